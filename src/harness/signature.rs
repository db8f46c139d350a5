//! What a failure is, independent of where it was found: for every differing texel the kind of
//! command that decided it, the pipeline stage and spec rule of that decision, the read-back
//! buffer and format, and the channels that differ (the shape, not the values). Known failures
//! are matched by it (`expectations`), and the fuzzer de-duplicates findings by it.

use std::fmt;

use serde::{Deserialize, Serialize};
use umbra_cases::ir::{Command, ReadBuffer, RunOutput, Scene};
use umbra_oracle::prediction::ExpectedReadback;
use umbra_oracle::store::{Aspect, Plane};
use umbra_oracle::verdict::texel_values;
use umbra_oracle::{Model, Prediction};

/// Differing texels traced per read-back and channel shape, spread evenly over them: tracing is a
/// prediction each, and the texels of one shape almost always share their cause.
pub const TRACED_PER_SHAPE: usize = 8;

/// One kind of difference: what a set of differing texels (or a diagnostics mismatch) has in
/// common. Displayed as `Draw/blend/§17.3.6 Color Rgba8 [rgb]`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Part {
    /// The command that decided the texels: `Draw`, `Clear`, `Blit`, `GenerateMipmap`, or
    /// `ReadBack` when nothing before the read-back wrote them.
    pub command: String,
    /// The pipeline stage of that decision: stencil, depth, blend, output, clear, blit, mipmap,
    /// readback or diagnostics.
    pub stage: String,
    /// The section of the spec that decides the stage.
    pub rule: String,
    /// The read-back buffer (`Color`, `Depth`, `Stencil`; empty for diagnostics).
    pub buffer: String,
    /// The read-back format (empty for diagnostics).
    pub format: String,
    /// The channels that differ: a subset of `rgba`, `d` or `s`.
    pub channels: String,
}

impl Part {
    /// The part without its channels: `Draw/blend/§17.3.6 Color Rgba8`.
    pub fn head(&self) -> String {
        let stage = format!("{}/{}/{}", self.command, self.stage, self.rule);
        if self.buffer.is_empty() {
            stage
        } else {
            format!("{stage} {} {}", self.buffer, self.format)
        }
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.head())?;
        if !self.buffer.is_empty() {
            write!(f, " [{}]", self.channels)?;
        }
        Ok(())
    }
}

/// A part and what is known of its texels.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Observed {
    pub part: Part,
    /// Differing texels of this shape (traced or not).
    pub texels: usize,
    /// The driver profile predicts every one of them exactly: the bug is the profile's model.
    pub profile_predicts: bool,
}

/// The signature of a failure: its parts, sorted, one per kind of difference.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Signature {
    pub parts: Vec<Observed>,
}

impl Signature {
    /// The parts as their display texts (what expectations files list).
    pub fn texts(&self) -> Vec<String> {
        self.parts.iter().map(|o| o.part.to_string()).collect()
    }

    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }
}

impl fmt::Display for Signature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.texts().join(" + "))
    }
}

/// The signature of `out` judged against `spec` (a failing verdict): every differing texel of
/// every read-back, grouped by channel shape and traced (up to [`TRACED_PER_SHAPE`] each), and
/// one part per other problem of the verdict (`problems`: diagnostics that differ, a missing or
/// misshapen read-back). `profile` is the driver profile's prediction, when the stack has one.
pub fn compute(
    scene: &Scene,
    spec: &Prediction,
    profile: Option<&Prediction>,
    out: &RunOutput,
    problems: &[String],
    trace: &dyn Fn(u32, u32) -> Option<Prediction>,
) -> Signature {
    let mut parts: Vec<Observed> = Vec::new();
    let mut add = |part: Part, texels: usize, predicted: bool| match parts
        .iter_mut()
        .find(|o| o.part == part)
    {
        Some(o) => {
            o.texels += texels;
            o.profile_predicts &= predicted;
        }
        None => parts.push(Observed {
            part,
            texels,
            profile_predicts: predicted,
        }),
    };
    for e in &spec.readbacks {
        let Some(a) = out.readbacks.iter().find(|r| r.command == e.command) else {
            continue;
        };
        let e = e.observed(spec.model, a.observed);
        let values = texel_values(&a.image.texels);
        let profile_plane = profile.and_then(|p| {
            p.readbacks
                .iter()
                .find(|r| r.command == e.command)
                .map(|r| r.observed(p.model, a.observed).into_owned().plane)
        });
        for (channels, texels) in differing_by_shape(&e, &values) {
            let predicted = |&(x, y): &(u32, u32)| {
                profile_plane
                    .as_ref()
                    .is_some_and(|p| admits(p, x, y, &values, e.plane.channels()))
            };
            let all_predicted = texels.iter().all(predicted);
            let step = texels.len().div_ceil(TRACED_PER_SHAPE).max(1);
            let traced: Vec<&(u32, u32)> = texels.iter().step_by(step).collect();
            // Every traced texel's decision is a part; the untraced ones are counted with the
            // first traced texel's.
            for (n, &&(x, y)) in traced.iter().enumerate() {
                let decided = deciding(scene, e.command, (x, y), trace(x, y).as_ref());
                let part = Part {
                    command: decided.0,
                    stage: decided.1.into(),
                    rule: decided.2.into(),
                    buffer: format!("{:?}", e.buffer),
                    format: format!("{:?}", e.format),
                    channels: channels.clone(),
                };
                let count = if n == 0 {
                    texels.len() - (traced.len() - 1)
                } else {
                    1
                };
                add(part, count, all_predicted);
            }
        }
    }
    for problem in problems {
        let (command, stage, rule) = problem_part(scene, problem);
        let part = Part {
            command: command.into(),
            stage: stage.into(),
            rule: rule.into(),
            buffer: String::new(),
            format: String::new(),
            channels: String::new(),
        };
        add(part, 0, false);
    }
    parts.sort_by(|a, b| a.part.cmp(&b.part));
    Signature { parts }
}

