//! The conformance scene families: one module per feature group of the conformance matrix.
//! Scenes are small (4x4 to 16x8) and pack many variations, one per pixel column or row, each
//! covering exactly its pixels (w = 1, power-of-two viewports, positions on pixel boundaries).

pub mod blend;
pub mod blit;
pub mod blit_frames;
pub mod blit_linear_edges;
pub mod clip;
pub mod completeness;
pub mod depth;
pub mod depth_read;
pub mod errors;
pub mod kit;
pub mod motion_blur;
pub mod mrt;
pub mod raster;
pub mod rtt;
pub mod shared_edges;
pub mod stencil;

use crate::ir::Scene;

/// Every conformance scene, family by family.
pub fn all() -> Vec<Scene> {
    let mut out = Vec::new();
    out.extend(stencil::all());
    out.extend(depth::all());
    out.extend(blend::all());
    out.extend(blit::all());
    out.extend(mrt::all());
    out.extend(rtt::all());
    out.extend(completeness::all());
    out.extend(raster::all());
    out.extend(clip::all());
    out.extend(depth_read::all());
    out.extend(motion_blur::all());
    out.extend(blit_frames::all());
    out.extend(blit_linear_edges::all());
    out.extend(errors::all());
    out.extend(shared_edges::all());
    out
}
