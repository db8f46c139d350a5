//! Strategies for draws: triangles whose window positions lie on the 1/256 subpixel grid, with
//! constant or sloped depth, drawn with a flat or an interpolated colour program. Classes: free
//! triangles, quads split on a diagonal (a shared edge), a triangle with its mirror image (both
//! facings), zero-area triangles beside real ones, and any of these in perspective (clip w != 1).

use proptest::prelude::*;

use super::state::color;
use crate::ir::{Draw, Program, Source, Vertex};

/// Subpixel steps per pixel: the 8 fractional bits llvmpipe and lavapipe snap to.
pub const SUBPIXEL: u32 = 256;
/// Size of the reference target the generators draw for; smaller targets scale it down.
pub const REFERENCE_SIZE: u32 = 64;
/// Grid steps across the reference target.
pub const GRID: u32 = SUBPIXEL * REFERENCE_SIZE;

/// One generated vertex: window position in 1/256 pixel steps of a 64x64 target, window depth
/// `z` and clip `w`. The clip position is `(x_ndc * w, y_ndc * w, z * w, w)`, so the window
/// position is the grid point again (exactly for powers of two; within an ulp otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenVertex {
    pub x: u32,
    pub y: u32,
    pub z: f32,
    pub w: f32,
}

impl GenVertex {
    /// A vertex at w = 1.
    pub fn new(x: u32, y: u32, z: f32) -> GenVertex {
        GenVertex { x, y, z, w: 1.0 }
    }
}

/// A generated draw, independent of the size of the target it lands on.
#[derive(Debug, Clone, PartialEq)]
pub struct GenDraw {
    pub triangles: Vec<[GenVertex; 3]>,
    pub shading: Shading,
    /// Reaches past the clip volume: see [`CLIP_CROSSING`].
    pub crossing: bool,
}

/// Whether the generators draw geometry crossing the clip volume (GL 4.6 §13.7): a tenth of the
/// draws are scaled by 2 about the target's centre in x and y (half of each triangle's reach
/// lies outside the viewport) and their window z mapped to `2z - 0.5` (crossing the near and far
/// planes). On since the driver profiles clip as Mesa's draw module does (`oracle/src/clip.rs`).
pub const CLIP_CROSSING: bool = true;

/// The fragment program of a generated draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Shading {
    Flat([f32; 4]),
    /// One colour per vertex, in the order of `triangles`.
    Interpolated(Vec<[[f32; 4]; 3]>),
}

/// Clip w values of the perspective class: powers of two (the window position stays exact) and
/// others (1/w rounds), all > 0 (the oracle does not clip).
pub const PERSPECTIVE_W: [f32; 6] = [0.5, 2.0, 4.0, 1.5, 3.0, 1.0];

/// A coordinate on the grid: anywhere, a pixel centre (tie-prone), a pixel corner, or an edge.
fn coordinate() -> impl Strategy<Value = u32> {
    prop_oneof![
        4 => 0..=GRID,
        2 => (0..REFERENCE_SIZE).prop_map(|p| p * SUBPIXEL + SUBPIXEL / 2),
        2 => (0..=REFERENCE_SIZE).prop_map(|p| p * SUBPIXEL),
        1 => Just(0),
        1 => Just(GRID),
    ]
}

fn point() -> impl Strategy<Value = (u32, u32)> {
    (coordinate(), coordinate())
}

/// Window z in [0, 1]: the planes, the middle, steps of 1/256, or anything.
fn depth() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => Just(0.0f32),
        2 => Just(1.0f32),
        2 => Just(0.5f32),
        3 => (0u32..=256).prop_map(|k| k as f32 / 256.0),
        2 => 0.0f32..=1.0,
    ]
}

/// `n` depths: one constant (half of the time) or `n` independent ones (sloped).
fn depths<const N: usize>() -> impl Strategy<Value = [f32; N]> {
    (prop::bool::weighted(0.5), [(); N].map(|_| depth())).prop_map(|(constant, z)| {
        if constant {
            [z[0]; N]
        } else {
            z
        }
    })
}

fn triangle() -> impl Strategy<Value = [GenVertex; 3]> {
    ([point(), point(), point()], depths::<3>())
        .prop_map(|(p, z)| [0, 1, 2].map(|k| GenVertex::new(p[k].0, p[k].1, z[k])))
}

