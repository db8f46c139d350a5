//! Blend factor selection (GL 4.6 §17.3.6.2, Table 17.2) on operands that tell every factor
//! apart, and the complementary pairs (`X`, `ONE_MINUS_X`) some drivers evaluate as a lerp.

use umbra_cases::ir::{BlendComponent, BlendEquation, BlendFactor, BlendState};
use umbra_oracle::blend::factor::{complementary, component, factor, Operands};
use umbra_oracle::blend::gallivm::Binary32;
use BlendFactor::*;

// Dyadic operands: every value and its `1 - x` is exact in binary32, and no two coincide.
const S: [f32; 4] = [0.125, 0.25, 0.375, 0.625];
const D: [f32; 4] = [0.5, 0.875, 0.0625, 0.75];
const C: [f32; 4] = [0.1875, 0.3125, 0.4375, 0.9375];

fn operands() -> Operands<Binary32> {
    Operands {
        s: S.map(Binary32),
        d: D.map(Binary32),
        c: C.map(Binary32),
    }
}

/// Table 17.2 by hand for channel `ch` (3 is alpha).
fn by_hand(f: BlendFactor, ch: usize) -> f32 {
    match f {
        Zero => 0.0,
        One => 1.0,
        SrcColor => S[ch],
        OneMinusSrcColor => 1.0 - S[ch],
        DstColor => D[ch],
        OneMinusDstColor => 1.0 - D[ch],
        SrcAlpha => 0.625,
        OneMinusSrcAlpha => 0.375,
        DstAlpha => 0.75,
        OneMinusDstAlpha => 0.25,
        ConstantColor => C[ch],
        OneMinusConstantColor => 1.0 - C[ch],
        ConstantAlpha => 0.9375,
        OneMinusConstantAlpha => 0.0625,
        // min(As, 1 - Ad) = min(0.625, 0.25) for colour; 1 for alpha.
        SrcAlphaSaturate if ch == 3 => 1.0,
        SrcAlphaSaturate => 0.25,
    }
}

#[test]
fn every_factor_on_every_channel() {
    let o = operands();
    for f in BlendFactor::ALL {
        for ch in 0..4 {
            assert_eq!(factor(f, ch, &o).0, by_hand(f, ch), "{f:?} channel {ch}");
        }
    }
}

#[test]
fn saturate_takes_the_smaller_of_source_alpha_and_one_minus_destination_alpha() {
    // As 0.125 against 1 - Ad = 0.5: the source alpha is the smaller this time.
    let o = Operands {
        s: [0.9, 0.9, 0.9, 0.125].map(Binary32),
        d: [0.0, 0.0, 0.0, 0.5].map(Binary32),
        c: [0.0; 4].map(Binary32),
    };
    assert_eq!(factor(SrcAlphaSaturate, 0, &o).0, 0.125);
    assert_eq!(factor(SrcAlphaSaturate, 3, &o).0, 1.0);
}

#[test]
fn alpha_state_applies_to_channel_three_only() {
    // §17.3.6.1 (glBlendFuncSeparate, glBlendEquationSeparate): RGB state for r, g, b.
    let color = BlendComponent {
        equation: BlendEquation::Add,
        src: SrcColor,
        dst: Zero,
    };
    let alpha = BlendComponent {
        equation: BlendEquation::Max,
        src: One,
        dst: DstAlpha,
    };
    let st = BlendState {
        enabled: true,
        color,
        alpha,
    };
    for ch in 0..3 {
        assert_eq!(*component(&st, ch), color, "channel {ch}");
    }
    assert_eq!(*component(&st, 3), alpha);
}

/// The pairs whose destination factor is one minus the source factor, as Table 17.2 defines
/// them (ZERO is one minus ONE).
const COMPLEMENTS: [(BlendFactor, BlendFactor); 7] = [
    (Zero, One),
    (SrcColor, OneMinusSrcColor),
    (DstColor, OneMinusDstColor),
    (SrcAlpha, OneMinusSrcAlpha),
    (DstAlpha, OneMinusDstAlpha),
    (ConstantColor, OneMinusConstantColor),
    (ConstantAlpha, OneMinusConstantAlpha),
];

#[test]
fn complementary_exactly_for_the_seven_pairs_either_way_round() {
    for src in BlendFactor::ALL {
        for dst in BlendFactor::ALL {
            let want = COMPLEMENTS
                .iter()
                .any(|&(a, b)| (src, dst) == (a, b) || (src, dst) == (b, a));
            let c = BlendComponent {
                equation: BlendEquation::Add,
                src,
                dst,
            };
            assert_eq!(complementary(&c), want, "{src:?} / {dst:?}");
        }
    }
}
