//! Runs one scene: walks the commands, keeps GL's state, and encodes each command as its own
//! command buffer, finished inside its own validation (and internal) error scope, so that a
//! wgpu error is reported on the command that caused it (as `Diagnostic::Error(
//! InvalidOperation)`; WebGPU has no GL error codes). Command buffers are submitted together
//! when a read-back needs them.

use std::cell::RefCell;

use umbra_cases::ir::{
    ColorBuffer, Command, Diagnostic, FramebufferRef, FramebufferStatus, GlError, RunOutput, Scene,
};
use wgpu::util::DeviceExt;

use super::device::Gpu;
use super::pipeline::{Cache, VERTEX_BYTES};
use super::resources::{ImageRef, Resources};
use super::shader::UNIFORM_SLOTS;
use super::state::GlState;
use super::target::{resolve, status, Fb};
use super::{blit, clear, draw, mipmap, readback};

/// What a command did besides its effect: nothing, a GL error, or a reason the stack cannot
/// run the scene (`Err`).
pub type Step = Result<Option<GlError>, String>;

/// A resource a binding after the uniform block refers to.
pub enum BindRes {
    View(ImageRef, wgpu::TextureAspect),
    /// A sampler: LINEAR when true, NEAREST otherwise (CLAMP_TO_EDGE).
    Sampler(bool),
}

/// Uniform block contents: `c` colours and `i` integer parameters.
#[derive(Debug, Clone, Copy, Default)]
pub struct Uniforms {
    pub c: [[f32; 4]; UNIFORM_SLOTS],
    pub i: [[i32; 4]; UNIFORM_SLOTS],
}

/// Samplers shared by all scenes.
pub struct Samplers {
    pub nearest: wgpu::Sampler,
    pub linear: wgpu::Sampler,
}

impl Samplers {
    pub fn new(device: &wgpu::Device) -> Samplers {
        let make = |f| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                mag_filter: f,
                min_filter: f,
                mipmap_filter: wgpu::MipmapFilterMode::Nearest,
                ..Default::default()
            })
        };
        Samplers {
            nearest: make(wgpu::FilterMode::Nearest),
            linear: make(wgpu::FilterMode::Linear),
        }
    }
}

/// The state of one scene's run.
pub struct Run<'a> {
    pub gpu: &'a Gpu,
    pub cache: &'a mut Cache,
    pub samplers: &'a Samplers,
    pub scene: &'a Scene,
    pub res: Resources,
    pub st: GlState,
    pub out: RunOutput,
    /// Index of the command being run.
    pub index: usize,
    /// Finished command buffers not yet submitted (one submission per read-back, not per
    /// command).
    pub pending: RefCell<Vec<wgpu::CommandBuffer>>,
}

impl<'a> Run<'a> {
    /// Runs every command; `Err` is the reason the scene cannot run on this stack.
    pub fn all(mut self) -> Result<RunOutput, String> {
        for (i, c) in self.scene.commands.iter().enumerate() {
            self.index = i;
            let internal = self
                .gpu
                .device
                .push_error_scope(wgpu::ErrorFilter::Internal);
            let scope = self
                .gpu
                .device
                .push_error_scope(wgpu::ErrorFilter::Validation);
            let step = self.command(c).map_err(|e| format!("commands[{i}]: {e}"))?;
            if let Some(e) = step {
                self.out.diagnostics.push((i, Diagnostic::Error(e)));
            }
            let errors = [
                pollster::block_on(scope.pop()),
                pollster::block_on(internal.pop()),
            ];
            if let Some(err) = errors.into_iter().flatten().next() {
                if std::env::var_os("UMBRA_WGPU_VERBOSE").is_some() {
                    eprintln!("umbra wgpu: commands[{i}] ({c:?}): {err:?}");
                }
                self.out
                    .diagnostics
                    .push((i, Diagnostic::Error(GlError::InvalidOperation)));
            }
        }
        self.flush();
        Ok(self.out)
    }

