//! EGL devices (EGL_EXT_device_enumeration, EGL_EXT_device_query): the list a stack's `device`
//! is matched against, and the platform display of the one chosen (EGL_EXT_platform_device).

use std::ffi::{c_char, c_void, CStr};

use khronos_egl as egl;

/// EGL_PLATFORM_DEVICE_EXT.
pub const PLATFORM_DEVICE: egl::Enum = 0x313F;
const EXTENSIONS: egl::Int = 0x3055;
const DRM_DEVICE_FILE: egl::Int = 0x3233;
const DRM_RENDER_NODE_FILE: egl::Int = 0x3377;

type QueryDevices = unsafe extern "system" fn(egl::Int, *mut *mut c_void, *mut egl::Int) -> u32;
type QueryDeviceString = unsafe extern "system" fn(*mut c_void, egl::Int) -> *const c_char;

/// One EGL device and how it describes itself.
pub struct Device {
    pub handle: *mut c_void,
    /// Its DRM device and render node files, or "software", and its extensions.
    pub description: String,
}

/// Every EGL device, or why they cannot be listed.
pub fn enumerate(egl: &super::context::Egl) -> Result<Vec<Device>, String> {
    let client = egl
        .query_string(None, egl::EXTENSIONS)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if !client.contains("EGL_EXT_device_enumeration") || !client.contains("EGL_EXT_platform_device")
    {
        return Err(format!(
            "EGL lacks EGL_EXT_device_enumeration or EGL_EXT_platform_device (client extensions: {client})"
        ));
    }
    let (Some(query), Some(string)) = (
        egl.get_proc_address("eglQueryDevicesEXT"),
        egl.get_proc_address("eglQueryDeviceStringEXT"),
    ) else {
        return Err("eglQueryDevicesEXT or eglQueryDeviceStringEXT is not loadable".into());
    };
    // SAFETY: the entry points have the signatures of EGL_EXT_device_enumeration and
    // EGL_EXT_device_query.
    let (query, string) = unsafe {
        (
            std::mem::transmute::<extern "system" fn(), QueryDevices>(query),
            std::mem::transmute::<extern "system" fn(), QueryDeviceString>(string),
        )
    };
    let mut count = 0;
    // SAFETY: a null list with size 0 asks for the count.
    if unsafe { query(0, std::ptr::null_mut(), &mut count) } == 0 {
        return Err("eglQueryDevicesEXT failed".into());
    }
    let mut handles = vec![std::ptr::null_mut(); count.max(0) as usize];
    // SAFETY: `handles` holds `count` entries.
    if unsafe { query(count, handles.as_mut_ptr(), &mut count) } == 0 {
        return Err("eglQueryDevicesEXT failed".into());
    }
    handles.truncate(count.max(0) as usize);
    let text = |h: *mut c_void, name| {
        // SAFETY: EGL returns a static NUL-terminated string or null.
        let p = unsafe { string(h, name) };
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    };
    Ok(handles
        .into_iter()
        .map(|h| {
            let extensions = text(h, EXTENSIONS).unwrap_or_default();
            let mut parts: Vec<String> = [DRM_DEVICE_FILE, DRM_RENDER_NODE_FILE]
                .into_iter()
                .filter_map(|n| text(h, n))
                .collect();
            if extensions.contains("EGL_MESA_device_software") {
                parts.push("software".into());
            }
            parts.push(format!("[{extensions}]"));
            Device {
                handle: h,
                description: parts.join(" "),
            }
        })
        .collect())
}

/// The device whose description contains `wanted`, or the list of what there is.
pub fn choose(devices: Vec<Device>, wanted: &str) -> Result<Device, String> {
    let listed: Vec<String> = devices.iter().map(|d| d.description.clone()).collect();
    let mut matching: Vec<Device> = devices
        .into_iter()
        .filter(|d| d.description.contains(wanted))
        .collect();
    match matching.len() {
        1 => Ok(matching.remove(0)),
        n => Err(format!(
            "{} EGL device matches '{wanted}' ({n} do); devices found: {}",
            if n == 0 { "no" } else { "more than one" },
            if listed.is_empty() {
                "none".to_string()
            } else {
                listed.join("; ")
            }
        )),
    }
}
