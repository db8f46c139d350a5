//! Shared-edges scenes of the raster group (GL 4.6 §14.6.1): on an 8x8 target the diagonal from (2.5, 2.5) to
//! (5.5, 5.5) runs through the centres of pixels (3,3) and (4,4). Two triangles on either side
//! of it (a quad's halves in one draw or two, a triangle and its mirror image) must produce
//! exactly one fragment there; two on the same side (a fold) may produce 0, 1 or 2. A third
//! triangle drawn between a pair's members, and a tie whose colour and stencil go together,
//! check that each member is applied in its own place with its own values.

use super::kit::*;
use crate::ir::*;

const N: u32 = 8;

fn v(x: f32, y: f32, z: f32, color: [f32; 4]) -> Vertex {
    vertex(N, N, x, y, z, vec![color])
}

/// P, (5.5, 2.5), Q: below the diagonal, counter-clockwise.
fn below(z: f32, c: [f32; 4]) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z, c), v(5.5, 2.5, z, c), v(5.5, 5.5, z, c)]
}

/// P, Q, (2.5, 5.5): the quad's other half, counter-clockwise.
fn above(z: f32, c: [f32; 4]) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z, c), v(5.5, 5.5, z, c), v(2.5, 5.5, z, c)]
}

/// `below` mirrored across the diagonal: clockwise.
fn mirrored(z: f32, c: [f32; 4]) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z, c), v(2.5, 5.5, z, c), v(5.5, 5.5, z, c)]
}

/// P, (7.5, 2.5), Q: below the diagonal like `below` (a fold over it).
fn folded(z: f32, c: [f32; 4]) -> Vec<Vertex> {
    vec![v(2.5, 2.5, z, c), v(7.5, 2.5, z, c), v(5.5, 5.5, z, c)]
}

/// Two triangles over the whole target.
fn everything(z: f32, c: [f32; 4]) -> Vec<Vertex> {
    let (a, b, d, e) = (
        v(0.0, 0.0, z, c),
        v(8.0, 0.0, z, c),
        v(8.0, 8.0, z, c),
        v(0.0, 8.0, z, c),
    );
    vec![a.clone(), b, d.clone(), a, d, e]
}

/// (0, 0), (8, 0), (0, 8): its hypotenuse runs through the centres with x + y = 7, ties no
/// other triangle shares.
fn corner(c: [f32; 4]) -> Vec<Vertex> {
    vec![
        v(0.0, 0.0, 0.5, c),
        v(8.0, 0.0, 0.5, c),
        v(0.0, 8.0, 0.5, c),
    ]
}

fn varying(vertices: Vec<Vertex>) -> Command {
    outputs(vertices, vec![Source::Varying(0)])
}

const WHITE: [f32; 4] = [1.0; 4];

