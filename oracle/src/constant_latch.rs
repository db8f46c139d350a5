//! zink's blend constant, which its profile models: zink passes the GL blend colour to Vulkan
//! (vkCmdSetBlendConstants) only at a draw whose blend state (equations, factors, enables and
//! colour masks of every draw buffer) differs from the previous draw's, and at the first draw
//! after a flush (a read-back); in between, a draw blends with the constant current when it was
//! last passed. Measured on Mesa 22.3.6 gl-zink (docs/drivers.md, "Blend constant"): a
//! glBlendColor between draws of one blend state is not seen, nor across a framebuffer,
//! program, scissored clear, blit, mipmap generation, depth or raster state change; a changed
//! blend state or colour mask, or a read-back of any buffer, makes the next draw pass the
//! current one. GL 4.6 §17.3.6.2 makes every draw blend with the colour current at it.

use umbra_cases::ir::BlendState;
use umbra_cases::limits::MAX_DRAW_BUFFERS;

/// What makes zink pass the constant again: the blend state and colour mask per draw buffer.
pub type BlendKey = (
    [BlendState; MAX_DRAW_BUFFERS],
    [[bool; 4]; MAX_DRAW_BUFFERS],
);

/// The constant zink last passed, and the blend state of the draw that passed it.
#[derive(Debug, Clone, Default)]
pub struct ConstantLatch {
    last_draw: Option<BlendKey>,
    passed: Option<[f32; 4]>,
}

impl ConstantLatch {
    /// A draw with blend state and colour masks `key` while the GL blend colour is `current`.
    pub fn draw(&mut self, key: BlendKey, current: [f32; 4]) {
        if self.last_draw != Some(key) || self.passed.is_none() {
            self.passed = Some(current);
            self.last_draw = Some(key);
        }
    }

    /// A flush: the next draw passes the constant whatever its state.
    pub fn flush(&mut self) {
        self.passed = None;
    }

    /// The constant the draws blend with: the one last passed, else `current`.
    pub fn constant(&self, current: [f32; 4]) -> [f32; 4] {
        self.passed.unwrap_or(current)
    }
}
