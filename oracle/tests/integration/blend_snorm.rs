//! RGBA8_SNORM blending on the driver profiles (blend/snorm.rs), measured with raw read-backs.
//! Values are worked out by hand from that model and the measurements it names: softpipe clamps
//! the source, the constant and the result to [0, 1] and leaves factors unclamped; llvmpipe and
//! zink blend SNORM8 in integers (lp_bld_blend.c); lavapipe (Vulkan) clamps to [-1, 1].
//! Operands keep every result at least 0.25 units from a rounding tie, so binary32 rounding
//! cannot move them.

use crate::blend::state;
use umbra_cases::ir::{BlendEquation, BlendFactor, BlendState, Format};
use umbra_oracle::blend::output;
use umbra_oracle::model::{Driver, Model};
use umbra_oracle::range::rgba_exact;
use BlendEquation::*;
use BlendFactor::*;

/// The stored red channel of one blend on RGBA8_SNORM.
fn red(d: Driver, st: &BlendState, s: f32, dst_raw: f32, k: f32) -> f64 {
    let (v, _) = output(
        Model::profile(d),
        Format::Rgba8Snorm,
        st,
        rgba_exact([s; 4]),
        rgba_exact([dst_raw; 4]),
        [k; 4],
    );
    v[0].value().expect("a profile gives one value")
}

#[test]
fn lavapipe_every_equation_on_signed_operands() {
    // s = 0.25 (31.75 units), d = -64 (-64/127), ONE / ONE, result clamped to [-1, 1], then
    // RNE(x * 127): ADD 31.75 - 64 = -32.25 -> -32; SUBTRACT 95.75 -> 96; REVERSE_SUBTRACT
    // -95.75 -> -96; MIN -64; MAX 31.75 -> 32.
    for (eq, want) in [
        (Add, -32.0),
        (Subtract, 96.0),
        (ReverseSubtract, -96.0),
        (Min, -64.0),
        (Max, 32.0),
    ] {
        let st = state(eq, One, One);
        assert_eq!(red(Driver::Lavapipe, &st, 0.25, -64.0, 0.0), want, "{eq:?}");
    }
    // No source clamp to [0, 1]: ONE / ZERO of -0.25 is -31.75 -> -32; -1.5 clamps to -1.
    let st = state(Add, One, Zero);
    assert_eq!(red(Driver::Lavapipe, &st, -0.25, 0.0, 0.0), -32.0);
    assert_eq!(red(Driver::Lavapipe, &st, -1.5, 0.0, 0.0), -127.0);
    // -128 reads as -1 (GL 4.6 §2.3.5.1): ZERO / ONE stores -127.
    assert_eq!(
        red(Driver::Lavapipe, &state(Add, Zero, One), 0.0, -128.0, 0.0),
        -127.0
    );
    // Factors clamp to [-1, 1]: ONE_MINUS_SRC_COLOR of -0.5 is 1.5 -> 1, so s * 1 + d * 0.
    let st = state(Add, OneMinusSrcColor, Zero);
    assert_eq!(red(Driver::Lavapipe, &st, -0.5, 0.0, 0.0), -64.0); // -63.5, tie to even
                                                                   // The constant is kept: CONSTANT_COLOR -0.5 times 0.5 is -0.25 -> -31.75 -> -32.
    let st = state(Add, ConstantColor, Zero);
    assert_eq!(red(Driver::Lavapipe, &st, 0.5, 0.0, -0.5), -32.0);
}

#[test]
fn softpipe_every_equation_clamps_the_result_to_zero_one() {
    // s = 0.25, d = 64 (64/127), ONE / ONE; softpipe stores trunc(x * 127 + 0.5) of the result
    // clamped to [0, 1]: ADD 95.75 -> 96; SUBTRACT -32.25 -> 0; REVERSE_SUBTRACT 32.25 -> 32;
    // MIN 31.75 -> 32; MAX 64.
    for (eq, want) in [
        (Add, 96.0),
        (Subtract, 0.0),
        (ReverseSubtract, 32.0),
        (Min, 32.0),
        (Max, 64.0),
    ] {
        let st = state(eq, One, One);
        assert_eq!(red(Driver::Softpipe, &st, 0.25, 64.0, 0.0), want, "{eq:?}");
    }
    // Measured: ONE / ONE_MINUS_SRC_ALPHA of 0.5 over -64 stores 32 (0.5 - 0.5 * 64/127 =
    // 0.248 -> 31.5 + 0.5).
    let st = state(Add, One, OneMinusSrcAlpha);
    assert_eq!(red(Driver::Softpipe, &st, 0.5, -64.0, 0.0), 32.0);
}

#[test]
fn softpipe_clamps_source_and_result() {
    // Measured: ZERO / ONE over -64 stores 0 (the result -0.504 clamped); a negative source
    // counts as 0: ONE / ONE of -0.25 over 64 stores 64; ONE / ZERO of 0.25 stores 31.75 -> 32.
    let d = Driver::Softpipe;
    assert_eq!(red(d, &state(Add, Zero, One), 0.9, -64.0, 0.0), 0.0);
    assert_eq!(red(d, &state(Add, One, One), -0.25, 64.0, 0.0), 64.0);
    assert_eq!(red(d, &state(Add, One, Zero), 0.25, 0.0, 0.0), 32.0);
}

