//! Images (textures, renderbuffers) and the framebuffers they are attached to.

use serde::{Deserialize, Serialize};

use super::Format;

/// A 2D texture with a full or partial mip chain; level `l` is `max(1, w >> l)` by `max(1, h >> l)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Texture {
    pub format: Format,
    #[serde(deserialize_with = "crate::limits::dimension")]
    pub width: u32,
    #[serde(deserialize_with = "crate::limits::dimension")]
    pub height: u32,
    /// Number of mip levels allocated (at least 1).
    #[serde(default = "one")]
    pub levels: u32,
}

/// A renderbuffer: a single image, no mip levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Renderbuffer {
    pub format: Format,
    #[serde(deserialize_with = "crate::limits::dimension")]
    pub width: u32,
    #[serde(deserialize_with = "crate::limits::dimension")]
    pub height: u32,
}

/// Framebuffer attachment points (GL 4.6 §9.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum AttachmentPoint {
    /// GL_COLOR_ATTACHMENTi, i in 0..8.
    Color(u8),
    Depth,
    Stencil,
    DepthStencil,
}

/// The image attached at an attachment point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Attachment {
    /// Level `level` of texture `texture` (index into `Scene::textures`).
    Texture { texture: u32, level: u32 },
    /// Renderbuffer `0` (index into `Scene::renderbuffers`).
    Renderbuffer(u32),
}

/// A framebuffer object: attachment points and what is attached to them.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Framebuffer {
    /// Attached in this order (glFramebufferTexture2D / glFramebufferRenderbuffer), so a later
    /// DEPTH, STENCIL or DEPTH_STENCIL attachment replaces what an earlier one put there.
    #[serde(deserialize_with = "crate::limits::bounded::<_, _, 11>")]
    pub attachments: Vec<(AttachmentPoint, Attachment)>,
}

impl Framebuffer {
    /// The image at the depth attachment point once every attachment is made.
    pub fn depth(&self) -> Option<Attachment> {
        self.last_at(AttachmentPoint::Depth)
    }

    /// The image at the stencil attachment point once every attachment is made.
    pub fn stencil(&self) -> Option<Attachment> {
        self.last_at(AttachmentPoint::Stencil)
    }

    /// GL 4.6 §9.2.7, §9.2.8: DEPTH_STENCIL_ATTACHMENT sets both the depth and the stencil
    /// point; the last attachment made to a point is the one it holds.
    fn last_at(&self, point: AttachmentPoint) -> Option<Attachment> {
        self.attachments
            .iter()
            .rev()
            .find(|(p, _)| *p == point || *p == AttachmentPoint::DepthStencil)
            .map(|(_, a)| *a)
    }
}

/// The default framebuffer: an RGBA8 colour buffer with a D24S8 depth/stencil buffer, like an
/// EGL pbuffer with those sizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefaultFramebuffer {
    #[serde(deserialize_with = "crate::limits::dimension")]
    pub width: u32,
    #[serde(deserialize_with = "crate::limits::dimension")]
    pub height: u32,
}

/// Which framebuffer a binding names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FramebufferRef {
    /// Framebuffer name 0.
    Default,
    /// Index into `Scene::framebuffers`.
    Fbo(u32),
}

/// A colour buffer selector for glDrawBuffers / glReadBuffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ColorBuffer {
    /// GL_NONE.
    None,
    /// GL_BACK: the default framebuffer's colour buffer.
    Back,
    /// GL_COLOR_ATTACHMENTi of a framebuffer object.
    Attachment(u8),
}

fn one() -> u32 {
    1
}
