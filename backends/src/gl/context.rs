//! The EGL side: libEGL loaded at run time, Mesa's surfaceless platform, one OpenGL core
//! context, and pbuffers (the default framebuffer) cached by size.

use std::collections::HashMap;
use std::ffi::c_void;

use khronos_egl as egl;

use super::device;
use crate::Stack;

/// EGL_PLATFORM_SURFACELESS_MESA (EGL_MESA_platform_surfaceless).
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

pub type Egl = egl::DynamicInstance<egl::EGL1_5>;

/// A current OpenGL context on a surfaceless EGL display.
pub struct Context {
    egl: Egl,
    display: egl::Display,
    config: egl::Config,
    context: egl::Context,
    pbuffers: HashMap<(u32, u32), egl::Surface>,
    /// The platform and device the display is on.
    display_kind: String,
}

impl Context {
    /// Loads libEGL.so.1, opens the surfaceless display (or the stack's EGL device) and
    /// creates an OpenGL 3.3 (or later) core context with an RGBA8 / D24 / S8 pbuffer config.
    /// Errors name the stack's package.
    pub fn open(stack: &Stack) -> Result<Context, String> {
        let fail = |what: String| {
            format!(
                "{}: {what} (the stack is provided by the Debian packages: {})",
                stack.name(),
                stack.package()
            )
        };
        // SAFETY: libEGL.so.1 is the system's EGL implementation.
        let egl = unsafe { Egl::load_required_from_filename("libEGL.so.1") }
            .map_err(|e| fail(format!("cannot load libEGL.so.1 with EGL 1.5: {e}")))?;
        let (platform, native, display_kind) = match &stack.device {
            None => (
                PLATFORM_SURFACELESS_MESA,
                egl::DEFAULT_DISPLAY,
                "surfaceless".to_string(),
            ),
            Some(wanted) => {
                let d = device::choose(device::enumerate(&egl).map_err(fail)?, wanted)
                    .map_err(|e| format!("{}: {e}", stack.name()))?;
                (
                    device::PLATFORM_DEVICE,
                    d.handle,
                    format!("device {}", d.description),
                )
            }
        };
        // SAFETY: the surfaceless platform takes no native display; the device platform takes
        // a device EGL enumerated.
        let display = unsafe { egl.get_platform_display(platform, native, &[egl::ATTRIB_NONE]) }
            .map_err(|e| fail(format!("eglGetPlatformDisplay({display_kind}): {e}")))?;
        egl.initialize(display)
            .map_err(|e| fail(format!("eglInitialize: {e}")))?;
        let config = choose_config(&egl, display).map_err(fail)?;
        egl.bind_api(egl::OPENGL_API)
            .map_err(|e| fail(format!("eglBindAPI(OPENGL): {e}")))?;
        let attributes = [
            egl::CONTEXT_MAJOR_VERSION,
            3,
            egl::CONTEXT_MINOR_VERSION,
            3,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
            egl::NONE,
        ];
        let context = egl
            .create_context(display, config, None, &attributes)
            .map_err(|e| fail(format!("eglCreateContext(OpenGL 3.3 core): {e}")))?;
        let mut ctx = Context {
            egl,
            display,
            config,
            context,
            pbuffers: HashMap::new(),
            display_kind,
        };
        ctx.make_current(1, 1).map_err(fail)?;
        Ok(ctx)
    }

    /// Makes the context current on the cached pbuffer of this size, creating it if needed.
    pub fn make_current(&mut self, width: u32, height: u32) -> Result<(), String> {
        let surface = match self.pbuffers.get(&(width, height)) {
            Some(s) => *s,
            None => {
                let attributes = [
                    egl::WIDTH,
                    width as i32,
                    egl::HEIGHT,
                    height as i32,
                    egl::NONE,
                ];
                let s = self
                    .egl
                    .create_pbuffer_surface(self.display, self.config, &attributes)
                    .map_err(|e| format!("eglCreatePbufferSurface({width}x{height}): {e}"))?;
                self.pbuffers.insert((width, height), s);
                s
            }
        };
        self.egl
            .make_current(
                self.display,
                Some(surface),
                Some(surface),
                Some(self.context),
            )
            .map_err(|e| format!("eglMakeCurrent({width}x{height} pbuffer): {e}"))
    }

    /// The EGL platform and device of the display, for reports.
    pub fn display_kind(&self) -> &str {
        &self.display_kind
    }

    /// The address of a GL entry point, null when the implementation has none.
    pub fn proc_address(&self, name: &str) -> *const c_void {
        self.egl
            .get_proc_address(name)
            .map_or(std::ptr::null(), |f| f as *const c_void)
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        for (_, s) in self.pbuffers.drain() {
            let _ = self.egl.destroy_surface(self.display, s);
        }
        let _ = self.egl.destroy_context(self.display, self.context);
        let _ = self.egl.terminate(self.display);
    }
}

/// The config with exactly 8-bit RGBA, 24-bit depth and 8-bit stencil that supports pbuffers
/// and OpenGL (EGL's own sort would prefer deeper colour).
fn choose_config(egl: &Egl, display: egl::Display) -> Result<egl::Config, String> {
    let wanted = [
        (egl::RED_SIZE, 8),
        (egl::GREEN_SIZE, 8),
        (egl::BLUE_SIZE, 8),
        (egl::ALPHA_SIZE, 8),
        (egl::DEPTH_SIZE, 24),
        (egl::STENCIL_SIZE, 8),
    ];
    let mut attributes = vec![
        egl::SURFACE_TYPE,
        egl::PBUFFER_BIT,
        egl::RENDERABLE_TYPE,
        egl::OPENGL_BIT,
    ];
    for (a, v) in wanted {
        attributes.extend([a, v]);
    }
    attributes.push(egl::NONE);
    let mut configs = Vec::with_capacity(64);
    egl.choose_config(display, &attributes, &mut configs)
        .map_err(|e| format!("eglChooseConfig: {e}"))?;
    configs
        .into_iter()
        .find(|&c| {
            wanted
                .iter()
                .all(|&(a, v)| egl.get_config_attrib(display, c, a) == Ok(v))
        })
        .ok_or_else(|| "no EGL config with RGBA8, depth 24, stencil 8, pbuffer and OpenGL".into())
}
