//! What running a scene produces, on the oracle or a backend: read-back images and GL
//! diagnostics. Plain data; rows run bottom-up (GL's lower-left origin).

use serde::{Deserialize, Serialize};

use super::{Format, ReadBuffer};

/// Texel values of a read-back, one entry per channel per texel, in the buffer's storage type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Texels {
    /// UNORM colour, raw integers (0..=2^bits-1).
    Unorm(Vec<u32>),
    /// SNORM colour, raw two's-complement integers.
    Snorm(Vec<i32>),
    /// Float colour (binary16 widened exactly) or binary32 depth.
    Float(Vec<f32>),
    /// Stencil indices.
    Stencil(Vec<u8>),
}

/// A read-back image.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    /// Channels per texel (4 for RGBA, 3 for RGB32F, 1 for R, depth and stencil).
    pub channels: u8,
    pub texels: Texels,
}

/// The result of one `ReadBack` command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Readback {
    /// Index of the `ReadBack` command in the scene.
    pub command: usize,
    pub buffer: ReadBuffer,
    /// Internal format of the image read.
    pub format: Format,
    pub image: Image,
    /// How the values were observed.
    #[serde(default)]
    pub observed: Observation,
}

/// How a backend observed a read-back's values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Observation {
    /// The stored values, as glReadPixels or a buffer copy returns them.
    #[default]
    Stored,
    /// Depth read by a shader (WebGPU cannot copy depth24plus): the binary32 value the
    /// sampler returned, which a UNORM format reaches through the UNORM-to-float conversion.
    Sampled,
}

/// GL error codes (GL 4.6 §2.3.1, Table 2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum GlError {
    InvalidEnum,
    InvalidValue,
    InvalidOperation,
    InvalidFramebufferOperation,
    OutOfMemory,
}

/// glCheckFramebufferStatus results (GL 4.6 §9.4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FramebufferStatus {
    Complete,
    IncompleteAttachment,
    IncompleteMissingAttachment,
    IncompleteDrawBuffer,
    IncompleteReadBuffer,
    Unsupported,
}

/// Something the implementation reported while running a command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Diagnostic {
    /// glGetError after the command.
    Error(GlError),
    /// Status of the draw framebuffer, checked after every bind.
    DrawFramebufferStatus(FramebufferStatus),
    /// Status of the read framebuffer, checked after every bind.
    ReadFramebufferStatus(FramebufferStatus),
}

/// Everything a run produced.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunOutput {
    pub readbacks: Vec<Readback>,
    /// Diagnostics with the index of the command they follow.
    pub diagnostics: Vec<(usize, Diagnostic)>,
}
