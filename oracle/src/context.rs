//! The GL context state the oracle keeps: the plain-data [`GlState`] it shares with the wgpu
//! backend. Its error and validity rules are the oracle's own (`execute`).

pub use umbra_cases::gl_state::GlState as Context;
