//! Shared by the gl_* tests. A driver is chosen by the environment when libEGL loads, so a test
//! of a stack re-runs its own test binary with one ignored child test selected and the stack's
//! environment set; the child opens the stack the parent named.
//!
//! With UMBRA_REQUIRE_BACKENDS=1 a stack that cannot be opened fails the child; otherwise it is
//! reported and the child returns.

use std::process::Command as Process;

use umbra_backends::gl::GlBackend;
use umbra_backends::Stack;

/// Names, in the child's environment, the stack its parent started it for.
const CHILD_ENV: &str = "UMBRA_GL_TEST_STACK";

/// Runs the ignored test `child` (its path in this binary, `module::test`) in a child process with `stack`'s environment,
/// and fails unless it ran and passed.
pub fn in_child(child: &str, stack: Stack) {
    let exe = std::env::current_exe().expect("the test binary knows its path");
    let out = Process::new(exe)
        .args([
            "--exact",
            child,
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, stack.name())
        .envs(&stack.env)
        .env(
            "MESA_SHADER_CACHE_DIR",
            umbra_backends::worker::default_shader_cache_dir(),
        )
        .output()
        .expect("the test binary starts");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!(
        "--- {} child stdout ---\n{stdout}\n--- stderr ---\n{stderr}",
        stack.name()
    );
    assert!(
        out.status.success(),
        "{}: the child failed ({})",
        stack.name(),
        out.status
    );
    assert!(
        stdout.contains("1 passed"),
        "{}: the child ran no test",
        stack.name()
    );
}

/// In a child started by [`in_child`]: the stack its parent named, opened. `None` when the test
/// was not started by a parent, or when the stack does not open and is not required.
pub fn open_in_child() -> Option<(Stack, GlBackend)> {
    let Ok(name) = std::env::var(CHILD_ENV) else {
        eprintln!("{CHILD_ENV} is not set: this test is started by its parent test");
        return None;
    };
    let stack = Stack::from_name(&name).expect("the parent passes a stack name");
    match GlBackend::open(&stack) {
        Ok(b) => Some((stack, b)),
        Err(e) if umbra_backends::backends_required() => {
            panic!("{name}: cannot open (UMBRA_REQUIRE_BACKENDS=1): {e}")
        }
        Err(e) => {
            eprintln!("{name}: backend not available, skipping: {e}");
            None
        }
    }
}