/// The command kind, stage and rule of a verdict problem (`command N: ...`): differing
/// diagnostics (GL 4.6 §2.3.1, errors), or a read-back missing, misshapen or unexpected (§18.2).
fn problem_part(scene: &Scene, problem: &str) -> (&'static str, &'static str, &'static str) {
    let command = problem
        .strip_prefix("command ")
        .and_then(|r| r.split(':').next())
        .and_then(|n| n.parse::<usize>().ok())
        .and_then(|i| scene.commands.get(i))
        .map(kind)
        .unwrap_or("Scene");
    if problem.contains(": diagnostics ") {
        (command, "diagnostics", "§2.3.1")
    } else {
        (command, "readback", "§18.2")
    }
}

/// The differing texels of a read-back grouped by the channels that differ, in the order the
/// shapes are first met; texels in row order.
fn differing_by_shape(e: &ExpectedReadback, values: &[f64]) -> Vec<(String, Vec<(u32, u32)>)> {
    let plane = &e.plane;
    let channels = plane.channels();
    let mut shapes: Vec<(String, Vec<(u32, u32)>)> = Vec::new();
    if values.len() != plane.pixels() * channels {
        return shapes;
    }
    for y in 0..plane.height {
        for x in 0..plane.width {
            let i = (y * plane.width + x) as usize * channels;
            let got = &values[i..i + channels];
            let texel = plane.texel(x, y);
            if texel.admits(got, channels) {
                continue;
            }
            // A channel differs when no allowed value has it; a texel whose channels are each
            // allowed but not together differs in all of them.
            let mut differ: Vec<usize> = (0..channels)
                .filter(|&c| {
                    !texel
                        .alternatives
                        .iter()
                        .any(|s| s.value[c].contains(got[c]))
                })
                .collect();
            if differ.is_empty() {
                differ = (0..channels).collect();
            }
            let shape = channel_names(plane.aspect, &differ);
            match shapes.iter_mut().find(|(s, _)| *s == shape) {
                Some((_, t)) => t.push((x, y)),
                None => shapes.push((shape, vec![(x, y)])),
            }
        }
    }
    shapes
}

fn channel_names(aspect: Aspect, channels: &[usize]) -> String {
    match aspect {
        Aspect::Color => channels.iter().map(|&c| ['r', 'g', 'b', 'a'][c]).collect(),
        Aspect::Depth => "d".into(),
        Aspect::Stencil => "s".into(),
    }
}

fn admits(plane: &Plane, x: u32, y: u32, values: &[f64], channels: usize) -> bool {
    if x >= plane.width || y >= plane.height || plane.channels() != channels {
        return false;
    }
    let i = (y * plane.width + x) as usize * channels;
    plane.texel(x, y).admits(&values[i..i + channels], channels)
}

