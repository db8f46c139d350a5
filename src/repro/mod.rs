//! `umbra repro FILE.ron --emit c`: a scene as a standalone program that reproduces it on a
//! driver without umbra, checking each read-back against the oracle's spec-mode allowed sets.

pub mod c;
pub mod cli;
pub mod header;
mod names;
mod prelude;

pub use c::{emit, Unsupported};

/// What `umbra repro` can emit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Emit {
    /// C with EGL (surfaceless) and GL 3.3 core; link with -lEGL -lGL.
    C,
}

impl Emit {
    pub fn from_name(s: &str) -> Option<Emit> {
        match s {
            "c" => Some(Emit::C),
            _ => None,
        }
    }
}