/// Clear black, depth 1, stencil 0; stencil INCR on every fragment; `draws`; read both.
fn counted(name: &str, draws: Vec<Command>) -> Scene {
    let mut c = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
        stencil_both(StencilFace {
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
    ];
    c.extend(draws);
    c.push(Command::ReadBack(ReadBuffer::Color));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    scene_with(name, "raster", N, N, c)
}

fn joined(a: Vec<Vertex>, b: Vec<Vertex>) -> Vec<Vertex> {
    a.into_iter().chain(b).collect()
}

/// Same winding, same side: 0, 1 or 2 at the diagonal (a false alarm when paired).
fn fold() -> Scene {
    let draw = varying(joined(below(0.5, WHITE), folded(0.5, WHITE)));
    counted("raster-shared-edges-fold-same-side", vec![draw])
}

/// Opposite windings, opposite sides: exactly one.
fn mirror() -> Scene {
    let draw = varying(joined(below(0.5, WHITE), mirrored(0.5, WHITE)));
    counted("raster-shared-edges-mirror-image", vec![draw])
}

/// A quad's halves in two adjacent draws of one program: exactly one.
fn two_draws() -> Scene {
    let draws = vec![varying(below(0.5, WHITE)), varying(above(0.5, WHITE))];
    counted("raster-shared-edges-quad-halves-two-draws", draws)
}

/// The same quad (lower half red, upper half green) in two adjacent draws under ONE, ONE: each
/// draw gives the diagonal exactly one fragment, and the same one both times (Appendix A
/// Rule 1): red or green, stencil 2, never yellow.
fn quad_twice() -> Scene {
    let (red, green) = ([1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]);
    let quad = || varying(joined(below(0.5, red), above(0.5, green)));
    let draws = vec![
        blend_all(BlendEquation::Add, BlendFactor::One, BlendFactor::One),
        quad(),
        quad(),
    ];
    counted("raster-shared-edges-quad-drawn-twice-additive", draws)
}

/// One draw: lower half (red, near), a quad over everything (blue), upper half (green, far),
/// depth LESS with writes: red or blue at the diagonal, never green.
fn between_depth() -> Scene {
    let (red, blue, green) = (
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
    );
    let mut vertices = below(0.2, red);
    vertices.extend(everything(0.5, blue));
    vertices.extend(above(0.8, green));
    let c = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None),
        depth_test(CompareFunc::Less, true),
        varying(vertices),
        Command::ReadBack(ReadBuffer::Color),
    ];
    scene_with(
        "raster-shared-edges-pair-around-a-quad-depth-less",
        "raster",
        N,
        N,
        c,
    )
}

/// The same order under ONE, ONE blending: (102, 0, 102) or (0, 102, 102) at the diagonal.
fn between_additive() -> Scene {
    let mut vertices = below(0.5, [0.4, 0.0, 0.0, 0.0]);
    vertices.extend(everything(0.5, [0.0, 0.0, 0.4, 0.0]));
    vertices.extend(above(0.5, [0.0, 0.4, 0.0, 0.0]));
    let c = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
        blend_all(BlendEquation::Add, BlendFactor::One, BlendFactor::One),
        varying(vertices),
        Command::ReadBack(ReadBuffer::Color),
    ];
    scene_with(
        "raster-shared-edges-pair-around-a-quad-additive",
        "raster",
        N,
        N,
        c,
    )
}

/// Stencil EQUAL 0, INCR: the tie triangle (red), then a quad over everything (green) in the
/// same draw: red or green on the hypotenuse, never black.
fn joint_in_a_draw() -> Scene {
    let vertices = joined(
        corner([1.0, 0.0, 0.0, 1.0]),
        everything(0.5, [0.0, 1.0, 0.0, 1.0]),
    );
    let c = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0)),
        stencil_both(StencilFace {
            func: CompareFunc::Equal,
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
        varying(vertices),
        Command::ReadBack(ReadBuffer::Color),
        Command::ReadBack(ReadBuffer::Stencil),
    ];
    scene_with(
        "raster-shared-edges-joint-colour-stencil-one-draw",
        "raster",
        N,
        N,
        c,
    )
}

/// The tie triangle (red, INCR), then a green quad where the stencil EQUALs 1: green or black
/// on the hypotenuse, never red.
fn joint_across_draws() -> Scene {
    let c = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0)),
        stencil_both(StencilFace {
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
        flat(corner(WHITE), [1.0, 0.0, 0.0, 1.0]),
        stencil_both(StencilFace {
            func: CompareFunc::Equal,
            reference: 1,
            ..StencilFace::default()
        }),
        flat(everything(0.5, WHITE), [0.0, 1.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
        Command::ReadBack(ReadBuffer::Stencil),
    ];
    scene_with(
        "raster-shared-edges-joint-colour-stencil-two-draws",
        "raster",
        N,
        N,
        c,
    )
}

pub fn all() -> Vec<Scene> {
    vec![
        fold(),
        mirror(),
        two_draws(),
        quad_twice(),
        between_depth(),
        between_additive(),
        joint_in_a_draw(),
        joint_across_draws(),
    ]
}