    fn command(&mut self, c: &Command) -> Step {
        match c {
            Command::BindDrawFramebuffer(f) => {
                self.st.draw_fb = *f;
                self.report_status(*f, true, false);
                Ok(None)
            }
            Command::BindReadFramebuffer(f) => {
                self.st.read_fb = *f;
                self.report_status(*f, false, true);
                Ok(None)
            }
            Command::BindFramebuffer(f) => {
                self.st.draw_fb = *f;
                self.st.read_fb = *f;
                self.report_status(*f, true, true);
                Ok(None)
            }
            Command::DrawBuffers(bufs) => Ok(self.draw_buffers(bufs)),
            Command::ReadBuffer(b) => {
                let f = self.st.read_fb;
                if !buffer_allowed(f, *b) {
                    return Ok(Some(GlError::InvalidOperation));
                }
                self.st.read_buffer.insert(f, *b);
                Ok(None)
            }
            Command::Viewport(r) => {
                self.st.viewport = *r;
                Ok(None)
            }
            Command::Scissor(s) => {
                self.st.scissor = *s;
                Ok(None)
            }
            Command::Clear(cl) => clear::clear(self, cl, None),
            Command::ClearColorBuffer { draw_buffer, color } => {
                let cl = umbra_cases::ir::Clear {
                    color: Some(*color),
                    depth: None,
                    stencil: None,
                };
                clear::clear(self, &cl, Some(*draw_buffer))
            }
            Command::Stencil(s) => {
                self.st.stencil = *s;
                Ok(None)
            }
            Command::Depth(d) => {
                let mut d = *d;
                d.range = d.range.map(|v| v.clamp(0.0, 1.0));
                self.st.depth = d;
                Ok(None)
            }
            Command::Blend { draw_buffer, state } => {
                match draw_buffer {
                    Some(i) => self.st.blend[*i as usize] = *state,
                    None => self.st.blend = [*state; 8],
                }
                Ok(None)
            }
            Command::BlendColor(c) => {
                self.st.blend_color = *c;
                Ok(None)
            }
            Command::ColorMask { draw_buffer, mask } => {
                match draw_buffer {
                    Some(i) => self.st.color_mask[*i as usize] = *mask,
                    None => self.st.color_mask = [*mask; 8],
                }
                Ok(None)
            }
            Command::Raster(r) => {
                self.st.raster = *r;
                Ok(None)
            }
            Command::Draw(d) => draw::draw(self, d),
            Command::Blit(b) => blit::blit(self, b),
            Command::GenerateMipmap(t) => mipmap::generate(self, *t),
            Command::ReadBack(b) => readback::readback(self, *b),
        }
    }

    fn draw_buffers(&mut self, bufs: &[ColorBuffer]) -> Option<GlError> {
        let f = self.st.draw_fb;
        // GL 4.6 §17.4.1: BACK only on the default framebuffer, attachments only on FBOs, and no
        // attachment twice.
        let twice = bufs
            .iter()
            .enumerate()
            .any(|(i, b)| *b != ColorBuffer::None && bufs[..i].contains(b));
        if twice || bufs.iter().any(|b| !buffer_allowed(f, *b)) {
            return Some(GlError::InvalidOperation);
        }
        self.st.draw_buffers.insert(f, bufs.to_vec());
        None
    }

    /// Pushes the draw/read status of `f` when it is not complete (GL backends check after
    /// every bind).
    fn report_status(&mut self, f: FramebufferRef, draw: bool, read: bool) {
        let fb = resolve(self.scene, f);
        let s = status(&self.res, f, &fb);
        if s == FramebufferStatus::Complete {
            return;
        }
        if draw {
            self.out
                .diagnostics
                .push((self.index, Diagnostic::DrawFramebufferStatus(s)));
        }
        if read {
            self.out
                .diagnostics
                .push((self.index, Diagnostic::ReadFramebufferStatus(s)));
        }
    }

