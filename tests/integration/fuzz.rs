//! The fuzzer against the test-only faulty backends (the llvmpipe profile with one injected
//! fault): with the default budget it finds each fault on every seed of `SEEDS`, minimizes a
//! failure to a scene of at most 3 commands besides its read-backs, and shows it in the report.
//!
//! What is counted: commands that are not `ReadBack`. A stencil fault cannot be shown in fewer
//! than a stencil clear (new storage is undefined), the stencil state, a draw and a read-back of
//! stencil; "at most 3 commands" is read as "at most 3 commands before the read-back(s)".

use std::path::PathBuf;
use std::process::Command as Process;

use umbra::fuzz::fault::{clean_passes, Fault};
use umbra::fuzz::{
    case_ids, commands_without_readbacks, fuzz_ids, minimize_generated, write_findings,
    write_report, Backend, CaseId, Finding, FuzzOptions, DEFAULT_CASES,
};
use umbra_cases::ir::{Command, ReadBuffer, StencilOp};
use umbra_oracle::Model;

const SEED: u64 = 1;
/// Failures minimized per seed; the smallest must have at most [`most_commands`] commands.
const MINIMIZED: usize = 3;

/// The commands besides read-backs a minimized failure of `fault` needs at most: a state
/// command and a draw or blit, and the clear or image the difference is seen on. CONSTANT_ALPHA
/// read as CONSTANT_COLOR needs the blend colour, the blend state and the draw, and, when the
/// constant weighs the destination (the case the generators mostly give), a clear that makes
/// the destination non-zero: each of the four is needed (without the clear the destination is
/// 0, without the blend colour the constant is, without the blend state nothing blends), and
/// no reduction moves the factor from the destination to the source.
fn most_commands(fault: Fault) -> usize {
    match fault {
        Fault::ConstantAlphaAsColor => 4,
        _ => 3,
    }
}
/// The seeds every fault must be found on.
const SEEDS: std::ops::RangeInclusive<u64> = 1..=5;

fn out_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz-test")
        .join(name)
}

fn finds_and_minimizes(fault: Fault) {
    for seed in SEEDS {
        finds_and_minimizes_on(fault, seed);
    }
}

