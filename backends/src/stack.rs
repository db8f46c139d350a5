//! Stacks as data: an API, how its driver is selected (environment variables, an EGL device, a
//! wgpu adapter), the driver it must report and its expectations file. The built-in stacks are
//! constructors of the same struct; user stacks come from a file or the command line.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The API a stack drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// OpenGL through EGL: the driver EGL gives (or the EGL device chosen).
    Gl,
    /// wgpu on a Vulkan adapter.
    Vulkan,
    /// wgpu on its GL backend (EGL).
    WgpuGl,
}

impl Kind {
    pub const ALL: [Kind; 3] = [Kind::Gl, Kind::Vulkan, Kind::WgpuGl];

    /// The kind's name in stack definitions.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Gl => "gl",
            Kind::Vulkan => "vulkan",
            Kind::WgpuGl => "wgpu-gl",
        }
    }

    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the stack runs on wgpu (Vulkan rules where GL and Vulkan differ).
    pub fn is_wgpu(self) -> bool {
        matches!(self, Kind::Vulkan | Kind::WgpuGl)
    }
}

/// A driver stack.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stack {
    /// Name on the command line and in reports.
    pub name: String,
    pub kind: Kind,
    /// Environment variables that select the driver (LD_LIBRARY_PATH, LIBGL_DRIVERS_PATH,
    /// MESA_LOADER_DRIVER_OVERRIDE, GALLIUM_DRIVER, VK_ICD_FILENAMES, ...), set before the
    /// worker loads EGL or the Vulkan loader.
    #[serde(default)]
    pub env: BTreeMap<String, String>,
    /// GL: the EGL device (EGL_EXT_device_enumeration) whose description contains this.
    #[serde(default)]
    pub device: Option<String>,
    /// wgpu: the adapter whose name contains this (case-insensitive).
    #[serde(default)]
    pub adapter: Option<String>,
    /// The driver the stack must report (see [`identify`]); another one is an error.
    #[serde(default)]
    pub driver: Option<String>,
    /// The expectations file, relative to the workspace (default `expectations/<name>.ron`).
    #[serde(default)]
    pub expectations: Option<String>,
    /// Debian packages that provide the stack, for "not available" messages.
    #[serde(default)]
    pub package: Option<String>,
}

/// Where Debian's chromium ships SwiftShader's Vulkan ICD.
pub const SWIFTSHADER_ICD: &str = "/usr/lib/chromium/vk_swiftshader_icd.json";

const MESA_GL: &str = "libegl-mesa0 libgl1-mesa-dri";
const MESA_VULKAN: &str = "mesa-vulkan-drivers libvulkan1";

impl Stack {
    /// A stack of `kind` named `name` that selects nothing: whatever the system gives.
    pub fn new(name: &str, kind: Kind) -> Stack {
        Stack {
            name: name.to_string(),
            kind,
            env: BTreeMap::new(),
            device: None,
            adapter: None,
            driver: None,
            expectations: None,
            package: None,
        }
    }

    fn builtin(name: &str, kind: Kind, env: &[(&str, &str)], driver: &str, package: &str) -> Stack {
        Stack {
            env: env
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
            driver: Some(driver.to_string()),
            package: Some(package.to_string()),
            ..Stack::new(name, kind)
        }
    }

    /// OpenGL on Mesa llvmpipe (EGL surfaceless, the default gallium driver).
    pub fn gl_llvmpipe() -> Stack {
        let env = [("GALLIUM_DRIVER", "llvmpipe")];
        Stack::builtin("gl-llvmpipe", Kind::Gl, &env, "llvmpipe", MESA_GL)
    }

    /// OpenGL on Mesa softpipe.
    pub fn gl_softpipe() -> Stack {
        let env = [("GALLIUM_DRIVER", "softpipe")];
        Stack::builtin("gl-softpipe", Kind::Gl, &env, "softpipe", MESA_GL)
    }

    /// OpenGL on Mesa zink over lavapipe.
    pub fn gl_zink() -> Stack {
        let env = [("LIBGL_ALWAYS_SOFTWARE", "1"), ("GALLIUM_DRIVER", "zink")];
        let package = "libegl-mesa0 libgl1-mesa-dri mesa-vulkan-drivers libvulkan1";
        Stack::builtin("gl-zink", Kind::Gl, &env, "zink", package)
    }

    /// wgpu on Vulkan, lavapipe's adapter.
    pub fn wgpu_vulkan() -> Stack {
        Stack {
            adapter: Some("llvmpipe".into()),
            ..Stack::builtin("wgpu-vulkan", Kind::Vulkan, &[], "lavapipe", MESA_VULKAN)
        }
    }