/// Twice the signed area of a triangle on the grid (positive: counter-clockwise, y up).
pub fn signed_area2(t: &[GenVertex; 3]) -> i64 {
    let [a, b, c] = t.map(|v| (v.x as i64, v.y as i64));
    (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
}

/// A quad as two triangles sharing a diagonal, both wound as the quad is. The corners lie in
/// the four quadrants around a centre (a simple quad); the diagonal taken is one along which
/// both halves have the quad's winding; `clockwise` reverses the corner order.
fn quad() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    let half = GRID / 2;
    (
        point(),
        [0..=half, 0..=half, 0..=half, 0..=half],
        [0..=half, 0..=half, 0..=half, 0..=half],
        depths::<4>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(move |((cx, cy), dx, dy, z, axis_aligned, clockwise)| {
            let (cx, cy) = (cx.clamp(1, GRID - 1), cy.clamp(1, GRID - 1));
            // Counter-clockwise quadrants: (+,+), (-,+), (-,-), (+,-), each clamped to the grid.
            let signs = [(1i64, 1i64), (-1, 1), (-1, -1), (1, -1)];
            let (ex, ey) = if axis_aligned {
                ([dx[0]; 4], [dy[0]; 4])
            } else {
                (dx, dy)
            };
            let mut corners: Vec<GenVertex> = (0..4)
                .map(|k| {
                    let at = |c: u32, s: i64, d: u32| {
                        (c as i64 + s * d as i64).clamp(0, GRID as i64) as u32
                    };
                    GenVertex::new(at(cx, signs[k].0, ex[k]), at(cy, signs[k].1, ey[k]), z[k])
                })
                .collect();
            if clockwise {
                corners.reverse();
            }
            let [a, b, c, d] = [corners[0], corners[1], corners[2], corners[3]];
            let along_ac = [[a, b, c], [a, c, d]];
            let along_bd = [[b, c, d], [b, d, a]];
            let sign = |t: &[GenVertex; 3]| signed_area2(t).signum();
            let consistent =
                |h: &[[GenVertex; 3]; 2]| sign(&h[0]) == sign(&h[1]) && sign(&h[0]) != 0;
            if consistent(&along_ac) || !consistent(&along_bd) {
                along_ac.to_vec()
            } else {
                along_bd.to_vec()
            }
        })
}

/// A triangle and its mirror image (reversed winding) about the vertical or horizontal line
/// through the target's centre or through one of its vertices (sharing that vertex; the centre
/// where the image would leave the grid).
fn mirrored() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    (triangle(), any::<bool>(), prop::option::of(0usize..3)).prop_map(|(t, vertical, through)| {
        let key = |v: &GenVertex| if vertical { v.x } else { v.y };
        let axis2 = through.map_or(GRID, |k| 2 * key(&t[k]));
        let fits = t.iter().all(|v| key(v) <= axis2 && axis2 - key(v) <= GRID);
        let axis2 = if fits { axis2 } else { GRID };
        let image = t.map(|v| {
            let mut m = v;
            if vertical {
                m.x = axis2 - v.x;
            } else {
                m.y = axis2 - v.y;
            }
            m
        });
        vec![t, image]
    })
}

/// A triangle with an axis-aligned edge and its mirror image across that edge: the two share
/// the edge and lie on opposite sides of it, with opposite windings (GL 4.6 §14.6.1: exactly one
/// of them covers a pixel centre on the edge).
fn mirrored_across_edge() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    (
        coordinate(),
        (coordinate(), coordinate()),
        coordinate(),
        1u32..=GRID / 2,
        depths::<3>(),
        any::<bool>(),
    )
        .prop_map(|(at, (e0, e1), along, reach, z, vertical)| {
            let at = at.clamp(1, GRID - 1);
            let e1 = if e0 == e1 {
                (e0 + GRID / 4) % (GRID + 1)
            } else {
                e1
            };
            // The apex's distance from the edge's line, within the grid on both sides.
            let d = reach.min(at).min(GRID - at).max(1);
            let v = |across: u32, along: u32, z: f32| {
                if vertical {
                    GenVertex::new(across, along, z)
                } else {
                    GenVertex::new(along, across, z)
                }
            };
            let t = [v(at, e0, z[0]), v(at, e1, z[1]), v(at + d, along, z[2])];
            let image = [t[0], t[1], v(at - d, along, z[2])];
            vec![t, image]
        })
}

