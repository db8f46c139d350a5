//! Shared edges (GL 4.6 §14.6.1) and joint outcomes in spec mode, on an 8x8 target where the
//! diagonal from P = (2.5, 2.5) to Q = (5.5, 5.5) runs through the pixel centres (3.5, 3.5) and
//! (4.5, 4.5): every triangle with that edge has a fill-rule tie at pixels (3,3) and (4,4).
//! "If two polygons lie on either side of a common edge (with identical endpoints) on which a
//! fragment center lies, then exactly one of the polygons results in the production of the
//! fragment"; nothing is required of polygons on the same side.

use umbra_cases::conformance::kit::{
    blend_all, clear, depth_test, flat, stencil_both, test_scene, vertex,
};
use umbra_cases::ir::*;
use umbra_oracle::store::Texel;
use umbra_oracle::{predict, Model, Prediction};

const N: u32 = 8;

fn v(x: f32, y: f32, z: f32) -> Vertex {
    vertex(N, N, x, y, z, vec![])
}

/// P, R = (5.5, 2.5), Q: below the diagonal, counter-clockwise.
fn below(z: f32) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z), v(5.5, 2.5, z), v(5.5, 5.5, z)]
}

/// P, Q, T = (2.5, 5.5): above the diagonal, counter-clockwise (the quad's other half).
fn above(z: f32) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z), v(5.5, 5.5, z), v(2.5, 5.5, z)]
}

/// `below` mirrored across the diagonal: P, T, Q, clockwise.
fn mirrored(z: f32) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z), v(2.5, 5.5, z), v(5.5, 5.5, z)]
}

/// P, S = (7.5, 2.5), Q: below the diagonal like `below`, counter-clockwise (a fold).
fn folded(z: f32) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z), v(7.5, 2.5, z), v(5.5, 5.5, z)]
}

