//! Raster family: shared edges counted with stencil INCR (a quad split on its diagonal,
//! adjacent quads, a fan around a pixel centre: GL 4.6 §14.6.1 requires a centre on a shared
//! edge to be covered by exactly one triangle, so every count is 0 or 1), pixel centres exactly
//! on edges, a thin triangle, zero-area triangles, and culling of front, back and both.

use super::kit::*;
use crate::ir::*;

/// Stencil INCR on every fragment (ALWAYS), after clearing colour black and stencil 0.
fn counting() -> Vec<Command> {
    vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0)),
        stencil_both(StencilFace {
            dppass: StencilOp::Incr,
            ..StencilFace::default()
        }),
    ]
}

fn read_both(c: &mut Vec<Command>) {
    c.push(Command::ReadBack(ReadBuffer::Color));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
}

/// 8x8: the quad [2.5, 5.5]^2 (corners on pixel centres, so its four edges and its diagonal run
/// through centres) as two triangles, and beside it [5.5, 7.5] x [2.5, 5.5] sharing the edge
/// x = 5.5. Each pixel is counted at most once.
fn quad_split() -> Scene {
    let (w, h) = (8, 8);
    let mut s = scene(
        "raster-quad-split-diagonal-centres-on-edges",
        "raster",
        w,
        h,
    );
    let mut c = counting();
    let mut v = quad(w, h, [2.5, 2.5, 5.5, 5.5], 0.5, Winding::Ccw);
    v.extend(quad(w, h, [5.5, 2.5, 7.5, 5.5], 0.5, Winding::Ccw));
    c.push(flat(v, [1.0, 1.0, 1.0, 1.0]));
    read_both(&mut c);
    s.commands = c;
    s
}

/// 8x8: eight triangles fanned around the pixel centre (4.5, 4.5), outer corners on a ring
/// through pixel boundaries and centres: the centre pixel, on every triangle's vertex, and the
/// centres on the spokes are each covered exactly once.
fn fan() -> Scene {
    let (w, h) = (8, 8);
    let mut s = scene("raster-fan-around-pixel-centre", "raster", w, h);
    let mut c = counting();
    let ring = [
        (1.0, 1.0),
        (4.5, 0.5),
        (8.0, 1.0),
        (7.5, 4.5),
        (8.0, 8.0),
        (4.5, 7.5),
        (1.0, 8.0),
        (0.5, 4.5),
    ];
    let mut v = Vec::new();
    for k in 0..8 {
        let (a, b) = (ring[k], ring[(k + 1) % 8]);
        v.push(vertex(w, h, 4.5, 4.5, 0.5, vec![]));
        v.push(vertex(w, h, a.0, a.1, 0.5, vec![]));
        v.push(vertex(w, h, b.0, b.1, 0.5, vec![]));
    }
    c.push(flat(v, [1.0, 1.0, 0.0, 1.0]));
    read_both(&mut c);
    s.commands = c;
    s
}

/// 16x4: a grid of 2x1 quads whose edges all run through pixel centres (x = 0.5 + 2i, y = 0.5
/// + j), alternating windings: every interior centre lies on a shared edge and is counted once.
fn grid_through_centres() -> Scene {
    let (w, h) = (16, 4);
    let mut s = scene("raster-grid-edges-through-centres", "raster", w, h);
    let mut c = counting();
    let mut v = Vec::new();
    for j in 0..3 {
        for i in 0..8 {
            let (x, y) = (0.5 + 2.0 * i as f32, 0.5 + j as f32);
            let winding = if (i + j) % 2 == 0 {
                Winding::Ccw
            } else {
                Winding::Cw
            };
            v.extend(quad(
                w,
                h,
                [x, y, (x + 2.0).min(16.0), y + 1.0],
                0.5,
                winding,
            ));
        }
    }
    c.push(flat(v, [0.0, 1.0, 1.0, 1.0]));
    read_both(&mut c);
    s.commands = c;
    s
}

