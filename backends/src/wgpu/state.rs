//! GL's per-context state as the IR sets it.

use std::collections::HashMap;

use umbra_cases::ir::{
    BlendState, ColorBuffer, DepthState, FramebufferRef, RasterState, Rect, StencilState,
};

/// The GL state a scene's commands have set so far.
#[derive(Debug, Clone)]
pub struct GlState {
    pub draw_fb: FramebufferRef,
    pub read_fb: FramebufferRef,
    /// glDrawBuffers per framebuffer (framebuffer state in GL).
    pub draw_buffers: HashMap<FramebufferRef, Vec<ColorBuffer>>,
    /// glReadBuffer per framebuffer.
    pub read_buffer: HashMap<FramebufferRef, ColorBuffer>,
    pub viewport: Rect,
    pub scissor: Option<Rect>,
    pub stencil: StencilState,
    pub depth: DepthState,
    pub blend: [BlendState; 8],
    pub blend_color: [f32; 4],
    pub color_mask: [[bool; 4]; 8],
    pub raster: RasterState,
}

impl GlState {
    /// GL's initial state for a default framebuffer of `width` x `height`.
    pub fn new(width: u32, height: u32) -> GlState {
        GlState {
            draw_fb: FramebufferRef::Default,
            read_fb: FramebufferRef::Default,
            draw_buffers: HashMap::new(),
            read_buffer: HashMap::new(),
            viewport: Rect {
                x: 0,
                y: 0,
                width,
                height,
            },
            scissor: None,
            stencil: StencilState::default(),
            depth: DepthState::default(),
            blend: [BlendState::default(); 8],
            blend_color: [0.0; 4],
            color_mask: [[true; 4]; 8],
            raster: RasterState::default(),
        }
    }

    /// The draw buffers of framebuffer `f` (initially BACK, or COLOR_ATTACHMENT0 for an FBO).
    pub fn draw_buffers_of(&self, f: FramebufferRef) -> Vec<ColorBuffer> {
        self.draw_buffers
            .get(&f)
            .cloned()
            .unwrap_or_else(|| vec![initial_buffer(f)])
    }

    /// The read buffer of framebuffer `f`.
    pub fn read_buffer_of(&self, f: FramebufferRef) -> ColorBuffer {
        self.read_buffer
            .get(&f)
            .copied()
            .unwrap_or_else(|| initial_buffer(f))
    }
}

fn initial_buffer(f: FramebufferRef) -> ColorBuffer {
    match f {
        FramebufferRef::Default => ColorBuffer::Back,
        FramebufferRef::Fbo(_) => ColorBuffer::Attachment(0),
    }
}
