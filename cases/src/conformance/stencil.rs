//! Stencil family: every func and op with partial value and write masks on both faces,
//! saturation and wrapping at the ends of [0, 255], references outside [0, 255], two-sided
//! stencil on mirrored geometry, clears under a write mask.
//!
//! Layout of the func/op scenes (16x4): rows hold four stored values (written with REPLACE);
//! columns 0..7 are front-facing (CCW) quads, columns 8..15 back-facing (CW) quads, column k and
//! 8 + k exercising func or op k with different front and back state (reference, write mask),
//! so that a face that took the other face's state shows.

use glam::{Mat4, Vec3};

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{cuboid, rect_z, to_clip};

const W: u32 = 16;
const H: u32 = 4;

fn face(func: CompareFunc, reference: i32, value_mask: u32, write_mask: u32) -> StencilFace {
    StencilFace {
        func,
        reference,
        value_mask,
        write_mask,
        ..StencilFace::default()
    }
}

/// Writes `stored[r]` into row r with REPLACE (colour black), then leaves the test disabled.
fn fill_rows(stored: [i32; 4]) -> Vec<Command> {
    let mut c = vec![clear(Some([0.0; 4]), Some(1.0), Some(0))];
    for (r, v) in stored.into_iter().enumerate() {
        c.push(stencil_both(StencilFace {
            dppass: StencilOp::Replace,
            ..face(CompareFunc::Always, v, 0xFF, 0xFF)
        }));
        c.push(flat(row(W, H, r as u32, 0.5), [0.0, 0.0, 0.0, 1.0]));
    }
    c
}

/// Colour of the pass of column k: distinct for k in 1..16 (0 is black, like the rows).
fn colour_of(k: usize) -> [f32; 4] {
    bits(k + 1)
}

/// Func `k` on column k (front) and 8 + k (back); the other face's state is NEVER with ZERO, so
/// a fragment judged with the wrong face's state zeroes its pixel.
fn funcs(value_mask: u32, write_mask: u32, target: Target) -> Scene {
    let name = format!(
        "stencil-funcs-both-faces-value-mask-{value_mask:02x}-write-mask-{write_mask:02x}{}",
        target_suffix(target)
    );
    let mut s = scene(&name, "stencil", W, H);
    let mut c = target.bind(&mut s, W, H);
    // Stored values: ref 0x5A is greater, equal, less, less than them under mask 0xFF; the
    // masks 0x0F and 0xF0 reorder them (0x0A vs 0x00, 0x0A, 0x05, 0x0B; 0x50 vs 0x20, 0x50,
    // 0xA0, 0x50).
    c.extend(fill_rows([0x20, 0x5A, 0xA5, 0x5B]));
    let wrong = StencilFace {
        sfail: StencilOp::Zero,
        ..face(CompareFunc::Never, 0, 0xFF, 0xFF)
    };
    for (k, func) in CompareFunc::ALL.into_iter().enumerate() {
        let right = StencilFace {
            sfail: StencilOp::Invert,
            dppass: StencilOp::Incr,
            ..face(func, 0x5A, value_mask, write_mask)
        };
        let col = |x: usize, winding| {
            quad(
                W,
                H,
                [x as f32, 0.0, x as f32 + 1.0, H as f32],
                0.5,
                winding,
            )
        };
        c.push(Command::Stencil(StencilState {
            enabled: true,
            front: right,
            back: wrong,
        }));
        c.push(flat(col(k, Winding::Ccw), colour_of(k)));
        c.push(Command::Stencil(StencilState {
            enabled: true,
            front: wrong,
            back: right,
        }));
        c.push(flat(col(8 + k, Winding::Cw), colour_of(k)));
    }
    finish(&mut s, c, target);
    s
}

/// Which op slot a scene exercises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Sfail,
    Dpfail,
    Dppass,
}