    /// The framebuffer `f` resolved, or the GL error a command on it raises when incomplete.
    pub fn complete_fb(&self, f: FramebufferRef) -> Result<Fb, GlError> {
        let fb = resolve(self.scene, f);
        match status(&self.res, f, &fb) {
            FramebufferStatus::Complete => Ok(fb),
            _ => Err(GlError::InvalidFramebufferOperation),
        }
    }

    /// A uniform buffer holding `u`.
    pub fn uniform_buffer(&self, u: &Uniforms) -> wgpu::Buffer {
        let mut bytes = Vec::with_capacity(2 * UNIFORM_SLOTS * 16);
        for v in u.c.iter().flatten() {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        for v in u.i.iter().flatten() {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        self.gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents: &bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    /// A vertex buffer of positions and (zero-padded) varyings.
    pub fn vertex_buffer(&self, vertices: &[([f32; 4], &[[f32; 4]])]) -> wgpu::Buffer {
        let mut bytes = Vec::with_capacity(vertices.len() * VERTEX_BYTES as usize);
        for (p, vary) in vertices {
            for k in 0..5 {
                let v = if k == 0 {
                    *p
                } else {
                    vary.get(k - 1).copied().unwrap_or_default()
                };
                for x in v {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        self.gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents: &bytes,
                usage: wgpu::BufferUsages::VERTEX,
            })
    }

    /// A triangle covering the whole viewport at depth `z`.
    pub fn fullscreen(&self, z: f32) -> wgpu::Buffer {
        self.vertex_buffer(&[
            ([-1.0, -1.0, z, 1.0], &[]),
            ([3.0, -1.0, z, 1.0], &[]),
            ([-1.0, 3.0, z, 1.0], &[]),
        ])
    }

    /// The bind group for `layout` with the uniform block and `binds`.
    pub fn bind_group(
        &self,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        binds: &[BindRes],
    ) -> wgpu::BindGroup {
        let views: Vec<Option<wgpu::TextureView>> = binds
            .iter()
            .map(|b| match b {
                BindRes::View(r, aspect) => Some(self.res.view(*r, *aspect)),
                BindRes::Sampler(_) => None,
            })
            .collect();
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: uniforms.as_entire_binding(),
        }];
        for (i, (b, v)) in binds.iter().zip(&views).enumerate() {
            let resource = match (b, v) {
                (_, Some(v)) => wgpu::BindingResource::TextureView(v),
                (BindRes::Sampler(true), None) => {
                    wgpu::BindingResource::Sampler(&self.samplers.linear)
                }
                _ => wgpu::BindingResource::Sampler(&self.samplers.nearest),
            };
            entries.push(wgpu::BindGroupEntry {
                binding: i as u32 + 1,
                resource,
            });
        }
        self.gpu
            .device
            .create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout,
                entries: &entries,
            })
    }

    /// A fresh command encoder.
    pub fn encoder(&self) -> wgpu::CommandEncoder {
        self.gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None })
    }

    /// Finishes `encoder` (wgpu validates the command here, inside the command's error scope)
    /// and queues it for the next [`Run::flush`].
    pub fn submit(&self, encoder: wgpu::CommandEncoder) {
        self.pending.borrow_mut().push(encoder.finish());
    }

    /// Submits every finished command buffer, in order, in one queue submission.
    pub fn flush(&self) {
        let buffers: Vec<_> = self.pending.borrow_mut().drain(..).collect();
        if !buffers.is_empty() {
            self.gpu.queue.submit(buffers);
        }
    }
}

fn buffer_allowed(f: FramebufferRef, b: ColorBuffer) -> bool {
    matches!(
        (f, b),
        (_, ColorBuffer::None)
            | (FramebufferRef::Default, ColorBuffer::Back)
            | (FramebufferRef::Fbo(_), ColorBuffer::Attachment(_))
    )
}