/// Two triangles on one edge that fold over it: both apexes on the same side, so they overlap
/// near the edge (GL 4.6 §14.6.1 asks exactly one fragment only of triangles on either side).
/// Two thirds share the winding (the edge traversed the same way), the rest are wound apart.
fn fold() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    (point(), point(), point(), point(), depths::<4>(), 0u32..3).prop_map(
        |(a, b, c, d, z, kind)| {
            let v = |p: (u32, u32), k: usize| GenVertex::new(p.0, p.1, z[k]);
            let side = |p: (u32, u32)| {
                let (ax, ay, bx, by) = (a.0 as i64, a.1 as i64, b.0 as i64, b.1 as i64);
                ((bx - ax) * (p.1 as i64 - ay) - (by - ay) * (p.0 as i64 - ax)).signum()
            };
            // A second apex on the other side (or on the line) moves halfway from the first
            // apex towards the edge's midpoint: inside the first triangle, on its side.
            let d = if side(d) == side(c) {
                d
            } else {
                ((2 * c.0 + a.0 + b.0) / 4, (2 * c.1 + a.1 + b.1) / 4)
            };
            let first = [v(a, 0), v(b, 1), v(c, 2)];
            if kind < 2 {
                vec![first, [v(a, 0), v(b, 1), v(d, 3)]]
            } else {
                vec![first, [v(b, 1), v(a, 0), v(d, 3)]]
            }
        },
    )
}

/// A triangle whose facing the spec leaves undecidable: a long edge and an apex within 1/64
/// pixel of its line (the vertex snapping of GL 4.6 §14.6.1, at least 4 subpixel bits, moves
/// each vertex by up to 1/32 pixel, enough to flip the sign of its area).
pub fn near_degenerate_triangle() -> impl Strategy<Value = [GenVertex; 3]> {
    (point(), point(), depths::<3>(), -4i64..=4, -4i64..=4).prop_map(|(a, b, z, dx, dy)| {
        let b = if a == b { (GRID - a.0, GRID - a.1) } else { b };
        let m = ((a.0 + b.0) / 2, (a.1 + b.1) / 2);
        let (dx, dy) = if dx == 0 && dy == 0 { (1, 1) } else { (dx, dy) };
        let at = |c: u32, d: i64| (c as i64 + d).clamp(0, GRID as i64) as u32;
        let c = (at(m.0, dx), at(m.1, dy));
        let v = |p: (u32, u32), k: usize| GenVertex::new(p.0, p.1, z[k]);
        [v(a, 0), v(b, 1), v(c, 2)]
    })
}

/// A zero-area triangle: three collinear grid points (the middle one exactly halfway, in any
/// order) or a repeated vertex.
fn degenerate_triangle() -> impl Strategy<Value = [GenVertex; 3]> {
    (point(), point(), depths::<3>(), 0usize..4).prop_map(|(a, b, z, kind)| {
        // Make a + b even per axis so that the midpoint is on the grid.
        let even = |a: u32, b: u32| match (a + b) % 2 {
            0 => b,
            _ if b > 0 => b - 1,
            _ => b + 1,
        };
        let b = (even(a.0, b.0), even(a.1, b.1));
        let m = ((a.0 + b.0) / 2, (a.1 + b.1) / 2);
        let v = |p: (u32, u32), k: usize| GenVertex::new(p.0, p.1, z[k]);
        match kind {
            0 => [v(a, 0), v(m, 1), v(b, 2)],
            1 => [v(a, 0), v(b, 1), v(m, 2)],
            2 => [v(a, 0), v(a, 1), v(b, 2)],
            _ => [v(a, 0), v(a, 1), v(a, 2)],
        }
    })
}

/// One or two zero-area triangles among one or two real ones, in any order.
fn with_degenerates() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    (
        prop::collection::vec(triangle(), 1..=2),
        prop::collection::vec(degenerate_triangle(), 1..=2),
        any::<bool>(),
    )
        .prop_map(|(real, zero, first)| {
            if first {
                [zero, real].concat()
            } else {
                [real, zero].concat()
            }
        })
}

/// Triangles with w != 1: each distinct window position gets a w of [`PERSPECTIVE_W`] (so that
/// vertices shared between triangles keep one clip position), at least one differing from 1.
fn perspective(base: Vec<[GenVertex; 3]>) -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    let pick = || proptest::sample::select(PERSPECTIVE_W.to_vec());
    ([pick(), pick(), pick(), pick()], 0..5usize).prop_map(move |(ws, forced)| {
        let mut seen: Vec<(u32, u32)> = Vec::new();
        let mut out = base.clone();
        for v in out.iter_mut().flatten() {
            let i = match seen.iter().position(|&p| p == (v.x, v.y)) {
                Some(i) => i,
                None => {
                    seen.push((v.x, v.y));
                    seen.len() - 1
                }
            };
            v.w = ws[i % ws.len()];
            // The first vertex is forced off w = 1 (to one of the five others) when every
            // pick was 1.
            if ws.iter().all(|&w| w == 1.0) && i == 0 {
                v.w = PERSPECTIVE_W[forced];
            }
        }
        out
    })
}