/// Op `k` in `slot` on column k (front, ref 0x5A, write mask `masks.0`) and 8 + k (back, ref
/// 0xC3, write mask `masks.1`), over stored values `stored` by row.
fn ops(slot: Slot, stored: [i32; 4], masks: (u32, u32), target: Target) -> Scene {
    let slot_name = match slot {
        Slot::Sfail => "sfail",
        Slot::Dpfail => "dpfail",
        Slot::Dppass => "dppass",
    };
    let name = format!(
        "stencil-ops-{slot_name}-both-faces-write-masks-{:02x}-{:02x}{}",
        masks.0,
        masks.1,
        target_suffix(target)
    );
    let mut s = scene(&name, "stencil", W, H);
    let mut c = target.bind(&mut s, W, H);
    c.extend(fill_rows(stored));
    // dpfail: depth cleared to 0.25, quads at 0.75 with LESS fail the depth test.
    if slot == Slot::Dpfail {
        c.push(clear(None, Some(0.25), None));
        c.push(depth_test(CompareFunc::Less, true));
    }
    for (k, op) in StencilOp::ALL.into_iter().enumerate() {
        let with = |reference, write_mask| {
            let mut f = face(
                if slot == Slot::Sfail {
                    CompareFunc::Never
                } else {
                    CompareFunc::Always
                },
                reference,
                0xFF,
                write_mask,
            );
            match slot {
                Slot::Sfail => f.sfail = op,
                Slot::Dpfail => f.dpfail = op,
                Slot::Dppass => f.dppass = op,
            }
            f
        };
        c.push(Command::Stencil(StencilState {
            enabled: true,
            front: with(0x5A, masks.0),
            back: with(0xC3, masks.1),
        }));
        let mut v = quad(
            W,
            H,
            [k as f32, 0.0, k as f32 + 1.0, H as f32],
            0.75,
            Winding::Ccw,
        );
        let x = 8.0 + k as f32;
        v.extend(quad(W, H, [x, 0.0, x + 1.0, H as f32], 0.75, Winding::Cw));
        c.push(flat(v, colour_of(k)));
    }
    finish(&mut s, c, target);
    s
}

fn target_suffix(target: Target) -> String {
    match target {
        Target::Default => String::new(),
        Target::Fbo {
            ds: Some((f, _, t)),
            ..
        } => format!(
            "-fbo-{}-{}",
            format_name(f),
            if t { "texture" } else { "renderbuffer" }
        ),
        Target::Fbo { .. } => "-fbo".into(),
    }
}

fn finish(s: &mut Scene, mut c: Vec<Command>, target: Target) {
    c.extend(read_color(target.color_buffer()));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    s.commands = c;
}

/// Column i drawn i times in one draw (overlapping quads, one fragment each per pixel): row 0
/// INCR_WRAP and row 1 INCR from 250, row 2 DECR_WRAP and row 3 DECR from 5. Expected
/// (250 + i) mod 256, min(250 + i, 255), (5 - i) mod 256, max(5 - i, 0).
fn repeated() -> Scene {
    let mut s = scene(
        "stencil-incr-decr-saturate-and-wrap-repeated",
        "stencil",
        W,
        H,
    );
    let mut c = vec![clear(Some([0.0; 4]), None, Some(250))];
    c.push(scissor(0, 2, W as i32, H as i32));
    c.push(clear(None, None, Some(5)));
    c.push(Command::Scissor(None));
    let ops = [
        StencilOp::IncrWrap,
        StencilOp::Incr,
        StencilOp::DecrWrap,
        StencilOp::Decr,
    ];
    for (r, op) in ops.into_iter().enumerate() {
        c.push(stencil_both(StencilFace {
            dppass: op,
            ..face(CompareFunc::Always, 0, 0xFF, 0xFF)
        }));
        let mut v = Vec::new();
        for i in 0..W {
            for _ in 0..i {
                v.extend(pixel_triangle(W, H, i, r as u32, 0.5, &[]));
            }
        }
        c.push(flat(v, colour_of(r)));
    }
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    s.commands = c;
    s
}

