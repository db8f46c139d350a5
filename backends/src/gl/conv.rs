//! IR values to GL enums, and GL enums back to IR diagnostics.

use super::tape::Gl;
use umbra_cases::ir::{
    AttachmentPoint, BlendEquation, BlendFactor, ColorBuffer, CompareFunc, CullFace, Filter,
    FramebufferStatus, GlError, StencilOp,
};

pub fn compare(f: CompareFunc) -> u32 {
    match f {
        CompareFunc::Never => glow::NEVER,
        CompareFunc::Less => glow::LESS,
        CompareFunc::Equal => glow::EQUAL,
        CompareFunc::LessEqual => glow::LEQUAL,
        CompareFunc::Greater => glow::GREATER,
        CompareFunc::NotEqual => glow::NOTEQUAL,
        CompareFunc::GreaterEqual => glow::GEQUAL,
        CompareFunc::Always => glow::ALWAYS,
    }
}

pub fn stencil_op(op: StencilOp) -> u32 {
    match op {
        StencilOp::Keep => glow::KEEP,
        StencilOp::Zero => glow::ZERO,
        StencilOp::Replace => glow::REPLACE,
        StencilOp::Incr => glow::INCR,
        StencilOp::Decr => glow::DECR,
        StencilOp::Invert => glow::INVERT,
        StencilOp::IncrWrap => glow::INCR_WRAP,
        StencilOp::DecrWrap => glow::DECR_WRAP,
    }
}

pub fn blend_equation(e: BlendEquation) -> u32 {
    match e {
        BlendEquation::Add => glow::FUNC_ADD,
        BlendEquation::Subtract => glow::FUNC_SUBTRACT,
        BlendEquation::ReverseSubtract => glow::FUNC_REVERSE_SUBTRACT,
        BlendEquation::Min => glow::MIN,
        BlendEquation::Max => glow::MAX,
    }
}

pub fn blend_factor(f: BlendFactor) -> u32 {
    match f {
        BlendFactor::Zero => glow::ZERO,
        BlendFactor::One => glow::ONE,
        BlendFactor::SrcColor => glow::SRC_COLOR,
        BlendFactor::OneMinusSrcColor => glow::ONE_MINUS_SRC_COLOR,
        BlendFactor::DstColor => glow::DST_COLOR,
        BlendFactor::OneMinusDstColor => glow::ONE_MINUS_DST_COLOR,
        BlendFactor::SrcAlpha => glow::SRC_ALPHA,
        BlendFactor::OneMinusSrcAlpha => glow::ONE_MINUS_SRC_ALPHA,
        BlendFactor::DstAlpha => glow::DST_ALPHA,
        BlendFactor::OneMinusDstAlpha => glow::ONE_MINUS_DST_ALPHA,
        BlendFactor::ConstantColor => glow::CONSTANT_COLOR,
        BlendFactor::OneMinusConstantColor => glow::ONE_MINUS_CONSTANT_COLOR,
        BlendFactor::ConstantAlpha => glow::CONSTANT_ALPHA,
        BlendFactor::OneMinusConstantAlpha => glow::ONE_MINUS_CONSTANT_ALPHA,
        BlendFactor::SrcAlphaSaturate => glow::SRC_ALPHA_SATURATE,
    }
}

pub fn cull_face(c: CullFace) -> u32 {
    match c {
        CullFace::Front => glow::FRONT,
        CullFace::Back => glow::BACK,
        CullFace::FrontAndBack => glow::FRONT_AND_BACK,
    }
}

pub fn filter(f: Filter) -> u32 {
    match f {
        Filter::Nearest => glow::NEAREST,
        Filter::Linear => glow::LINEAR,
    }
}

/// The minification filter that honours an explicit LOD with `f` inside a level: a
/// non-mipmapped filter would always read the base level.
pub fn min_filter(f: Filter) -> u32 {
    match f {
        Filter::Nearest => glow::NEAREST_MIPMAP_NEAREST,
        Filter::Linear => glow::LINEAR_MIPMAP_NEAREST,
    }
}

pub fn color_buffer(b: ColorBuffer) -> u32 {
    match b {
        ColorBuffer::None => glow::NONE,
        ColorBuffer::Back => glow::BACK,
        ColorBuffer::Attachment(i) => glow::COLOR_ATTACHMENT0 + i as u32,
    }
}

/// Every pending glGetError value, oldest first.
pub fn drain_errors(gl: &Gl) -> Vec<GlError> {
    let mut errors = Vec::new();
    // A context that keeps reporting errors stops after a bound: GL has at most one flag per code.
    for _ in 0..16 {
        // SAFETY: glGetError has no preconditions.
        let e = unsafe { gl.get_error() };
        match e {
            glow::NO_ERROR => break,
            glow::INVALID_ENUM => errors.push(GlError::InvalidEnum),
            glow::INVALID_VALUE => errors.push(GlError::InvalidValue),
            glow::INVALID_OPERATION => errors.push(GlError::InvalidOperation),
            glow::INVALID_FRAMEBUFFER_OPERATION => {
                errors.push(GlError::InvalidFramebufferOperation)
            }
            glow::OUT_OF_MEMORY => errors.push(GlError::OutOfMemory),
            // Codes outside GL 4.6 Table 2.3 (none in core) are not IR errors.
            _ => break,
        }
    }
    errors
}

/// A glCheckFramebufferStatus value as an IR status; `Err` with the value when the IR has no
/// name for it.
pub fn framebuffer_status(status: u32) -> Result<FramebufferStatus, u32> {
    Ok(match status {
        glow::FRAMEBUFFER_COMPLETE => FramebufferStatus::Complete,
        glow::FRAMEBUFFER_INCOMPLETE_ATTACHMENT => FramebufferStatus::IncompleteAttachment,
        glow::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT => {
            FramebufferStatus::IncompleteMissingAttachment
        }
        glow::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER => FramebufferStatus::IncompleteDrawBuffer,
        glow::FRAMEBUFFER_INCOMPLETE_READ_BUFFER => FramebufferStatus::IncompleteReadBuffer,
        glow::FRAMEBUFFER_UNSUPPORTED => FramebufferStatus::Unsupported,
        other => return Err(other),
    })
}

/// GL_*_ATTACHMENT of an attachment point.
pub fn attachment_point(p: AttachmentPoint) -> u32 {
    match p {
        AttachmentPoint::Color(i) => glow::COLOR_ATTACHMENT0 + i as u32,
        AttachmentPoint::Depth => glow::DEPTH_ATTACHMENT,
        AttachmentPoint::Stencil => glow::STENCIL_ATTACHMENT,
        AttachmentPoint::DepthStencil => glow::DEPTH_STENCIL_ATTACHMENT,
    }
}
