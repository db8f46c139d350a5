//! Clipping makes new vertices (GL 4.6 §13.7), snapped like any other: coverage near a clipped
//! edge is open (Rule::ClippedVertex), the rest of the triangle is decided.

use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Model};

const W: u32 = 16;
const H: u32 = 4;

/// The near plane crosses the 16x4 viewport at window x = 4.515625 (1/64 right of the centres
/// of column 4): one triangle (0, 1), (32, 1), (0, 8) covering the viewport, z_c = (x -
/// 4.515625) / 16 (w = 1), with stencil INCR and depth LESS after clearing stencil 0, depth 1.
fn near_plane_scene() -> Scene {
    let z = |x: f32| (x - 4.515625) / 16.0;
    let p = |x: f32, y: f32| vertex(W, H, x, y, z(x), vec![]);
    test_scene(
        W,
        H,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
            depth_test(CompareFunc::Less, true),
            stencil_both(StencilFace {
                dppass: StencilOp::Incr,
                ..StencilFace::default()
            }),
            flat(vec![p(0.0, 0.0), p(32.0, 0.0), p(0.0, 8.0)], [1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    )
}

/// Column 4's centres lie 1/64 pixel outside the near plane: within the half 1/16 step a new
/// vertex may snap by, so they may be drawn (as SwiftShader and llvmpipe do for such pixels) or
/// clipped. Columns 3 and 5 are a whole half pixel away: decided.
#[test]
fn near_plane_opens_only_the_pixels_beside_the_clipped_edge() {
    let p = predict(&near_plane_scene(), Model::GL_SPEC);
    let stencil = |x, y| p.readbacks[0].plane.texel(x, y);
    for y in 0..H {
        let open = stencil(4, y);
        assert!(open.admits(&[0.0], 1) && open.admits(&[1.0], 1), "{open:?}");
        assert!(!open.admits(&[2.0], 1), "{open:?}");
        assert!(open.rules.contains(Rule::ClippedVertex), "{open:?}");
        for x in 0..4 {
            let t = stencil(x, y);
            assert!(t.is_exact() && t.admits(&[0.0], 1), "({x},{y}) {t:?}");
        }
        for x in 5..W {
            let t = stencil(x, y);
            assert!(t.is_exact() && t.admits(&[1.0], 1), "({x},{y}) {t:?}");
        }
    }
}

/// Depth of a clipped triangle: the plane through new vertices that may each move by about 1/32
/// pixel, |dz/dx| = 1/16: at most (1/32 + float error) / 16 ~ 0.0021 away from z = 5.984375 / 16
/// at column 10, never 0.01 away.
#[test]
fn clipped_depth_admits_the_moved_plane_and_no_more() {
    let p = predict(&near_plane_scene(), Model::GL_SPEC);
    let t = p.readbacks[1].plane.texel(10, 1);
    let d24 = |z: f64| (z * 16777215.0).round();
    let z = (10.5 - 4.515625) / 16.0;
    for ok in [z, z - 0.0019, z + 0.0019] {
        assert!(t.admits(&[d24(ok)], 1), "{ok}: {t:?}");
    }
    for bad in [z - 0.01, z + 0.01] {
        assert!(!t.admits(&[d24(bad)], 1), "{bad}: {t:?}");
    }
    assert!(t.rules.contains(Rule::ClippedVertex), "{t:?}");
}

/// A triangle wholly inside the clip volume is not widened by the clipping rule.
#[test]
fn unclipped_triangle_has_no_clipping_slack() {
    let z = |x: f32| x / 32.0;
    let p = |x: f32, y: f32| vertex(W, H, x, y, z(x), vec![]);
    let s = test_scene(
        W,
        H,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
            depth_test(CompareFunc::Always, true),
            flat(vec![p(0.0, 0.0), p(16.0, 0.0), p(0.0, 4.0)], [1.0; 4]),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    let pred = predict(&s, Model::GL_SPEC);
    let t = pred.readbacks[0].plane.texel(4, 1);
    assert!(!t.rules.contains(Rule::ClippedVertex), "{t:?}");
}

/// Clip-family scenes on the spec: the x, y, near and far crossings predict without a lint of
/// an unmodelled triangle, and some of their pixels are open by the clipping rule.
#[test]
fn clip_family_names_the_rule() {
    for s in umbra_cases::conformance::clip::all() {
        let p = predict(&s, Model::GL_SPEC);
        let stencil = p.readbacks.last().expect("stencil read-back");
        let mut open = 0;
        for y in 0..s.default_framebuffer.height {
            for x in 0..s.default_framebuffer.width {
                if stencil
                    .plane
                    .texel(x, y)
                    .rules
                    .contains(Rule::ClippedVertex)
                {
                    open += 1;
                }
            }
        }
        assert!(open > 0, "{}: no pixel opened by clipping", s.name);
    }
}

/// Colour after clearing black and drawing one white triangle over the 4x4 target.
fn drawn(triangle: Vec<Vertex>, model: Model) -> umbra_oracle::Prediction {
    let scene = test_scene(
        4,
        4,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
            flat(triangle, [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    predict(&scene, model)
}

#[test]
fn a_triangle_just_beyond_the_far_plane_is_open_by_precision_not_by_clipping() {
    // Every vertex at z_c = w_c (1 + 2^-23): no edge is cut (the whole triangle lies beyond
    // the plane), so an open z test is interpolation's precision (§2.3.4.1), no new vertex.
    let beyond = 1.0 + f32::EPSILON;
    let p = drawn(
        vec![
            vertex(4, 4, -4.0, -4.0, beyond, vec![]),
            vertex(4, 4, 12.0, -4.0, beyond, vec![]),
            vertex(4, 4, -4.0, 12.0, beyond, vec![]),
        ],
        Model::GL_SPEC,
    );
    let t = p.readbacks[0].plane.texel(1, 1);
    assert!(
        t.admits(&[0.0, 0.0, 0.0, 255.0], 4) && t.admits(&[255.0; 4], 4),
        "{t:?}"
    );
    assert!(t.rules.contains(Rule::FloatPrecision), "{t:?}");
    assert!(!t.rules.contains(Rule::ClippedVertex), "{t:?}");
}

/// A triangle with a vertex inside the 4x4 viewport at (0.25, 0.25) whose two edges from it
/// leave the viewport: clipping cuts them (new vertices), covering pixel (1, 1) well inside.
fn cut_triangle() -> Vec<Vertex> {
    vec![
        vertex(4, 4, 0.25, 0.25, 0.5, vec![]),
        vertex(4, 4, 12.0, 0.5, 0.5, vec![]),
        vertex(4, 4, 0.5, 12.0, 0.5, vec![]),
    ]
}

#[test]
fn an_exact_colour_names_no_interpolation_or_clipping_rule() {
    // A flat colour over a triangle that clipping cuts: the colour does not depend on where
    // the new vertices land, so the covered pixel's value is exact and names no rule.
    let p = drawn(cut_triangle(), Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(1, 1);
    assert!(t.is_exact() && t.admits(&[255.0; 4], 4), "{t:?}");
    assert_eq!(t.rules, umbra_oracle::rule::Rules::NONE, "{t:?}");
}

#[test]
fn a_vertex_at_w_below_zero_leaves_every_target_texel_open() {
    // Homogeneous clipping of w <= 0 is not modelled: every texel may be anything, by
    // Rule::Unmodelled, in every model.
    let mut triangle = full_viewport(0.5);
    triangle.truncate(3);
    triangle[0].position = [1.0, 1.0, 0.5, -1.0];
    for model in [
        Model::GL_SPEC,
        Model::profile(umbra_oracle::Driver::Llvmpipe),
    ] {
        let p = drawn(triangle.clone(), model);
        for (x, y) in [(0, 0), (3, 3)] {
            let t = p.readbacks[0].plane.texel(x, y);
            assert!(t.admits(&[0.0, 0.0, 0.0, 255.0], 4), "{model:?}: {t:?}");
            assert!(t.admits(&[17.0, 99.0, 201.0, 3.0], 4), "{model:?}: {t:?}");
            assert!(t.rules.contains(Rule::Unmodelled), "{model:?}: {t:?}");
        }
    }
}

#[test]
fn a_masked_write_keeps_the_kept_channels_rules_and_adds_none_for_an_exact_colour() {
    // Draw 1 leaves pixel (1, 1) open by interpolation (a varying colour between texel values);
    // draw 2, red only through the colour mask, writes an exact value from a clipped triangle:
    // the channels it keeps stay open and keep naming interpolation's rule (GL 4.6 §17.4.2),
    // and nothing in the new value is clipping's.
    let varying = |c: f32| vec![[c, 0.3, 0.7, 0.9]];
    let interpolated = vec![
        vertex(4, 4, 0.0, 0.0, 0.5, varying(0.1)),
        vertex(4, 4, 4.0, 0.0, 0.5, varying(0.2)),
        vertex(4, 4, 0.0, 4.0, 0.5, varying(0.3)),
    ];
    let scene = test_scene(
        4,
        4,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
            outputs(interpolated, vec![Source::Varying(0)]),
            Command::ColorMask {
                draw_buffer: None,
                mask: [true, false, false, false],
            },
            flat(cut_triangle(), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&scene, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(1, 1);
    assert!(!t.is_exact(), "{t:?}");
    assert!(
        t.rules.contains(Rule::FloatPrecision),
        "the kept channels' rule: {t:?}"
    );
    assert!(!t.rules.contains(Rule::ClippedVertex), "{t:?}");
}
