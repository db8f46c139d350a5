//! Which images a framebuffer's buffers are (GL 4.6 §9.2, §17.4.1, §18.2.1).

use umbra_cases::ir::{AttachmentPoint, ColorBuffer, FramebufferRef, Scene};

use crate::memory::{ImageId, Memory};

/// The image behind a colour buffer selection of `fb`, if any.
pub fn color_image(scene: &Scene, fb: FramebufferRef, buffer: ColorBuffer) -> Option<ImageId> {
    match (fb, buffer) {
        (_, ColorBuffer::None) => None,
        (FramebufferRef::Default, ColorBuffer::Back) => Some(ImageId::DefaultColor),
        (FramebufferRef::Fbo(i), ColorBuffer::Attachment(c)) => {
            attached(scene, i, AttachmentPoint::Color(c))
        }
        _ => None,
    }
}

fn attached(scene: &Scene, fbo: u32, point: AttachmentPoint) -> Option<ImageId> {
    scene.framebuffers[fbo as usize]
        .attachments
        .iter()
        .find(|(p, _)| *p == point)
        .map(|(_, a)| ImageId::of(*a))
}

/// The depth image of `fb`: the last DEPTH or DEPTH_STENCIL attachment (GL 4.6 §9.2.7).
pub fn depth_image(scene: &Scene, fb: FramebufferRef) -> Option<ImageId> {
    match fb {
        FramebufferRef::Default => Some(ImageId::DefaultDepthStencil),
        FramebufferRef::Fbo(i) => scene.framebuffers[i as usize].depth().map(ImageId::of),
    }
}

/// The stencil image of `fb`: the last STENCIL or DEPTH_STENCIL attachment (GL 4.6 §9.2.7).
pub fn stencil_image(scene: &Scene, fb: FramebufferRef) -> Option<ImageId> {
    match fb {
        FramebufferRef::Default => Some(ImageId::DefaultDepthStencil),
        FramebufferRef::Fbo(i) => scene.framebuffers[i as usize].stencil().map(ImageId::of),
    }
}

/// Every image attached to `fb`, once a later attachment has replaced an earlier one at its
/// point (GL 4.6 §9.2.7).
pub fn all_images(scene: &Scene, fb: FramebufferRef) -> Vec<ImageId> {
    match fb {
        FramebufferRef::Default => vec![ImageId::DefaultColor, ImageId::DefaultDepthStencil],
        FramebufferRef::Fbo(i) => {
            let framebuffer = &scene.framebuffers[i as usize];
            let colors = framebuffer
                .attachments
                .iter()
                .filter(|(p, _)| matches!(p, AttachmentPoint::Color(_)))
                .map(|(_, a)| *a);
            let mut images: Vec<ImageId> = Vec::new();
            for a in colors
                .chain(framebuffer.depth())
                .chain(framebuffer.stencil())
            {
                let id = ImageId::of(a);
                if !images.contains(&id) {
                    images.push(id);
                }
            }
            images
        }
    }
}

/// The framebuffer's size: the smallest width and height of its attachments (GL 4.6 §9.4.2,
/// rendering is limited to the intersection).
pub fn size(scene: &Scene, memory: &Memory, fb: FramebufferRef) -> (u32, u32) {
    all_images(scene, fb)
        .into_iter()
        .map(|id| {
            let image = memory.image(id);
            (image.width, image.height)
        })
        .fold((u32::MAX, u32::MAX), |(w, h), (iw, ih)| {
            (w.min(iw), h.min(ih))
        })
}
