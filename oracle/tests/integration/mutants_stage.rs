//! The per-fragment stages (oracle/src/stage/) on cases their other tests leave out, each
//! expected value worked out by hand from the spec: they kill mutants of the stages that change
//! what a draw records or writes.

use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::rule::Rule;
use umbra_oracle::store::Aspect;
use umbra_oracle::trace::{Stage, TraceEvent};
use umbra_oracle::{explain, predict, Model};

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

/// 16x2, stencil cleared to 5: a sliver along y = 0.5 whose facing the snapping of its
/// vertices can flip (undecided_facing.rs), both faces with `face`.
fn sliver(face: StencilFace, stencil_on: bool) -> Scene {
    let (w, h) = (16, 2);
    let p = |x: f32, y: f32| vertex(w, h, x, y, 0.5, vec![]);
    test_scene(
        w,
        h,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(5)),
            Command::Stencil(StencilState {
                enabled: stencil_on,
                front: face,
                back: face,
            }),
            flat(vec![p(0.3, 0.47), p(8.3, 0.53), p(15.7, 0.49)], [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    )
}

/// GL 4.6 §17.3.6, §17.4.2: a fragment of either face that passes writes white either way,
/// and the trace lists that one written value once.
#[test]
fn either_face_writing_the_same_colour_is_traced_once() {
    let p = explain(&sliver(StencilFace::default(), true), Model::GL_SPEC, 8, 0);
    let draw = p
        .trace
        .iter()
        .find(|e| e.command == 2)
        .expect("the draw reaches (8,0)");
    let line = draw
        .text
        .lines()
        .find(|l| l.contains("draw buffer 0"))
        .expect("a colour line");
    assert!(line.ends_with("-> (255, 255, 255, 255)"), "{line}");
}

/// GL 4.6 §8.5, §9.2.4: a new pbuffer's stencil is undefined, any of 0..=255 on 8 bits;
/// ALWAYS with KEEP keeps whichever it is (§17.3.3), and no index beyond 8 bits appears. The
/// fragment's facing and coverage at (0,0) are decided: only the undefined contents leave the
/// value open.
#[test]
fn keep_on_an_undefined_stencil_keeps_every_eight_bit_index() {
    let s = test_scene(
        4,
        1,
        vec![
            stencil_both(StencilFace::default()),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(0, 0);
    for v in [0.0, 1.0, 5.0, 128.0, 254.0, 255.0] {
        assert!(t.admits(&[v], 1), "{v}: {t:?}");
    }
    assert!(!t.admits(&[256.0], 1), "{t:?}");
    assert!(!t.admits(&[257.0], 1), "{t:?}");
    assert!(t.rules.contains(Rule::UndefinedContents), "{t:?}");
    assert!(!t.rules.contains(Rule::FillRuleTie), "{t:?}");
}

/// GL 4.6 §17.3.3: a fragment that fails the stencil test is discarded; the depth test is not
/// performed, so the trace has no depth comparison for it.
#[test]
fn a_fragment_the_stencil_test_rejects_is_not_depth_tested() {
    let s = test_scene(
        4,
        1,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(0.25), Some(0)),
            stencil_both(StencilFace {
                func: CompareFunc::Never,
                ..StencilFace::default()
            }),
            depth_test(CompareFunc::Always, true),
            flat(full_viewport(0.5), [1.0; 4]),
        ],
    );
    let p = explain(&s, Model::GL_SPEC, 0, 0);
    let draw = p
        .trace
        .iter()
        .find(|e| e.command == 3)
        .expect("the draw reaches (0,0)");
    assert!(draw.text.contains("-> fail; sfail Keep"), "{}", draw.text);
    assert!(!draw.text.contains("depth: func"), "{}", draw.text);
}

/// GL 4.6 §2.3.5.2: clearing RGBA8 to 0.5 stores 127 or 128 (127.5 rounds either way); a draw
/// whose fragment fails the stencil test leaves that value and the rule that leaves it open.
#[test]
fn a_rejected_fragment_keeps_the_rules_of_the_value_it_leaves() {
    let s = test_scene(
        4,
        1,
        vec![
            clear(Some([0.5, 0.5, 0.5, 1.0]), None, Some(0)),
            stencil_both(StencilFace {
                func: CompareFunc::Never,
                ..StencilFace::default()
            }),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.admits(&[127.0, 127.0, 127.0, 255.0], 4), "{t:?}");
    assert!(t.admits(&[128.0, 128.0, 128.0, 255.0], 4), "{t:?}");
    assert!(!t.admits(&[255.0, 255.0, 255.0, 255.0], 4), "{t:?}");
    assert!(t.rules.contains(Rule::NormalizedConversion), "{t:?}");
}

/// P = (2.5, 2.5) is a vertex of both halves of the quad P, R = (5.5, 2.5), Q = (5.5, 5.5),
/// T = (2.5, 5.5) on 8x8, at the centre of pixel (2, 2): the fragment there lies on two edges
/// of each half (GL 4.6 §14.6.1), so at most one half produces it, either one. The lower half
/// is red, the upper green; stencil INCR counts the fragments.
#[test]
fn either_half_may_own_a_shared_vertex_at_a_pixel_centre() {
    let v = |x: f32, y: f32, c: [f32; 4]| vertex(8, 8, x, y, 0.5, vec![c]);
    let (red, green) = ([1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]);
    let vertices = vec![
        v(2.5, 2.5, red),
        v(5.5, 2.5, red),
        v(5.5, 5.5, red),
        v(2.5, 2.5, green),
        v(5.5, 5.5, green),
        v(2.5, 5.5, green),
    ];
    let s = test_scene(
        8,
        8,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0)),
            stencil_both(StencilFace {
                dppass: StencilOp::Incr,
                ..StencilFace::default()
            }),
            Command::Draw(Draw {
                vertices,
                program: Program::Outputs(vec![Source::Varying(0)]),
            }),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let color = p.readbacks[0].plane.texel(2, 2);
    assert!(color.admits(&[255.0, 0.0, 0.0, 255.0], 4), "{color:?}");
    assert!(color.admits(&[0.0, 255.0, 0.0, 255.0], 4), "{color:?}");
    let stencil = p.readbacks[1].plane.texel(2, 2);
    assert!(stencil.admits(&[1.0], 1), "{stencil:?}");
    assert!(!stencil.admits(&[2.0], 1), "{stencil:?}");
}

/// 4x1, colour black, depth 0.5, stencil 0. Draw 1: a white quad at window depth 0.5 with
/// depth LESS, read back. In D24, 0.5 is 8388607.5 (GL 4.6 §2.3.5.2): the cleared and the
/// incoming value are each 8388607 or 8388608, so LESS may pass or fail (§17.3.4) and (0,0),
/// covered by one triangle of a decided facing, is black or white for that reason alone.
/// Draw 2: a quad whose right edge passes through the centre of (0,0) (a fill-rule tie, the
/// fragment may or may not exist), rejected by stencil NEVER: it changes nothing there.
fn open_depth_then_rejected_tie() -> Scene {
    let tie = quad(4, 1, [-1.0, 0.0, 0.5, 1.0], 0.5, Winding::Ccw);
    test_scene(
        4,
        1,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(0.5), Some(0)),
            depth_test(CompareFunc::Less, true),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
            stencil_both(StencilFace {
                func: CompareFunc::Never,
                ..StencilFace::default()
            }),
            flat(tie, [0.0, 0.0, 1.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    )
}

#[test]
fn an_open_depth_test_leaves_the_colour_open_for_the_depth_conversion_only() {
    let p = predict(&open_depth_then_rejected_tie(), Model::GL_SPEC);
    for (k, r) in p.readbacks.iter().enumerate() {
        let t = r.plane.texel(0, 0);
        assert!(t.admits(&[0.0, 0.0, 0.0, 255.0], 4), "{k}: {t:?}");
        assert!(t.admits(&[255.0, 255.0, 255.0, 255.0], 4), "{k}: {t:?}");
        assert!(!t.admits(&[0.0, 0.0, 255.0, 255.0], 4), "{k}: {t:?}");
        assert!(t.rules.contains(Rule::DepthConversion), "{k}: {t:?}");
        assert!(!t.rules.contains(Rule::FillRuleTie), "{k}: {t:?}");
    }
}

/// GL 4.6 §8.5, §9.2.4: a new pbuffer's depth is undefined; a fragment at 0.5 (8388607 or
/// 8388608 in D24) that fails depth NEVER writes nothing (§17.3.4), so the depth buffer is
/// open for its undefined contents only, not for the conversion of a value never written.
#[test]
fn a_rejected_fragment_adds_nothing_to_an_undefined_depth() {
    let s = test_scene(
        4,
        1,
        vec![
            depth_test(CompareFunc::Never, true),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.admits(&[0.0], 1) && t.admits(&[8388607.0], 1), "{t:?}");
    assert!(t.rules.contains(Rule::UndefinedContents), "{t:?}");
    assert!(!t.rules.contains(Rule::DepthConversion), "{t:?}");
}

/// GL 4.6 §17.3.6: on a fixed-point buffer the blend result is clamped to [0, 1]. White plus
/// 0.5 (127 or 128 of 255 after §2.3.5.2) under ONE, ONE is at least 1: exactly 255, a value
/// the spec decides, so no rule leaves it open.
#[test]
fn an_additive_blend_that_saturates_is_exact() {
    let s = test_scene(
        4,
        1,
        vec![
            clear(Some([1.0; 4]), None, None),
            blend_all(BlendEquation::Add, BlendFactor::One, BlendFactor::One),
            flat(full_viewport(0.5), [0.5; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.is_exact() && t.admits(&[255.0; 4], 4), "{t:?}");
    assert!(t.rules.is_empty(), "{t:?}");
}

/// The colour accesses' `would_write` at `(0, 0)`, by draw command.
fn would_write_by_draw(s: &Scene) -> Vec<(usize, Option<[f64; 4]>)> {
    let p = explain(s, Model::GL_SPEC, 0, 0);
    p.trace
        .iter()
        .flat_map(|e| e.accesses.iter().map(move |a| (e.command, a)))
        .filter(|(_, a)| a.aspect == Aspect::Color && a.stage != Stage::Clear)
        .map(|(c, a)| (c, a.would_write.map(|v| v.map(|r| r.lo))))
        .collect()
}

/// GL 4.6 §17.3.4, §17.4.2: a fragment the depth test rejects for every stored value records
/// what it would have written had it passed, through the write mask (red and blue of magenta,
/// green and alpha kept from the clear to (0, 0, 0, 0)); one that passes records nothing.
#[test]
fn a_rejected_fragment_records_what_it_would_have_written_masked() {
    let s = test_scene(
        4,
        1,
        vec![
            clear(Some([0.0; 4]), Some(0.25), None),
            Command::ColorMask {
                draw_buffer: None,
                mask: [true, true, true, false],
            },
            // 0.5 LESS 0.25: rejected.
            depth_test(CompareFunc::Less, false),
            flat(full_viewport(0.5), [1.0, 0.0, 1.0, 1.0]),
            // 0.5 ALWAYS: written.
            depth_test(CompareFunc::Always, false),
            flat(full_viewport(0.5), [1.0, 0.0, 1.0, 1.0]),
        ],
    );
    assert_eq!(
        would_write_by_draw(&s),
        vec![(3, Some([255.0, 0.0, 255.0, 0.0])), (5, None)]
    );
}
