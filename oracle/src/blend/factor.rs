//! Blend factor selection (GL 4.6 §17.3.6.2, Table 17.2), generic over the number type each
//! model computes in.

use umbra_cases::ir::{BlendComponent, BlendFactor};

/// The arithmetic a model needs to form factors: its 0, its 1, `1 - x` and `min`.
pub trait FactorArith: Copy {
    fn zero() -> Self;
    fn one() -> Self;
    fn one_minus(self) -> Self;
    fn min(self, o: Self) -> Self;
}

/// Inputs of factor selection: source, destination and constant colour, in the model's type.
pub struct Operands<T> {
    pub s: [T; 4],
    pub d: [T; 4],
    pub c: [T; 4],
}

/// The value of factor `f` for channel `ch` (3 is alpha). SRC_ALPHA_SATURATE is
/// `min(As, 1 - Ad)` for colour and 1 for alpha.
pub fn factor<T: FactorArith>(f: BlendFactor, ch: usize, o: &Operands<T>) -> T {
    match f {
        BlendFactor::Zero => T::zero(),
        BlendFactor::One => T::one(),
        BlendFactor::SrcColor => o.s[ch],
        BlendFactor::OneMinusSrcColor => o.s[ch].one_minus(),
        BlendFactor::DstColor => o.d[ch],
        BlendFactor::OneMinusDstColor => o.d[ch].one_minus(),
        BlendFactor::SrcAlpha => o.s[3],
        BlendFactor::OneMinusSrcAlpha => o.s[3].one_minus(),
        BlendFactor::DstAlpha => o.d[3],
        BlendFactor::OneMinusDstAlpha => o.d[3].one_minus(),
        BlendFactor::ConstantColor => o.c[ch],
        BlendFactor::OneMinusConstantColor => o.c[ch].one_minus(),
        BlendFactor::ConstantAlpha => o.c[3],
        BlendFactor::OneMinusConstantAlpha => o.c[3].one_minus(),
        BlendFactor::SrcAlphaSaturate if ch == 3 => T::one(),
        BlendFactor::SrcAlphaSaturate => o.s[3].min(o.d[3].one_minus()),
    }
}

/// The component (RGB or alpha state) that applies to channel `ch`.
pub fn component(state: &umbra_cases::ir::BlendState, ch: usize) -> &BlendComponent {
    if ch == 3 {
        &state.alpha
    } else {
        &state.color
    }
}

/// True when the destination factor is one minus the source factor (`X`, `ONE_MINUS_X`, either
/// way round): the pair some drivers evaluate as a lerp.
pub fn complementary(c: &BlendComponent) -> bool {
    use BlendFactor::*;
    let pair = |a, b| (c.src == a && c.dst == b) || (c.src == b && c.dst == a);
    pair(Zero, One)
        || pair(SrcColor, OneMinusSrcColor)
        || pair(DstColor, OneMinusDstColor)
        || pair(SrcAlpha, OneMinusSrcAlpha)
        || pair(DstAlpha, OneMinusDstAlpha)
        || pair(ConstantColor, OneMinusConstantColor)
        || pair(ConstantAlpha, OneMinusConstantAlpha)
}
