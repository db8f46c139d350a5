//! The GL enum names and C literals the emitted program spells out.

use umbra_cases::ir::{
    AttachmentPoint, BlendEquation, BlendFactor, ColorBuffer, CompareFunc, CullFace, Filter,
    Format, StencilOp,
};

pub fn compare(f: CompareFunc) -> &'static str {
    match f {
        CompareFunc::Never => "GL_NEVER",
        CompareFunc::Less => "GL_LESS",
        CompareFunc::Equal => "GL_EQUAL",
        CompareFunc::LessEqual => "GL_LEQUAL",
        CompareFunc::Greater => "GL_GREATER",
        CompareFunc::NotEqual => "GL_NOTEQUAL",
        CompareFunc::GreaterEqual => "GL_GEQUAL",
        CompareFunc::Always => "GL_ALWAYS",
    }
}

pub fn stencil_op(op: StencilOp) -> &'static str {
    match op {
        StencilOp::Keep => "GL_KEEP",
        StencilOp::Zero => "GL_ZERO",
        StencilOp::Replace => "GL_REPLACE",
        StencilOp::Incr => "GL_INCR",
        StencilOp::Decr => "GL_DECR",
        StencilOp::Invert => "GL_INVERT",
        StencilOp::IncrWrap => "GL_INCR_WRAP",
        StencilOp::DecrWrap => "GL_DECR_WRAP",
    }
}

pub fn equation(e: BlendEquation) -> &'static str {
    match e {
        BlendEquation::Add => "GL_FUNC_ADD",
        BlendEquation::Subtract => "GL_FUNC_SUBTRACT",
        BlendEquation::ReverseSubtract => "GL_FUNC_REVERSE_SUBTRACT",
        BlendEquation::Min => "GL_MIN",
        BlendEquation::Max => "GL_MAX",
    }
}

pub fn factor(f: BlendFactor) -> &'static str {
    match f {
        BlendFactor::Zero => "GL_ZERO",
        BlendFactor::One => "GL_ONE",
        BlendFactor::SrcColor => "GL_SRC_COLOR",
        BlendFactor::OneMinusSrcColor => "GL_ONE_MINUS_SRC_COLOR",
        BlendFactor::DstColor => "GL_DST_COLOR",
        BlendFactor::OneMinusDstColor => "GL_ONE_MINUS_DST_COLOR",
        BlendFactor::SrcAlpha => "GL_SRC_ALPHA",
        BlendFactor::OneMinusSrcAlpha => "GL_ONE_MINUS_SRC_ALPHA",
        BlendFactor::DstAlpha => "GL_DST_ALPHA",
        BlendFactor::OneMinusDstAlpha => "GL_ONE_MINUS_DST_ALPHA",
        BlendFactor::ConstantColor => "GL_CONSTANT_COLOR",
        BlendFactor::OneMinusConstantColor => "GL_ONE_MINUS_CONSTANT_COLOR",
        BlendFactor::ConstantAlpha => "GL_CONSTANT_ALPHA",
        BlendFactor::OneMinusConstantAlpha => "GL_ONE_MINUS_CONSTANT_ALPHA",
        BlendFactor::SrcAlphaSaturate => "GL_SRC_ALPHA_SATURATE",
    }
}

pub fn cull(c: CullFace) -> &'static str {
    match c {
        CullFace::Front => "GL_FRONT",
        CullFace::Back => "GL_BACK",
        CullFace::FrontAndBack => "GL_FRONT_AND_BACK",
    }
}

pub fn filter(f: Filter) -> &'static str {
    match f {
        Filter::Nearest => "GL_NEAREST",
        Filter::Linear => "GL_LINEAR",
    }
}

pub fn color_buffer(b: ColorBuffer) -> String {
    match b {
        ColorBuffer::None => "GL_NONE".into(),
        ColorBuffer::Back => "GL_BACK".into(),
        ColorBuffer::Attachment(i) => format!("GL_COLOR_ATTACHMENT0 + {i}"),
    }
}

pub fn attachment_point(p: AttachmentPoint) -> String {
    match p {
        AttachmentPoint::Color(i) => format!("GL_COLOR_ATTACHMENT0 + {i}"),
        AttachmentPoint::Depth => "GL_DEPTH_ATTACHMENT".into(),
        AttachmentPoint::Stencil => "GL_STENCIL_ATTACHMENT".into(),
        AttachmentPoint::DepthStencil => "GL_DEPTH_STENCIL_ATTACHMENT".into(),
    }
}

/// Sized internal format, and the client format and type that allocate it with no data.
pub fn format(f: Format) -> (&'static str, &'static str, &'static str) {
    match f {
        Format::Rgba8 => ("GL_RGBA8", "GL_RGBA", "GL_UNSIGNED_BYTE"),
        Format::Rgba8Snorm => ("GL_RGBA8_SNORM", "GL_RGBA", "GL_BYTE"),
        Format::R8 => ("GL_R8", "GL_RED", "GL_UNSIGNED_BYTE"),
        Format::Rgba16f => ("GL_RGBA16F", "GL_RGBA", "GL_FLOAT"),
        Format::Rgba32f => ("GL_RGBA32F", "GL_RGBA", "GL_FLOAT"),
        Format::Rgb32f => ("GL_RGB32F", "GL_RGB", "GL_FLOAT"),
        Format::R32f => ("GL_R32F", "GL_RED", "GL_FLOAT"),
        Format::Depth16 => (
            "GL_DEPTH_COMPONENT16",
            "GL_DEPTH_COMPONENT",
            "GL_UNSIGNED_SHORT",
        ),
        Format::Depth24Stencil8 => (
            "GL_DEPTH24_STENCIL8",
            "GL_DEPTH_STENCIL",
            "GL_UNSIGNED_INT_24_8",
        ),
        Format::Depth32f => ("GL_DEPTH_COMPONENT32F", "GL_DEPTH_COMPONENT", "GL_FLOAT"),
        Format::Depth32fStencil8 => (
            "GL_DEPTH32F_STENCIL8",
            "GL_DEPTH_STENCIL",
            "GL_FLOAT_32_UNSIGNED_INT_24_8_REV",
        ),
        Format::Stencil8 => ("GL_STENCIL_INDEX8", "GL_STENCIL_INDEX", "GL_UNSIGNED_BYTE"),
    }
}

/// A binary32 value as a C float literal (exact: the shortest decimal that round-trips).
pub fn f32_lit(v: f32) -> String {
    if v.is_nan() {
        "NAN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "INFINITY" } else { "-INFINITY" }.into()
    } else {
        format!("{v:?}f")
    }
}

/// A binary64 value as a C double literal.
pub fn f64_lit(v: f64) -> String {
    if v.is_nan() {
        "NAN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "INFINITY" } else { "-INFINITY" }.into()
    } else {
        format!("{v:?}")
    }
}
