//! Stencil test and operations (GL 4.6 §17.3.3), checked against values worked out by hand.

use umbra_cases::conformance::kit::{flat, quad, test_scene, Winding};
use umbra_cases::ir::*;
use umbra_oracle::rule::Rule;
use umbra_oracle::stencil::{apply_op, compare, effective_reference, op_for, write};
use umbra_oracle::store::Plane;
use umbra_oracle::{predict, Api, Driver, Model};

/// stored 0xA5 = 1010_0101, ref 0x5A = 0101_1010.
#[test]
fn every_op_on_a_byte_by_hand() {
    let cases = [
        (StencilOp::Keep, 0xA5),
        (StencilOp::Zero, 0x00),
        (StencilOp::Replace, 0x5A),
        (StencilOp::Incr, 0xA6),
        (StencilOp::Decr, 0xA4),
        (StencilOp::Invert, 0x5A),
        (StencilOp::IncrWrap, 0xA6),
        (StencilOp::DecrWrap, 0xA4),
    ];
    for (op, expected) in cases {
        assert_eq!(apply_op(op, 0xA5, 0x5A, 8), expected, "{op:?}");
    }
    // Saturation and wrapping at the ends of [0, 255].
    assert_eq!(apply_op(StencilOp::Incr, 0xFF, 0, 8), 0xFF);
    assert_eq!(apply_op(StencilOp::IncrWrap, 0xFF, 0, 8), 0x00);
    assert_eq!(apply_op(StencilOp::Decr, 0x00, 0, 8), 0x00);
    assert_eq!(apply_op(StencilOp::DecrWrap, 0x00, 0, 8), 0xFF);
}

/// Write mask 0x3C keeps bits 0xC3 of the old value: 0xA5 & 0xC3 = 0x81.
#[test]
fn write_mask_by_hand() {
    assert_eq!(write(0xA5, 0x00, 0x3C, 8), 0x81); // ZERO
    assert_eq!(write(0xA5, 0x5A, 0x3C, 8), 0x99); // REPLACE / INVERT: 0x5A & 0x3C = 0x18
    assert_eq!(write(0xA5, 0xA6, 0x3C, 8), 0xA5); // INCR: 0xA6 & 0x3C = 0x24
    assert_eq!(write(0xA5, 0x5A, 0xFFFF_FF00, 8), 0xA5); // only bits above s: nothing
}

/// ref 0x5A, stored 0xA5: with mask 0x0F, 0x0A against 0x05; with 0xF0, 0x50 against 0xA0.
#[test]
fn every_func_with_masks_by_hand() {
    use CompareFunc::*;
    let low = [
        (Never, false),
        (Less, false),
        (Equal, false),
        (LessEqual, false),
        (Greater, true),
        (NotEqual, true),
        (GreaterEqual, true),
        (Always, true),
    ];
    for (func, expected) in low {
        assert_eq!(
            compare(func, 0x5A, 0xA5, 0x0F),
            expected,
            "{func:?} mask 0x0F"
        );
    }
    let high = [
        (Less, true),
        (Greater, false),
        (Equal, false),
        (LessEqual, true),
    ];
    for (func, expected) in high {
        assert_eq!(
            compare(func, 0x5A, 0xA5, 0xF0),
            expected,
            "{func:?} mask 0xF0"
        );
    }
    // Equal under a mask that hides the differing bits: 0x5A & 0x00 == 0xA5 & 0x00.
    assert!(compare(Equal, 0x5A, 0xA5, 0x00));
}

#[test]
fn reference_out_of_range_clamps_in_gl_and_truncates_in_vulkan() {
    assert_eq!(effective_reference(Api::Gl, 300, 8), 255);
    assert_eq!(effective_reference(Api::Gl, -5, 8), 0);
    assert_eq!(effective_reference(Api::Vulkan, 300, 8), 44);
    assert_eq!(effective_reference(Api::Vulkan, -1, 8), 255);
}

fn face(func: CompareFunc, op: StencilOp, value_mask: u32, write_mask: u32) -> StencilFace {
    StencilFace {
        func,
        reference: 0x5A,
        value_mask,
        write_mask,
        sfail: op,
        dpfail: StencilOp::Keep,
        dppass: op,
    }
}

