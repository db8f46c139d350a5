//! The scene IR: plain serde data, GL conventions (lower-left origin, GL semantics), RON files.

mod command;
mod draw;
mod format;
mod framebuffer;
mod result;
mod scene;
mod state;

pub use command::*;
pub use draw::*;
pub use format::*;
pub use framebuffer::*;
pub use result::*;
pub use scene::*;
pub use state::*;
