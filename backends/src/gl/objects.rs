//! A scene's GL objects: textures, renderbuffers and framebuffer objects, created before its
//! commands run and deleted after.

use super::tape::Gl;
use umbra_cases::ir::{Attachment, AttachmentPoint, Format, Scene};

use super::caps::Capabilities;
use super::formats;

/// The GL names of a scene's objects, indexed like the scene's lists.
#[derive(Default)]
pub struct Objects {
    pub textures: Vec<glow::Texture>,
    pub renderbuffers: Vec<glow::Renderbuffer>,
    pub framebuffers: Vec<glow::Framebuffer>,
}

impl Objects {
    /// Creates every object of `scene`; leaves GL_FRAMEBUFFER, GL_TEXTURE_2D and
    /// GL_RENDERBUFFER bound to 0. On failure, what was created is deleted.
    pub fn create(gl: &Gl, caps: &Capabilities, scene: &Scene) -> Result<Self, String> {
        let mut o = Objects::default();
        match o.fill(gl, caps, scene) {
            Ok(()) => Ok(o),
            Err(e) => {
                o.delete(gl);
                Err(e)
            }
        }
    }

    fn fill(&mut self, gl: &Gl, caps: &Capabilities, scene: &Scene) -> Result<(), String> {
        let o = self;
        // SAFETY: object creation and allocation on the current context with valid sizes.
        unsafe {
            for t in &scene.textures {
                let name = gl.create_texture()?;
                o.textures.push(name);
                allocate_texture(gl, caps, name, t.format, t.width, t.height, t.levels);
            }
            for r in &scene.renderbuffers {
                let name = gl.create_renderbuffer()?;
                o.renderbuffers.push(name);
                gl.bind_renderbuffer(glow::RENDERBUFFER, Some(name));
                gl.renderbuffer_storage(
                    glow::RENDERBUFFER,
                    formats::internal(r.format),
                    r.width as i32,
                    r.height as i32,
                );
            }
            gl.bind_renderbuffer(glow::RENDERBUFFER, None);
            for fb in &scene.framebuffers {
                let name = gl.create_framebuffer()?;
                o.framebuffers.push(name);
                gl.bind_framebuffer(glow::FRAMEBUFFER, Some(name));
                for &(point, attachment) in &fb.attachments {
                    let point = attachment_point(point);
                    match attachment {
                        Attachment::Texture { texture, level } => gl.framebuffer_texture_2d(
                            glow::FRAMEBUFFER,
                            point,
                            glow::TEXTURE_2D,
                            Some(o.textures[texture as usize]),
                            level as i32,
                        ),
                        Attachment::Renderbuffer(r) => gl.framebuffer_renderbuffer(
                            glow::FRAMEBUFFER,
                            point,
                            glow::RENDERBUFFER,
                            Some(o.renderbuffers[r as usize]),
                        ),
                    }
                }
            }
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        }
        Ok(())
    }

    /// Deletes every object.
    pub fn delete(self, gl: &Gl) {
        // SAFETY: the names were created on this context and are no longer used.
        unsafe {
            for f in self.framebuffers {
                gl.delete_framebuffer(f);
            }
            for r in self.renderbuffers {
                gl.delete_renderbuffer(r);
            }
            for t in self.textures {
                gl.delete_texture(t);
            }
        }
    }
}

/// GL_*_ATTACHMENT of an attachment point.
pub fn attachment_point(p: AttachmentPoint) -> u32 {
    match p {
        AttachmentPoint::Color(i) => glow::COLOR_ATTACHMENT0 + i as u32,
        AttachmentPoint::Depth => glow::DEPTH_ATTACHMENT,
        AttachmentPoint::Stencil => glow::STENCIL_ATTACHMENT,
        AttachmentPoint::DepthStencil => glow::DEPTH_STENCIL_ATTACHMENT,
    }
}

/// Allocates `levels` levels of `name` (glTexStorage2D where available, else glTexImage2D per
/// level) with GL_TEXTURE_MAX_LEVEL = levels - 1; leaves GL_TEXTURE_2D bound to 0.
///
/// # Safety
/// `name` is a texture of the current context.
unsafe fn allocate_texture(
    gl: &Gl,
    caps: &Capabilities,
    name: glow::Texture,
    format: Format,
    width: u32,
    height: u32,
    levels: u32,
) {
    gl.bind_texture(glow::TEXTURE_2D, Some(name));
    let internal = formats::internal(format);
    if caps.texture_storage {
        gl.tex_storage_2d(
            glow::TEXTURE_2D,
            levels as i32,
            internal,
            width as i32,
            height as i32,
        );
    } else {
        let (client_format, client_type) = formats::upload(format);
        for l in 0..levels {
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                l as i32,
                internal as i32,
                (width >> l).max(1) as i32,
                (height >> l).max(1) as i32,
                0,
                client_format,
                client_type,
                glow::PixelUnpackData::Slice(None),
            );
        }
    }
    gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MAX_LEVEL, levels as i32 - 1);
    gl.bind_texture(glow::TEXTURE_2D, None);
}

/// True when a 4x4 `format` image (texture or renderbuffer) alone at its attachment point makes
/// a complete framebuffer. Deletes what it made and clears the errors it raised.
pub fn probe_complete(gl: &Gl, caps: &Capabilities, format: Format, texture: bool) -> bool {
    let point = if format.is_color() {
        AttachmentPoint::Color(0)
    } else if format.has_depth() && format.has_stencil() {
        AttachmentPoint::DepthStencil
    } else if format.has_depth() {
        AttachmentPoint::Depth
    } else {
        AttachmentPoint::Stencil
    };
    // SAFETY: objects created and deleted here on the current context.
    unsafe {
        let Ok(fb) = gl.create_framebuffer() else {
            return false;
        };
        gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fb));
        if !format.is_color() {
            gl.draw_buffer(glow::NONE);
            gl.read_buffer(glow::NONE);
        }
        let mut complete = false;
        if texture {
            if let Ok(t) = gl.create_texture() {
                allocate_texture(gl, caps, t, format, 4, 4, 1);
                gl.framebuffer_texture_2d(
                    glow::FRAMEBUFFER,
                    attachment_point(point),
                    glow::TEXTURE_2D,
                    Some(t),
                    0,
                );
                complete =
                    gl.check_framebuffer_status(glow::FRAMEBUFFER) == glow::FRAMEBUFFER_COMPLETE;
                gl.delete_texture(t);
            }
        } else if let Ok(r) = gl.create_renderbuffer() {
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(r));
            gl.renderbuffer_storage(glow::RENDERBUFFER, formats::internal(format), 4, 4);
            gl.bind_renderbuffer(glow::RENDERBUFFER, None);
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                attachment_point(point),
                glow::RENDERBUFFER,
                Some(r),
            );
            complete = gl.check_framebuffer_status(glow::FRAMEBUFFER) == glow::FRAMEBUFFER_COMPLETE;
            gl.delete_renderbuffer(r);
        }
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.delete_framebuffer(fb);
        let errors = super::enums::drain_errors(gl);
        complete && errors.is_empty()
    }
}