/// Clear black, stencil 0; every fragment increments the stencil (ALWAYS, INCR).
fn counting(mut draws: Vec<Command>) -> Vec<Command> {
    let mut c = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
        stencil_both(StencilFace {
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
    ];
    c.append(&mut draws);
    c.push(Command::ReadBack(ReadBuffer::Color));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    c
}

fn stencil_at(p: &Prediction, x: u32, y: u32) -> &Texel {
    p.readbacks[1].plane.texel(x, y)
}

fn color_at(p: &Prediction, x: u32, y: u32) -> &Texel {
    p.readbacks[0].plane.texel(x, y)
}

/// The stencil counts a pixel admits, of 0..=3.
fn counts(t: &Texel) -> Vec<u32> {
    (0..=3).filter(|&k| t.admits(&[k as f64], 1)).collect()
}

const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

/// Spec mode counts exactly one fragment at both tie pixels of the diagonal under `draws`.
fn assert_diagonal_counted_once(draws: Vec<Command>) {
    let p = predict(&test_scene(N, N, counting(draws)), Model::GL_SPEC);
    for (x, y) in [(3, 3), (4, 4)] {
        assert_eq!(counts(stencil_at(&p, x, y)), [1], "({x},{y})");
    }
}

#[test]
fn a_fold_over_a_shared_edge_admits_zero_one_or_two_fragments() {
    // Both third vertices lie below the diagonal: §14.6.1's rule does not apply, and each tie
    // is the implementation's (0, 1 or 2). Inside both triangles, (4, 3) is counted twice.
    let mut v = below(0.5);
    v.extend(folded(0.5));
    let p = predict(
        &test_scene(N, N, counting(vec![flat(v, WHITE)])),
        Model::GL_SPEC,
    );
    for (x, y) in [(3, 3), (4, 4)] {
        assert_eq!(counts(stencil_at(&p, x, y)), [0, 1, 2], "({x},{y})");
    }
    assert_eq!(counts(stencil_at(&p, 4, 3)), [2]);
}

#[test]
fn a_triangle_and_its_mirror_image_cover_the_shared_edge_exactly_once() {
    // Opposite windings, third vertices on opposite sides: exactly one fragment (the class of a
    // zero-area bug that drops both or draws both).
    let mut v = below(0.5);
    v.extend(mirrored(0.5));
    assert_diagonal_counted_once(vec![flat(v, WHITE)]);
}

#[test]
fn a_clipped_triangle_still_shares_its_unclipped_edge() {
    // F = (40, -30) lies below the diagonal, far outside the viewport, so clipping cuts the
    // edges to and from F (new vertices, GL 4.6 §13.7) but not P -> Q: the ties there pair with
    // `above`'s as without clipping. P, Q, F is clockwise, P, F, Q counter-clockwise (the
    // rasterizer walks their edges in opposite directions).
    let (pv, qv, fv) = (v(2.5, 2.5, 0.5), v(5.5, 5.5, 0.5), v(40.0, -30.0, 0.5));
    for mut vertices in [
        vec![pv.clone(), qv.clone(), fv.clone()],
        vec![pv.clone(), fv.clone(), qv.clone()],
    ] {
        vertices.extend(above(0.5));
        assert_diagonal_counted_once(vec![flat(vertices, WHITE)]);
    }
}

#[test]
fn quad_halves_in_two_consecutive_draws_cover_the_shared_edge_exactly_once() {
    // Two adjacent Draw commands with the same program: the edge is still shared (§14.6.1
    // speaks of polygons, not of one draw call).
    assert_diagonal_counted_once(vec![flat(below(0.5), WHITE), flat(above(0.5), WHITE)]);
}

/// A triangle covering pixels (3,3) and (4,4) well inside it.
fn between(z: f32) -> Vec<Vertex> {
    vec![v(0.0, 0.0, z), v(8.0, 0.0, z), v(8.0, 8.0, z)]
        .into_iter()
        .chain([v(0.0, 0.0, z), v(8.0, 8.0, z), v(0.0, 8.0, z)])
        .collect()
}

fn u8s(c: [f32; 4]) -> [f64; 4] {
    c.map(|v| (v as f64 * 255.0).round())
}

#[test]
fn a_pair_with_another_triangle_between_keeps_each_order_and_no_hull() {
    // One draw: the lower half (red, near), a quad over everything (blue, middle), the upper
    // half (green, far), depth LESS with writes. Where the lower half takes the tie pixel it
    // wins and the quad fails: red; where the upper half takes it, the quad passes and the upper
    // half fails: blue. Green never shows, nor any blend of the halves' colours.
    let mut vertices = below(0.2);
    vertices.extend(between(0.5));
    vertices.extend(above(0.8));
    // One program for all three: the colour comes from a varying, constant per triangle.
    let colors = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
    ];
    let per = [3, 6, 3];
    let mut k = 0;
    for (c, n) in colors.iter().zip(per) {
        for _ in 0..n {
            vertices[k].varyings = vec![*c];
            k += 1;
        }
    }
    let draw = Command::Draw(Draw {
        vertices,
        program: Program::Outputs(vec![Source::Varying(0)]),
    });
    let commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
        depth_test(CompareFunc::Less, true),
        draw,
        Command::ReadBack(ReadBuffer::Color),
    ];
    let p = predict(&test_scene(N, N, commands), Model::GL_SPEC);
    for (x, y) in [(3, 3), (4, 4)] {
        let t = color_at(&p, x, y);
        assert!(t.admits(&u8s(colors[0]), 4), "red at ({x},{y}): {t:?}");
        assert!(t.admits(&u8s(colors[1]), 4), "blue at ({x},{y}): {t:?}");
        assert!(!t.admits(&u8s(colors[2]), 4), "green at ({x},{y}): {t:?}");
        assert!(
            !t.admits(&[128.0, 128.0, 0.0, 255.0], 4),
            "a hull at ({x},{y}): {t:?}"
        );
        assert_eq!(t.alternatives.len(), 2, "({x},{y}) {t:?}");
    }
}

#[test]
fn a_pair_with_another_triangle_between_under_additive_blending_gives_both_orders_only() {
    // ONE, ONE: lower half + quad, or quad + upper half; never both halves, neither, or a
    // mixture of their colours (the old hull admitted (51, 51, 102)).
    let a = [0.4, 0.0, 0.0, 0.0];
    let c = [0.0, 0.0, 0.4, 0.0];
    let b = [0.0, 0.4, 0.0, 0.0];
    let mut vertices = below(0.5);
    vertices.extend(between(0.5));
    vertices.extend(above(0.5));
    for (k, vtx) in vertices.iter_mut().enumerate() {
        vtx.varyings = vec![if k < 3 {
            a
        } else if k < 9 {
            c
        } else {
            b
        }];
    }
    let commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
        blend_all(BlendEquation::Add, BlendFactor::One, BlendFactor::One),
        Command::Draw(Draw {
            vertices,
            program: Program::Outputs(vec![Source::Varying(0)]),
        }),
        Command::ReadBack(ReadBuffer::Color),
    ];
    let p = predict(&test_scene(N, N, commands), Model::GL_SPEC);
    for (x, y) in [(3, 3), (4, 4)] {
        let t = color_at(&p, x, y);
        assert!(
            t.admits(&[102.0, 0.0, 102.0, 255.0], 4),
            "A + C at ({x},{y}): {t:?}"
        );
        assert!(
            t.admits(&[0.0, 102.0, 102.0, 255.0], 4),
            "C + B at ({x},{y}): {t:?}"
        );
        for never in [
            [51.0, 51.0, 102.0, 255.0],
            [102.0, 102.0, 102.0, 255.0],
            [0.0, 0.0, 102.0, 255.0],
        ] {
            assert!(!t.admits(&never, 4), "{never:?} at ({x},{y}): {t:?}");
        }
    }
}