/// The command kind, stage and rule that decided texel `(x, y)` of the read-back at
/// `readback`: the last command before it that wrote the pixel by `traced` (the explain
/// trace at the pixel: draws and clears), or the last blit into a rectangle holding it, or the
/// last mipmap generation, whichever is later.
fn deciding(
    scene: &Scene,
    readback: usize,
    (x, y): (u32, u32),
    traced: Option<&Prediction>,
) -> (String, &'static str, &'static str) {
    let buffer = match scene.commands.get(readback) {
        Some(Command::ReadBack(b)) => *b,
        _ => ReadBuffer::Color,
    };
    let event = traced.and_then(|p| p.trace.iter().rev().find(|e| e.command < readback));
    let untraced = (0..readback).rev().find(|&i| match &scene.commands[i] {
        Command::Blit(b) => contains(b.dst, x, y),
        Command::GenerateMipmap(_) => true,
        _ => false,
    });
    let at = match (event, untraced) {
        (Some(e), Some(u)) if u > e.command => Decided::Untraced(u),
        (Some(e), _) => Decided::Traced(e.command, &e.text),
        (None, Some(u)) => Decided::Untraced(u),
        (None, None) => return ("ReadBack".into(), "readback", "§18.2"),
    };
    let (index, text) = match at {
        Decided::Traced(i, t) => (i, t.as_str()),
        Decided::Untraced(i) => (i, ""),
    };
    let command = &scene.commands[index];
    let (stage, rule) = match command {
        Command::Draw(_) => draw_stage(scene, index, buffer, text),
        Command::Clear(_) | Command::ClearColorBuffer { .. } => ("clear", "§17.4.3"),
        Command::Blit(_) => ("blit", "§18.3.1"),
        Command::GenerateMipmap(_) => ("mipmap", "§8.14.4"),
        _ => ("state", "§17.3"),
    };
    (kind(command).into(), stage, rule)
}

enum Decided<'a> {
    Traced(usize, &'a String),
    Untraced(usize),
}

/// The stage of a draw that decided a texel, from its trace at the pixel: a test the spec says
/// rejects the fragment, else blending (when enabled) or the colour output's conversion. (A
/// coverage the spec leaves open is no stage of its own: the value written decides.)
fn draw_stage(
    scene: &Scene,
    index: usize,
    buffer: ReadBuffer,
    text: &str,
) -> (&'static str, &'static str) {
    let rejected_by = |test: &str| {
        text.split("; ")
            .any(|n| n.starts_with(test) && n.contains("-> fail"))
    };
    match buffer {
        ReadBuffer::Stencil => return ("stencil", "§17.3.3"),
        ReadBuffer::Depth if rejected_by("stencil") => return ("stencil", "§17.3.3"),
        ReadBuffer::Depth => return ("depth", "§17.3.4"),
        ReadBuffer::Color => {}
    }
    if rejected_by("stencil") {
        ("stencil", "§17.3.3")
    } else if rejected_by("depth") {
        ("depth", "§17.3.4")
    } else if blending(scene, index) {
        ("blend", "§17.3.6")
    } else {
        ("output", "§17.3.8")
    }
}

/// Blending is enabled on some draw buffer when command `index` runs.
fn blending(scene: &Scene, index: usize) -> bool {
    let mut enabled = [false; 8];
    for c in &scene.commands[..index] {
        if let Command::Blend { draw_buffer, state } = c {
            match draw_buffer {
                Some(i) => {
                    if let Some(e) = enabled.get_mut(*i as usize) {
                        *e = state.enabled;
                    }
                }
                None => enabled = [state.enabled; 8],
            }
        }
    }
    enabled.iter().any(|e| *e)
}

fn contains([x0, y0, x1, y1]: [i32; 4], x: u32, y: u32) -> bool {
    let (x, y) = (x as i64, y as i64);
    let (lx, hx) = (x0.min(x1) as i64, x0.max(x1) as i64);
    let (ly, hy) = (y0.min(y1) as i64, y0.max(y1) as i64);
    (lx..hx).contains(&x) && (ly..hy).contains(&y)
}

/// The kind of a command, as its IR variant is named.
pub fn kind(c: &Command) -> &'static str {
    match c {
        Command::BindDrawFramebuffer(_) => "BindDrawFramebuffer",
        Command::BindReadFramebuffer(_) => "BindReadFramebuffer",
        Command::BindFramebuffer(_) => "BindFramebuffer",
        Command::DrawBuffers(_) => "DrawBuffers",
        Command::ReadBuffer(_) => "ReadBuffer",
        Command::Viewport(_) => "Viewport",
        Command::Scissor(_) => "Scissor",
        Command::Clear(_) => "Clear",
        Command::ClearColorBuffer { .. } => "ClearColorBuffer",
        Command::Stencil(_) => "Stencil",
        Command::Depth(_) => "Depth",
        Command::Blend { .. } => "Blend",
        Command::BlendColor(_) => "BlendColor",
        Command::ColorMask { .. } => "ColorMask",
        Command::Raster(_) => "Raster",
        Command::Draw(_) => "Draw",
        Command::Blit(_) => "Blit",
        Command::GenerateMipmap(_) => "GenerateMipmap",
        Command::ReadBack(_) => "ReadBack",
    }
}

/// The trace of `scene` at one pixel under `model` (none when the oracle refuses).
pub fn tracer(scene: &Scene, model: Model) -> impl Fn(u32, u32) -> Option<Prediction> + '_ {
    move |x, y| umbra_oracle::explain_within(scene, model, x, y, super::judge::oracle_limits()).ok()
}
