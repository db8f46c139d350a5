//! Stencil basics: the lecture's receiver and occluder snippets (`lecture_stencil`), renamed
//! into the effects' group.

use crate::ir::Scene;
use crate::scenes::lecture_stencil::StencilScene;

/// Both snippets at framebuffer size `size` (the geometry spans the view, so it scales).
pub fn scenes(size: u32) -> Vec<Scene> {
    let s = StencilScene {
        size,
        ..StencilScene::default()
    };
    let mut out = vec![s.receiver_scene(), s.shadow_scene()];
    for (scene, name) in out.iter_mut().zip([
        "effect-stencil-receiver",
        "effect-stencil-shadow-depth-equal",
    ]) {
        scene.name = name.into();
        scene.group = "effect-stencil".into();
    }
    out
}
