//! Framebuffer completeness (GL 4.6 §9.4): the status glCheckFramebufferStatus must return.

use umbra_cases::ir::{
    Attachment, AttachmentPoint, Format, FramebufferRef, FramebufferStatus, Scene,
};

use crate::model::{Driver, Model};

/// GL 4.6 Table 8.12 / §9.4.2 "Required Framebuffer Formats": colour formats every
/// implementation must render to. RGBA8_SNORM and RGB32F are not required.
fn required_color_renderable(format: Format) -> bool {
    matches!(
        format,
        Format::Rgba8 | Format::R8 | Format::Rgba16f | Format::Rgba32f | Format::R32f
    )
}

/// Whether a driver renders to a colour format that the spec does not require.
fn driver_renders(driver: Driver, format: Format) -> bool {
    match format {
        // docs/drivers.md, "Completeness": RGB32F attachments are complete on llvmpipe,
        // softpipe and zink; wgpu has no RGB32F format.
        Format::Rgb32f => driver != Driver::Lavapipe,
        Format::Rgba8Snorm => true,
        _ => required_color_renderable(format),
    }
}

fn image_format(scene: &Scene, a: Attachment) -> Format {
    match a {
        Attachment::Texture { texture, .. } => scene.textures[texture as usize].format,
        Attachment::Renderbuffer(r) => scene.renderbuffers[r as usize].format,
    }
}

/// Every status the implementation may return for `fb`, the first being the one this model
/// predicts (in a driver profile the only one).
pub fn status(model: Model, scene: &Scene, fb: FramebufferRef) -> Vec<FramebufferStatus> {
    use FramebufferStatus::*;
    let FramebufferRef::Fbo(i) = fb else {
        // GL 4.6 §9.4.2: the default framebuffer is complete when it exists.
        return vec![Complete];
    };
    let attachments = &scene.framebuffers[i as usize].attachments;
    // GL 4.6 §9.4.2: at least one image attached.
    if attachments.is_empty() {
        return vec![IncompleteMissingAttachment];
    }
    let mut optional_color = false;
    for &(point, attachment) in attachments {
        let format = image_format(scene, attachment);
        // GL 4.6 §9.4.1: each attachment's format must suit its attachment point.
        let suits = match point {
            AttachmentPoint::Color(_) => format.is_color(),
            AttachmentPoint::Depth => format.has_depth(),
            AttachmentPoint::Stencil => format.has_stencil(),
            AttachmentPoint::DepthStencil => format.has_depth() && format.has_stencil(),
        };
        if !suits {
            return vec![IncompleteAttachment];
        }
        if matches!(point, AttachmentPoint::Color(_)) && !required_color_renderable(format) {
            optional_color = true;
            if let Some(d) = model.driver() {
                if !driver_renders(d, format) {
                    return vec![IncompleteAttachment];
                }
            }
        }
    }
    // GL 4.6 §9.4.2: with both depth and stencil attached, only the same image is required.
    // GL 4.6 §9.2.7: the images the depth and stencil points hold once all are attached.
    let framebuffer = &scene.framebuffers[i as usize];
    let (depth, stencil) = (framebuffer.depth(), framebuffer.stencil());
    let separate = matches!((depth, stencil), (Some(d), Some(s)) if d != s);
    // GL 4.6 §9.4.2: a stencil attachment need only be supported in a depth+stencil format.
    let stencil_only = stencil.is_some_and(|s| !image_format(scene, s).has_depth());
    match model.driver() {
        // Mesa's state tracker refuses depth and stencil in different buffers (st_cb_fbo.c).
        Some(_) if separate => vec![Unsupported],
        Some(_) => vec![Complete],
        None if separate || stencil_only => vec![Complete, Unsupported],
        None if optional_color => vec![Complete, IncompleteAttachment, Unsupported],
        None => vec![Complete],
    }
}

/// Framebuffer objects of `scene` that the driver of `model` does not support although the spec
/// allows them to be complete: the scene is then outside what that driver can run.
pub fn unsupported_by_driver(model: Model, scene: &Scene) -> Vec<u32> {
    let spec = Model::spec(model.api);
    (0..scene.framebuffers.len() as u32)
        .filter(|&i| {
            let fb = FramebufferRef::Fbo(i);
            model.driver().is_some()
                && status(model, scene, fb) != vec![FramebufferStatus::Complete]
                && status(spec, scene, fb).contains(&FramebufferStatus::Complete)
        })
        .collect()
}
