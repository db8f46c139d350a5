//! Internal formats of textures and renderbuffers, named as in GL 4.6 Table 8.12/8.13.

use serde::{Deserialize, Serialize};

/// A sized internal format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Format {
    /// GL_RGBA8: four 8-bit unsigned normalized channels.
    Rgba8,
    /// GL_RGBA8_SNORM: four 8-bit signed normalized channels.
    Rgba8Snorm,
    /// GL_R8: one 8-bit unsigned normalized channel.
    R8,
    /// GL_RGBA16F: four binary16 channels.
    Rgba16f,
    /// GL_RGBA32F: four binary32 channels.
    Rgba32f,
    /// GL_RGB32F: three binary32 channels (alpha reads as 1).
    Rgb32f,
    /// GL_R32F: one binary32 channel.
    R32f,
    /// GL_DEPTH_COMPONENT16: 16-bit unsigned normalized depth.
    Depth16,
    /// GL_DEPTH24_STENCIL8: 24-bit unsigned normalized depth and 8-bit stencil.
    Depth24Stencil8,
    /// GL_DEPTH_COMPONENT32F: binary32 depth.
    Depth32f,
    /// GL_DEPTH32F_STENCIL8: binary32 depth and 8-bit stencil.
    Depth32fStencil8,
    /// GL_STENCIL_INDEX8: 8-bit stencil.
    Stencil8,
}

/// How a colour channel is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ChannelType {
    /// Unsigned normalized fixed point with this many bits.
    Unorm(u8),
    /// Signed normalized fixed point with this many bits.
    Snorm(u8),
    /// IEEE binary16.
    Float16,
    /// IEEE binary32.
    Float32,
}

impl Format {
    /// Every format, for enumeration in tests and generators.
    pub const ALL: [Format; 12] = [
        Format::Rgba8,
        Format::Rgba8Snorm,
        Format::R8,
        Format::Rgba16f,
        Format::Rgba32f,
        Format::Rgb32f,
        Format::R32f,
        Format::Depth16,
        Format::Depth24Stencil8,
        Format::Depth32f,
        Format::Depth32fStencil8,
        Format::Stencil8,
    ];

    /// Number of colour channels (0 for depth and stencil formats).
    pub fn color_channels(self) -> usize {
        match self {
            Format::Rgba8 | Format::Rgba8Snorm | Format::Rgba16f | Format::Rgba32f => 4,
            Format::Rgb32f => 3,
            Format::R8 | Format::R32f => 1,
            _ => 0,
        }
    }

    /// Storage type of the colour channels, `None` for depth and stencil formats.
    pub fn color_type(self) -> Option<ChannelType> {
        match self {
            Format::Rgba8 | Format::R8 => Some(ChannelType::Unorm(8)),
            Format::Rgba8Snorm => Some(ChannelType::Snorm(8)),
            Format::Rgba16f => Some(ChannelType::Float16),
            Format::Rgba32f | Format::Rgb32f | Format::R32f => Some(ChannelType::Float32),
            _ => None,
        }
    }

    /// Storage type of the depth component, if any.
    pub fn depth_type(self) -> Option<ChannelType> {
        match self {
            Format::Depth16 => Some(ChannelType::Unorm(16)),
            Format::Depth24Stencil8 => Some(ChannelType::Unorm(24)),
            Format::Depth32f | Format::Depth32fStencil8 => Some(ChannelType::Float32),
            _ => None,
        }
    }

    /// Number of stencil bits (0 when the format has no stencil component).
    pub fn stencil_bits(self) -> u8 {
        match self {
            Format::Depth24Stencil8 | Format::Depth32fStencil8 | Format::Stencil8 => 8,
            _ => 0,
        }
    }

    /// True for formats with a colour component.
    pub fn is_color(self) -> bool {
        self.color_channels() > 0
    }

    /// True for formats with a depth component.
    pub fn has_depth(self) -> bool {
        self.depth_type().is_some()
    }

    /// True for formats with a stencil component.
    pub fn has_stencil(self) -> bool {
        self.stencil_bits() > 0
    }

    /// True for floating-point colour formats (blending does not clamp, GL 4.6 §17.3.6).
    pub fn is_float_color(self) -> bool {
        matches!(
            self.color_type(),
            Some(ChannelType::Float16 | ChannelType::Float32)
        )
    }
}
