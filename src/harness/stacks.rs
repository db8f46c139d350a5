//! Which oracle models judge each stack.

use umbra_backends::Stack;
use umbra_oracle::{Api, Driver, Mode, Model};

/// The API whose rules a stack follows where GL and Vulkan differ.
pub fn api(stack: Stack) -> Api {
    match stack {
        Stack::GlLlvmpipe | Stack::GlSoftpipe | Stack::GlZink => Api::Gl,
        Stack::WgpuVulkan | Stack::WgpuGl => Api::Vulkan,
    }
}

/// Spec mode under the stack's API: the conformance verdict.
pub fn spec_model(stack: Stack) -> Model {
    Model {
        mode: Mode::Spec,
        api: api(stack),
    }
}

/// The driver profile that must match the stack bit for bit.
pub fn profile_model(stack: Stack) -> Model {
    let driver = match stack {
        Stack::GlLlvmpipe | Stack::WgpuGl => Driver::Llvmpipe,
        Stack::GlSoftpipe => Driver::Softpipe,
        Stack::GlZink => Driver::Zink,
        Stack::WgpuVulkan => Driver::Lavapipe,
    };
    Model {
        mode: Mode::Profile(driver),
        api: api(stack),
    }
}
