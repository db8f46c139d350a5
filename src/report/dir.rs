//! The report directory (target/umbra-report by default): the matrix, one line per case, and
//! for every case that did not pass its scene, its detail and the explain trace. Files are
//! written to a temporary name of their own (hidden, with the pid) and renamed, so an
//! interrupted run leaves complete files and no file of the user's is overwritten.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use umbra_cases::ir::Scene;

use super::case::{CaseReport, Status};
use crate::harness::judge::oracle_limits;
use crate::harness::prediction_cache;

/// Writes `contents` to `path` atomically; an error names the file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let named =
        |e: std::io::Error| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()));
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(named)?;
    }
    let tmp = temp_path(path);
    let written = std::fs::File::create_new(&tmp)
        .and_then(|mut f| {
            f.write_all(contents)?;
            f.sync_all()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written.map_err(named)
}

/// A temporary name next to `path` that no other write uses: `.<name>.<pid>.<n>.tmp`.
fn temp_path(path: &Path) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(
        ".{name}.{}.{}.tmp",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ))
}

/// The default report directory.
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("umbra-report")
}

/// A report path component for a scene or column name.
pub fn file_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The directory of a case in the report: `cases/<column>/<scene>/`.
pub fn case_dir(dir: &Path, r: &CaseReport) -> PathBuf {
    dir.join("cases")
        .join(file_name(&r.column))
        .join(file_name(&r.scene))
}

/// Writes the files of one case that did not pass (scene, detail, trace).
pub fn write_case(dir: &Path, scene: &Scene, r: &CaseReport) -> std::io::Result<()> {
    if r.status == Status::Pass
        && r.profile_finding.is_none()
        && !scene.group.starts_with("effect-")
    {
        return Ok(());
    }
    let case_dir = case_dir(dir, r);
    write_atomic(
        &case_dir.join("scene.ron"),
        umbra_cases::to_ron(scene).as_bytes(),
    )?;
    let mut text = format!("{} on {}: {}\n{}\n", r.scene, r.column, r.status, r.detail);
    if let Some(p) = &r.profile_finding {
        text.push_str(&format!("\nprofile finding (bit-exact comparison): {p}\n"));
    }
    if !r.explain.is_empty() {
        text.push_str("\nexplain (first differing pixel):\n");
        for l in &r.explain {
            text.push_str(&format!("  {l}\n"));
        }
    }
    write_atomic(&case_dir.join("verdict.txt"), text.as_bytes())
}

/// Writes expected, actual and difference images of every read-back of a case.
pub fn write_case_images(
    dir: &Path,
    scene: &Scene,
    r: &CaseReport,
    spec: umbra_oracle::Model,
    actual: Option<&umbra_cases::ir::RunOutput>,
) -> std::io::Result<()> {
    let case_dir = case_dir(dir, r);
    // The prediction the case was judged against, from the spec cache; one of its own only for
    // a scene the oracle's limits refuse.
    let prediction = match prediction_cache::prediction(scene, spec, oracle_limits()) {
        Ok(p) => p,
        Err(_) => std::sync::Arc::new(umbra_oracle::predict(scene, spec)),
    };
    for e in &prediction.readbacks {
        let a = actual.and_then(|o| o.readbacks.iter().find(|x| x.command == e.command));
        let stem = format!("command{}-{:?}", e.command, e.buffer).to_lowercase();
        let how = a.map(|a| a.observed).unwrap_or_default();
        super::images::write_images(&case_dir, &stem, &e.observed(spec, how), a)?;
    }
    Ok(())
}

/// Writes the summary of a finished run: matrix, lints and one line per case.
pub fn write_summary(
    dir: &Path,
    matrix: &str,
    reports: &[CaseReport],
    notes: &[String],
) -> std::io::Result<()> {
    write_summary_marked(dir, None, matrix, reports, notes)
}

/// Writes the summary, with the incomplete-run `marker` under its title when there is one.
pub fn write_summary_marked(
    dir: &Path,
    marker: Option<&str>,
    matrix: &str,
    reports: &[CaseReport],
    notes: &[String],
) -> std::io::Result<()> {
    let mut text = String::from("umbra conformance report\n\n");
    if let Some(m) = marker {
        text.push_str(m);
        text.push_str("\n\n");
    }
    text.push_str(&super::provenance::summary_block(dir));
    text.push_str(matrix);
    text.push('\n');
    for n in notes {
        text.push_str(n);
        text.push('\n');
    }
    text.push_str("\ncases:\n");
    for r in reports {
        text.push_str(&format!(
            "  {:8} {:14} {:40} {} texels, {} open{}{}\n",
            r.status.short(),
            r.column,
            r.scene,
            r.compared,
            r.open,
            if r.detail.is_empty() {
                String::new()
            } else {
                format!(": {}", r.detail.lines().next().unwrap_or(""))
            },
            if r.profile_finding.is_some() {
                " [profile finding]"
            } else {
                ""
            },
        ));
    }
    write_atomic(&dir.join("summary.txt"), text.as_bytes())
}

/// Removes the case folders an earlier run left in `dir/cases` (files umbra writes there:
/// scenes, verdicts, images, temporary files). A folder that holds anything else is kept and
/// returned, to be listed as stale.
pub fn remove_stale_cases(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let cases = dir.join("cases");
    if !cases.is_dir() {
        return Ok(vec![]);
    }
    let mut kept = Vec::new();
    for column in std::fs::read_dir(&cases)? {
        let column = column?.path();
        if !column.is_dir() {
            kept.push(column);
            continue;
        }
        for case in std::fs::read_dir(&column)? {
            let case = case?.path();
            if !remove_case_files(&case)? {
                kept.push(case);
            }
        }
        let _ = std::fs::remove_dir(&column);
    }
    let _ = std::fs::remove_dir(&cases);
    Ok(kept)
}

/// Removes the files umbra writes in one case folder, then the folder; false when something
/// else is in it (then it stays).
fn remove_case_files(case: &Path) -> std::io::Result<bool> {
    if !case.is_dir() {
        return Ok(false);
    }
    let mut foreign = false;
    for entry in std::fs::read_dir(case)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if entry.file_type()?.is_file() && is_case_file(&name) {
            std::fs::remove_file(entry.path())?;
        } else {
            foreign = true;
        }
    }
    if !foreign {
        std::fs::remove_dir(case)?;
    }
    Ok(!foreign)
}

/// A file name umbra writes in a case folder.
fn is_case_file(name: &str) -> bool {
    matches!(
        name,
        "scene.ron" | "verdict.txt" | "original.ron" | "repro.c" | "repro.txt"
    ) || [".png", ".exr", ".tmp"].iter().any(|e| name.ends_with(e))
}

/// The case folders in `dir/cases` (`cases/<column>/<scene>`).
pub fn case_dirs(dir: &Path) -> Vec<PathBuf> {
    let subdirs = |d: &Path| -> Vec<PathBuf> {
        std::fs::read_dir(d)
            .map(|entries| {
                entries
                    .filter_map(|e| Some(e.ok()?.path()))
                    .filter(|p| p.is_dir())
                    .collect()
            })
            .unwrap_or_default()
    };
    let mut all: Vec<PathBuf> = subdirs(&dir.join("cases"))
        .iter()
        .flat_map(|c| subdirs(c))
        .collect();
    all.sort();
    all
}
