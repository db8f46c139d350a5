//! What the oracle predicts for: the spec (every allowed value) or one named driver (bit-exact),
//! under GL or Vulkan semantics.

use serde::{Deserialize, Serialize};

use crate::driver_bug::{DriverBug, DriverBugs};

/// A named implementation modelled bit for bit (the facts and their measurements: docs/drivers.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Driver {
    /// Mesa llvmpipe (GL).
    Llvmpipe,
    /// Mesa softpipe (GL).
    Softpipe,
    /// Mesa zink over lavapipe (GL).
    Zink,
    /// Mesa lavapipe as seen through wgpu (Vulkan).
    Lavapipe,
}

impl Driver {
    /// Whether the driver runs llvmpipe's JIT (gallivm): llvmpipe, and lavapipe under zink or
    /// wgpu.
    pub fn is_gallivm(self) -> bool {
        matches!(self, Driver::Llvmpipe | Driver::Zink | Driver::Lavapipe)
    }
}

/// Which API's rules apply where GL and Vulkan differ (the stencil reference, for one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Api {
    Gl,
    Vulkan,
}

/// Spec mode or a driver profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mode {
    /// Every value the spec allows.
    Spec,
    /// The named driver's value.
    Profile(Driver),
}

/// The target of a prediction (by default GL spec mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Model {
    pub mode: Mode,
    pub api: Api,
    /// Modelled driver bugs predicted as fixed (driver_bug.rs): a profile's counterfactual.
    /// Empty for every prediction a verdict is made against.
    #[serde(default, skip_serializing_if = "DriverBugs::is_empty")]
    pub fixed: DriverBugs,
}

impl Default for Model {
    fn default() -> Model {
        Model::GL_SPEC
    }
}

impl Model {
    /// GL spec mode.
    pub const GL_SPEC: Model = Model {
        mode: Mode::Spec,
        api: Api::Gl,
        fixed: DriverBugs::NONE,
    };

    /// Spec mode under `api`.
    pub const fn spec(api: Api) -> Model {
        Model {
            mode: Mode::Spec,
            api,
            fixed: DriverBugs::NONE,
        }
    }

    /// The profile of a driver under the API it is reached through.
    pub const fn profile(driver: Driver) -> Model {
        let api = match driver {
            Driver::Lavapipe => Api::Vulkan,
            _ => Api::Gl,
        };
        Model {
            mode: Mode::Profile(driver),
            api,
            fixed: DriverBugs::NONE,
        }
    }

    /// This model with `bugs` predicted as fixed as well.
    pub fn fixing(self, bugs: DriverBugs) -> Model {
        Model {
            fixed: bugs.iter().fold(self.fixed, DriverBugs::with),
            ..self
        }
    }

    /// Whether the prediction takes the path of driver bug `bug`: its profile models it and
    /// it is not predicted as fixed.
    pub fn has(self, bug: DriverBug) -> bool {
        bug.modelled_by(self) && !self.fixed.contains(bug)
    }

    /// Whether the profile models `bug` and predicts it as fixed.
    pub fn fixes(self, bug: DriverBug) -> bool {
        bug.modelled_by(self) && self.fixed.contains(bug)
    }

    /// The driver, in profile mode.
    pub fn driver(self) -> Option<Driver> {
        match self.mode {
            Mode::Spec => None,
            Mode::Profile(d) => Some(d),
        }
    }

    pub fn is_spec(self) -> bool {
        self.mode == Mode::Spec
    }

    /// The names [`Model::from_name`] accepts, as the command line spells them.
    pub const NAMES: [&'static str; 5] = ["spec", "llvmpipe", "softpipe", "zink", "lavapipe"];

    /// GL spec mode (`spec`) or a driver's profile under its API, by name.
    pub fn from_name(name: &str) -> Option<Model> {
        let driver = match name {
            "spec" => return Some(Model::GL_SPEC),
            "llvmpipe" => Driver::Llvmpipe,
            "softpipe" => Driver::Softpipe,
            "zink" => Driver::Zink,
            "lavapipe" => Driver::Lavapipe,
            _ => return None,
        };
        Some(Model::profile(driver))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_is_a_distinct_model() {
        let models: Vec<Model> = Model::NAMES
            .iter()
            .map(|n| Model::from_name(n).unwrap_or_else(|| panic!("{n}")))
            .collect();
        assert_eq!(models[0], Model::GL_SPEC);
        assert_eq!(models[4], Model::profile(Driver::Lavapipe));
        assert_eq!(models[4].api, Api::Vulkan);
        for (i, a) in models.iter().enumerate() {
            assert!(models[i + 1..].iter().all(|b| b != a), "{a:?} twice");
        }
        assert_eq!(Model::from_name("gl-llvmpipe"), None);
    }
}
