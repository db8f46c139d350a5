//! Which oracle models judge a stack: the spec under the stack's API, and the profile of the
//! driver the backend reports (none for a driver umbra has no model of, never a borrowed one).

use umbra_backends::{identify, BackendInfo, Kind, Stack};
use umbra_oracle::{Api, Driver, Model};

/// The API whose rules a stack follows where GL and Vulkan differ.
pub fn api(stack: &Stack) -> Api {
    if stack.kind.is_wgpu() {
        Api::Vulkan
    } else {
        Api::Gl
    }
}

/// Spec mode under the stack's API: the conformance verdict.
pub fn spec_model(stack: &Stack) -> Model {
    Model::spec(api(stack))
}

/// The profile modelling `driver` (an [`identify`] name) on a stack of `kind`: llvmpipe on GL
/// and through wgpu's GL backend, softpipe and zink on GL, lavapipe through wgpu's Vulkan.
pub fn profile_for(kind: Kind, driver: &str) -> Option<Driver> {
    match (kind, driver) {
        (Kind::Gl | Kind::WgpuGl, "llvmpipe") => Some(Driver::Llvmpipe),
        (Kind::Gl, "softpipe") => Some(Driver::Softpipe),
        (Kind::Gl, "zink") => Some(Driver::Zink),
        (Kind::Vulkan, "lavapipe") => Some(Driver::Lavapipe),
        _ => None,
    }
}

fn profile(stack: &Stack, driver: Option<Driver>) -> Option<Model> {
    driver.map(|d| Model {
        api: api(stack),
        ..Model::profile(d)
    })
}

/// The profile of the driver a stack requires (a built-in's), before any backend opens.
pub fn profile_model(stack: &Stack) -> Option<Model> {
    let driver = stack.driver.as_deref()?;
    profile(stack, profile_for(stack.kind, driver))
}

/// The profile of the driver the backend reports.
pub fn reported_profile(info: &BackendInfo) -> Option<Model> {
    let driver = identify(info.stack.kind, info)?;
    profile(&info.stack, profile_for(info.stack.kind, driver))
}

/// A profile's name in reports; "none" when the driver has none.
pub fn profile_name(model: Option<Model>) -> &'static str {
    match model.and_then(|m| m.driver()) {
        Some(Driver::Llvmpipe) => "llvmpipe",
        Some(Driver::Softpipe) => "softpipe",
        Some(Driver::Zink) => "zink",
        Some(Driver::Lavapipe) => "lavapipe",
        None => "none",
    }
}

/// How one stack's cases are judged: its report column, the spec model and its profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Judging {
    pub column: String,
    pub spec: Model,
    pub profile: Option<Model>,
}

impl Judging {
    /// The models of the stack whose backend reported `info`.
    pub fn of(info: &BackendInfo) -> Judging {
        Judging {
            column: info.stack.name().to_string(),
            spec: spec_model(&info.stack),
            profile: reported_profile(info),
        }
    }

    /// The models of a stack by its definition alone (a built-in's required driver).
    pub fn expected(stack: &Stack) -> Judging {
        Judging {
            column: stack.name().to_string(),
            spec: spec_model(stack),
            profile: profile_model(stack),
        }
    }
}