    /// wgpu on its GL backend (EGL, llvmpipe).
    pub fn wgpu_gl() -> Stack {
        let env = [("GALLIUM_DRIVER", "llvmpipe")];
        Stack::builtin("wgpu-gl", Kind::WgpuGl, &env, "llvmpipe", MESA_GL)
    }

    /// wgpu on Vulkan, Google's SwiftShader (the ICD Debian's chromium ships).
    pub fn wgpu_swiftshader() -> Stack {
        let env = [("VK_ICD_FILENAMES", SWIFTSHADER_ICD)];
        let kind = Kind::Vulkan;
        Stack::builtin("wgpu-swiftshader", kind, &env, "swiftshader", "chromium")
    }

    /// The named built-in stacks, the default set of a run.
    pub fn builtins() -> Vec<Stack> {
        vec![
            Stack::gl_llvmpipe(),
            Stack::gl_softpipe(),
            Stack::gl_zink(),
            Stack::wgpu_vulkan(),
            Stack::wgpu_gl(),
            Stack::wgpu_swiftshader(),
        ]
    }

    /// A built-in stack or a bare kind (`gl`, `vulkan`, `wgpu-gl`) by name.
    pub fn from_name(name: &str) -> Option<Stack> {
        Stack::builtins()
            .into_iter()
            .find(|s| s.name == name)
            .or_else(|| Kind::from_name(name).map(|k| Stack::new(name, k)))
    }

    /// The names [`Stack::from_name`] knows, for error messages.
    pub fn known_names() -> Vec<String> {
        let mut names: Vec<String> = Stack::builtins().into_iter().map(|s| s.name).collect();
        names.extend(Kind::ALL.iter().map(|k| k.name().to_string()));
        names
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// The Debian packages that provide the stack, or a hint for a user stack.
    pub fn package(&self) -> &str {
        self.package
            .as_deref()
            .unwrap_or("whatever provides the driver its variables select")
    }

    /// The definition as one line of RON, as the worker receives it.
    pub fn to_ron(&self) -> String {
        ron::to_string(self).unwrap_or_else(|e| format!("unserializable stack: {e}"))
    }

    /// A stack from its RON definition.
    pub fn from_ron(text: &str) -> Result<Stack, String> {
        ron::from_str(text).map_err(|e| format!("stack definition: {e}"))
    }

    /// What selected the driver, for reports: the variables, device and adapter.
    pub fn selection(&self) -> String {
        let mut parts: Vec<String> = self.env.iter().map(|(k, v)| format!("{k}={v}")).collect();
        if let Some(d) = &self.device {
            parts.push(format!("EGL device ~ {d}"));
        }
        if let Some(a) = &self.adapter {
            parts.push(format!("adapter ~ {a}"));
        }
        if parts.is_empty() {
            "nothing (the system's default driver)".into()
        } else {
            parts.join(" ")
        }
    }

    /// Refuses a backend whose driver is not the one the stack requires (a built-in stack on
    /// another driver would be judged under a name and profile that are not its own).
    pub fn check(&self, info: &crate::BackendInfo) -> Result<(), String> {
        let Some(wanted) = &self.driver else {
            return Ok(());
        };
        let found = identify(self.kind, info);
        if found == Some(wanted.as_str()) {
            return Ok(());
        }
        Err(format!(
            "{}: requires the {wanted} driver, but the driver reports renderer '{}', driver '{}' \
             ({}); define a stack of kind {} for it instead",
            self.name,
            info.renderer,
            info.driver,
            found.unwrap_or("a driver umbra has no model of"),
            self.kind.name()
        ))
    }
}

/// The driver a backend's report names: `llvmpipe`, `softpipe`, `zink`, `lavapipe` or
/// `swiftshader`; none for a driver umbra does not know.
pub fn identify(kind: Kind, info: &crate::BackendInfo) -> Option<&'static str> {
    let renderer = info.renderer.to_ascii_lowercase();
    let driver = info.driver.to_ascii_lowercase();
    match kind {
        // zink's renderer names the Vulkan driver under it ("zink (llvmpipe ...)").
        Kind::Gl | Kind::WgpuGl if renderer.starts_with("zink") => Some("zink"),
        Kind::Gl | Kind::WgpuGl if renderer.starts_with("softpipe") => Some("softpipe"),
        Kind::Gl | Kind::WgpuGl if renderer.starts_with("llvmpipe") => Some("llvmpipe"),
        // lavapipe's device is named llvmpipe; its VkDriverId name is "llvmpipe" too.
        Kind::Vulkan if driver == "llvmpipe" || renderer.starts_with("llvmpipe") => {
            Some("lavapipe")
        }
        Kind::Vulkan if renderer.contains("swiftshader") => Some("swiftshader"),
        _ => None,
    }
}
