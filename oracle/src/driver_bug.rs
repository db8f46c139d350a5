//! The driver bugs the profiles model, each with the conforming path a profile takes when the
//! bug is predicted as fixed ([`crate::Model::fixed`]): what the driver would give without it.
//! A failure whose profile prediction conforms once a bug is fixed is that bug, in whatever
//! command it shows (the harness's attribution: README, "How a case is judged").

use serde::{Deserialize, Serialize};

use crate::model::{Api, Driver, Model};

/// One modelled driver bug (the measurements: docs/drivers.md), written by its
/// [`DriverBug::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "&'static str")]
pub enum DriverBug {
    /// llvmpipe's setup drops a draw of three triangles whose last has zero height
    /// (clip.rs `gallivm_drops_draw`). Fixed: the draw is rasterized (GL 4.6 §14.6.1).
    GallivmDrawShortcut,
    /// Mesa clips a blit's source to the read framebuffer's intersection of every attachment
    /// (blit.rs). Fixed: the source buffers' intersection (GL 4.6 §18.3.1).
    MesaBlitReadClip,
    /// zink passes the blend constant only when the blend state changes (constant_latch.rs).
    /// Fixed: every draw blends with the current colour (GL 4.6 §17.3.6.2).
    ZinkConstantLatch,
    /// softpipe's tile cache holds what it writes and blends with what it holds
    /// (tile_cache.rs). Fixed: every blend reads the stored value (GL 4.6 §17.3.6).
    SoftpipeTileCache,
    /// softpipe and zink blend RGB32F as RGBX with SRC_ALPHA_SATURATE as ZERO (blend.rs).
    /// Fixed: the factor of GL 4.6 §17.3.6.1.
    RgbxSaturateAsZero,
    /// llvmpipe and zink blend SNORM8 in 8-bit integers (blend/snorm.rs `gallivm_gl`). Fixed:
    /// the float path with source, destination, factors and result clamped to [-1, 1]
    /// (GL 4.6 §17.3.6.1), the constant kept (§17.3.6.5).
    GallivmSnormBlend,
    /// softpipe clamps an SNORM source, constant and result to [0, 1] in its blend path
    /// (blend/snorm.rs `softpipe`). Fixed: as [`DriverBug::GallivmSnormBlend`], then
    /// softpipe's own SNORM conversion.
    SoftpipeSnormBlend,
    /// The gallivm drivers convert a colour to SNORM without clamping it to [-1, 1] first
    /// (convert.rs `snorm_gallivm`). Fixed: clamped first (GL 4.6 §17.3.8).
    GallivmSnormConversion,
}

impl DriverBug {
    pub const ALL: [DriverBug; 8] = [
        DriverBug::GallivmDrawShortcut,
        DriverBug::MesaBlitReadClip,
        DriverBug::ZinkConstantLatch,
        DriverBug::SoftpipeTileCache,
        DriverBug::RgbxSaturateAsZero,
        DriverBug::GallivmSnormBlend,
        DriverBug::SoftpipeSnormBlend,
        DriverBug::GallivmSnormConversion,
    ];

    /// The name expectations files use (`model: "gallivm-draw-shortcut"`).
    pub fn name(self) -> &'static str {
        match self {
            DriverBug::GallivmDrawShortcut => "gallivm-draw-shortcut",
            DriverBug::MesaBlitReadClip => "mesa-blit-read-clip",
            DriverBug::ZinkConstantLatch => "zink-constant-latch",
            DriverBug::SoftpipeTileCache => "softpipe-tile-cache",
            DriverBug::RgbxSaturateAsZero => "rgbx-saturate-as-zero",
            DriverBug::GallivmSnormBlend => "gallivm-snorm8-blend",
            DriverBug::SoftpipeSnormBlend => "softpipe-snorm-blend",
            DriverBug::GallivmSnormConversion => "gallivm-snorm-conversion",
        }
    }

    pub fn from_name(name: &str) -> Option<DriverBug> {
        DriverBug::ALL.into_iter().find(|b| b.name() == name)
    }

    fn bit(self) -> u16 {
        1 << self as u16
    }

    /// Whether the profile of `model` models this bug (spec mode models none).
    pub fn modelled_by(self, model: Model) -> bool {
        let Some(driver) = model.driver() else {
            return false;
        };
        use Driver::*;
        match self {
            DriverBug::GallivmDrawShortcut => driver != Softpipe,
            DriverBug::MesaBlitReadClip => model.api == Api::Gl,
            DriverBug::ZinkConstantLatch => driver == Zink,
            DriverBug::SoftpipeTileCache | DriverBug::SoftpipeSnormBlend => driver == Softpipe,
            DriverBug::RgbxSaturateAsZero => matches!(driver, Softpipe | Zink),
            DriverBug::GallivmSnormBlend => matches!(driver, Llvmpipe | Zink),
            DriverBug::GallivmSnormConversion => driver.is_gallivm(),
        }
    }

    /// The bugs the profile of `model` models.
    pub fn of(model: Model) -> impl Iterator<Item = DriverBug> {
        DriverBug::ALL
            .into_iter()
            .filter(move |b| b.modelled_by(model))
    }
}

