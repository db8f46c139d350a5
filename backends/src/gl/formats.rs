//! The GL names of the IR's formats: internal format, the client format/type used to allocate
//! a level with glTexImage2D, and the format/type that reads it back bit for bit.

use umbra_cases::ir::Format;

/// How a buffer is read with glReadPixels and what its bytes mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pixels {
    /// GL_UNSIGNED_BYTE channels.
    Unorm8,
    /// GL_BYTE channels.
    Snorm8,
    /// GL_FLOAT channels.
    Float,
    /// GL_UNSIGNED_SHORT depth.
    Depth16,
    /// GL_DEPTH_STENCIL / GL_UNSIGNED_INT_24_8: depth in the top 24 bits.
    Depth24,
    /// GL_STENCIL_INDEX / GL_UNSIGNED_BYTE.
    Stencil8,
}

impl Pixels {
    /// Bytes per channel in the read-back data.
    pub fn channel_bytes(self) -> usize {
        match self {
            Pixels::Unorm8 | Pixels::Snorm8 | Pixels::Stencil8 => 1,
            Pixels::Depth16 => 2,
            Pixels::Float | Pixels::Depth24 => 4,
        }
    }

    /// glReadPixels `type`.
    pub fn gl_type(self) -> u32 {
        match self {
            Pixels::Unorm8 | Pixels::Stencil8 => glow::UNSIGNED_BYTE,
            Pixels::Snorm8 => glow::BYTE,
            Pixels::Float => glow::FLOAT,
            Pixels::Depth16 => glow::UNSIGNED_SHORT,
            Pixels::Depth24 => glow::UNSIGNED_INT_24_8,
        }
    }
}

/// GL_* sized internal format.
pub fn internal(f: Format) -> u32 {
    match f {
        Format::Rgba8 => glow::RGBA8,
        Format::Rgba8Snorm => glow::RGBA8_SNORM,
        Format::R8 => glow::R8,
        Format::Rgba16f => glow::RGBA16F,
        Format::Rgba32f => glow::RGBA32F,
        Format::Rgb32f => glow::RGB32F,
        Format::R32f => glow::R32F,
        Format::Depth16 => glow::DEPTH_COMPONENT16,
        Format::Depth24Stencil8 => glow::DEPTH24_STENCIL8,
        Format::Depth32f => glow::DEPTH_COMPONENT32F,
        Format::Depth32fStencil8 => glow::DEPTH32F_STENCIL8,
        Format::Stencil8 => glow::STENCIL_INDEX8,
    }
}

/// glTexImage2D's `format` and `type` compatible with `f` (no data is uploaded).
pub fn upload(f: Format) -> (u32, u32) {
    match f {
        Format::Rgba8 => (glow::RGBA, glow::UNSIGNED_BYTE),
        Format::Rgba8Snorm => (glow::RGBA, glow::BYTE),
        Format::R8 => (glow::RED, glow::UNSIGNED_BYTE),
        Format::Rgba16f | Format::Rgba32f => (glow::RGBA, glow::FLOAT),
        Format::Rgb32f => (glow::RGB, glow::FLOAT),
        Format::R32f => (glow::RED, glow::FLOAT),
        Format::Depth16 => (glow::DEPTH_COMPONENT, glow::UNSIGNED_SHORT),
        Format::Depth32f => (glow::DEPTH_COMPONENT, glow::FLOAT),
        Format::Depth24Stencil8 => (glow::DEPTH_STENCIL, glow::UNSIGNED_INT_24_8),
        Format::Depth32fStencil8 => (glow::DEPTH_STENCIL, glow::FLOAT_32_UNSIGNED_INT_24_8_REV),
        Format::Stencil8 => (glow::STENCIL_INDEX, glow::UNSIGNED_BYTE),
    }
}

/// glReadPixels `format`, the pixel layout, and the channel count of a colour read of `f`.
pub fn read_color(f: Format) -> Option<(u32, Pixels, u8)> {
    Some(match f {
        Format::Rgba8 => (glow::RGBA, Pixels::Unorm8, 4),
        Format::R8 => (glow::RED, Pixels::Unorm8, 1),
        Format::Rgba8Snorm => (glow::RGBA, Pixels::Snorm8, 4),
        Format::Rgba16f | Format::Rgba32f => (glow::RGBA, Pixels::Float, 4),
        Format::Rgb32f => (glow::RGB, Pixels::Float, 3),
        Format::R32f => (glow::RED, Pixels::Float, 1),
        _ => return None,
    })
}

/// glReadPixels `format` and the layout of a depth read of `f`.
pub fn read_depth(f: Format) -> Option<(u32, Pixels)> {
    Some(match f {
        Format::Depth16 => (glow::DEPTH_COMPONENT, Pixels::Depth16),
        Format::Depth24Stencil8 => (glow::DEPTH_STENCIL, Pixels::Depth24),
        Format::Depth32f | Format::Depth32fStencil8 => (glow::DEPTH_COMPONENT, Pixels::Float),
        _ => return None,
    })
}

/// GL's name for a format in messages.
pub fn name(f: Format) -> &'static str {
    match f {
        Format::Rgba8 => "GL_RGBA8",
        Format::Rgba8Snorm => "GL_RGBA8_SNORM",
        Format::R8 => "GL_R8",
        Format::Rgba16f => "GL_RGBA16F",
        Format::Rgba32f => "GL_RGBA32F",
        Format::Rgb32f => "GL_RGB32F",
        Format::R32f => "GL_R32F",
        Format::Depth16 => "GL_DEPTH_COMPONENT16",
        Format::Depth24Stencil8 => "GL_DEPTH24_STENCIL8",
        Format::Depth32f => "GL_DEPTH_COMPONENT32F",
        Format::Depth32fStencil8 => "GL_DEPTH32F_STENCIL8",
        Format::Stencil8 => "GL_STENCIL_INDEX8",
    }
}
