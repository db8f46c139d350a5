//! IR state to wgpu pipeline state: compare functions, stencil, depth, blend, write masks.

use umbra_cases::ir::{
    BlendFactor, BlendState, CompareFunc, DepthState, StencilFace, StencilOp, StencilState,
};

pub fn compare(f: CompareFunc) -> wgpu::CompareFunction {
    use wgpu::CompareFunction as C;
    match f {
        CompareFunc::Never => C::Never,
        CompareFunc::Less => C::Less,
        CompareFunc::Equal => C::Equal,
        CompareFunc::LessEqual => C::LessEqual,
        CompareFunc::Greater => C::Greater,
        CompareFunc::NotEqual => C::NotEqual,
        CompareFunc::GreaterEqual => C::GreaterEqual,
        CompareFunc::Always => C::Always,
    }
}

fn stencil_op(op: StencilOp) -> wgpu::StencilOperation {
    use wgpu::StencilOperation as S;
    match op {
        StencilOp::Keep => S::Keep,
        StencilOp::Zero => S::Zero,
        StencilOp::Replace => S::Replace,
        StencilOp::Incr => S::IncrementClamp,
        StencilOp::Decr => S::DecrementClamp,
        StencilOp::Invert => S::Invert,
        StencilOp::IncrWrap => S::IncrementWrap,
        StencilOp::DecrWrap => S::DecrementWrap,
    }
}

fn stencil_face(f: &StencilFace) -> wgpu::StencilFaceState {
    wgpu::StencilFaceState {
        compare: compare(f.func),
        fail_op: stencil_op(f.sfail),
        depth_fail_op: stencil_op(f.dpfail),
        pass_op: stencil_op(f.dppass),
    }
}

/// The stencil reference as wgpu/Vulkan take it: the GLint truncated to its low 8 bits (GL
/// would clamp it to [0, 255]; this is the documented GL-vs-Vulkan divergence).
pub fn stencil_reference(reference: i32) -> u32 {
    reference as u32 & 0xFF
}

/// wgpu stencil state and reference for a draw whose triangles include front faces (`front`)
/// and/or back faces (`back`). WebGPU has one reference, read mask and write mask; a draw that
/// needs two is `Err` with the reason.
pub fn stencil(
    s: &StencilState,
    front: bool,
    back: bool,
) -> Result<(wgpu::StencilState, u32), String> {
    if !s.enabled {
        return Ok((wgpu::StencilState::default(), 0));
    }
    let (f, b) = (&s.front, &s.back);
    let shared = if front { f } else { b };
    if front && back {
        let differ = [
            (
                f.reference as u32 & 0xFF != b.reference as u32 & 0xFF,
                "references",
            ),
            (f.value_mask & 0xFF != b.value_mask & 0xFF, "value masks"),
            (f.write_mask & 0xFF != b.write_mask & 0xFF, "write masks"),
        ];
        if let Some((_, what)) = differ.iter().find(|(d, _)| *d) {
            return Err(format!(
                "front and back stencil {what} differ in a draw with both faces; WebGPU has one per pipeline"
            ));
        }
    }
    Ok((
        wgpu::StencilState {
            front: stencil_face(f),
            back: stencil_face(b),
            read_mask: shared.value_mask & 0xFF,
            write_mask: shared.write_mask & 0xFF,
        },
        stencil_reference(shared.reference),
    ))
}

/// Depth compare and write for the depth state (a disabled test neither tests nor writes).
pub fn depth(d: &DepthState) -> (wgpu::CompareFunction, bool) {
    if d.enabled {
        (compare(d.func), d.write)
    } else {
        (wgpu::CompareFunction::Always, false)
    }
}

/// How a pass must set the blend constant for GL's factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConstantUse {
    /// CONSTANT_COLOR (or its ONE_MINUS form): the constant as is.
    Color,
    /// CONSTANT_ALPHA (or ONE_MINUS): the constant as (a, a, a, a).
    Alpha,
}

