//! wgpu 30 on Vulkan (lavapipe) and on wgpu's GL backend. Not written yet.

use crate::{Backend, Stack};

/// Opens a wgpu device on `stack`.
pub fn open(stack: Stack) -> Result<Box<dyn Backend>, String> {
    Err(format!("{}: the wgpu backend is not built yet", stack.name()))
}
