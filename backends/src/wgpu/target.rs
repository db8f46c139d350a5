//! Framebuffers resolved to images, and their completeness decided from the IR (wgpu has no
//! framebuffer objects, so GL's glCheckFramebufferStatus is computed here, GL 4.6 §9.4.2).

use umbra_cases::ir::{
    Attachment, AttachmentPoint, ColorBuffer, FramebufferRef, FramebufferStatus, Scene,
};

use super::resources::{Image, ImageRef, Resources};

/// The images of a framebuffer by attachment point.
#[derive(Debug, Clone, Default)]
pub struct Fb {
    pub color: [Option<ImageRef>; 8],
    pub depth: Option<ImageRef>,
    pub stencil: Option<ImageRef>,
}

/// Resolves `f` of `scene`.
pub fn resolve(scene: &Scene, f: FramebufferRef) -> Fb {
    let mut fb = Fb::default();
    let FramebufferRef::Fbo(i) = f else {
        fb.color[0] = Some(ImageRef {
            image: Image::DefaultColor,
            level: 0,
        });
        let ds = ImageRef {
            image: Image::DefaultDepthStencil,
            level: 0,
        };
        fb.depth = Some(ds);
        fb.stencil = Some(ds);
        return fb;
    };
    let image = |a: Attachment| match a {
        Attachment::Texture { texture, level } => ImageRef {
            image: Image::Texture(texture),
            level,
        },
        Attachment::Renderbuffer(r) => ImageRef {
            image: Image::Renderbuffer(r),
            level: 0,
        },
    };
    let framebuffer = &scene.framebuffers[i as usize];
    for (point, a) in &framebuffer.attachments {
        if let AttachmentPoint::Color(c) = point {
            fb.color[*c as usize] = Some(image(*a));
        }
    }
    fb.depth = framebuffer.depth().map(image);
    fb.stencil = framebuffer.stencil().map(image);
    fb
}

/// glCheckFramebufferStatus of `fb` as Mesa decides it: an attachment whose format does not fit
/// its point is INCOMPLETE_ATTACHMENT, no attachment at all is INCOMPLETE_MISSING_ATTACHMENT,
/// depth and stencil in different images is UNSUPPORTED (Mesa's st_validate_framebuffer). Draw
/// and read buffers naming empty points are complete (GL 4.1+ dropped those checks).
pub fn status(res: &Resources, f: FramebufferRef, fb: &Fb) -> FramebufferStatus {
    if f == FramebufferRef::Default {
        return FramebufferStatus::Complete;
    }
    let fmt = |r: ImageRef| res.tex(r.image).ir_format;
    if fb.color.iter().flatten().any(|r| !fmt(*r).is_color())
        || fb.depth.is_some_and(|r| !fmt(r).has_depth())
        || fb.stencil.is_some_and(|r| !fmt(r).has_stencil())
    {
        return FramebufferStatus::IncompleteAttachment;
    }
    if fb.color.iter().all(Option::is_none) && fb.depth.is_none() && fb.stencil.is_none() {
        return FramebufferStatus::IncompleteMissingAttachment;
    }
    if let (Some(d), Some(s)) = (fb.depth, fb.stencil) {
        if d != s {
            return FramebufferStatus::Unsupported;
        }
    }
    FramebufferStatus::Complete
}

/// The image a colour buffer selector names in `fb`, if any.
pub fn color_buffer(fb: &Fb, b: ColorBuffer) -> Option<ImageRef> {
    match b {
        ColorBuffer::None => None,
        ColorBuffer::Back | ColorBuffer::Attachment(_) => {
            let i = match b {
                ColorBuffer::Attachment(i) => i as usize,
                _ => 0,
            };
            fb.color.get(i).copied().flatten()
        }
    }
}

/// The depth/stencil image of `fb` (one image holds both when both are attached).
pub fn depth_stencil(fb: &Fb) -> Option<ImageRef> {
    fb.depth.or(fb.stencil)
}
