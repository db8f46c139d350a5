//! Backends run a scene for real and return what it produced. They translate the IR and read
//! back; they hold no oracle logic and make no verdicts.

use serde::{Deserialize, Serialize};
use umbra_cases::ir::{RunOutput, Scene};

/// A driver stack: an API, a driver, and how the driver is selected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Stack {
    /// OpenGL on Mesa llvmpipe (EGL surfaceless, the default gallium driver).
    GlLlvmpipe,
    /// OpenGL on Mesa softpipe (GALLIUM_DRIVER=softpipe).
    GlSoftpipe,
    /// OpenGL on Mesa zink over lavapipe (LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=zink).
    GlZink,
    /// wgpu on Vulkan (lavapipe).
    WgpuVulkan,
    /// wgpu on its GL backend (EGL).
    WgpuGl,
}

impl Stack {
    pub const ALL: [Stack; 5] = [
        Stack::GlLlvmpipe,
        Stack::GlSoftpipe,
        Stack::GlZink,
        Stack::WgpuVulkan,
        Stack::WgpuGl,
    ];

    /// Short name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Stack::GlLlvmpipe => "gl-llvmpipe",
            Stack::GlSoftpipe => "gl-softpipe",
            Stack::GlZink => "gl-zink",
            Stack::WgpuVulkan => "wgpu-vulkan",
            Stack::WgpuGl => "wgpu-gl",
        }
    }

    pub fn from_name(name: &str) -> Option<Stack> {
        Stack::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Environment variables that select the driver; they must be set before the process
    /// loads EGL or the Vulkan loader.
    pub fn env(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Stack::GlLlvmpipe => &[("GALLIUM_DRIVER", "llvmpipe")],
            Stack::GlSoftpipe => &[("GALLIUM_DRIVER", "softpipe")],
            Stack::GlZink => &[("LIBGL_ALWAYS_SOFTWARE", "1"), ("GALLIUM_DRIVER", "zink")],
            Stack::WgpuVulkan => &[],
            Stack::WgpuGl => &[("GALLIUM_DRIVER", "llvmpipe")],
        }
    }

    /// The Debian package that provides the stack, for "missing backend" messages.
    pub fn package(self) -> &'static str {
        match self {
            Stack::GlLlvmpipe | Stack::GlSoftpipe => "libegl-mesa0 libgl1-mesa-dri",
            Stack::GlZink => "libegl-mesa0 libgl1-mesa-dri mesa-vulkan-drivers libvulkan1",
            Stack::WgpuVulkan => "mesa-vulkan-drivers libvulkan1",
            Stack::WgpuGl => "libegl-mesa0 libgl1-mesa-dri",
        }
    }
}

/// What a backend says about itself once it is up.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BackendInfo {
    pub stack: Stack,
    /// GL_RENDERER / adapter name.
    pub renderer: String,
    /// GL_VERSION / driver info.
    pub version: String,
}

/// The result of running one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// The scene ran; here is what it produced.
    Ran(RunOutput),
    /// The stack cannot run this scene, and why (never a pass, never a silent skip).
    Unsupported(String),
}

/// A driver stack that runs scenes. One instance holds one context, reused across scenes.
pub trait Backend {
    fn info(&self) -> &BackendInfo;
    /// Runs a validated scene from a clean state.
    fn run(&mut self, scene: &Scene) -> Outcome;
}

pub mod gl;
pub mod wgpu;

/// Opens the backend of `stack` in this process. The process environment must already select
/// the driver (see [`Stack::env`]); one process holds one stack.
pub fn open(stack: Stack) -> Result<Box<dyn Backend>, String> {
    match stack {
        Stack::GlLlvmpipe | Stack::GlSoftpipe | Stack::GlZink => gl::open(stack),
        Stack::WgpuVulkan | Stack::WgpuGl => wgpu::open(stack),
    }
}

pub mod worker;

/// Whether every stack must start: with UMBRA_REQUIRE_BACKENDS=1, as in CI, a stack that cannot
/// be started is a failure, not a skip.
pub fn backends_required() -> bool {
    std::env::var("UMBRA_REQUIRE_BACKENDS").is_ok_and(|v| v == "1")
}
