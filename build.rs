//! Records the git revision umbra is built from (`UMBRA_GIT_REVISION`), for the provenance of
//! every report; a build outside a git checkout says so.

use std::process::Command;

/// `git ARGS` in the package's directory, trimmed; `None` when git fails or says nothing.
fn git(args: &[&str]) -> Option<String> {
    Command::new("git")
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
}

fn main() {
    let revision = git(&["rev-parse", "HEAD"])
        .unwrap_or_else(|| "unknown (not built from a git checkout)".to_string());
    println!("cargo:rustc-env=UMBRA_GIT_REVISION={revision}");
    // A new commit changes HEAD's ref (or HEAD itself when detached). HEAD lives in the git
    // directory, the refs in the common one: both are `.git` in a plain clone, but a linked
    // worktree's `.git` is a file naming its own directory. Only paths that exist: cargo reruns
    // a script whose watched path is missing on every build.
    let dirs = (
        git(&["rev-parse", "--git-dir"]),
        git(&["rev-parse", "--git-common-dir"]),
    );
    if let (Some(dir), Some(common)) = dirs {
        for path in [
            format!("{dir}/HEAD"),
            format!("{common}/refs/heads"),
            format!("{common}/packed-refs"),
        ] {
            if std::path::Path::new(&path).exists() {
                println!("cargo:rerun-if-changed={path}");
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
