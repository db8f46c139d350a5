//! GL's context state as a scene's commands set it (GL 4.6 Table 23.*), as plain data with GL's
//! initial values. The oracle and the wgpu backend both keep their bookkeeping in it; each keeps
//! its own error and validity rules, so that the two stay independent where they are compared.

use std::collections::HashMap;

use crate::ir::{
    BlendState, ColorBuffer, DepthState, FramebufferRef, RasterState, Rect, Scene, StencilState,
};
use crate::limits::MAX_DRAW_BUFFERS;

/// Context state, plus the per-framebuffer draw and read buffer selections.
#[derive(Debug, Clone)]
pub struct GlState {
    pub draw_framebuffer: FramebufferRef,
    pub read_framebuffer: FramebufferRef,
    /// glDrawBuffers state, per framebuffer (GL 4.6 §17.4.1: framebuffer state).
    pub draw_buffers: HashMap<FramebufferRef, Vec<ColorBuffer>>,
    /// glReadBuffer state, per framebuffer (GL 4.6 §18.2.1).
    pub read_buffers: HashMap<FramebufferRef, ColorBuffer>,
    pub viewport: Rect,
    pub scissor: Option<Rect>,
    pub stencil: StencilState,
    pub depth: DepthState,
    pub blend: [BlendState; MAX_DRAW_BUFFERS],
    pub blend_color: [f32; 4],
    pub color_mask: [[bool; 4]; MAX_DRAW_BUFFERS],
    pub raster: RasterState,
}

impl GlState {
    /// GL's initial state; the viewport is the default framebuffer's size (GL 4.6 §13.8.1).
    pub fn new(scene: &Scene) -> GlState {
        let d = scene.default_framebuffer;
        GlState {
            draw_framebuffer: FramebufferRef::Default,
            read_framebuffer: FramebufferRef::Default,
            draw_buffers: HashMap::new(),
            read_buffers: HashMap::new(),
            viewport: Rect {
                x: 0,
                y: 0,
                width: d.width,
                height: d.height,
            },
            scissor: None,
            stencil: StencilState::default(),
            depth: DepthState::default(),
            blend: [BlendState::default(); MAX_DRAW_BUFFERS],
            blend_color: [0.0; 4],
            color_mask: [[true; 4]; MAX_DRAW_BUFFERS],
            raster: RasterState::default(),
        }
    }

    /// Draw buffers of `fb`: initially BACK for the default framebuffer and COLOR_ATTACHMENT0
    /// for a framebuffer object (GL 4.6 §17.4.1).
    pub fn draw_buffers_of(&self, fb: FramebufferRef) -> Vec<ColorBuffer> {
        self.draw_buffers
            .get(&fb)
            .cloned()
            .unwrap_or_else(|| vec![initial_buffer(fb)])
    }

    /// Read buffer of `fb`, with the same initial values (GL 4.6 §18.2.1).
    pub fn read_buffer_of(&self, fb: FramebufferRef) -> ColorBuffer {
        self.read_buffers
            .get(&fb)
            .copied()
            .unwrap_or_else(|| initial_buffer(fb))
    }
}

/// The initial draw and read buffer of `fb`.
fn initial_buffer(fb: FramebufferRef) -> ColorBuffer {
    match fb {
        FramebufferRef::Default => ColorBuffer::Back,
        FramebufferRef::Fbo(_) => ColorBuffer::Attachment(0),
    }
}
