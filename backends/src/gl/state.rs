//! Restores every piece of GL state a scene can change to its initial value (GL 4.6 §23 state
//! tables), so that each case starts from a clean context.

use super::tape::Gl;

/// Texture units a program may use (one per output, at most 8; the post effects use 2).
pub const TEXTURE_UNITS: u32 = 8;

/// Resets the state the IR's commands touch; `width` x `height` is the default framebuffer, whose
/// size gives the initial viewport and scissor box. `back` is the default framebuffer's initial
/// draw and read buffer.
pub fn reset(gl: &Gl, width: u32, height: u32, back: u32) {
    let (w, h) = (width as i32, height as i32);
    // SAFETY: state setters with valid arguments on the current context.
    unsafe {
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.draw_buffer(back);
        gl.read_buffer(back);
        gl.viewport(0, 0, w, h);
        gl.scissor(0, 0, w, h);
        for cap in [
            glow::SCISSOR_TEST,
            glow::STENCIL_TEST,
            glow::DEPTH_TEST,
            glow::BLEND,
            glow::CULL_FACE,
        ] {
            gl.disable(cap);
        }
        gl.clear_color(0.0, 0.0, 0.0, 0.0);
        gl.clear_depth_f64(1.0);
        gl.clear_stencil(0);
        gl.stencil_func_separate(glow::FRONT_AND_BACK, glow::ALWAYS, 0, u32::MAX);
        gl.stencil_mask_separate(glow::FRONT_AND_BACK, u32::MAX);
        gl.stencil_op_separate(glow::FRONT_AND_BACK, glow::KEEP, glow::KEEP, glow::KEEP);
        gl.depth_func(glow::LESS);
        gl.depth_mask(true);
        gl.depth_range_f64(0.0, 1.0);
        gl.blend_equation_separate(glow::FUNC_ADD, glow::FUNC_ADD);
        gl.blend_func_separate(glow::ONE, glow::ZERO, glow::ONE, glow::ZERO);
        gl.blend_color(0.0, 0.0, 0.0, 0.0);
        gl.color_mask(true, true, true, true);
        gl.cull_face(glow::BACK);
        gl.front_face(glow::CCW);
        for unit in 0..TEXTURE_UNITS {
            gl.active_texture(glow::TEXTURE0 + unit);
            gl.bind_texture(glow::TEXTURE_2D, None);
            gl.bind_sampler(unit, None);
        }
        gl.active_texture(glow::TEXTURE0);
        gl.use_program(None);
    }
}
