//! A scene: the objects it creates and the commands it runs.

use serde::{Deserialize, Serialize};

use super::{Command, DefaultFramebuffer, Framebuffer, Renderbuffer, Texture};

/// Everything a case is: created objects, then commands in order. Objects are named by their
/// index in their list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short identifier, used in reports and file names.
    pub name: String,
    /// The feature group the scene belongs to in the conformance matrix (e.g. "stencil").
    #[serde(default)]
    pub group: String,
    pub default_framebuffer: DefaultFramebuffer,
    #[serde(
        default,
        deserialize_with = "crate::limits::bounded::<_, _, { crate::limits::MAX_OBJECTS }>"
    )]
    pub textures: Vec<Texture>,
    #[serde(
        default,
        deserialize_with = "crate::limits::bounded::<_, _, { crate::limits::MAX_OBJECTS }>"
    )]
    pub renderbuffers: Vec<Renderbuffer>,
    #[serde(
        default,
        deserialize_with = "crate::limits::bounded::<_, _, { crate::limits::MAX_OBJECTS }>"
    )]
    pub framebuffers: Vec<Framebuffer>,
    #[serde(deserialize_with = "crate::limits::bounded::<_, _, { crate::limits::MAX_COMMANDS }>")]
    pub commands: Vec<Command>,
}