/// References 300 and -1 (GL clamps to 255 and 0; Vulkan keeps the low 8 bits: 44 and 255).
/// Columns 0..3: REPLACE with 300 (expected 255); 4..7: REPLACE with -1 over 0x80 (expected 0);
/// 8..11: EQUAL 300 against 255, pass writes ZERO and green; 12..15: LESS -1 against 0x80
/// (0 < 0x80 passes), pass writes INCR (0x81) and blue.
fn reference_out_of_range() -> Scene {
    let mut s = scene("stencil-reference-300-and-minus-1-clamp", "stencil", W, H);
    let mut c = vec![clear(Some([0.0, 0.0, 0.0, 1.0]), None, Some(0x80))];
    c.push(scissor(8, 0, 12, H as i32));
    c.push(clear(None, None, Some(255)));
    c.push(Command::Scissor(None));
    let cols = |x0: f32| quad(W, H, [x0, 0.0, x0 + 4.0, H as f32], 0.5, Winding::Ccw);
    let cases = [
        (
            CompareFunc::Always,
            300,
            StencilOp::Replace,
            [1.0, 0.0, 0.0, 1.0],
        ),
        (
            CompareFunc::Always,
            -1,
            StencilOp::Replace,
            [1.0, 1.0, 0.0, 1.0],
        ),
        (
            CompareFunc::Equal,
            300,
            StencilOp::Zero,
            [0.0, 1.0, 0.0, 1.0],
        ),
        (CompareFunc::Less, -1, StencilOp::Incr, [0.0, 0.0, 1.0, 1.0]),
    ];
    for (k, (func, reference, op, colour)) in cases.into_iter().enumerate() {
        c.push(stencil_both(StencilFace {
            dppass: op,
            ..face(func, reference, 0xFF, 0xFF)
        }));
        c.push(flat(cols(4.0 * k as f32), colour));
    }
    c.extend(read_color(ColorBuffer::Back));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    s.commands = c;
    s
}

/// Two-sided stencil on geometry mirrored by glScalef(-1, 1, 1) (negative determinant: window
/// winding flips). Front REPLACE ref f, back REPLACE ref b. Columns 0..3: quad A, CCW, front face
/// CCW: front, 1. Columns 12..15: A mirrored (CW), front face CCW: back, 2. Columns 4..7: quad B
/// (CCW) under front face CW: back, 4. Columns 8..11: B mirrored (CW) under front face CW: front
/// again, as the lecture's planar reflection draws it: 3.
fn mirrored_quads() -> Scene {
    let mut s = scene(
        "stencil-two-sided-mirrored-quads-front-face-cw",
        "stencil",
        W,
        H,
    );
    let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    let a = rect_z(-1.0, -1.0, -0.5, 1.0, 0.5);
    let b = rect_z(-0.5, -1.0, 0.0, 1.0, 0.5);
    let mut c = vec![clear(Some([0.0; 4]), None, Some(0))];
    let two_sided = |front: i32, back: i32| {
        let f = |r| StencilFace {
            dppass: StencilOp::Replace,
            ..face(CompareFunc::Always, r, 0xFF, 0xFF)
        };
        Command::Stencil(StencilState {
            enabled: true,
            front: f(front),
            back: f(back),
        })
    };
    c.push(two_sided(1, 2));
    let mut v = to_clip(&a, Mat4::IDENTITY);
    v.extend(to_clip(&a, mirror));
    c.push(flat(v, [1.0, 0.0, 0.0, 1.0]));
    c.push(Command::Raster(RasterState {
        cull: None,
        front_face: FrontFace::Cw,
    }));
    c.push(two_sided(3, 4));
    let mut v = to_clip(&b, Mat4::IDENTITY);
    v.extend(to_clip(&b, mirror));
    c.push(flat(v, [0.0, 1.0, 0.0, 1.0]));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    s.commands = c;
    s
}

