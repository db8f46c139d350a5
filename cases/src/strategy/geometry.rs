//! Strategies for draws: triangles whose window positions lie on the 1/256 subpixel grid (w = 1),
//! with constant or sloped depth, drawn with a flat or an interpolated colour program.

use proptest::prelude::*;

use super::state::color;
use crate::ir::{Draw, Program, Source, Vertex};

/// Subpixel steps per pixel: the 8 fractional bits llvmpipe and lavapipe snap to.
pub const SUBPIXEL: u32 = 256;
/// Size of the reference target the generators draw for; smaller targets scale it down.
pub const REFERENCE_SIZE: u32 = 64;
const GRID: u32 = SUBPIXEL * REFERENCE_SIZE;

/// A generated draw, independent of the size of the target it lands on.
#[derive(Debug, Clone, PartialEq)]
pub struct GenDraw {
    /// Window positions in 1/256 pixel steps of a 64x64 target, and clip z, per vertex.
    pub triangles: Vec<[(u32, u32, f32); 3]>,
    pub shading: Shading,
}

/// The fragment program of a generated draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Shading {
    Flat([f32; 4]),
    /// One colour per vertex, in the order of `triangles`.
    Interpolated(Vec<[[f32; 4]; 3]>),
}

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

/// Clip z in [0, 1]: the planes, the middle, steps of 1/256, or anything.
fn depth() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => Just(0.0f32),
        2 => Just(1.0f32),
        2 => Just(0.5f32),
        3 => (0u32..=256).prop_map(|k| k as f32 / 256.0),
        2 => 0.0f32..=1.0,
    ]
}

fn triangle() -> impl Strategy<Value = [(u32, u32, f32); 3]> {
    let xy = || (coordinate(), coordinate());
    (
        [xy(), xy(), xy()],
        prop::bool::weighted(0.5),
        [depth(), depth(), depth()],
    )
        .prop_map(|(p, constant, z)| {
            let z = if constant { [z[0]; 3] } else { z };
            [
                (p[0].0, p[0].1, z[0]),
                (p[1].0, p[1].1, z[1]),
                (p[2].0, p[2].1, z[2]),
            ]
        })
}

/// One to three triangles, flat or interpolated.
pub fn draw() -> impl Strategy<Value = GenDraw> {
    prop::collection::vec(triangle(), 1..=3).prop_flat_map(|triangles| {
        let n = triangles.len();
        let shading = prop_oneof![
            color().prop_map(Shading::Flat),
            prop::collection::vec([color(), color(), color()], n).prop_map(Shading::Interpolated),
        ];
        (Just(triangles), shading).prop_map(|(triangles, shading)| GenDraw { triangles, shading })
    })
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
        let mut vertices = Vec::with_capacity(self.triangles.len() * 3);
        for (t, tri) in self.triangles.iter().enumerate() {
            for (v, &(x, y, z)) in tri.iter().enumerate() {
                let varyings = match &self.shading {
                    Shading::Flat(_) => vec![],
                    Shading::Interpolated(c) => vec![c[t][v]],
                };
                vertices.push(Vertex {
                    position: [clip(x, width), clip(y, height), z, 1.0],
                    varyings,
                });
            }
        }
        let program = match self.shading {
            Shading::Flat(c) => Program::Outputs(vec![Source::Constant(c)]),
            Shading::Interpolated(_) => Program::Outputs(vec![Source::Varying(0)]),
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
}
