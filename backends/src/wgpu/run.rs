//! One scene's run: the state every command module works on ([`Run`]), what a command returns
//! ([`Step`]), and the wgpu objects the modules build through it (uniform and vertex buffers,
//! bind groups, encoders, submission). Imports no command module; the command loop is
//! `commands`.

use std::cell::RefCell;

use umbra_cases::gl_state::GlState;
use umbra_cases::ir::{FramebufferRef, FramebufferStatus, GlError, RunOutput, Scene};
use wgpu::util::DeviceExt;

use super::device::Gpu;
use super::pipeline::{Cache, VERTEX_BYTES};
use super::resources::{ImageRef, Resources};
use super::shader::{uniforms, UNIFORM_SLOTS};
use super::target::{resolve, status, Fb};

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

impl Uniforms {
    /// Sets the height of the framebuffer drawn to, which the prelude's `gl_pixel` reads.
    pub fn set_framebuffer_height(&mut self, h: u32) {
        self.i[uniforms::FRAMEBUFFER_HEIGHT][0] = h as i32;
    }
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