fn finds_and_minimizes_on(fault: Fault, seed: u64) {
    let out = out_dir(&format!("{}-{seed}", fault.name().replace(':', "-")));
    let mut backend = Backend::Fault(fault);
    let quick = FuzzOptions {
        progress: false,
        minimize: false,
    };
    let mut summary = fuzz_ids(
        &mut backend,
        &case_ids(&[], DEFAULT_CASES, seed),
        seed,
        quick,
    );
    assert!(
        !summary.findings.is_empty(),
        "{} seed {seed}: no failure in {DEFAULT_CASES} cases\n{}",
        fault.name(),
        summary.text()
    );
    // The first few failures of the fault's own (the unfaulted profile passes them; the others
    // are the profile's modelled bugs), minimized as `umbra fuzz` does; the smallest replaces
    // its case.
    let mut minimized: Vec<Finding> = summary
        .findings
        .iter()
        .filter(|f| clean_passes(&f.original))
        .take(MINIMIZED)
        .map(|first| {
            let id = CaseId {
                key: first.key,
                name: first.original.name.clone(),
            };
            minimize_generated(&mut backend, &id)
                .unwrap_or_else(|| panic!("{}: {} no longer fails", fault.name(), id.name))
        })
        .collect();
    minimized.sort_by_key(|f| commands_without_readbacks(&f.minimized));
    let f = minimized.swap_remove(0);
    for (scene, r) in summary.scenes.iter_mut().zip(summary.reports.iter_mut()) {
        if r.scene == f.original.name {
            *scene = f.minimized.clone();
            *r = f.report.clone();
        }
    }
    summary.findings = vec![f.clone()];
    if let Err(e) =
        write_findings(&out, &summary, Model::GL_SPEC).and_then(|()| write_report(&out, &summary))
    {
        panic!("{e}");
    }
    let m = &f.minimized;
    // The minimizer only removes: never more commands than the original.
    assert!(m.commands.len() <= f.original.commands.len(), "{}", m.name);
    // The minimized scene is a failure of the fault: it fails on the faulty backend and the
    // unfaulted profile passes it.
    assert!(fault.run(m).status.is_bad(), "{}: no longer fails", m.name);
    assert!(clean_passes(m), "{}: fails without the fault too", m.name);
    assert!(
        commands_without_readbacks(m) <= most_commands(fault),
        "{} seed {seed}: the smallest of {MINIMIZED} failures, {}, minimized to {} commands besides read-backs:\n{}",
        fault.name(),
        m.name,
        commands_without_readbacks(m),
        umbra_cases::to_ron(m)
    );
    // It is shown in the report: in index.html, and in its case directory as the minimized
    // scene (which reads back as the same scene), the verdict with the explain trace, and
    // expected / actual / difference images.
    let index = std::fs::read_to_string(out.join("index.html")).unwrap_or_default();
    assert!(index.contains(&m.name), "{} not in index.html", m.name);
    let dir = umbra::report::dir::case_dir(&out, &f.report);
    match umbra_cases::load_file(&dir.join("scene.ron")) {
        Ok(s) => assert_eq!(&s, m, "{}", dir.display()),
        Err(e) => panic!("{e}"),
    }
    let verdict = std::fs::read_to_string(dir.join("verdict.txt")).unwrap_or_default();
    assert!(
        verdict.contains("explain") && verdict.contains("expected"),
        "{verdict}"
    );
    let files: Vec<String> = std::fs::read_dir(&dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    for kind in ["-expected.", "-actual.", "-difference.png"] {
        assert!(
            files.iter().any(|f| f.contains(kind)),
            "{kind} in {files:?}"
        );
    }
}

#[test]
fn finds_incr_wrap() {
    finds_and_minimizes(Fault::IncrWrap);
}

#[test]
fn finds_invert_ignoring_the_write_mask() {
    finds_and_minimizes(Fault::InvertIgnoresMask);
}

#[test]
fn finds_swapped_stencil_faces() {
    finds_and_minimizes(Fault::SwappedFaces);
}

#[test]
fn finds_constant_alpha_as_constant_color() {
    finds_and_minimizes(Fault::ConstantAlphaAsColor);
}

#[test]
fn finds_linear_blits_filtering_as_nearest() {
    finds_and_minimizes(Fault::LinearBlitAsNearest);
}

/// Seeds the faults of issue #15 must be found on, without minimizing (each minimization
/// costs more than the detection).
const DETECTION_SEEDS: std::ops::RangeInclusive<u64> = 1..=3;

/// `fault` fails a case of the default budget on every seed of [`DETECTION_SEEDS`], and the
/// unfaulted profile passes that case (the failure is the fault's).
fn detects(fault: Fault) {
    let quick = FuzzOptions {
        progress: false,
        minimize: false,
    };
    for seed in DETECTION_SEEDS {
        let summary = fuzz_ids(
            &mut Backend::Fault(fault),
            &case_ids(&[], DEFAULT_CASES, seed),
            seed,
            quick,
        );
        // A failure the unfaulted profile passes is the fault's (the others are findings of
        // the profile itself).
        let ours = summary.findings.iter().any(|f| clean_passes(&f.original));
        assert!(
            ours,
            "{} seed {seed}: no failure of the fault's own in {DEFAULT_CASES} cases\n{}",
            fault.name(),
            summary.text()
        );
    }
}

/// A driver that clamps the blend colour to [0, 1] on float targets is caught (issue #15: the
/// generators before float targets with constants above 1 let it pass 200 cases of seed 1).
#[test]
fn finds_the_blend_colour_clamped_on_float_targets() {
    detects(Fault::FloatBlendColorClamped);
}

/// A driver whose depth EQUAL passes where LEQUAL would is caught (other geometry redrawn under
/// EQUAL, issue #15).
#[test]
fn finds_depth_equal_as_lequal() {
    detects(Fault::DepthEqualAsLequal);
}

/// The same seed gives the same findings, and a finding minimizes the same way twice.
#[test]
fn fuzzing_is_deterministic() {
    let fault = Fault::ConstantAlphaAsColor;
    let quick = FuzzOptions {
        progress: false,
        minimize: false,
    };
    let ids = case_ids(&[], DEFAULT_CASES, SEED);
    let run = || fuzz_ids(&mut Backend::Fault(fault), &ids, SEED, quick);
    let (a, b) = (run(), run());
    assert_eq!(a.text(), b.text());
    let Some(first) = a.findings.first() else {
        panic!("no finding\n{}", a.text())
    };
    let id = CaseId {
        key: first.key,
        name: first.original.name.clone(),
    };
    let minimized = || {
        minimize_generated(&mut Backend::Fault(fault), &id)
            .map(|f| f.minimized)
            .unwrap_or_else(|| panic!("{} no longer fails", id.name))
    };
    assert_eq!(minimized(), minimized());
}

/// Against a predicate that only asks for an INCR somewhere, the smallest valid scene is the
/// stencil command alone (all its other fields reset) and one read-back, on a 1x1 framebuffer:
/// every other command can go, and halving stops at 1.
#[test]
fn minimizer_reaches_the_smallest_scene_of_a_synthetic_predicate() {
    let scene = umbra_cases::strategy::generate(SEED, 400)
        .into_iter()
        .find(|s| has_incr(s) && s.commands.len() > 6)
        .unwrap_or_else(|| panic!("no generated scene with INCR"));
    let m = umbra::fuzz::minimize::minimize(&scene, &mut |s| has_incr(s));
    assert_eq!(m.commands.len(), 2, "{m:#?}");
    assert!(matches!(m.commands[1], Command::ReadBack(_)), "{m:#?}");
    let Command::Stencil(st) = &m.commands[0] else {
        panic!("{m:#?}")
    };
    // One face keeps INCR in one op; every other field is GL's default.
    let incr_ops = [st.front, st.back]
        .iter()
        .flat_map(|f| [f.sfail, f.dpfail, f.dppass])
        .filter(|op| *op == StencilOp::Incr)
        .count();
    assert_eq!(incr_ops, 1, "{st:?}");
    assert_eq!(
        (m.default_framebuffer.width, m.default_framebuffer.height),
        (1, 1)
    );
    assert!(m.textures.is_empty() && m.renderbuffers.is_empty() && m.framebuffers.is_empty());
}

fn has_incr(s: &umbra_cases::ir::Scene) -> bool {
    s.commands.iter().any(|c| match c {
        Command::Stencil(st) => [st.front, st.back]
            .iter()
            .any(|f| [f.sfail, f.dpfail, f.dppass].contains(&StencilOp::Incr)),
        _ => false,
    })
}

/// `umbra replay` exits 1 on a scene that fails on the backend, 0 without a backend; `umbra
/// minimize` prints a scene that loads.
#[test]
fn replay_and_minimize_commands() {
    let exe = env!("CARGO_BIN_EXE_umbra");
    let dir = out_dir("cli");
    let scene = umbra_cases::strategy::generate(SEED, DEFAULT_CASES)
        .into_iter()
        .find(|s| Fault::IncrWrap.run(s).status.is_bad())
        .unwrap_or_else(|| panic!("no INCR failure in {DEFAULT_CASES} cases"));
    let file = dir.join("failing.ron");
    if let Err(e) = umbra::report::dir::write_atomic(&file, umbra_cases::to_ron(&scene).as_bytes())
    {
        panic!("{}: {e}", file.display());
    }
    let run = |args: &[&str]| match Process::new(exe).args(args).output() {
        Ok(o) => o,
        Err(e) => panic!("{exe}: {e}"),
    };
    let path = file.to_string_lossy().into_owned();
    let oracle = run(&["replay", &path]);
    assert_eq!(oracle.status.code(), Some(0), "{oracle:?}");
    let faulty = run(&["replay", &path, "--backend", "fault:incr-wrap"]);
    assert_eq!(faulty.status.code(), Some(1), "{faulty:?}");
    let min = run(&["minimize", &path, "--backend", "fault:incr-wrap"]);
    assert_eq!(min.status.code(), Some(0), "{min:?}");
    let text = String::from_utf8_lossy(&min.stdout);
    match umbra_cases::parse(&text, "minimize output") {
        Ok(m) => {
            assert!(Fault::IncrWrap.run(&m).status.is_bad());
            assert!(m.commands.contains(&Command::ReadBack(ReadBuffer::Stencil)));
        }
        Err(e) => panic!("{e}\n{text}"),
    }
}

/// `umbra fuzz --jobs N`: cases judged on N backends and decided in case order, so the findings
/// (the lowest-index case of each signature, the later ones listed under it) and every report
/// file are the same for any N, timings aside; `--minimize-budget 0` holds for every finding.
#[test]
fn fuzz_reports_are_the_same_for_any_jobs() {
    let exe = env!("CARGO_BIN_EXE_umbra");
    let base = out_dir("jobs");
    let run = |jobs: &str| {
        let out = base.join(format!("jobs{jobs}"));
        let args = [
            "fuzz",
            "--backend",
            "fault:incr-wrap",
            "--cases",
            "200",
            "--minimize-budget",
            "0",
            "--jobs",
            jobs,
            "--out",
        ];
        let o = match Process::new(exe).args(args).arg(&out).output() {
            Ok(o) => o,
            Err(e) => panic!("{exe}: {e}"),
        };
        assert_eq!(o.status.code(), Some(1), "{o:?}");
        // The summary, without the provenance before it.
        let summary: Vec<String> = String::from_utf8_lossy(&o.stdout)
            .lines()
            .skip_while(|l| !l.starts_with("fuzz fault:incr-wrap seed 1"))
            .take_while(|l| !l.starts_with("report:"))
            .map(str::to_string)
            .collect();
        (out, summary)
    };
    let (one, summary) = run("1");
    let index = |name: &str| -> usize {
        let n = name.rsplit('-').next().unwrap_or("");
        n.parse()
            .unwrap_or_else(|_| panic!("{name}: not a generated case"))
    };
    let mut grouped = 0;
    for (line, next) in summary.iter().zip(summary.iter().skip(1)) {
        let Some(duplicates) = next.strip_prefix("  and ") else {
            continue;
        };
        assert!(
            line.contains("not minimized: the minimize budget"),
            "{line}"
        );
        let representative = index(line.split(' ').next().unwrap_or(""));
        let later = duplicates.rsplit_once("): ").map_or("", |(_, l)| l);
        for name in later.split(", ") {
            assert!(index(name) > representative, "{line}\n{next}");
        }
        grouped += 1;
    }
    assert!(
        grouped > 0,
        "no signature met twice:\n{}",
        summary.join("\n")
    );
    let reference = crate::run_parallel::comparable(&one);
    for jobs in ["2", "3"] {
        let (out, text) = run(jobs);
        assert_eq!(text, summary, "--jobs {jobs}");
        crate::run_parallel::assert_same(&reference, &crate::run_parallel::comparable(&out), jobs);
    }
}
