//! The fuzzer against the test-only faulty backends (the llvmpipe profile with one injected
//! fault): with the default budget and seed 1 it finds each fault, and minimizes a failure to a
//! scene of at most 3 commands besides its read-backs.
//!
//! What is counted: commands that are not `ReadBack`. A stencil fault cannot be shown in fewer
//! than a stencil clear (new storage is undefined), the stencil state, a draw and a read-back of
//! stencil; "at most 3 commands" is read as "at most 3 commands before the read-back(s)".

use std::path::PathBuf;
use std::process::Command as Process;

use umbra::fuzz::fault::{clean_passes, Fault};
use umbra::fuzz::{commands_without_readbacks, fuzz, Backend, DEFAULT_CASES};
use umbra_cases::ir::{Command, ReadBuffer, StencilOp};

const SEED: u64 = 1;

fn out_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz-test")
        .join(name)
}

fn finds_and_minimizes(fault: Fault) {
    let out = out_dir(&fault.name().replace(':', "-"));
    let mut backend = Backend::Fault(fault);
    let summary = match fuzz(&mut backend, DEFAULT_CASES, SEED, &out, false) {
        Ok(s) => s,
        Err(e) => panic!("fuzz {}: {e}", fault.name()),
    };
    assert!(
        !summary.findings.is_empty(),
        "{}: no failure in {DEFAULT_CASES} cases\n{}",
        fault.name(),
        summary.text()
    );
    for f in &summary.findings {
        let m = &f.minimized;
        // The minimizer only removes: never more commands than the original.
        assert!(m.commands.len() <= f.original.commands.len(), "{}", m.name);
        assert!(
            m.commands.iter().any(|c| matches!(c, Command::ReadBack(_))),
            "{}: the minimized scene reads nothing back",
            m.name
        );
        // The minimized scene is a failure of the fault: it fails on the faulty backend and
        // the unfaulted profile passes it.
        assert!(fault.run(m).status.is_bad(), "{}: no longer fails", m.name);
        assert!(clean_passes(m), "{}: fails without the fault too", m.name);
        // It was written to the report directory and reads back as the same scene.
        let file = umbra::fuzz::finding_dir(&out, fault.name()).join(format!("{}.ron", m.name));
        match umbra_cases::load_file(&file) {
            Ok(s) => assert_eq!(&s, m, "{}", file.display()),
            Err(e) => panic!("{e}"),
        }
    }
    let smallest = summary
        .findings
        .iter()
        .map(|f| commands_without_readbacks(&f.minimized))
        .min()
        .unwrap_or(usize::MAX);
    assert!(
        smallest <= 3,
        "{}: smallest minimized scene has {smallest} commands besides read-backs\n{}",
        fault.name(),
        summary.text()
    );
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

/// The same seed gives the same findings, minimized the same way.
#[test]
fn fuzzing_is_deterministic() {
    let fault = Fault::ConstantAlphaAsColor;
    let run = |dir: &str| {
        let mut b = Backend::Fault(fault);
        match fuzz(&mut b, DEFAULT_CASES, SEED, &out_dir(dir), false) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        }
    };
    let (a, b) = (run("det-a"), run("det-b"));
    assert_eq!(a.text(), b.text());
    let scenes = |s: &umbra::fuzz::FuzzSummary| {
        s.findings
            .iter()
            .map(|f| f.minimized.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(scenes(&a), scenes(&b));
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
    if let Err(e) =
        umbra::harness::report::write_atomic(&file, umbra_cases::to_ron(&scene).as_bytes())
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
