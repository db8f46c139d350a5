//! A scene's GL objects: textures, renderbuffers and framebuffer objects, created before its
//! commands run and deleted after.

use super::tape::Gl;
use umbra_cases::ir::{Attachment, Scene};

use super::caps::Capabilities;
use super::conv::attachment_point;
use super::formats;
use super::storage::allocate_texture;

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
                allocate_texture(
                    gl,
                    caps.texture_storage,
                    name,
                    t.format,
                    t.width,
                    t.height,
                    t.levels,
                );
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
