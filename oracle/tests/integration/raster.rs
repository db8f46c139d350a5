//! Rasterization (GL 4.6 §14.6.1): shared edges covered exactly once, ties reported, and each
//! driver's tie rule.

use crate::sweep::DRIVERS;
use umbra_cases::conformance::kit::{flat, quad, test_scene, Winding};
use umbra_cases::ir::*;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Driver, Model};

/// An 8x8 framebuffer; the quad [2.5, 5.5]^2 (two triangles sharing the diagonal) increments
/// the stencil where it covers.
fn counted_quad() -> Scene {
    let incr = StencilFace {
        dppass: StencilOp::Incr,
        ..StencilFace::default()
    };
    test_scene(
        8,
        8,
        vec![
            Command::Clear(Clear {
                stencil: Some(0),
                ..Clear::default()
            }),
            Command::Stencil(StencilState {
                enabled: true,
                front: incr,
                back: incr,
            }),
            flat(
                quad(8, 8, [2.5, 2.5, 5.5, 5.5], 0.5, Winding::Ccw),
                [1.0; 4],
            ),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    )
}

/// The stencil read back, row by row (GL rows, bottom first); every texel must be exact.
pub(crate) fn counts(scene: &Scene, model: Model) -> Vec<Vec<f64>> {
    let p = predict(scene, model);
    let plane = &p.readbacks[0].plane;
    (0..plane.height)
        .map(|y| {
            (0..plane.width)
                .map(|x| {
                    let t = plane.texel(x, y);
                    assert!(t.is_exact(), "{model:?} ({x},{y}) {t:?}");
                    t.alternatives[0].value[0].lo
                })
                .collect()
        })
        .collect()
}

#[test]
fn llvmpipe_owns_left_and_bottom_edges_exactly_once() {
    // Centres 2.5 lie on the left and bottom edges (owned), 5.5 on the right and top (not):
    // pixels 2..=4 in both axes, each exactly once (the diagonal is shared).
    let c = counts(&counted_quad(), Model::profile(Driver::Llvmpipe));
    for (y, row) in c.iter().enumerate() {
        for (x, v) in row.iter().enumerate() {
            let inside = (2..=4).contains(&x) && (2..=4).contains(&y);
            assert_eq!(*v, if inside { 1.0 } else { 0.0 }, "({x},{y})");
        }
    }
}

#[test]
fn lavapipe_owns_left_and_top_edges() {
    // Top-left in framebuffer rows becomes left-top after wgpu's flip: rows 3..=5.
    let c = counts(&counted_quad(), Model::profile(Driver::Lavapipe));
    for (y, row) in c.iter().enumerate() {
        for (x, v) in row.iter().enumerate() {
            let inside = (2..=4).contains(&x) && (3..=5).contains(&y);
            assert_eq!(*v, if inside { 1.0 } else { 0.0 }, "({x},{y})");
        }
    }
}

#[test]
fn spec_mode_reports_edge_ties_and_fixes_the_rest() {
    let p = predict(&counted_quad(), Model::GL_SPEC);
    let plane = &p.readbacks[0].plane;
    for y in 0..8u32 {
        for x in 0..8u32 {
            let t = plane.texel(x, y);
            let on_edge = (x == 2 || x == 5) && (2..=5).contains(&y)
                || (y == 2 || y == 5) && (2..=5).contains(&x);
            let inside = (3..=4).contains(&x) && (3..=4).contains(&y);
            if on_edge {
                assert!(
                    t.admits(&[0.0], 1) && t.admits(&[1.0], 1),
                    "({x},{y}) {t:?}"
                );
                assert!(!t.admits(&[2.0], 1), "never twice: ({x},{y}) {t:?}");
                assert!(t.rules.contains(Rule::FillRuleTie), "({x},{y}) {t:?}");
            } else if inside {
                // Including (3,3) and (4,4) on the shared diagonal: covered exactly once.
                assert!(t.is_exact() && t.admits(&[1.0], 1), "({x},{y}) {t:?}");
            } else {
                assert!(t.is_exact() && t.admits(&[0.0], 1), "({x},{y}) {t:?}");
            }
        }
    }
}

#[test]
fn every_profile_conforms_on_the_tie_quad() {
    let spec = predict(&counted_quad(), Model::GL_SPEC);
    for d in DRIVERS {
        let out = predict(&counted_quad(), Model::profile(d))
            .as_run_output()
            .expect("exact");
        let v = umbra_oracle::verdict::judge(&spec, &out);
        assert!(v.passed(), "{d:?}: {v:?}");
    }
}

#[test]
fn culling_discards_the_named_face() {
    let s = |cull| {
        test_scene(
            2,
            1,
            vec![
                Command::Clear(Clear {
                    color: Some([0.0; 4]),
                    ..Clear::default()
                }),
                Command::Raster(RasterState {
                    cull: Some(cull),
                    front_face: FrontFace::Ccw,
                }),
                flat(
                    quad(2, 1, [0.0, 0.0, 1.0, 1.0], 0.5, Winding::Ccw),
                    [1.0; 4],
                ),
                flat(quad(2, 1, [1.0, 0.0, 2.0, 1.0], 0.5, Winding::Cw), [1.0; 4]),
                Command::ReadBack(ReadBuffer::Color),
            ],
        )
    };
    for (cull, left, right) in [
        (CullFace::Back, 255.0, 0.0),
        (CullFace::Front, 0.0, 255.0),
        (CullFace::FrontAndBack, 0.0, 0.0),
    ] {
        let p = predict(&s(cull), Model::GL_SPEC);
        let plane = &p.readbacks[0].plane;
        assert!(plane.texel(0, 0).admits(&[left; 4], 4), "{cull:?}");
        assert!(plane.texel(1, 0).admits(&[right; 4], 4), "{cull:?}");
    }
}

#[test]
fn a_triangle_of_one_point_covers_no_centre() {
    // Three vertices at window (2, 2), on the 1/256 grid so snapping cannot move them: the
    // polygon has no interior and no edge of positive length, so no centre lies in it or on its
    // boundary (§14.6.1), although its edge functions vanish at every centre.
    let point = umbra_cases::conformance::kit::vertex(8, 8, 2.0, 2.0, 0.0, vec![]);
    let mut scene = counted_quad();
    let Command::Draw(d) = &mut scene.commands[2] else {
        panic!("counted_quad draws third");
    };
    d.vertices = vec![point; 3];
    let vulkan = Model {
        api: umbra_oracle::model::Api::Vulkan,
        ..Model::GL_SPEC
    };
    for model in [Model::GL_SPEC, vulkan] {
        let p = predict(&scene, model);
        for y in 0..8 {
            for x in 0..8 {
                let t = p.readbacks[0].plane.texel(x, y);
                assert!(
                    t.is_exact() && t.admits(&[0.0], 1),
                    "{model:?} ({x}, {y}): {t:?}"
                );
            }
        }
    }
}
