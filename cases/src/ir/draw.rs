//! Draw calls: clip-space triangles with varyings, and the fixed set of fragment programs.

use serde::{Deserialize, Serialize};

/// One vertex: a clip-space position and up to [`MAX_VARYINGS`] vec4 varyings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vertex {
    /// Clip coordinates (x, y, z, w).
    pub position: [f32; 4],
    /// Perspective-correct interpolated attributes, read by [`Source::Varying`] and texture lookups.
    #[serde(
        default,
        deserialize_with = "crate::limits::bounded::<_, _, MAX_VARYINGS>"
    )]
    pub varyings: Vec<[f32; 4]>,
}

/// Most varyings a vertex may carry.
pub const MAX_VARYINGS: usize = 4;

/// Texture minification and magnification filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Filter {
    Nearest,
    Linear,
}

/// Where a fragment output's value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Source {
    /// A constant colour (GLSL: a uniform).
    Constant([f32; 4]),
    /// Varying `i`, interpolated.
    Varying(u8),
    /// `textureLod(texture, varyings[coord].xy, level)` with min and mag filter `filter` and
    /// CLAMP_TO_EDGE wrapping. `texture` indexes `Scene::textures`.
    Texture {
        texture: u32,
        level: u32,
        filter: Filter,
        coord: u8,
    },
}

/// Reverse-mapped depth of field (the lecture's "reverse mapping"), defined in integers so that
/// every conforming implementation computes the same result. For the fragment at texel `p` (the
/// integer window position): `d = texelFetch(depth, p, 0).r`, `r = min(max_radius,
/// floor(abs(d - focal_depth) * radius_per_depth))` in binary32 with no contraction; the output
/// is the rounded mean `(sum + n/2) / n` of `round(255 * c)` over the `n` texels of `color`
/// (UNORM8) in the box `p ± r` clipped to the texture, written as `mean / 255.0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthOfField {
    /// UNORM8 colour texture (level 0).
    pub color: u32,
    /// Depth or R32F texture (level 0) holding window depth.
    pub depth: u32,
    pub focal_depth: f32,
    pub radius_per_depth: f32,
    pub max_radius: u32,
}

/// Motion blur along a velocity buffer, defined in integers like [`DepthOfField`]. For the
/// fragment at texel `p`: `v = floor(texelFetch(velocity, p, 0).xy + 0.5)` as integers (pixels
/// per frame); for `k` in `0..samples` the sample is at `p + floor_div(v * (2k - (samples - 1)),
/// 2 * (samples - 1))` clamped to the texture; the output is the rounded mean of `round(255 * c)`
/// of `color` over the samples, written as `mean / 255.0`. `samples` is at least 2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionBlur {
    /// UNORM8 colour texture (level 0).
    pub color: u32,
    /// Float texture (level 0) whose R and G hold the window-space velocity in pixels.
    pub velocity: u32,
    pub samples: u32,
}

/// The fragment program of a draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Program {
    /// `layout(location = i) out vec4` takes `outputs[i]`; output `i` goes to draw buffer `i`.
    /// One constant output is a flat colour, one varying an interpolated colour, several are MRT.
    Outputs(Vec<Source>),
    /// Writes draw buffer 0.
    DepthOfField(DepthOfField),
    /// Writes draw buffer 0.
    MotionBlur(MotionBlur),
}

impl Program {
    /// The texture levels the program samples, as `(texture, level)`, in source order.
    pub fn sampled(&self) -> Vec<(u32, u32)> {
        match self {
            Program::Outputs(sources) => sources
                .iter()
                .filter_map(|s| match s {
                    Source::Texture { texture, level, .. } => Some((*texture, *level)),
                    _ => None,
                })
                .collect(),
            Program::DepthOfField(d) => vec![(d.color, 0), (d.depth, 0)],
            Program::MotionBlur(m) => vec![(m.color, 0), (m.velocity, 0)],
        }
    }
}

/// glDrawArrays(GL_TRIANGLES, ...): every three vertices form a triangle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Draw {
    #[serde(
        deserialize_with = "crate::limits::bounded::<_, _, { crate::limits::MAX_VERTICES_PER_DRAW }>"
    )]
    pub vertices: Vec<Vertex>,
    pub program: Program,
}