#[test]
fn softpipe_leaves_factors_unclamped() {
    // ONE_MINUS_DST_ALPHA over -64 (-0.504) is 1.504, used as it is: 0.25 * 1.504 * 127 = 47.75
    // stores 48 (clamped to 1 as §17.3.6.1 says, 31.75 would store 32).
    let st = state(Add, OneMinusDstAlpha, Zero);
    assert_eq!(red(Driver::Softpipe, &st, 0.25, -64.0, 0.0), 48.0);
    assert_eq!(red(Driver::Lavapipe, &st, 0.25, -64.0, 0.0), 32.0);
}

#[test]
fn softpipe_clamps_the_constant() {
    // Measured: a constant of 1.5 acts as 1, and -0.5 under CONSTANT_COLOR as 0.
    let d = Driver::Softpipe;
    let k = red(d, &state(Add, ConstantColor, One), 0.25, 32.0, 1.5);
    let one = red(d, &state(Add, One, One), 0.25, 32.0, 0.0);
    assert_eq!(k, one);
    assert_eq!(one, 64.0); // 31.75 + 32 = 63.75
    assert_eq!(
        red(d, &state(Add, ConstantColor, One), 0.5, 64.0, -0.5),
        64.0
    );
}

/// The stored channels of one blend on RGBA8_SNORM, each channel its own operands.
fn stored(d: Driver, st: &BlendState, s: [f32; 4], dst_raw: [f32; 4], k: [f32; 4]) -> [f64; 4] {
    let (v, _) = output(
        Model::profile(d),
        Format::Rgba8Snorm,
        st,
        rgba_exact(s),
        rgba_exact(dst_raw),
        k,
    );
    v.map(|r| r.value().expect("a profile gives one value"))
}

fn separate(rgb: (BlendFactor, BlendFactor), alpha: (BlendFactor, BlendFactor)) -> BlendState {
    use umbra_cases::ir::BlendComponent;
    let c = |(src, dst)| BlendComponent {
        equation: Add,
        src,
        dst,
    };
    BlendState {
        enabled: true,
        color: c(rgb),
        alpha: c(alpha),
    }
}

#[test]
fn gallivm_gl_blends_snorm8_in_integers() {
    // Each measured on llvmpipe and zink with raw read-backs (corpus mesa-snorm-blend-integer-
    // path), and worked by hand: sources RNE(x * 127) saturated, mul(a, b) = (t + (t >> 7) ±
    // 64) >> 7 with t = a * b.
    for d in [Driver::Llvmpipe, Driver::Zink] {
        // ONE / ONE: no inverse factor, each product the operand, the sums saturated to 8 bits:
        // -95 + -95 and -95 + -64 store -128.
        let st = state(Add, One, One);
        let got = stored(
            d,
            &st,
            [-0.75, -0.5, 0.75, 0.5],
            [-95.0, -95.0, 95.0, 64.0],
            [0.0; 4],
        );
        assert_eq!(got, [-128.0, -128.0, 127.0, 127.0], "{d:?}");
        // ONE_MINUS_CONSTANT_COLOR / CONSTANT_ALPHA under (1.5, -0.5, 0.25, -0.5): the RGB factor
        // is inverse, so every lane's factor is read unsigned: 127 - 127 = 0, 127 + 64 = 191
        // (mul(64, 191) = 96), 127 - 32 = 95 (48); the alpha lane's CONSTANT_ALPHA -64 is 192
        // unsigned: mul(64, 192) = 97.
        let st = separate((OneMinusConstantColor, Zero), (ConstantAlpha, Zero));
        let got = stored(d, &st, [0.5; 4], [64.0; 4], [1.5, -0.5, 0.25, -0.5]);
        assert_eq!(got, [0.0, 96.0, 48.0, 97.0], "{d:?}");
        // ONE / ONE_MINUS_SRC_ALPHA with source alpha -0.5 (-64): the destination factor 191
        // unsigned, the source side's ONE multiplied (mul(-64, 127) = -65): r 32 + 96 = 128 ->
        // 127, g 64 + 48 = 112, b 95 + mul(-64, 191) = 95 - 97 = -2, a -65 + 0.
        let st = separate((One, OneMinusSrcAlpha), (One, Zero));
        let got = stored(
            d,
            &st,
            [0.25, 0.5, 0.75, -0.5],
            [64.0, 32.0, -64.0, 64.0],
            [0.0; 4],
        );
        assert_eq!(got, [127.0, 112.0, -2.0, -65.0], "{d:?}");
    }
}

#[test]
fn softpipe_clamps_an_unblended_snorm_source_only_with_several_colour_buffers() {
    // The corpus scene's pixel 2: blending off, an RGBA8_SNORM buffer drawn together with an
    // RGBA16F one, source (-0.5, -1, 1.5, 0.25). softpipe's blend path clamps the source to
    // [0, 1] (0, 0, 127, 32); llvmpipe converts it as given (-64, -127, 127, 32). Pixels 0 and 1
    // (one buffer) go through the blend either way.
    let scene =
        umbra_cases::conformance::kit::corpus_scene("softpipe-snorm-blend-clamps-to-unorm.ron");
    let pixel2 = |d: Driver| {
        let p = umbra_oracle::predict(&scene, Model::profile(d));
        let t = p.readbacks[0].plane.texel(2, 0);
        assert!(t.is_exact(), "{d:?}: {t:?}");
        t.alternatives[0].value.map(|r| r.lo)
    };
    assert_eq!(pixel2(Driver::Softpipe), [0.0, 0.0, 127.0, 32.0]);
    assert_eq!(pixel2(Driver::Llvmpipe), [-64.0, -127.0, 127.0, 32.0]);
}
