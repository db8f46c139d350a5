//! repro.c in the case folder of every bad case on a GL stack: the C program of the scene
//! (`umbra repro --emit c`) under a header naming the stack, its environment and driver, and
//! the rule it broke. A scene the emitter refuses gets repro.txt saying why instead. Written
//! once per case folder (a run starts with its case folders cleared).

use std::path::Path;

use umbra_backends::stack::Kind;
use umbra_backends::Stack;

use super::case::{CaseReport, Status};
use super::dir::{case_dir, write_atomic};
use super::provenance::Provenance;
use crate::repro::header::{emit_failure, Failure};

/// Writes the repro of every bad GL case of `reports` whose folder has its scene and no repro.
pub fn write_repros(out: &Path, reports: &[CaseReport]) -> std::io::Result<()> {
    let provenance = Provenance::read(out);
    for r in reports.iter().filter(|r| wants_repro(r.status)) {
        let dir = case_dir(out, r);
        let scene_file = dir.join("scene.ron");
        if !scene_file.is_file() || dir.join("repro.c").exists() || dir.join("repro.txt").exists() {
            continue;
        }
        let Some(failure) = failure(r, provenance.as_ref()) else {
            continue;
        };
        let Ok(scene) = umbra_cases::load_file(&scene_file) else {
            continue;
        };
        match emit_failure(&scene, &failure) {
            Ok(program) => write_atomic(&dir.join("repro.c"), program.as_bytes())?,
            Err(why) => write_atomic(
                &dir.join("repro.txt"),
                format!("no repro.c: the C emitter does not support this scene: {why}\n")
                    .as_bytes(),
            )?,
        }
    }
    Ok(())
}

/// A driver's failure, crash or timeout (not the oracle's limits).
fn wants_repro(s: Status) -> bool {
    matches!(s, Status::Fail | Status::Crash | Status::Timeout)
}

/// What the header says of `r`, when its column is a GL stack (from the run's provenance, or a
/// built-in stack of that name).
fn failure(r: &CaseReport, provenance: Option<&Provenance>) -> Option<Failure> {
    let recorded = provenance.and_then(|p| p.stacks.iter().find(|s| s.name == r.column));
    let builtin = Stack::builtins().into_iter().find(|s| s.name() == r.column);
    let is_gl = match (recorded, &builtin) {
        (Some(s), _) => s.kind == Kind::Gl.name(),
        (None, Some(b)) => b.kind == Kind::Gl,
        (None, None) => false,
    };
    if !is_gl {
        return None;
    }
    let selection = match (recorded, &builtin) {
        (Some(s), _) => s.selection.clone(),
        (None, Some(b)) => b.selection(),
        (None, None) => String::new(),
    };
    let run_prefix = builtin.as_ref().filter(|b| b.device.is_none()).map(|b| {
        b.env
            .iter()
            .map(|(k, v)| format!("{k}={v} "))
            .collect::<String>()
    });
    let first_line = r.detail.lines().next().unwrap_or("").to_string();
    let rule = match &r.signature {
        Some(s) if !s.is_empty() => s.to_string(),
        _ => first_line.clone(),
    };
    Some(Failure {
        scene: r.scene.clone(),
        stack: r.column.clone(),
        selection,
        run_prefix,
        driver: recorded.map(|s| format!("{} ({}), {}", s.renderer, s.vendor, s.version)),
        status: r.status.short().to_string(),
        rule,
        detail: first_line,
    })
}
