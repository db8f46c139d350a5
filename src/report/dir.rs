//! The report directory (target/umbra-report by default): the matrix, one line per case, and
//! for every case that did not pass its scene, its detail and the explain trace. Files are
//! written to a temporary name and renamed, so an interrupted run leaves complete files.

use std::io::Write;
use std::path::{Path, PathBuf};

use umbra_cases::ir::Scene;

use super::case::{CaseReport, Status};

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension("tmp");
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(contents)?;
    f.sync_all()?;
    std::fs::rename(&tmp, path)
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
    let prediction = umbra_oracle::predict(scene, spec);
    for e in &prediction.readbacks {
        let a = actual.and_then(|o| o.readbacks.iter().find(|x| x.command == e.command));
        let stem = format!("command{}-{:?}", e.command, e.buffer).to_lowercase();
        let how = a.map(|a| a.observed).unwrap_or_default();
        super::images::write_images(&case_dir, &stem, &e.observed(spec, how), a)?;
    }
    Ok(())
}

/// Writes the summary: matrix, lints and one line per case.
pub fn write_summary(
    dir: &Path,
    matrix: &str,
    reports: &[CaseReport],
    notes: &[String],
) -> std::io::Result<()> {
    let mut text = String::from("umbra conformance report\n\n");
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
