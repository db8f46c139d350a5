//! Adjacent draws with one program run as one batch (their shared edges pair, GL 4.6 §14.6.1);
//! a batch holds at most one largest draw's worth of vertices, and every draw runs in exactly
//! one batch.

use umbra_cases::conformance::kit::{clear, flat, pixel_triangle, stencil_both, test_scene};
use umbra_cases::ir::*;
use umbra_cases::limits::MAX_VERTICES_PER_DRAW;
use umbra_oracle::{predict, Driver, Model};

/// A draw of `MAX_VERTICES_PER_DRAW` vertices with one constant colour: zero-area triangles
/// (no fragments) and, last, one triangle covering only pixel (0, 0)'s centre.
fn full_draw() -> Command {
    let corner = pixel_triangle(4, 4, 0, 0, 0.0, &[]);
    let mut vertices = vec![corner[0].clone(); MAX_VERTICES_PER_DRAW - 3];
    vertices.extend(corner);
    flat(vertices, [1.0; 4])
}

#[test]
fn every_draw_of_a_long_run_with_one_program_increments_once() {
    // Three draws of one program, each as large as a draw may be: they cannot share one batch.
    // The pixel's stencil counts the three covering triangles under INCR.
    let mut c = vec![
        clear(None, None, Some(0)),
        stencil_both(StencilFace {
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
    ];
    c.extend([full_draw(), full_draw(), full_draw()]);
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    let scene = test_scene(4, 4, c);
    for model in [Model::GL_SPEC, Model::profile(Driver::Llvmpipe)] {
        let p = predict(&scene, model);
        let t = p.readbacks[0].plane.texel(0, 0);
        assert!(t.is_exact() && t.admits(&[3.0], 1), "{model:?}: {t:?}");
    }
}

#[test]
fn the_memory_bound_holds_a_batch_of_draws_at_once() {
    // Two adjacent draws of one program over the whole target run as one batch, which holds
    // both draws' fragments; a third with another program is a batch of its own.
    let one = flat(pixel_triangle(4, 4, 0, 0, 0.0, &[]), [1.0; 4]);
    let other = flat(pixel_triangle(4, 4, 0, 0, 0.0, &[]), [0.0; 4]);
    let single = umbra_oracle::footprint::of(&test_scene(4, 4, vec![one.clone()])).transient;
    let batched = test_scene(4, 4, vec![one.clone(), one.clone(), other]);
    assert!(single > 0);
    assert_eq!(umbra_oracle::footprint::of(&batched).transient, 2 * single);
}

/// A draw of `n` vertices (a multiple of 3) with one constant colour: zero-area triangles and,
/// last, one triangle covering only pixel (0, 0)'s centre.
fn draw_of(n: usize) -> Command {
    let corner = pixel_triangle(4, 4, 0, 0, 0.0, &[]);
    let mut vertices = vec![corner[0].clone(); n - 3];
    vertices.extend(corner);
    flat(vertices, [1.0; 4])
}

/// The memory bound's largest temporary: a batch's fragments, so it tells what one batch held.
fn transient(commands: Vec<Command>) -> u64 {
    umbra_oracle::footprint::of(&test_scene(4, 4, commands)).transient
}

#[test]
fn a_batch_holds_draws_up_to_exactly_one_largest_draw_of_vertices() {
    // 3 + (MAX - 3) vertices: exactly the limit, one batch holding both.
    let (small, rest) = (draw_of(3), draw_of(MAX_VERTICES_PER_DRAW - 3));
    let both = transient(vec![small.clone(), rest.clone()]);
    assert_eq!(both, transient(vec![small]) + transient(vec![rest]));
    // Two largest draws: a batch each, the first's own vertices counted.
    let full = transient(vec![full_draw()]);
    assert_eq!(transient(vec![full_draw(), full_draw()]), full);
    // 6 + (MAX - 3) vertices, three over the limit: two batches.
    let (small, over) = (draw_of(6), draw_of(MAX_VERTICES_PER_DRAW - 3));
    let apart = transient(vec![small.clone(), over.clone()]);
    assert_eq!(apart, transient(vec![small]).max(transient(vec![over])));
}

#[test]
fn a_batch_names_the_draw_whose_equal_test_met_other_geometry() {
    // Command 2 stores depth 0.5 over the target; the batch 4..=5 redraws under EQUAL: command
    // 4 the same geometry (invariant, no lint), command 5 other geometry over pixel (0, 0).
    use umbra_cases::conformance::kit::{depth_test, full_viewport};
    use umbra_oracle::lint::LintKind;
    let scene = test_scene(
        4,
        4,
        vec![
            clear(None, Some(1.0), None),
            depth_test(CompareFunc::Less, true),
            flat(full_viewport(0.5), [1.0; 4]),
            depth_test(CompareFunc::Equal, false),
            flat(full_viewport(0.5), [0.5; 4]),
            flat(pixel_triangle(4, 4, 0, 0, 0.5, &[]), [0.5; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    for model in [Model::GL_SPEC, Model::profile(Driver::Llvmpipe)] {
        let p = predict(&scene, model);
        let named: Vec<usize> = p
            .lints
            .iter()
            .filter(|l| matches!(l.kind, LintKind::DepthEqualNotInvariant { .. }))
            .map(|l| l.command)
            .collect();
        assert_eq!(named, [5], "{model:?}: {:?}", p.lints);
    }
}