impl TryFrom<String> for DriverBug {
    type Error = String;

    fn try_from(name: String) -> Result<DriverBug, String> {
        DriverBug::from_name(&name).ok_or_else(|| {
            let names: Vec<&str> = DriverBug::ALL.iter().map(|b| b.name()).collect();
            format!(
                "{name:?} is no modelled driver bug (one of {})",
                names.join(", ")
            )
        })
    }
}

impl From<DriverBug> for &'static str {
    fn from(bug: DriverBug) -> &'static str {
        bug.name()
    }
}

impl std::fmt::Display for DriverBug {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of [`DriverBug`]s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct DriverBugs(u16);

impl DriverBugs {
    pub const NONE: DriverBugs = DriverBugs(0);

    pub fn one(bug: DriverBug) -> DriverBugs {
        DriverBugs(bug.bit())
    }

    pub fn with(self, bug: DriverBug) -> DriverBugs {
        DriverBugs(self.0 | bug.bit())
    }

    pub fn contains(self, bug: DriverBug) -> bool {
        self.0 & bug.bit() != 0
    }

    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }

    pub fn iter(self) -> impl Iterator<Item = DriverBug> {
        DriverBug::ALL
            .into_iter()
            .filter(move |b| self.contains(*b))
    }
}

impl FromIterator<DriverBug> for DriverBugs {
    fn from_iter<I: IntoIterator<Item = DriverBug>>(bugs: I) -> DriverBugs {
        bugs.into_iter().fold(DriverBugs::NONE, DriverBugs::with)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bug_has_its_own_name_and_bit() {
        for (i, a) in DriverBug::ALL.iter().enumerate() {
            assert_eq!(DriverBug::from_name(a.name()), Some(*a));
            assert_eq!(a.to_string(), a.name());
            let one = DriverBugs::one(*a);
            assert_eq!(one.iter().collect::<Vec<_>>(), vec![*a]);
            assert!(!one.is_empty() && one.with(*a) == one, "{a} twice is {a}");
            for b in &DriverBug::ALL[i + 1..] {
                assert_ne!(a.name(), b.name());
                assert!(!one.contains(*b), "{a} and {b} share a bit");
            }
        }
        assert_eq!(DriverBug::from_name("gallivm"), None);
        assert!(DriverBugs::NONE.is_empty() && DriverBugs::default() == DriverBugs::NONE);
        let all: DriverBugs = DriverBug::ALL.into_iter().collect();
        assert_eq!(all.iter().count(), DriverBug::ALL.len());
    }

    #[test]
    fn spec_mode_models_no_bug_and_every_bug_is_some_profiles() {
        assert_eq!(DriverBug::of(Model::GL_SPEC).count(), 0);
        for bug in DriverBug::ALL {
            let drivers = [
                Driver::Llvmpipe,
                Driver::Softpipe,
                Driver::Zink,
                Driver::Lavapipe,
            ];
            assert!(
                drivers.iter().any(|d| bug.modelled_by(Model::profile(*d))),
                "{bug}"
            );
        }
        let softpipe = Model::profile(Driver::Softpipe);
        assert_eq!(
            DriverBug::of(softpipe).collect::<Vec<_>>(),
            vec![
                DriverBug::MesaBlitReadClip,
                DriverBug::SoftpipeTileCache,
                DriverBug::RgbxSaturateAsZero,
                DriverBug::SoftpipeSnormBlend,
            ]
        );
        let name: &str = DriverBug::GallivmSnormBlend.into();
        assert_eq!(name, "gallivm-snorm8-blend");
    }
}
