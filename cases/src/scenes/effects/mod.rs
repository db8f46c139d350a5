//! The lecture's multi-pass effects (EECS 487 lecture 31) as full scenes: one module per
//! effect, each a parameter struct with defaults and builders; `all` gathers them at one size.

pub mod accumulation;
pub mod blit;
pub mod dof;
pub mod kit;
pub mod motion_blur;
pub mod mrt;
pub mod reflection;
pub mod shadow;
pub mod stencil;

use crate::ir::Scene;

/// The matrix library the builders' parameters are written in, for callers (tests) that
/// build parameters or project points without depending on it themselves.
pub use glam;

/// Every effect scene at framebuffer size `size` (a multiple of 16 keeps every scaled blit
/// free of ties; the forward depth-of-field source stays 16x16).
pub fn all(size: u32) -> Vec<Scene> {
    let mut out = stencil::scenes(size);
    out.extend(
        shadow::ShadowScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out.extend(
        reflection::ReflectionScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out.extend(
        accumulation::AccumulationScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out.extend(
        dof::DofScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out.extend(
        motion_blur::MotionBlurScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out.extend(
        mrt::MrtScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out.extend(
        blit::BlitScene {
            size,
            ..Default::default()
        }
        .scenes(),
    );
    out
}