/// The triangle (0, 0), (8, 0), (0, 8): its hypotenuse runs through the centre of (3, 4) (and
/// every pixel with x + y = 7), a tie no other triangle shares.
fn corner() -> Vec<Vertex> {
    vec![v(0.0, 0.0, 0.5), v(8.0, 0.0, 0.5), v(0.0, 8.0, 0.5)]
}

#[test]
fn colour_and_stencil_stay_joint_within_a_draw() {
    // Stencil EQUAL 0, INCR: the tie triangle (red) then a quad over everything (green). If the
    // tie fragment exists it writes red and stencil 1, and the quad then fails; if not, the quad
    // writes green. Black (neither) cannot remain: per-aspect alternatives admitted it.
    let mut vertices = corner();
    vertices.extend(between(0.5));
    for (k, vtx) in vertices.iter_mut().enumerate() {
        vtx.varyings = vec![if k < 3 {
            [1.0, 0.0, 0.0, 1.0]
        } else {
            [0.0, 1.0, 0.0, 1.0]
        }];
    }
    let commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0)),
        stencil_both(StencilFace {
            func: CompareFunc::Equal,
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
        Command::Draw(Draw {
            vertices,
            program: Program::Outputs(vec![Source::Varying(0)]),
        }),
        Command::ReadBack(ReadBuffer::Color),
        Command::ReadBack(ReadBuffer::Stencil),
    ];
    let p = predict(&test_scene(N, N, commands), Model::GL_SPEC);
    let t = color_at(&p, 3, 4);
    assert!(t.admits(&[255.0, 0.0, 0.0, 255.0], 4), "{t:?}");
    assert!(t.admits(&[0.0, 255.0, 0.0, 255.0], 4), "{t:?}");
    assert!(!t.admits(&[0.0, 0.0, 0.0, 255.0], 4), "{t:?}");
    assert_eq!(counts(stencil_at(&p, 3, 4)), [1]);
}