/// A rotated cuboid (left half) and its mirror image under glScalef(-1, 1, 1) (right half),
/// drawn with back faces culled and depth LESS: the original under front face CCW, the mirror
/// under front face CW, so both keep their near faces. Stencil front INCR (write mask 0x0F),
/// back INVERT (write mask 0x80, never reached): inside each silhouette 1, outside 0. Depth
/// holds the near faces; a mirror drawn with the wrong facing would keep the far ones.
fn mirrored_cuboid() -> Scene {
    let (w, h) = (16, 8);
    let mut s = scene(
        "stencil-two-sided-mirrored-cuboid-cull-back",
        "stencil",
        w,
        h,
    );
    let mesh = cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    let rotate = Mat4::from_rotation_x(0.5) * Mat4::from_rotation_y(0.6);
    let place = |x: f32| {
        Mat4::from_translation(Vec3::new(x, 0.0, 0.5))
            * Mat4::from_scale(Vec3::new(0.35, 0.7, 0.35))
    };
    let front = StencilFace {
        dppass: StencilOp::Incr,
        ..face(CompareFunc::Always, 0, 0xFF, 0x0F)
    };
    let back = StencilFace {
        dppass: StencilOp::Invert,
        ..face(CompareFunc::Always, 0, 0xFF, 0x80)
    };
    let mut c = vec![
        clear(Some([0.0; 4]), Some(1.0), Some(0)),
        depth_test(CompareFunc::Less, true),
        Command::Stencil(StencilState {
            enabled: true,
            front,
            back,
        }),
        Command::Raster(RasterState {
            cull: Some(CullFace::Back),
            front_face: FrontFace::Ccw,
        }),
        flat(to_clip(&mesh, place(-0.5) * rotate), [1.0, 0.5, 0.0, 1.0]),
        Command::Raster(RasterState {
            cull: Some(CullFace::Back),
            front_face: FrontFace::Cw,
        }),
        flat(
            to_clip(
                &mesh,
                place(0.5) * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * rotate,
            ),
            [0.0, 0.5, 1.0, 1.0],
        ),
    ];
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    c.push(Command::ReadBack(ReadBuffer::Depth));
    s.commands = c;
    s
}

/// glClear of the stencil buffer under the front write mask (the back mask does not apply):
/// 0xA5 everywhere; then front mask 0x0F (back 0x00) clear 0x5A: 0xAA; then columns 4..7 with
/// mask 0xF0, clear 0xFF: 0xFA; then rows 2..3 with mask 0x00, clear 0: unchanged.
fn clear_write_mask() -> Scene {
    let (w, h) = (8, 4);
    let mut s = scene("stencil-clear-front-write-mask-scissored", "stencil", w, h);
    let masks = |front: u32, back: u32| {
        Command::Stencil(StencilState {
            enabled: false,
            front: face(CompareFunc::Always, 0, 0xFF, front),
            back: face(CompareFunc::Always, 0, 0xFF, back),
        })
    };
    s.commands = vec![
        clear(None, None, Some(0xA5)),
        masks(0x0F, 0x00),
        clear(None, None, Some(0x5A)),
        masks(0xF0, 0xFF),
        scissor(4, 0, 8, 4),
        clear(None, None, Some(0xFF)),
        masks(0x00, 0xFF),
        scissor(0, 2, 8, 4),
        clear(None, None, Some(0)),
        Command::Scissor(None),
        Command::ReadBack(ReadBuffer::Stencil),
    ];
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    let d24_rb = Target::with_ds(
        Format::Depth24Stencil8,
        AttachmentPoint::DepthStencil,
        false,
    );
    let d32fs8_tex = Target::with_ds(
        Format::Depth32fStencil8,
        AttachmentPoint::DepthStencil,
        true,
    );
    vec![
        funcs(0xFF, 0xFF, Target::Default),
        funcs(0x0F, 0xFF, Target::Default),
        funcs(0xF0, 0x3C, Target::Default),
        funcs(0x0F, 0xF0, d24_rb),
        ops(
            Slot::Dppass,
            [0x00, 0x01, 0xFE, 0xFF],
            (0xFF, 0xFF),
            Target::Default,
        ),
        ops(
            Slot::Dppass,
            [0x00, 0xA5, 0x5A, 0xFF],
            (0x3C, 0xF0),
            Target::Default,
        ),
        ops(
            Slot::Sfail,
            [0x00, 0xA5, 0x5A, 0xFF],
            (0x3C, 0xF0),
            Target::Default,
        ),
        ops(
            Slot::Dpfail,
            [0x00, 0x01, 0xFE, 0xFF],
            (0x0F, 0xC3),
            Target::Default,
        ),
        ops(Slot::Dppass, [0x00, 0x01, 0xFE, 0xFF], (0xFF, 0x0F), d24_rb),
        ops(
            Slot::Dpfail,
            [0x00, 0xA5, 0x5A, 0xFF],
            (0xF0, 0xFF),
            d32fs8_tex,
        ),
        repeated(),
        reference_out_of_range(),
        mirrored_quads(),
        mirrored_cuboid(),
        clear_write_mask(),
    ]
}
