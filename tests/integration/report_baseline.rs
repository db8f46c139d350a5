//! `--baseline FILE` in deqp-runner's shape, on a fault backend: a first run's failures
//! (taken from its results.csv, as a CI keeps them) listed in the baseline are expected
//! failures in the second run, which then exits 0; a listed case that passes is an unexpected
//! pass; every report format agrees. A malformed baseline is refused naming file and line.

use std::path::Path;
use std::process::{Command, Output};

use umbra::report::results::{self, CiStatus, CsvLine};

use crate::common;

const BACKEND: &str = "fault:incr-wrap";

fn fuzz(out: &Path, extra: &[&str]) -> Output {
    Command::new(common::exe())
        .args(["fuzz", "--backend", BACKEND, "--cases", "40", "--seed", "1"])
        .args(["--no-minimize", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("umbra runs")
}

fn results_csv(out: &Path) -> Vec<CsvLine> {
    let text = std::fs::read_to_string(out.join("results.csv")).expect("results.csv");
    results::parse_csv(&text).unwrap_or_else(|e| panic!("{e}"))
}

fn status_of(lines: &[CsvLine], name: &str) -> Option<CiStatus> {
    lines.iter().find(|l| l.name == name).map(|l| l.status)
}

#[test]
fn a_baseline_expects_its_failures_and_flags_its_passes() {
    let first = common::temp_dir("baseline-first");
    let run = fuzz(&first, &[]);
    assert_eq!(run.status.code(), Some(1), "the fault is found: {run:?}");
    let lines = results_csv(&first);
    let failed: Vec<&CsvLine> = lines
        .iter()
        .filter(|l| l.status == CiStatus::Fail)
        .collect();
    let passed = lines
        .iter()
        .find(|l| l.status == CiStatus::Pass)
        .expect("a passing case");
    assert!(!failed.is_empty(), "no failure on {BACKEND}");
    assert!(failed
        .iter()
        .all(|l| l.name.starts_with("fault:incr-wrap@")));

    // The first run's failures (one as Crash: any listed failure is expected), a pass, and a
    // comment; a results.csv line with its duration is a baseline line too.
    let mut baseline = String::from("# known on the fault backend\n");
    for (i, l) in failed.iter().enumerate() {
        let listed = if i == 0 { "Crash" } else { "Fail" };
        baseline.push_str(&format!("{},{listed}\n", l.name));
    }
    baseline.push_str(&format!("{},Fail,0.250\n", passed.name));
    let file = first.join("fails.txt");
    std::fs::write(&file, baseline).expect("baseline written");

    let second = common::temp_dir("baseline-second");
    let run = fuzz(&second, &["--baseline", &file.to_string_lossy()]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "every failure is in the baseline: {run:?}"
    );
    let lines = results_csv(&second);
    for l in &failed {
        assert_eq!(
            status_of(&lines, &l.name),
            Some(CiStatus::ExpectedFail),
            "{}",
            l.name
        );
    }
    assert_eq!(
        status_of(&lines, &passed.name),
        Some(CiStatus::UnexpectedPass)
    );
    let unlisted_bad = lines
        .iter()
        .filter(|l| matches!(l.status, CiStatus::Fail | CiStatus::UnexpectedPass))
        .count();
    assert_eq!(unlisted_bad, 1, "only the listed pass stands out");

    // The other formats say the same.
    let json = results::read_json(&second.join("results.json")).expect("results.json");
    let record = |name: &str| json.cases.iter().find(|c| c.name == name).expect("case");
    assert_eq!(record(&failed[0].name).umbra_status, "xfail");
    assert!(record(&failed[0].name)
        .detail
        .starts_with("baseline: listed as Crash, got Fail"));
    assert_eq!(record(&passed.name).umbra_status, "XPASS");
    let junit = std::fs::read_to_string(second.join("junit.xml")).expect("junit.xml");
    assert!(!junit.contains("<failure"), "{junit}");
    let summary = std::fs::read_to_string(second.join("summary.txt")).expect("summary.txt");
    assert!(summary.contains("XPASS"), "{summary}");
    let _ = std::fs::remove_dir_all(&first);
    let _ = std::fs::remove_dir_all(&second);
}

#[test]
fn a_malformed_baseline_is_refused_naming_file_and_line() {
    let dir = common::temp_dir("baseline-bad");
    let file = dir.join("fails.txt");
    std::fs::write(
        &file,
        "fault:incr-wrap@gen-1-0,Fail\nfault:incr-wrap@gen-1-1,Failed\n",
    )
    .expect("written");
    let run = fuzz(&dir.join("out"), &["--baseline", &file.to_string_lossy()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{run:?}");
    assert!(
        stderr.contains(&format!("{}:2:", file.display())) && stderr.contains("Failed"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
