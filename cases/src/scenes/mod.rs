//! Scene builders: the lecture's techniques as scenes, matrices applied on the CPU with glam.

pub mod effects;
pub mod geometry;
pub mod lecture_stencil;

use crate::ir::Scene;

/// Every built-in scene, at its default size.
pub fn all() -> Vec<Scene> {
    let stencil = lecture_stencil::StencilScene::default();
    let mut out = vec![stencil.receiver_scene(), stencil.shadow_scene()];
    out.extend(crate::conformance::all());
    out
}