/// A front-facing quad over the left half and a back-facing (clockwise) quad over the right
/// half of a 4x2 framebuffer whose stencil is 0xA5; each face has its own state.
fn two_faced(front: StencilFace, back: StencilFace, front_face: FrontFace) -> Scene {
    test_scene(
        4,
        2,
        vec![
            Command::Clear(Clear {
                stencil: Some(0xA5),
                ..Clear::default()
            }),
            Command::Raster(RasterState {
                cull: None,
                front_face,
            }),
            Command::Stencil(StencilState {
                enabled: true,
                front,
                back,
            }),
            flat(
                quad(4, 2, [0.0, 0.0, 2.0, 2.0], 0.5, Winding::Ccw),
                [1.0; 4],
            ),
            flat(quad(4, 2, [2.0, 0.0, 4.0, 2.0], 0.5, Winding::Cw), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    )
}

fn stencil_row(model: Model, s: &Scene) -> Vec<f64> {
    let p = predict(s, model);
    let plane = &p.readbacks[0].plane;
    (0..4)
        .map(|x| {
            let t = plane.texel(x, 0);
            assert!(t.is_exact(), "stencil is exact by spec: {t:?}");
            t.alternatives[0].value[0].lo
        })
        .collect()
}

#[test]
fn front_and_back_state_apply_to_their_faces() {
    // Front: GREATER passes under mask 0x0F (0x0A > 0x05); INVERT through write mask 0x3C:
    // 0x99. Back: LESS fails under 0x0F; sfail INCR with a full mask: 0xA6.
    let s = two_faced(
        face(CompareFunc::Greater, StencilOp::Invert, 0x0F, 0x3C),
        face(CompareFunc::Less, StencilOp::Incr, 0x0F, 0xFF),
        FrontFace::Ccw,
    );
    for model in [
        Model::GL_SPEC,
        Model::profile(Driver::Llvmpipe),
        Model::profile(Driver::Softpipe),
    ] {
        assert_eq!(
            stencil_row(model, &s),
            vec![153.0, 153.0, 166.0, 166.0],
            "{model:?}"
        );
    }
}

#[test]
fn front_face_cw_swaps_which_state_applies() {
    // With glFrontFace(GL_CW) the counter-clockwise left quad is back-facing: LESS fails, INCR
    // gives 0xA6; the clockwise right quad is front-facing: GREATER passes, INVERT gives 0x99.
    let s = two_faced(
        face(CompareFunc::Greater, StencilOp::Invert, 0x0F, 0x3C),
        face(CompareFunc::Less, StencilOp::Incr, 0x0F, 0xFF),
        FrontFace::Cw,
    );
    assert_eq!(
        stencil_row(Model::GL_SPEC, &s),
        vec![166.0, 166.0, 153.0, 153.0]
    );
}

#[test]
fn every_func_and_op_through_the_pipeline() {
    // For each func and op, the pipeline's result is the by-hand rule: the mask-0x0F
    // comparison of 0x0A against 0x05 decides sfail or dppass; the op's result goes through
    // write mask 0x3C onto 0xA5. Expected results per op (after the mask) from the tables above.
    let masked = |op: StencilOp| -> f64 {
        match op {
            StencilOp::Keep
            | StencilOp::Incr
            | StencilOp::Decr
            | StencilOp::IncrWrap
            | StencilOp::DecrWrap => 0xA5 as f64,
            StencilOp::Zero => 0x81 as f64,
            StencilOp::Replace | StencilOp::Invert => 0x99 as f64,
        }
    };
    for func in CompareFunc::ALL {
        for op in StencilOp::ALL {
            let front = StencilFace {
                sfail: StencilOp::Keep,
                ..face(func, op, 0x0F, 0x3C)
            };
            let passes = compare(func, 0x5A, 0xA5, 0x0F);
            let back = face(CompareFunc::Never, StencilOp::Zero, 0xFF, 0xFF);
            let s = two_faced(front, back, FrontFace::Ccw);
            let row = stencil_row(Model::GL_SPEC, &s);
            let left = if passes { masked(op) } else { 0xA5 as f64 };
            assert_eq!(row, vec![left, left, 0.0, 0.0], "{func:?} {op:?}");
        }
    }
}

#[test]
fn out_of_range_reference_is_linted() {
    let mut f = face(CompareFunc::Equal, StencilOp::Keep, 0xFF, 0xFF);
    f.reference = 300;
    let s = two_faced(f, f, FrontFace::Ccw);
    let p = predict(&s, Model::GL_SPEC);
    assert!(
        p.lints
            .iter()
            .any(|l| l.to_string().contains("stencil reference 300")),
        "{:?}",
        p.lints
    );
}

/// Each comparison function (GL 4.6 §17.3.3 for stencil, §17.3.4 for depth, the same table):
/// whether `a func b` holds for a < b, a == b, a > b.
pub(crate) const COMPARISONS: [(CompareFunc, bool, bool, bool); 8] = [
    (CompareFunc::Never, false, false, false),
    (CompareFunc::Less, true, false, false),
    (CompareFunc::Equal, false, true, false),
    (CompareFunc::LessEqual, true, true, false),
    (CompareFunc::Greater, false, false, true),
    (CompareFunc::NotEqual, true, false, true),
    (CompareFunc::GreaterEqual, false, true, true),
    (CompareFunc::Always, true, true, true),
];

/// GL 4.6 §17.3.3: each function at equality and on either side of it (`ref func stored`).
#[test]
fn every_func_below_at_and_above_equality() {
    for (func, below, equal, above) in COMPARISONS {
        assert_eq!(
            compare(func, 0x11, 0x12, 0xFF),
            below,
            "{func:?} 0x11 vs 0x12"
        );
        assert_eq!(
            compare(func, 0x12, 0x12, 0xFF),
            equal,
            "{func:?} 0x12 vs 0x12"
        );
        assert_eq!(
            compare(func, 0x13, 0x12, 0xFF),
            above,
            "{func:?} 0x13 vs 0x12"
        );
        // The reference is on the left: ref 0x12 against stored 0x13 is "below".
        assert_eq!(
            compare(func, 0x12, 0x13, 0xFF),
            below,
            "{func:?} 0x12 vs 0x13"
        );
    }
}

/// GL 4.6 §17.3.3: the masks apply to both sides; 0x1F and 0x2F differ only in bit 5, so under
/// mask 0x0F they compare equal, and under 0x30 it is 0x10 against 0x20.
#[test]
fn the_value_mask_applies_to_both_sides() {
    use CompareFunc::*;
    assert!(compare(Equal, 0x1F, 0x2F, 0x0F));
    assert!(!compare(Less, 0x1F, 0x2F, 0x0F));
    assert!(compare(GreaterEqual, 0x2F, 0x1F, 0x0F));
    assert!(compare(Less, 0x1F, 0x2F, 0x30));
    assert!(!compare(Less, 0x2F, 0x1F, 0x30));
}

/// Table 17.2 on a 4-bit stencil buffer: saturation at 15, wrap to 0, INVERT of the low 4 bits.
#[test]
fn ops_on_a_four_bit_buffer() {
    assert_eq!(apply_op(StencilOp::Incr, 14, 0, 4), 15);
    assert_eq!(apply_op(StencilOp::Incr, 15, 0, 4), 15);
    assert_eq!(apply_op(StencilOp::IncrWrap, 15, 0, 4), 0);
    assert_eq!(apply_op(StencilOp::IncrWrap, 7, 0, 4), 8);
    assert_eq!(apply_op(StencilOp::DecrWrap, 0, 0, 4), 15);
    assert_eq!(apply_op(StencilOp::DecrWrap, 8, 0, 4), 7);
    assert_eq!(apply_op(StencilOp::Decr, 1, 0, 4), 0);
    assert_eq!(apply_op(StencilOp::Invert, 0b0101, 0, 4), 0b1010);
    assert_eq!(apply_op(StencilOp::Invert, 0, 0, 4), 15);
    assert_eq!(apply_op(StencilOp::Replace, 3, 9, 4), 9);
    assert_eq!(apply_op(StencilOp::Zero, 9, 3, 4), 0);
    assert_eq!(apply_op(StencilOp::Keep, 9, 3, 4), 9);
}

/// GL 4.6 §17.3.3: only the low s bits of the write mask matter; on 4 bits, mask 0xF6 acts as
/// 0x6: old 0b1001, new 0b0110 gives (0b1001 & 0b1001) | (0b0110 & 0b0110) = 0b1111.
#[test]
fn write_mask_on_a_four_bit_buffer() {
    assert_eq!(write(0b1001, 0b0110, 0xF6, 4), 0b1111);
    assert_eq!(write(0b1001, 0b0000, 0x06, 4), 0b1001);
    assert_eq!(write(0b1001, 0b1111, 0x0F, 4), 0b1111);
    assert_eq!(write(0b1001, 0b0000, 0x0F, 4), 0);
    // A full mask on 8 bits stores the new value; a zero mask keeps the old one.
    assert_eq!(write(0xA5, 0x3C, 0xFF, 8), 0x3C);
    assert_eq!(write(0xA5, 0x3C, 0x00, 8), 0xA5);
}

/// GL 4.6 §17.3.3: the reference is clamped to [0, 2^s - 1] in GL; Vulkan 1.3 §27.10 takes its
/// low s bits.
#[test]
fn reference_inside_and_at_the_ends_of_the_range() {
    for api in [Api::Gl, Api::Vulkan] {
        assert_eq!(effective_reference(api, 0, 8), 0, "{api:?}");
        assert_eq!(effective_reference(api, 0x5A, 8), 0x5A, "{api:?}");
        assert_eq!(effective_reference(api, 255, 8), 255, "{api:?}");
        assert_eq!(effective_reference(api, 9, 4), 9, "{api:?}");
    }
    assert_eq!(effective_reference(Api::Gl, 16, 4), 15);
    assert_eq!(effective_reference(Api::Vulkan, 16, 4), 0);
    assert_eq!(effective_reference(Api::Vulkan, 0x123, 8), 0x23);
    assert_eq!(effective_reference(Api::Gl, 256, 8), 255);
    assert_eq!(effective_reference(Api::Vulkan, 256, 8), 0);
    assert_eq!(effective_reference(Api::Gl, -1, 8), 0);
}

/// GL 4.6 §17.3.3: sfail when the stencil test fails (whatever the depth test), dpfail when it
/// passes and the depth test fails, dppass when both pass.
#[test]
fn op_for_picks_by_outcome() {
    let f = StencilFace {
        func: CompareFunc::Always,
        reference: 0,
        value_mask: 0xFF,
        write_mask: 0xFF,
        sfail: StencilOp::Zero,
        dpfail: StencilOp::Invert,
        dppass: StencilOp::Replace,
    };
    assert_eq!(op_for(&f, false, false), StencilOp::Zero);
    assert_eq!(op_for(&f, false, true), StencilOp::Zero);
    assert_eq!(op_for(&f, true, false), StencilOp::Invert);
    assert_eq!(op_for(&f, true, true), StencilOp::Replace);
}

/// A stencil blit of [0, 2) x [0, 2) onto [1, 3) x [0, 2) of the same buffer: it overlaps
/// itself, so any index may be there (§18.3.1).
fn overlapping_stencil_blit() -> Command {
    Command::Blit(Blit {
        src: [0, 0, 2, 2],
        dst: [1, 0, 3, 2],
        mask: BlitMask {
            color: false,
            depth: false,
            stencil: true,
        },
        filter: Filter::Nearest,
    })
}

/// The front faces' stencil test `func` against `reference` with full masks, `sfail` and
/// `dppass` (KEEP where depth fails).
fn front_test(func: CompareFunc, reference: i32, sfail: StencilOp, dppass: StencilOp) -> Command {
    Command::Stencil(StencilState {
        enabled: true,
        front: StencilFace {
            func,
            reference,
            value_mask: 0xFF,
            write_mask: 0xFF,
            sfail,
            dpfail: StencilOp::Keep,
            dppass,
        },
        back: StencilFace::default(),
    })
}

/// A quad over the whole 4x2 target in `color`.
fn cover(color: [f32; 4]) -> Command {
    flat(quad(4, 2, [0.0, 0.0, 4.0, 2.0], 0.5, Winding::Ccw), color)
}

/// A 4x2 scene: colour 0 and stencil `clear`, then a stencil blit of [0, 2) x [0, 2) onto
/// [1, 3) x [0, 2) of the same buffer (it overlaps itself: any index there, §18.3.1), the
/// stencil test `func` against `reference` through `value_mask` on front faces with REPLACE on
/// pass and KEEP otherwise, a white quad over everything, and read-backs of stencil then colour.
fn open_stencil_scene(clear: i32, func: CompareFunc, reference: i32, value_mask: u32) -> Scene {
    let face = StencilFace {
        func,
        reference,
        value_mask,
        write_mask: 0xFF,
        sfail: StencilOp::Keep,
        dpfail: StencilOp::Keep,
        dppass: StencilOp::Replace,
    };
    test_scene(
        4,
        2,
        vec![
            Command::Clear(Clear {
                color: Some([0.0; 4]),
                stencil: Some(clear),
                ..Clear::default()
            }),
            overlapping_stencil_blit(),
            Command::Stencil(StencilState {
                enabled: true,
                front: face,
                back: StencilFace::default(),
            }),
            cover([1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::ReadBack(ReadBuffer::Color),
        ],
    )
}

/// [`open_stencil_scene`]'s stencil and colour read-backs as spec mode predicts them.
fn open_stencil_readbacks(
    clear: i32,
    func: CompareFunc,
    reference: i32,
    value_mask: u32,
) -> (Plane, Plane) {
    let scene = open_stencil_scene(clear, func, reference, value_mask);
    let mut readbacks = predict(&scene, Model::GL_SPEC).readbacks.into_iter();
    let mut next = || {
        readbacks
            .next()
            .expect("the scene reads back stencil, then colour")
    };
    (next().plane, next().plane)
}

/// A pixel whose stored stencil may be any index (a stencil blit overlapping itself, §18.3.1)
/// meets EQUAL ref 1 mask 1 with REPLACE on pass: by hand, the odd indices pass and store 1,
/// the even ones fail and keep their index; the colour is the draw's where it passed and the
/// clear's where it failed. The 256 indices are tested as the two classes (pass, fail), each
/// kept as its hull under Rule::MergedAlternatives, and every index's result stays admitted.
#[test]
fn an_open_stored_stencil_is_tested_as_pass_and_fail_classes() {
    let (stencil, color) = open_stencil_readbacks(0, CompareFunc::Equal, 1, 1);
    // Outside the blit: stored 0 fails, keeps 0 and the clear colour.
    let t = stencil.texel(0, 0);
    assert!(
        t.is_exact() && t.alternatives[0].value[0].lo == 0.0,
        "{t:?}"
    );
    assert!(color.texel(0, 0).is_exact() && color.texel(0, 0).admits(&[0.0; 4], 4));
    let t = stencil.texel(1, 0);
    for index in 0..=255u32 {
        let written = if index % 2 == 1 { 1 } else { index };
        assert!(
            t.admits(&[written as f64], 1),
            "{index} -> {written}: {t:?}"
        );
    }
    assert!(t.rules.contains(Rule::MergedAlternatives), "{t:?}");
    assert!(t.rules.contains(Rule::BlitOverlap), "{t:?}");
    // The blit left the old 0 or any index: 0 (which fails and stays), the pass class's 1 and
    // the fail class's hull, not one value per index.
    assert!(t.alternatives.len() <= 3, "{t:?}");
    let c = color.texel(1, 0);
    assert_eq!(c.alternatives.len(), 2, "{c:?}");
    assert!(c.admits(&[0.0; 4], 4) && c.admits(&[255.0; 4], 4), "{c:?}");
    assert!(c
        .alternatives
        .iter()
        .all(|a| a.value.iter().all(|r| r.is_exact())));
}

#[test]
fn each_stencil_class_keeps_its_own_outcome() {
    // Stencil cleared to 100, then any value where a blit overlapped itself; GREATER 200
    // (passes below 200) with REPLACE on pass and KEEP on failure. Outside the blit the exact
    // 100 passes and becomes exactly 200, with no merged class. Inside, the indices
    // below 200 pass and become 200, those from 200 fail and keep their class's hull: 5 or 199
    // can no longer be there.
    let (stencil, color) = open_stencil_readbacks(100, CompareFunc::Greater, 200, 0xFF);
    let t = stencil.texel(0, 0);
    assert!(t.is_exact() && t.admits(&[200.0], 1), "{t:?}");
    assert!(!t.rules.contains(Rule::MergedAlternatives), "{t:?}");
    let c = color.texel(0, 0);
    assert!(c.is_exact() && c.admits(&[255.0; 4], 4), "{c:?}");
    assert!(!c.rules.contains(Rule::MergedAlternatives), "{c:?}");
    let t = stencil.texel(1, 0);
    for kept in [200.0, 230.0, 255.0] {
        assert!(t.admits(&[kept], 1), "{kept}: {t:?}");
    }
    for gone in [0.0, 5.0, 199.0] {
        assert!(!t.admits(&[gone], 1), "{gone}: {t:?}");
    }
    assert!(t.rules.contains(Rule::MergedAlternatives), "{t:?}");
    let c = color.texel(1, 0);
    assert!(c.admits(&[0.0; 4], 4) && c.admits(&[255.0; 4], 4), "{c:?}");
}

/// A pass class of a few indices is a small hull, and a later test takes it one index at a
/// time. Stencil 0, then any index where a blit overlapped itself; LESS ref 250 with REPLACE on
/// failure and KEEP on pass leaves 250 or the pass class's hull 251..=255. Then EQUAL ref 253
/// with INVERT on failure and KEEP on pass: by hand 250 -> 5, 251 -> 4, 252 -> 3, 253 stays,
/// 254 -> 1, 255 -> 0. 2 is no index's result (253 passes); the hull's five indices, tested
/// as classes again, would admit it (the enumeration threshold as `==`, or with `+` for `-`).
#[test]
fn a_small_stored_hull_is_tested_index_by_index() {
    let scene = test_scene(
        4,
        2,
        vec![
            Command::Clear(Clear {
                color: Some([0.0; 4]),
                stencil: Some(0),
                ..Clear::default()
            }),
            overlapping_stencil_blit(),
            front_test(CompareFunc::Less, 250, StencilOp::Replace, StencilOp::Keep),
            cover([1.0; 4]),
            front_test(CompareFunc::Equal, 253, StencilOp::Invert, StencilOp::Keep),
            cover([1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    let stencil = &predict(&scene, Model::GL_SPEC).readbacks[0].plane;
    let t = stencil.texel(1, 0);
    for index in [5.0, 4.0, 3.0, 253.0, 1.0, 0.0] {
        assert!(t.admits(&[index], 1), "{index}: {t:?}");
    }
    for gone in [2.0, 6.0, 250.0, 251.0] {
        assert!(!t.admits(&[gone], 1), "{gone}: {t:?}");
    }
}

/// A pixel whose joint record went stale is read as the product of its aspects' values; past
/// MAX_OUTCOMES (32) combinations the widest aspect is merged into its hull
/// (Rule::MergedAlternatives). Stencil 0 and black, then any index where a blit overlapped
/// itself; a white quad under LESS ref 247 (REPLACE on failure, KEEP on pass) leaves (black,
/// 247) or (white, 248..=255); a green quad under EQUAL ref 250 with INCR either way leaves
/// (black, 248), (green, 251) and white with 249, 250 and 252..=255; a blue quad under EQUAL
/// 253 and a red one under EQUAL 255 (KEEP) recolour those two: 5 colours, 8 indices, 8
/// tuples. A depth clear rewrites the depth/stencil image other than by a draw, so the next
/// quad (no tests, colour masked) reads 5 x 8 = 40 combinations: the 8 indices become the one
/// range 248..=255, every index still admitted, and the colours stay five.
#[test]
fn a_stale_pixel_past_max_outcomes_merges_its_widest_aspect() {
    let equal = |reference, op| front_test(CompareFunc::Equal, reference, op, op);
    let (white, green, blue, red) = (
        [1.0; 4],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [1.0, 0.0, 0.0, 1.0],
    );
    let scene = test_scene(
        4,
        2,
        vec![
            Command::Clear(Clear {
                color: Some([0.0, 0.0, 0.0, 1.0]),
                stencil: Some(0),
                depth: Some(1.0),
            }),
            overlapping_stencil_blit(),
            front_test(CompareFunc::Less, 247, StencilOp::Replace, StencilOp::Keep),
            cover(white),
            equal(250, StencilOp::Incr),
            cover(green),
            equal(253, StencilOp::Keep),
            cover(blue),
            equal(255, StencilOp::Keep),
            cover(red),
            Command::Clear(Clear {
                depth: Some(0.5),
                ..Clear::default()
            }),
            Command::Stencil(StencilState::default()),
            Command::ColorMask {
                draw_buffer: None,
                mask: [false; 4],
            },
            cover(white),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&scene, Model::GL_SPEC);
    let (stencil, color) = (&p.readbacks[0].plane, &p.readbacks[1].plane);
    let t = stencil.texel(1, 0);
    assert_eq!(t.alternatives.len(), 1, "{t:?}");
    for index in 248..=255 {
        assert!(t.admits(&[index as f64], 1), "{index}: {t:?}");
    }
    assert!(!t.admits(&[247.0], 1), "{t:?}");
    assert!(t.rules.contains(Rule::MergedAlternatives), "{t:?}");
    let c = color.texel(1, 0);
    assert_eq!(c.alternatives.len(), 5, "{c:?}");
}