fn factor(f: BlendFactor, uses: &mut Vec<ConstantUse>) -> wgpu::BlendFactor {
    use wgpu::BlendFactor as F;
    match f {
        BlendFactor::Zero => F::Zero,
        BlendFactor::One => F::One,
        BlendFactor::SrcColor => F::Src,
        BlendFactor::OneMinusSrcColor => F::OneMinusSrc,
        BlendFactor::DstColor => F::Dst,
        BlendFactor::OneMinusDstColor => F::OneMinusDst,
        BlendFactor::SrcAlpha => F::SrcAlpha,
        BlendFactor::OneMinusSrcAlpha => F::OneMinusSrcAlpha,
        BlendFactor::DstAlpha => F::DstAlpha,
        BlendFactor::OneMinusDstAlpha => F::OneMinusDstAlpha,
        BlendFactor::ConstantColor => {
            uses.push(ConstantUse::Color);
            F::Constant
        }
        BlendFactor::OneMinusConstantColor => {
            uses.push(ConstantUse::Color);
            F::OneMinusConstant
        }
        BlendFactor::ConstantAlpha => {
            uses.push(ConstantUse::Alpha);
            F::Constant
        }
        BlendFactor::OneMinusConstantAlpha => {
            uses.push(ConstantUse::Alpha);
            F::OneMinusConstant
        }
        BlendFactor::SrcAlphaSaturate => F::SrcAlphaSaturated,
    }
}

fn component(
    c: &umbra_cases::ir::BlendComponent,
    uses: &mut Vec<ConstantUse>,
) -> wgpu::BlendComponent {
    use umbra_cases::ir::BlendEquation as E;
    let operation = match c.equation {
        E::Add => wgpu::BlendOperation::Add,
        E::Subtract => wgpu::BlendOperation::Subtract,
        E::ReverseSubtract => wgpu::BlendOperation::ReverseSubtract,
        E::Min => wgpu::BlendOperation::Min,
        E::Max => wgpu::BlendOperation::Max,
    };
    // GL ignores the factors of MIN and MAX; WebGPU requires them to be ONE.
    if matches!(c.equation, E::Min | E::Max) {
        return wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation,
        };
    }
    wgpu::BlendComponent {
        src_factor: factor(c.src, uses),
        dst_factor: factor(c.dst, uses),
        operation,
    }
}

/// The wgpu blend state of one draw buffer, recording which constant form its RGB factors use
/// (for the alpha channel CONSTANT_COLOR and CONSTANT_ALPHA both take the constant's alpha, so
/// the alpha factors put no constraint on the constant). `any_constant` is set when any factor
/// uses the constant.
pub fn blend(
    b: &BlendState,
    uses: &mut Vec<ConstantUse>,
    any_constant: &mut bool,
) -> Option<wgpu::BlendState> {
    let mut alpha_uses = Vec::new();
    let out = b.enabled.then(|| wgpu::BlendState {
        color: component(&b.color, uses),
        alpha: component(&b.alpha, &mut alpha_uses),
    });
    *any_constant |= !uses.is_empty() || !alpha_uses.is_empty();
    out
}

/// The blend constant for the forms `uses` needs, or why no one constant serves them all.
pub fn blend_constant(
    uses: &[ConstantUse],
    any_constant: bool,
    c: [f32; 4],
) -> Result<Option<wgpu::Color>, String> {
    let color = uses.contains(&ConstantUse::Color);
    let alpha = uses.contains(&ConstantUse::Alpha);
    let rgb_is_alpha = c[0] == c[3] && c[1] == c[3] && c[2] == c[3];
    let wide = |v: [f32; 4]| wgpu::Color {
        r: v[0] as f64,
        g: v[1] as f64,
        b: v[2] as f64,
        a: v[3] as f64,
    };
    match (color, alpha) {
        (false, false) if any_constant => Ok(Some(wide(c))),
        (false, false) => Ok(None),
        (true, false) => Ok(Some(wide(c))),
        (false, true) => Ok(Some(wide([c[3]; 4]))),
        (true, true) if rgb_is_alpha => Ok(Some(wide(c))),
        (true, true) => Err(format!(
            "CONSTANT_COLOR and CONSTANT_ALPHA in one pass with blend colour {c:?} (RGB differ from alpha): wgpu has no CONSTANT_ALPHA factor, only one constant"
        )),
    }
}

pub fn write_mask(m: [bool; 4]) -> wgpu::ColorWrites {
    let mut w = wgpu::ColorWrites::empty();
    for (on, bit) in m.iter().zip([
        wgpu::ColorWrites::RED,
        wgpu::ColorWrites::GREEN,
        wgpu::ColorWrites::BLUE,
        wgpu::ColorWrites::ALPHA,
    ]) {
        if *on {
            w |= bit;
        }
    }
    w
}
