//! MRT family: several fragment outputs to several draw buffers of one FBO (COLOR0..3, RGBA8
//! and RGBA32F mixed), draw-buffer lists with NONE and a permutation, per-buffer colour masks and
//! blend state, glClearBufferfv per draw buffer, and a read buffer selected for each read-back.

use super::kit::*;
use crate::ir::*;

const W: u32 = 8;
const H: u32 = 4;

/// Formats of COLOR0..3.
const FORMATS: [Format; 4] = [
    Format::Rgba8,
    Format::Rgba32f,
    Format::Rgba8,
    Format::Rgba32f,
];

/// A scene with FBO 0: COLOR0..3 renderbuffers of [`FORMATS`], bound with `draw_buffers`; every
/// attachment cleared (through a full draw-buffer list) to `bits(8 + i)` first.
fn start(name: &str, draw_buffers: Vec<ColorBuffer>) -> (Scene, Vec<Command>) {
    let mut s = scene(name, "mrt", W, H);
    let mut attachments = Vec::new();
    for (i, f) in FORMATS.into_iter().enumerate() {
        s.renderbuffers.push(renderbuffer(f, W, H));
        attachments.push((
            AttachmentPoint::Color(i as u8),
            Attachment::Renderbuffer(i as u32),
        ));
    }
    s.framebuffers.push(fbo(attachments));
    let all: Vec<ColorBuffer> = (0..4).map(ColorBuffer::Attachment).collect();
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::DrawBuffers(all),
    ];
    for i in 0..4u8 {
        c.push(Command::ClearColorBuffer {
            draw_buffer: i,
            color: bits(8 + i as usize),
        });
    }
    c.push(Command::DrawBuffers(draw_buffers));
    (s, c)
}

/// Reads back COLOR0..3 in turn.
fn finish(mut s: Scene, mut c: Vec<Command>) -> Scene {
    for i in 0..4 {
        c.extend(read_color(ColorBuffer::Attachment(i)));
    }
    s.commands = c;
    s
}

/// Output o of the draw over column x: a colour distinct per (x, o); RGBA32F buffers receive it
/// scaled past 1 and below 0 where the output is float-bound (the same value goes to RGBA8
/// buffers, clamped there).
fn value(x: u32, o: usize) -> [f32; 4] {
    let b = bits((x as usize + 3 * o) % 16);
    [b[0] * 1.5, b[1] - 0.5, b[2], 1.0]
}

/// Four outputs to COLOR0..3; column x writes `value(x, o)` to output o.
fn four_outputs() -> Scene {
    let all = (0..4).map(ColorBuffer::Attachment).collect();
    let (s, mut c) = start("mrt-four-outputs-rgba8-rgba32f-mixed", all);
    for x in 0..W {
        let sources = (0..4).map(|o| Source::Constant(value(x, o))).collect();
        c.push(outputs(column(W, H, x, 0.5), sources));
    }
    finish(s, c)
}

/// glDrawBuffers(COLOR2, NONE, COLOR0): output 0 goes to COLOR2, output 1 nowhere, output 2 to
/// COLOR0; COLOR1 and COLOR3 keep their clear colours.
fn none_and_permutation() -> Scene {
    let list = vec![
        ColorBuffer::Attachment(2),
        ColorBuffer::None,
        ColorBuffer::Attachment(0),
    ];
    let (s, mut c) = start("mrt-draw-buffers-color2-none-color0", list);
    for x in 0..W {
        let sources = (0..3).map(|o| Source::Constant(value(x, o))).collect();
        c.push(outputs(column(W, H, x, 0.5), sources));
    }
    finish(s, c)
}