/// The geometry classes at w = 1.
fn flat_geometry() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    prop_oneof![
        4 => prop::collection::vec(triangle(), 1..=3).boxed(),
        2 => quad().boxed(),
        1 => mirrored().boxed(),
        1 => mirrored_across_edge().boxed(),
        1 => fold().boxed(),
        1 => with_degenerates().boxed(),
    ]
}

/// Triangles of any class; a fifth of them in perspective.
pub fn geometry() -> impl Strategy<Value = Vec<[GenVertex; 3]>> {
    prop_oneof![
        4 => flat_geometry().boxed(),
        1 => flat_geometry().prop_flat_map(perspective).boxed(),
    ]
}

/// The shading of `n` triangles: flat or interpolated.
fn shading(n: usize) -> impl Strategy<Value = Shading> {
    prop_oneof![
        color().prop_map(Shading::Flat),
        prop::collection::vec([color(), color(), color()], n).prop_map(Shading::Interpolated),
    ]
}

/// A draw of `triangles`, flat or interpolated.
pub fn shaded(triangles: Vec<[GenVertex; 3]>) -> impl Strategy<Value = GenDraw> {
    let n = triangles.len();
    (Just(triangles), shading(n)).prop_map(|(triangles, shading)| GenDraw {
        triangles,
        shading,
        crossing: false,
    })
}

/// A draw of any geometry class, flat or interpolated; with [`CLIP_CROSSING`], a tenth of them
/// crossing the clip volume.
pub fn draw() -> BoxedStrategy<GenDraw> {
    let d = geometry().prop_flat_map(shaded);
    if CLIP_CROSSING {
        (d, prop::bool::weighted(0.1))
            .prop_map(|(d, crossing)| GenDraw { crossing, ..d })
            .boxed()
    } else {
        d.boxed()
    }
}

/// A draw whose triangles face both ways, or whose facing is undecidable: a triangle with its
/// mirror image (perhaps in perspective, perhaps sharing an edge), or near-degenerate
/// triangles beside a real one.
pub fn two_faced_draw() -> impl Strategy<Value = GenDraw> {
    prop_oneof![
        2 => mirrored().boxed(),
        1 => mirrored_across_edge().boxed(),
        1 => mirrored().prop_flat_map(perspective).boxed(),
        3 => (
            prop::collection::vec(near_degenerate_triangle(), 1..=2),
            triangle(),
            any::<bool>(),
        )
            .prop_map(|(thin, real, first)| {
                if first {
                    [thin, vec![real]].concat()
                } else {
                    [vec![real], thin].concat()
                }
            })
            .boxed(),
    ]
    .prop_flat_map(shaded)
}

/// A quad's two halves as two draws of one program: the first half, then the second (GL 4.6
/// §14.6.1's shared-edge rule holds across draws with the same program and state).
pub fn split_quad_draws() -> impl Strategy<Value = [GenDraw; 2]> {
    (quad(), prop::bool::weighted(0.5))
        .prop_flat_map(|(halves, flat)| {
            let shading = if flat {
                color()
                    .prop_map(|c| [Shading::Flat(c), Shading::Flat(c)])
                    .boxed()
            } else {
                (shading_interpolated(), shading_interpolated())
                    .prop_map(|(a, b)| [a, b])
                    .boxed()
            };
            (Just(halves), shading)
        })
        .prop_map(|(halves, [s0, s1])| {
            let draw = |t: [GenVertex; 3], shading| GenDraw {
                triangles: vec![t],
                shading,
                crossing: false,
            };
            [draw(halves[0], s0), draw(halves[1], s1)]
        })
}

/// Interpolated shading of one triangle.
fn shading_interpolated() -> impl Strategy<Value = Shading> {
    [color(), color(), color()].prop_map(|c| Shading::Interpolated(vec![c]))
}

/// The triangles of `d` drawn by another program: flat shading becomes interpolated and back
/// (the IR's Constant and Varying sources are different fragment shaders), with new colours.
pub fn other_program(d: GenDraw) -> impl Strategy<Value = GenDraw> {
    let n = d.triangles.len();
    let flat = matches!(d.shading, Shading::Flat(_));
    let shading = if flat {
        prop::collection::vec([color(), color(), color()], n)
            .prop_map(Shading::Interpolated)
            .boxed()
    } else {
        color().prop_map(Shading::Flat).boxed()
    };
    shading.prop_map(move |shading| GenDraw {
        triangles: d.triangles.clone(),
        shading,
        crossing: d.crossing,
    })
}