#[test]
fn colour_and_stencil_stay_joint_across_draws() {
    // Draw 1: the tie triangle, red, stencil INCR: (red, 1) or (black, 0). Draw 2 (another
    // program): a quad, green, where the stencil EQUALs 1: (green, 1) or (black, 0). Red cannot
    // remain: per-aspect alternatives admitted (red, 0).
    let commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0)),
        stencil_both(StencilFace {
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
        flat(corner(), [1.0, 0.0, 0.0, 1.0]),
        stencil_both(StencilFace {
            func: CompareFunc::Equal,
            reference: 1,
            ..StencilFace::default()
        }),
        flat(between(0.5), [0.0, 1.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
        Command::ReadBack(ReadBuffer::Stencil),
    ];
    let p = predict(&test_scene(N, N, commands), Model::GL_SPEC);
    let t = color_at(&p, 3, 4);
    assert!(t.admits(&[0.0, 255.0, 0.0, 255.0], 4), "{t:?}");
    assert!(t.admits(&[0.0, 0.0, 0.0, 255.0], 4), "{t:?}");
    assert!(!t.admits(&[255.0, 0.0, 0.0, 255.0], 4), "{t:?}");
    assert_eq!(counts(stencil_at(&p, 3, 4)), [0, 1]);
}

#[test]
fn a_masked_clear_keeps_the_rules_of_alternatives_it_leaves_apart_and_none_it_merges() {
    // A lone triangle's tie pixels hold black (not drawn) or green (drawn) by FillRuleTie.
    // Clearing red only leaves two values, still by that rule; clearing green only merges them
    // into one exact value, which names no rule.
    let green = [0.0, 1.0, 0.0, 1.0];
    let masked_clear = |mask: [bool; 4]| {
        let commands = vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
            flat(below(0.5), green),
            Command::ColorMask {
                draw_buffer: None,
                mask,
            },
            clear(Some([1.0; 4]), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ];
        let p = predict(&test_scene(N, N, commands), Model::GL_SPEC);
        p.readbacks[0].plane.texel(3, 3).clone()
    };
    let apart = masked_clear([true, false, false, false]);
    assert_eq!(apart.alternatives.len(), 2, "{apart:?}");
    assert!(
        apart.rules.contains(umbra_oracle::rule::Rule::FillRuleTie),
        "{apart:?}"
    );
    let merged = masked_clear([false, true, false, false]);
    assert!(merged.is_exact(), "{merged:?}");
    assert_eq!(merged.rules, umbra_oracle::rule::Rules::NONE, "{merged:?}");
}

#[test]
fn a_stencil_clear_writes_through_the_front_write_mask() {
    // GL 4.6 §17.4.3: the front write mask applies to the stencil clear. Pixel (3, 3) is a tie
    // of a lone triangle counted by INCR: stencil 0 or 1 by FillRuleTie; (4, 3) inside: 1.
    let masked_clear = |write_mask: u32| {
        let mut commands = counting(vec![flat(below(0.5), WHITE)]);
        let reads = commands.split_off(commands.len() - 2);
        commands.extend([
            stencil_both(StencilFace {
                write_mask,
                ..StencilFace::default()
            }),
            clear(None, None, Some(0xF6)),
        ]);
        commands.extend(reads);
        predict(&test_scene(N, N, commands), Model::GL_SPEC)
    };
    // 0xF0: the clear's high bits over the counted low ones; the tie stays two values.
    let p = masked_clear(0xF0);
    assert_eq!(counts_over(stencil_at(&p, 4, 3), 0xF0), [1]);
    let tie = stencil_at(&p, 3, 3);
    assert_eq!(counts_over(tie, 0xF0), [0, 1], "{tie:?}");
    assert!(
        tie.rules.contains(umbra_oracle::rule::Rule::FillRuleTie),
        "{tie:?}"
    );
    // 0: nothing written; 0xFF: the whole value, the tie merged into it.
    let p = masked_clear(0);
    assert_eq!(counts(stencil_at(&p, 4, 3)), [1]);
    let p = masked_clear(0xFF);
    let t = stencil_at(&p, 3, 3);
    assert!(t.is_exact() && t.admits(&[246.0], 1), "{t:?}");
    // 0x01: the clear's 0 over the counted bit merges the tie into one exact 0, by no rule.
    let p = masked_clear(0x01);
    let t = stencil_at(&p, 3, 3);
    assert!(t.is_exact() && t.admits(&[0.0], 1), "{t:?}");
    assert_eq!(t.rules, umbra_oracle::rule::Rules::NONE, "{t:?}");
}

/// The counts of 0..=3 a stencil texel admits on top of the bits `base`.
fn counts_over(t: &Texel, base: u32) -> Vec<u32> {
    (0..=3)
        .filter(|&k| t.admits(&[(base | k) as f64], 1))
        .collect()
}

/// The suite's `raster-shared-edges-quad-drawn-twice-additive` (the same quad, lower half red
/// and upper half green, drawn twice under ONE, ONE with the stencil counting), with `between`
/// inserted between its two draws.
fn quad_twice(between: Vec<Command>) -> Prediction {
    let mut scene = umbra_cases::conformance::shared_edges::all()
        .into_iter()
        .find(|s| s.name == "raster-shared-edges-quad-drawn-twice-additive")
        .expect("the suite has the scene");
    let draws: Vec<usize> = (0..scene.commands.len())
        .filter(|&i| matches!(scene.commands[i], Command::Draw(_)))
        .collect();
    assert_eq!(draws.len(), 2, "the scene draws the quad twice");
    scene.commands.splice(draws[1]..draws[1], between);
    predict(&scene, Model::GL_SPEC)
}

/// GL 4.6 Appendix A Rule 1: a tie pixel of the quad gets the same half both times, red or
/// green (each saturated twice), never yellow (one of each), and exactly two fragments.
fn assert_the_same_half_twice(p: &Prediction) {
    let (stencil, color) = match p.readbacks.as_slice() {
        [.., color, stencil] => (&stencil.plane, &color.plane),
        _ => panic!("the scene reads back colour, then stencil"),
    };
    for (x, y) in [(3, 3), (4, 4)] {
        let t = color.texel(x, y);
        assert!(t.admits(&[255.0, 0.0, 0.0, 255.0], 4), "({x},{y}): {t:?}");
        assert!(t.admits(&[0.0, 255.0, 0.0, 255.0], 4), "({x},{y}): {t:?}");
        assert!(
            !t.admits(&[255.0, 255.0, 0.0, 255.0], 4),
            "({x},{y}): {t:?}"
        );
        assert_eq!(counts(stencil.texel(x, y)), [2], "({x},{y})");
    }
}

#[test]
fn a_pair_drawn_again_decides_its_shared_edge_the_same_way() {
    // A read-back between the draws: each outcome of the first keeps its pair tag (the halves'
    // values differ, so `settle` keeps them apart), and the second draw follows it.
    assert_the_same_half_twice(&quad_twice(vec![Command::ReadBack(ReadBuffer::Color)]));
}

#[test]
fn a_pair_drawn_again_in_the_same_batch_decides_the_same_way() {
    // No command between the draws: one batch, four fragments on the edge at each tie pixel.
    // Each draw's halves pair under the same pair id, so the second follows the first.
    assert_the_same_half_twice(&quad_twice(vec![]));
}
