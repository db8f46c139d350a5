//! Helpers the `cargo test` runs share: starting a stack's worker, where a stack that cannot
//! start is a failure under UMBRA_REQUIRE_BACKENDS=1 (CI) and a reported skip otherwise.

use std::path::{Path, PathBuf};
use std::time::Duration;

use umbra_backends::worker::{Worker, WorkerOptions};
use umbra_backends::Stack;
use umbra_cases::conformance::kit;
use umbra_cases::ir::{Command, ReadBuffer, Scene};

/// UMBRA_REQUIRE_BACKENDS=1: a missing stack fails the test.
pub fn required() -> bool {
    umbra_backends::backends_required()
}

/// An empty scratch directory for one test, named by `tag` and this process.
pub fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("umbra-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary directory");
    d
}

/// The umbra executable the tests start workers from.
pub fn exe() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_umbra"))
}

/// Reports a test part that cannot run here: a failure when backends are required, a printed
/// skip otherwise. Returns so that the caller can `return` after it.
pub fn skip(why: &str) {
    assert!(!required(), "{why}, and UMBRA_REQUIRE_BACKENDS=1");
    eprintln!("skipping: {why}");
}

/// A worker for `stack` (60 s per case), or `None` with the reason and the package that
/// provides it printed; panics instead when the stack is required.
pub fn spawn_or_skip(stack: Stack, what: &str) -> Option<Worker> {
    let options = WorkerOptions {
        timeout: Duration::from_secs(60),
        ..WorkerOptions::default()
    };
    spawn_with_or_skip(stack, options, what)
}

/// [`spawn_or_skip`] with the caller's worker options.
pub fn spawn_with_or_skip(stack: Stack, options: WorkerOptions, what: &str) -> Option<Worker> {
    match Worker::spawn(exe(), stack.clone(), options) {
        Ok(w) => Some(w),
        Err(e) => {
            assert!(
                !required(),
                "{} is required but cannot start: {e}",
                stack.name()
            );
            eprintln!(
                "skipping {what} on {}: {e} (install: apt-get install {})",
                stack.name(),
                stack.package()
            );
            None
        }
    }
}

/// A 3x2 default framebuffer cleared to (1, 0, 0, 1): RGBA8 stores RNE(c * 255), so every
/// texel reads (255, 0, 0, 255).
pub fn red_scene() -> Scene {
    kit::scene_with(
        "red",
        "smoke",
        3,
        2,
        vec![
            kit::clear(Some([1.0, 0.0, 0.0, 1.0]), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    )
}