/// A draw that covers much of the target: a quad split on its diagonal, half of the time the
/// whole target.
pub fn covering_draw() -> impl Strategy<Value = GenDraw> {
    prop_oneof![
        1 => quad(),
        1 => depths::<4>().prop_map(|z| {
            let c = [(0, 0), (GRID, 0), (GRID, GRID), (0, GRID)];
            let v = |k: usize| GenVertex::new(c[k].0, c[k].1, z[k]);
            vec![[v(0), v(1), v(2)], [v(0), v(2), v(3)]]
        }),
    ]
    .prop_flat_map(shaded)
}

/// Clip coordinate of grid position `k` (reference target) on a target `size` pixels wide: the
/// position is scaled to the target's own 1/256 grid, then `2 * x / size - 1`, exact in binary32
/// for power-of-two sizes.
fn clip(k: u32, size: u32) -> f32 {
    let local = (k as u64 * size as u64 / REFERENCE_SIZE as u64) as f32;
    local / (SUBPIXEL * size / 2) as f32 - 1.0
}

impl GenDraw {
    /// The IR draw on a `width` x `height` target (powers of two).
    pub fn to_ir(&self, width: u32, height: u32) -> Draw {
        self.to_ir_outputs(width, height, 1)
    }

    /// The IR draw writing `outputs` colour outputs (1 or 2): the second is the first with its
    /// channels rotated (r, g, b, a) -> (b, r, g, 1 - a), so that the buffers differ.
    pub fn to_ir_outputs(&self, width: u32, height: u32, outputs: usize) -> Draw {
        let second = |c: [f32; 4]| [c[2], c[0], c[1], 1.0 - c[3]];
        let mut vertices = Vec::with_capacity(self.triangles.len() * 3);
        for (t, tri) in self.triangles.iter().enumerate() {
            for (k, v) in tri.iter().enumerate() {
                let varyings = match &self.shading {
                    Shading::Flat(_) => vec![],
                    Shading::Interpolated(c) if outputs > 1 => vec![c[t][k], second(c[t][k])],
                    Shading::Interpolated(c) => vec![c[t][k]],
                };
                let w = v.w;
                // Crossing: x and y scaled by 2 about the centre, z mapped to 2z - 0.5 (exact).
                let (reach, z) = if self.crossing {
                    (2.0, 2.0 * v.z - 0.5)
                } else {
                    (1.0, v.z)
                };
                vertices.push(Vertex {
                    position: [
                        clip(v.x, width) * reach * w,
                        clip(v.y, height) * reach * w,
                        z * w,
                        w,
                    ],
                    varyings,
                });
            }
        }
        let program = match (&self.shading, outputs > 1) {
            (Shading::Flat(c), false) => Program::Outputs(vec![Source::Constant(*c)]),
            (Shading::Flat(c), true) => {
                Program::Outputs(vec![Source::Constant(*c), Source::Constant(second(*c))])
            }
            (Shading::Interpolated(_), false) => Program::Outputs(vec![Source::Varying(0)]),
            (Shading::Interpolated(_), true) => {
                Program::Outputs(vec![Source::Varying(0), Source::Varying(1)])
            }
        };
        Draw { vertices, program }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_maps_the_grid_onto_the_target() {
        // Grid 0 is the left edge (-1), the full grid the right edge (+1), on any size.
        assert_eq!(clip(0, 64), -1.0);
        assert_eq!(clip(GRID, 64), 1.0);
        assert_eq!(clip(GRID, 16), 1.0);
        // Pixel centre 3.5 of a 64 target: grid 3.5 * 256 = 896; clip 896 / 8192 - 1.
        assert_eq!(clip(896, 64), 896.0 / 8192.0 - 1.0);
        // On a 16 target the same point is 896 * 16 / 64 = 224 steps: 224 / 2048 - 1.
        assert_eq!(clip(896, 16), 224.0 / 2048.0 - 1.0);
    }

    #[test]
    fn signed_area_is_positive_counter_clockwise() {
        // (0,0), (2,0), (0,2): twice the area is 4, counter-clockwise with y up.
        let t = [(0, 0), (2, 0), (0, 2)].map(|(x, y)| GenVertex::new(x, y, 0.0));
        assert_eq!(signed_area2(&t), 4);
        assert_eq!(signed_area2(&[t[0], t[2], t[1]]), -4);
    }
}
