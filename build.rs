//! Records the git revision umbra is built from (`UMBRA_GIT_REVISION`), for the provenance of
//! every report; a build outside a git checkout says so.

use std::process::Command;

fn main() {
    let revision = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown (not built from a git checkout)".to_string());
    println!("cargo:rustc-env=UMBRA_GIT_REVISION={revision}");
    // A new commit changes HEAD's ref (or HEAD itself when detached). Only paths that exist:
    // cargo reruns a script whose watched path is missing on every build.
    for path in [".git/HEAD", ".git/refs/heads", ".git/packed-refs"] {
        if std::path::Path::new(path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
