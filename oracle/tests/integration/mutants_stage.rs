//! The per-fragment stages (oracle/src/stage/) on cases their other tests leave out, each
//! expected value worked out by hand from the spec: they kill mutants of the stages that change
//! what a draw records or writes.

use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::store::Aspect;
use umbra_oracle::trace::{Stage, TraceEvent};
use umbra_oracle::{explain, Model};

/// The stage each event's colour access names, in order, at `(x, y)`.
fn colour_stages(trace: &[TraceEvent]) -> Vec<Stage> {
    trace
        .iter()
        .flat_map(|e| e.accesses.iter())
        .filter(|a| a.aspect == Aspect::Color)
        .map(|a| a.stage)
        .collect()
}

/// GL 4.6 §17.3.3, §17.3.4: a fragment the stencil test rejects is decided by the stencil
/// stage, one that passes it and fails the depth test by the depth stage, and one that passes
/// both (blending off) writes its converted output.
#[test]
fn the_trace_names_the_stage_that_decided_each_fragment() {
    // Depth cleared to 0.25; every quad is at window depth 0.5. On 4x1 the quads'
    // diagonal passes below the centre of pixel (0, 0): one triangle covers it.
    let s = test_scene(
        4,
        1,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(0.25), Some(0)),
            // Stencil NEVER: rejected by the stencil test.
            stencil_both(StencilFace {
                func: CompareFunc::Never,
                ..StencilFace::default()
            }),
            flat(full_viewport(0.5), [1.0; 4]),
            // Stencil ALWAYS, depth 0.5 LESS 0.25: rejected by the depth test.
            stencil_both(StencilFace::default()),
            depth_test(CompareFunc::Less, true),
            flat(full_viewport(0.5), [1.0; 4]),
            // Depth ALWAYS: passes both, written as output.
            depth_test(CompareFunc::Always, true),
            flat(full_viewport(0.5), [1.0; 4]),
        ],
    );
    let p = explain(&s, Model::GL_SPEC, 0, 0);
    let draws: Vec<TraceEvent> = p.trace.into_iter().filter(|e| e.command != 0).collect();
    assert_eq!(
        colour_stages(&draws),
        vec![Stage::Stencil, Stage::Depth, Stage::Output],
        "{draws:#?}"
    );
    let not_written = "colour: not written";
    assert!(draws[0].text.contains(not_written), "{}", draws[0].text);
    assert!(draws[1].text.contains(not_written), "{}", draws[1].text);
    assert!(!draws[2].text.contains(not_written), "{}", draws[2].text);
}
