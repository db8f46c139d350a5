//! OpenGL 3.3 core through glow on Mesa EGL (surfaceless platform, a pbuffer as the default
//! framebuffer). Not written yet.

use crate::{Backend, Stack};

/// Opens a GL context on `stack` (the driver was selected by the process environment).
pub fn open(stack: Stack) -> Result<Box<dyn Backend>, String> {
    Err(format!("{}: the GL backend is not built yet", stack.name()))
}
