//! Per-fragment and rasterization state, one struct per GL state group. Every field has GL's
//! initial value as its default, so a RON file names only what it changes.

use serde::{Deserialize, Serialize};

/// Comparison functions shared by the stencil and depth tests (GL 4.6 §17.3.3, §17.3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CompareFunc {
    Never,
    Less,
    Equal,
    LessEqual,
    Greater,
    NotEqual,
    GreaterEqual,
    Always,
}

impl CompareFunc {
    pub const ALL: [CompareFunc; 8] = [
        CompareFunc::Never,
        CompareFunc::Less,
        CompareFunc::Equal,
        CompareFunc::LessEqual,
        CompareFunc::Greater,
        CompareFunc::NotEqual,
        CompareFunc::GreaterEqual,
        CompareFunc::Always,
    ];
}

/// Stencil operations (GL 4.6 §17.3.3, Table 17.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum StencilOp {
    Keep,
    Zero,
    Replace,
    /// GL_INCR: saturates at 2^s - 1.
    Incr,
    /// GL_DECR: saturates at 0.
    Decr,
    Invert,
    IncrWrap,
    DecrWrap,
}

impl StencilOp {
    pub const ALL: [StencilOp; 8] = [
        StencilOp::Keep,
        StencilOp::Zero,
        StencilOp::Replace,
        StencilOp::Incr,
        StencilOp::Decr,
        StencilOp::Invert,
        StencilOp::IncrWrap,
        StencilOp::DecrWrap,
    ];
}

/// Stencil state of one face: glStencilFuncSeparate, glStencilMaskSeparate, glStencilOpSeparate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StencilFace {
    pub func: CompareFunc,
    /// The reference as passed to GL (a GLint); GL clamps it, Vulkan truncates it.
    pub reference: i32,
    pub value_mask: u32,
    pub write_mask: u32,
    /// Op when the stencil test fails.
    pub sfail: StencilOp,
    /// Op when the stencil test passes and the depth test fails.
    pub dpfail: StencilOp,
    /// Op when both tests pass.
    pub dppass: StencilOp,
}

impl Default for StencilFace {
    fn default() -> Self {
        StencilFace {
            func: CompareFunc::Always,
            reference: 0,
            value_mask: u32::MAX,
            write_mask: u32::MAX,
            sfail: StencilOp::Keep,
            dpfail: StencilOp::Keep,
            dppass: StencilOp::Keep,
        }
    }
}

/// The stencil test's enable and both faces' state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StencilState {
    pub enabled: bool,
    pub front: StencilFace,
    pub back: StencilFace,
}

/// Depth test, depth write mask and depth range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthState {
    pub enabled: bool,
    pub func: CompareFunc,
    /// glDepthMask.
    pub write: bool,
    /// glDepthRange(near, far), clamped to [0, 1].
    pub range: [f32; 2],
}

impl Default for DepthState {
    fn default() -> Self {
        DepthState {
            enabled: false,
            func: CompareFunc::Less,
            write: true,
            range: [0.0, 1.0],
        }
    }
}

/// Blend equations (GL 4.6 §17.3.6.1, Table 17.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BlendEquation {
    Add,
    Subtract,
    ReverseSubtract,
    Min,
    Max,
}

impl BlendEquation {
    pub const ALL: [BlendEquation; 5] = [
        BlendEquation::Add,
        BlendEquation::Subtract,
        BlendEquation::ReverseSubtract,
        BlendEquation::Min,
        BlendEquation::Max,
    ];
}

/// Blend factors (GL 4.6 §17.3.6.2, Table 17.2). Dual-source factors are not modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    DstColor,
    OneMinusDstColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
    ConstantColor,
    OneMinusConstantColor,
    ConstantAlpha,
    OneMinusConstantAlpha,
    SrcAlphaSaturate,
}

impl BlendFactor {
    pub const ALL: [BlendFactor; 15] = [
        BlendFactor::Zero,
        BlendFactor::One,
        BlendFactor::SrcColor,
        BlendFactor::OneMinusSrcColor,
        BlendFactor::DstColor,
        BlendFactor::OneMinusDstColor,
        BlendFactor::SrcAlpha,
        BlendFactor::OneMinusSrcAlpha,
        BlendFactor::DstAlpha,
        BlendFactor::OneMinusDstAlpha,
        BlendFactor::ConstantColor,
        BlendFactor::OneMinusConstantColor,
        BlendFactor::ConstantAlpha,
        BlendFactor::OneMinusConstantAlpha,
        BlendFactor::SrcAlphaSaturate,
    ];
}

/// Equation and factors of the RGB or the alpha part of blending.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BlendComponent {
    pub equation: BlendEquation,
    pub src: BlendFactor,
    pub dst: BlendFactor,
}

impl Default for BlendComponent {
    fn default() -> Self {
        BlendComponent {
            equation: BlendEquation::Add,
            src: BlendFactor::One,
            dst: BlendFactor::Zero,
        }
    }
}

/// Blend state of one draw buffer: glEnablei(GL_BLEND), glBlendEquationSeparatei,
/// glBlendFuncSeparatei.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BlendState {
    pub enabled: bool,
    pub color: BlendComponent,
    pub alpha: BlendComponent,
}

/// Which faces glCullFace discards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CullFace {
    Front,
    Back,
    FrontAndBack,
}

/// glFrontFace.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FrontFace {
    #[default]
    Ccw,
    Cw,
}

/// Face culling and winding.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RasterState {
    /// `None`: GL_CULL_FACE disabled.
    pub cull: Option<CullFace>,
    pub front_face: FrontFace,
}

/// A rectangle in window coordinates: lower-left corner and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub x: i32,
    pub y: i32,
    pub width: u32,
    pub height: u32,
}
