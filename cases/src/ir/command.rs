//! The command stream: what a scene does, in order, mirroring the GL entry points it stands for.

use serde::{Deserialize, Serialize};

use super::{
    BlendState, ColorBuffer, DepthState, Draw, Filter, FramebufferRef, RasterState, Rect,
    StencilState,
};

/// glClear with the clear values given; buffers with `None` are not cleared. Honours the
/// scissor, colour write masks, depth write mask and stencil front write mask.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Clear {
    pub color: Option<[f32; 4]>,
    pub depth: Option<f32>,
    pub stencil: Option<i32>,
}

/// Which buffers a blit copies (glBlitFramebuffer's mask).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BlitMask {
    pub color: bool,
    pub depth: bool,
    pub stencil: bool,
}

/// glBlitFramebuffer from the read to the draw framebuffer. Rectangles are `[x0, y0, x1, y1]`;
/// lower bounds inclusive, upper exclusive; `x0 > x1` or `y0 > y1` flips.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Blit {
    pub src: [i32; 4],
    pub dst: [i32; 4],
    pub mask: BlitMask,
    pub filter: Filter,
}

/// A buffer of the currently bound read framebuffer that a verdict compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ReadBuffer {
    /// The colour buffer selected by the last `ReadBuffer` command.
    Color,
    Depth,
    Stencil,
}

/// One step of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Command {
    /// glBindFramebuffer(GL_DRAW_FRAMEBUFFER, ..).
    BindDrawFramebuffer(FramebufferRef),
    /// glBindFramebuffer(GL_READ_FRAMEBUFFER, ..).
    BindReadFramebuffer(FramebufferRef),
    /// glBindFramebuffer(GL_FRAMEBUFFER, ..): both bindings.
    BindFramebuffer(FramebufferRef),
    /// glDrawBuffers on the bound draw framebuffer.
    DrawBuffers(Vec<ColorBuffer>),
    /// glReadBuffer on the bound read framebuffer.
    ReadBuffer(ColorBuffer),
    /// glViewport.
    Viewport(Rect),
    /// glScissor with GL_SCISSOR_TEST enabled; `None` disables the test.
    Scissor(Option<Rect>),
    /// glClear.
    Clear(Clear),
    /// glClearBufferfv(GL_COLOR, draw_buffer, color).
    ClearColorBuffer { draw_buffer: u8, color: [f32; 4] },
    /// Stencil enable and both faces.
    Stencil(StencilState),
    /// Depth test, write mask and range.
    Depth(DepthState),
    /// Blend state of draw buffer `draw_buffer`, or of all draw buffers when `None`.
    Blend {
        draw_buffer: Option<u8>,
        state: BlendState,
    },
    /// glBlendColor (stored unclamped).
    BlendColor([f32; 4]),
    /// glColorMaski for `draw_buffer`, or glColorMask for all when `None`; order r, g, b, a.
    ColorMask {
        draw_buffer: Option<u8>,
        mask: [bool; 4],
    },
    /// Face culling and front face.
    Raster(RasterState),
    /// glDrawArrays(GL_TRIANGLES) with a fragment program.
    Draw(Draw),
    /// glBlitFramebuffer.
    Blit(Blit),
    /// glGenerateMipmap of a texture (index into `Scene::textures`).
    GenerateMipmap(u32),
    /// glReadPixels of the whole of a buffer of the read framebuffer; the verdict compares it.
    ReadBack(ReadBuffer),
}
