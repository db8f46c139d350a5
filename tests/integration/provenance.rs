//! Provenance in every report format: the console lines and summary.txt, junit.xml's properties,
//! provenance.json (index.html, through Chromium, in report_html); an expectations file made on
//! another driver is a warning at the top.

use std::path::Path;

use umbra::harness::expectations::{Expectations, MadeOn};
use umbra::harness::stacks::reported_profile;
use umbra::report::case::{CaseReport, Status};
use umbra::report::dir::write_summary;
use umbra::report::junit::write_junit;
use umbra::report::provenance::Provenance;
use umbra_backends::{BackendInfo, Stack};

use crate::common;

/// llvmpipe's report as its GL backend gives it.
fn llvmpipe_info() -> BackendInfo {
    BackendInfo {
        stack: Stack::gl_llvmpipe(),
        renderer: "llvmpipe (LLVM 15.0.6, 256 bits)".into(),
        vendor: "Mesa/X.org".into(),
        version: "4.5 (Core Profile) Mesa 22.3.6".into(),
        driver: String::new(),
        api: "OpenGL core through EGL (surfaceless)".into(),
        notes: String::new(),
    }
}

/// A provenance of one stack whose expectations were made on Mesa 22.0, written to `dir`.
pub fn write_sample(dir: &Path, reports: &[CaseReport]) -> Provenance {
    let info = llvmpipe_info();
    let made_elsewhere = Expectations {
        made_on: Some(MadeOn {
            renderer: info.renderer.clone(),
            version: "4.5 (Core Profile) Mesa 22.0.0".into(),
        }),
        ..Expectations::default()
    };
    let mut p = Provenance::start(42, 7);
    p.add_stack(&info, reported_profile(&info), &made_elsewhere);
    p.count(reports);
    p.write(dir).expect("provenance.json written");
    p
}

/// The fields every format must show.
pub const FIELDS: [&str; 7] = [
    "llvmpipe (LLVM 15.0.6, 256 bits)",
    "Mesa/X.org",
    "4.5 (Core Profile) Mesa 22.3.6",
    "GALLIUM_DRIVER=llvmpipe",
    "OpenGL core through EGL (surfaceless)",
    "Mesa 22.0.0",
    env!("UMBRA_GIT_REVISION"),
];

fn case(column: &str) -> CaseReport {
    CaseReport {
        scene: "stencil-a".into(),
        group: "stencil".into(),
        column: column.into(),
        status: Status::Pass,
        detail: String::new(),
        profile_finding: None,
        explain: vec![],
        compared: 4,
        open: 0,
        signature: None,
    }
}

#[test]
fn every_report_format_records_what_ran() {
    let dir = common::temp_dir("provenance");
    let reports = vec![case("gl-llvmpipe"), case("gl-llvmpipe")];
    let columns = vec!["gl-llvmpipe".to_string()];
    let p = write_sample(&dir, &reports);
    assert_eq!(p.cases.get("gl-llvmpipe"), Some(&2));
    assert_eq!(p.stacks[0].profile, "llvmpipe");
    assert!(!p.command_line.is_empty() && p.date.ends_with('Z'));
    write_summary(&dir, "matrix", &reports, &[]).expect("summary written");
    write_junit(&dir, &reports, &columns).expect("junit written");
    let console = p.lines().join("\n");
    let summary = std::fs::read_to_string(dir.join("summary.txt")).expect("summary.txt");
    let junit = std::fs::read_to_string(dir.join("junit.xml")).expect("junit.xml");
    let json = std::fs::read_to_string(dir.join("provenance.json")).expect("provenance.json");
    for (format, text) in [
        ("console", &console),
        ("summary.txt", &summary),
        ("junit.xml", &junit),
        ("provenance.json", &json),
    ] {
        for f in FIELDS
            .iter()
            .chain([&p.date.as_str(), &p.command_line[0].as_str()])
        {
            assert!(text.contains(f), "{format} lacks {f}:\n{text}");
        }
    }
    // The warning is at the top: summary.txt's first lines, junit.xml's properties.
    let warning = summary
        .lines()
        .position(|l| l.starts_with("WARNING: gl-llvmpipe: expectations"))
        .expect("a warning line");
    assert!(warning < summary.lines().position(|l| l == "matrix").unwrap_or(0));
    assert!(junit.contains("<property name=\"warning\""), "{junit}");
    assert!(junit.contains("<property name=\"stack.profile\" value=\"llvmpipe\"/>"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_stack_without_a_model_is_judged_by_no_profile() {
    let info = BackendInfo {
        stack: Stack::new("vulkan", umbra_backends::Kind::Vulkan),
        renderer: "SwiftShader Device (Subzero)".into(),
        driver: "SwiftShader driver".into(),
        ..llvmpipe_info()
    };
    let mut p = Provenance::start(1, 0);
    p.add_stack(&info, reported_profile(&info), &Expectations::default());
    assert_eq!(p.stacks[0].profile, "none");
    assert!(p.warnings.is_empty());
    assert!(p.lines().join("\n").contains("profile none"));
}