/// glColorMaski per draw buffer (draw buffer i masks a different set of channels), then one
/// four-output draw over everything.
fn color_masks() -> Scene {
    let all = (0..4).map(ColorBuffer::Attachment).collect();
    let (s, mut c) = start("mrt-color-mask-per-draw-buffer", all);
    let masks = [
        [true, false, true, false],
        [false, true, true, true],
        [true, true, false, false],
        [false, false, false, true],
    ];
    for (i, mask) in masks.into_iter().enumerate() {
        c.push(Command::ColorMask {
            draw_buffer: Some(i as u8),
            mask,
        });
    }
    for x in 0..W {
        let sources = (0..4).map(|o| Source::Constant(value(x, o))).collect();
        c.push(outputs(column(W, H, x, 0.5), sources));
    }
    c.push(Command::ColorMask {
        draw_buffer: None,
        mask: [true; 4],
    });
    finish(s, c)
}

/// Per-draw-buffer blend state (glBlendFuncSeparatei / glBlendEquationSeparatei): buffer 0 ADD
/// ONE/ONE, buffer 1 REVERSE_SUBTRACT SRC_ALPHA/ONE, buffer 2 disabled, buffer 3 MAX for RGB and
/// ADD CONSTANT_ALPHA/ONE for alpha, over the clear colours.
fn blend_per_buffer() -> Scene {
    use BlendFactor::*;
    let all = (0..4).map(ColorBuffer::Attachment).collect();
    let (s, mut c) = start("mrt-blend-state-per-draw-buffer", all);
    let comp = |equation, src, dst| BlendComponent { equation, src, dst };
    let on = |color, alpha| BlendState {
        enabled: true,
        color,
        alpha,
    };
    let add_one = comp(BlendEquation::Add, One, One);
    let states = [
        on(add_one, add_one),
        on(
            comp(BlendEquation::ReverseSubtract, SrcAlpha, One),
            comp(BlendEquation::ReverseSubtract, SrcAlpha, One),
        ),
        BlendState::default(),
        on(
            comp(BlendEquation::Max, Zero, Zero),
            comp(BlendEquation::Add, ConstantAlpha, One),
        ),
    ];
    c.push(Command::BlendColor([0.0, 0.0, 0.0, 0.5]));
    for (i, state) in states.into_iter().enumerate() {
        c.push(Command::Blend {
            draw_buffer: Some(i as u8),
            state,
        });
    }
    for x in 0..W {
        let sources = (0..4).map(|o| Source::Constant(value(x, o))).collect();
        c.push(outputs(column(W, H, x, 0.5), sources));
    }
    c.push(blend_off());
    finish(s, c)
}

/// glClearBufferfv(GL_COLOR, i) names draw buffer i of the list (COLOR3, COLOR1, NONE, COLOR0),
/// not attachment i: draw buffer 0 clears COLOR3, 1 COLOR1 (under a colour mask on draw buffer 1
/// only), 2 nothing; then glClear with a scissor clears every listed buffer's columns 0..3.
fn clear_per_draw_buffer() -> Scene {
    let list = vec![
        ColorBuffer::Attachment(3),
        ColorBuffer::Attachment(1),
        ColorBuffer::None,
        ColorBuffer::Attachment(0),
    ];
    let (s, mut c) = start("mrt-clear-buffer-per-draw-buffer-permuted", list);
    c.push(Command::ColorMask {
        draw_buffer: Some(1),
        mask: [true, false, true, false],
    });
    c.push(Command::ClearColorBuffer {
        draw_buffer: 0,
        color: [2.0, -1.0, 0.5, 1.0],
    });
    c.push(Command::ClearColorBuffer {
        draw_buffer: 1,
        color: [1.0, 1.0, 1.0, 1.0],
    });
    c.push(Command::ClearColorBuffer {
        draw_buffer: 2,
        color: [1.0, 1.0, 0.0, 1.0],
    });
    c.push(Command::ColorMask {
        draw_buffer: None,
        mask: [true; 4],
    });
    c.push(scissor(0, 0, 4, H as i32));
    c.push(clear(Some([0.0, 1.0, 0.0, 0.0]), None, None));
    c.push(Command::Scissor(None));
    finish(s, c)
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![
        four_outputs(),
        none_and_permutation(),
        color_masks(),
        blend_per_buffer(),
        clear_per_draw_buffer(),
    ]
}
