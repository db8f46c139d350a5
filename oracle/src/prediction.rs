//! What the oracle predicts for a scene: expected read-backs, GL diagnostics, lints and traces.

use std::borrow::Cow;

use umbra_cases::ir::{ChannelType, Diagnostic, Format, Observation, ReadBuffer};

use crate::lint::Lint;
use crate::model::Model;
use crate::store::{Aspect, Plane};

/// The expected content of one `ReadBack`.
#[derive(Debug, Clone)]
pub struct ExpectedReadback {
    pub command: usize,
    pub buffer: ReadBuffer,
    pub format: Format,
    pub plane: Plane,
    /// The read may also fail (the framebuffer may be incomplete): then no image comes back.
    pub optional: bool,
}

impl ExpectedReadback {
    /// What may be observed when the values are read `how`: stored values as they are; UNORM
    /// depth read by a shader as the binary32 values it samples (`convert::sample_unorm_depth`),
    /// a `Depth32f` plane.
    pub fn observed(&self, model: Model, how: Observation) -> Cow<'_, ExpectedReadback> {
        let bits = match (how, self.plane.aspect, self.plane.format.depth_type()) {
            (Observation::Sampled, Aspect::Depth, Some(ChannelType::Unorm(b))) => b,
            _ => return Cow::Borrowed(self),
        };
        let mut e = self.clone();
        e.plane.format = Format::Depth32f;
        for t in &mut e.plane.texels {
            for s in &mut t.alternatives {
                let (v, rules) = crate::convert::sample_unorm_depth(model, bits, s.value[0]);
                s.value[0] = v;
                t.rules = t.rules.union(rules);
            }
        }
        Cow::Owned(e)
    }
}

/// The diagnostic lists a command may produce (each alternative complete and in order).
#[derive(Debug, Clone, PartialEq)]
pub struct ExpectedDiagnostics {
    pub command: usize,
    pub alternatives: Vec<Vec<Diagnostic>>,
}

pub use crate::trace::TraceEvent;

/// Everything predicted for a scene.
#[derive(Debug, Clone, Default)]
pub struct Prediction {
    /// The model predicted for.
    pub model: Model,
    pub readbacks: Vec<ExpectedReadback>,
    /// Commands whose diagnostics are anything but "none"; every other command must report
    /// nothing.
    pub diagnostics: Vec<ExpectedDiagnostics>,
    pub lints: Vec<Lint>,
    /// Events at the traced pixels, when some were asked for.
    pub trace: Vec<TraceEvent>,
    /// Most texels the oracle held at once, after any command: its image planes' and the
    /// read-backs' (what `footprint::worst_case` bounds, at one alternative per texel).
    pub peak_texels: usize,
    /// Where framebuffer statuses are implementation-dependent: each world's prediction
    /// (worlds.rs), which `readbacks`, `diagnostics` and `trace` merge. An implementation's
    /// output must match one world (`verdict::judge`). Empty otherwise.
    pub worlds: Vec<Prediction>,
}

impl Prediction {
    /// World `world` of this prediction (`verdict::judged_world`), or the prediction itself.
    pub fn in_world(&self, world: Option<usize>) -> &Prediction {
        world.and_then(|i| self.worlds.get(i)).unwrap_or(self)
    }

    /// [`Prediction::in_world`], by value.
    pub fn into_world(mut self, world: Option<usize>) -> Prediction {
        match world {
            Some(i) if i < self.worlds.len() => self.worlds.swap_remove(i),
            _ => self,
        }
    }
}

impl Prediction {
    /// The diagnostic alternatives of command `i` (`[[]]` when it must report nothing).
    pub fn diagnostics_of(&self, i: usize) -> Vec<Vec<Diagnostic>> {
        self.diagnostics
            .iter()
            .find(|d| d.command == i)
            .map(|d| d.alternatives.clone())
            .unwrap_or_else(|| vec![vec![]])
    }
}

/// The texels of an exactly known plane, in the read-back representation of its format.
pub fn exact_texels(plane: &Plane) -> Option<umbra_cases::ir::Texels> {
    use umbra_cases::ir::{ChannelType, Texels};
    let channels = plane.channels();
    let mut values = Vec::with_capacity(plane.pixels() * channels);
    for t in plane.iter() {
        if !t.is_exact() {
            return None;
        }
        values.extend(t.alternatives[0].value[..channels].iter().map(|r| r.lo));
    }
    let ty = match plane.aspect {
        crate::store::Aspect::Color => plane.format.color_type(),
        crate::store::Aspect::Depth => plane.format.depth_type(),
        crate::store::Aspect::Stencil => {
            return Some(Texels::Stencil(values.iter().map(|v| *v as u8).collect()))
        }
    };
    Some(match ty {
        Some(ChannelType::Unorm(_)) => Texels::Unorm(values.iter().map(|v| *v as u32).collect()),
        Some(ChannelType::Snorm(_)) => Texels::Snorm(values.iter().map(|v| *v as i32).collect()),
        _ => Texels::Float(values.iter().map(|v| *v as f32).collect()),
    })
}

impl Prediction {
    /// This prediction as an implementation's output, when every value is exact (a driver
    /// profile's); `None` when some texel is open.
    pub fn as_run_output(&self) -> Option<umbra_cases::ir::RunOutput> {
        let mut out = umbra_cases::ir::RunOutput::default();
        for r in &self.readbacks {
            out.readbacks.push(umbra_cases::ir::Readback {
                command: r.command,
                buffer: r.buffer,
                format: r.format,
                image: umbra_cases::ir::Image {
                    width: r.plane.width,
                    height: r.plane.height,
                    channels: r.plane.channels() as u8,
                    texels: exact_texels(&r.plane)?,
                },
                observed: umbra_cases::ir::Observation::Stored,
            });
        }
        for d in &self.diagnostics {
            for diag in d.alternatives.first()? {
                out.diagnostics.push((d.command, diag.clone()));
            }
        }
        Some(out)
    }
}