/// 16x8: a thin sliver from (0.25, 0.5) to (15.75, 7.25) and (15.75, 7.75).
fn thin() -> Scene {
    let (w, h) = (16, 8);
    let mut s = scene("raster-thin-triangle", "raster", w, h);
    let mut c = counting();
    let p = |x, y| vertex(w, h, x, y, 0.5, vec![]);
    c.push(flat(
        vec![p(0.25, 0.5), p(15.75, 7.25), p(15.75, 7.75)],
        [1.0, 0.0, 1.0, 1.0],
    ));
    read_both(&mut c);
    s.commands = c;
    s
}

/// 16x8: two zero-area triangles (collinear corners; a repeated corner) produce no fragments:
/// colour stays black and stencil 0.
fn zero_area() -> Scene {
    let (w, h) = (16, 8);
    let mut s = scene("raster-zero-area-triangles", "raster", w, h);
    let mut c = counting();
    let p = |x, y| vertex(w, h, x, y, 0.5, vec![]);
    c.push(flat(
        vec![
            p(0.0, 0.0),
            p(8.0, 4.0),
            p(16.0, 8.0),
            p(2.0, 6.0),
            p(2.0, 6.0),
            p(12.0, 1.0),
        ],
        [1.0, 1.0, 1.0, 1.0],
    ));
    read_both(&mut c);
    s.commands = c;
    s
}

/// 16x4: group g of four columns culls none, FRONT, BACK, FRONT_AND_BACK; in each a CCW quad on
/// its first two columns and a CW quad on the last two; rows 0..1 under front face CCW, rows
/// 2..3 under front face CW. Expected red (CCW) / green (CW) where not culled.
fn culling() -> Scene {
    let (w, h) = (16, 4);
    let mut s = scene("raster-cull-none-front-back-both", "raster", w, h);
    let mut c = vec![clear(Some([0.0, 0.0, 0.0, 1.0]), None, None)];
    let culls = [
        None,
        Some(CullFace::Front),
        Some(CullFace::Back),
        Some(CullFace::FrontAndBack),
    ];
    for (y0, front_face) in [(0.0, FrontFace::Ccw), (2.0, FrontFace::Cw)] {
        for (g, cull) in culls.into_iter().enumerate() {
            c.push(Command::Raster(RasterState { cull, front_face }));
            let x = 4.0 * g as f32;
            c.push(flat(
                quad(w, h, [x, y0, x + 2.0, y0 + 2.0], 0.5, Winding::Ccw),
                [1.0, 0.0, 0.0, 1.0],
            ));
            c.push(flat(
                quad(w, h, [x + 2.0, y0, x + 4.0, y0 + 2.0], 0.5, Winding::Cw),
                [0.0, 1.0, 0.0, 1.0],
            ));
        }
    }
    c.push(Command::ReadBack(ReadBuffer::Color));
    s.commands = c;
    s
}

/// Every scene of the family.
/// 4x1, one red column per clip z (w = 1): -1e-45 and 1e-45 (binary32 denormals, which GLSL
/// 4.60 §4.7.1 lets the vertex shader flush to zero: the first may be clipped, GL 4.6 §13.7, or
/// drawn at z 0; every Mesa stack draws it), -1e-30 (normal, outside 0 <= z_c <= w_c: clipped,
/// black) and 0 (on the near plane: drawn).
fn denormal_clip_z() -> Scene {
    let (w, h) = (4, 1);
    let mut s = scene("raster-denormal-clip-z", "raster", w, h);
    let mut c = vec![clear(Some([0.0, 0.0, 0.0, 1.0]), None, None)];
    for (x, z) in [-1e-45f32, 1e-45, -1e-30, 0.0].into_iter().enumerate() {
        c.push(flat(column(w, h, x as u32, z), [1.0, 0.0, 0.0, 1.0]));
    }
    c.push(Command::ReadBack(ReadBuffer::Color));
    s.commands = c;
    s
}

pub fn all() -> Vec<Scene> {
    vec![
        quad_split(),
        fan(),
        grid_through_centres(),
        thin(),
        zero_area(),
        culling(),
        denormal_clip_z(),
    ]
}
