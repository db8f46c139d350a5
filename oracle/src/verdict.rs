//! Comparing what an implementation produced with what the oracle predicted.

use umbra_cases::ir::{Diagnostic, RunOutput, Texels};

use crate::prediction::Prediction;
use crate::rule::Rules;
use crate::store::Plane;

/// The first texel where a read-back left the allowed set.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelMismatch {
    pub command: usize,
    pub x: u32,
    pub y: u32,
    pub expected: String,
    pub actual: Vec<f64>,
    /// Texels of this read-back outside the allowed set.
    pub count: usize,
}

/// Everything that did not match.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Verdict {
    pub mismatches: Vec<PixelMismatch>,
    /// Problems other than pixels: missing read-backs, wrong sizes, unexpected diagnostics.
    pub problems: Vec<String>,
    /// Texels compared, and how many of them the spec left open (more than one value allowed).
    pub compared: usize,
    pub open: usize,
    /// Rules behind the open texels.
    pub open_rules: Rules,
}

impl Verdict {
    pub fn passed(&self) -> bool {
        self.mismatches.is_empty() && self.problems.is_empty()
    }
}

/// The texel values of a read-back as reals, channel-major per texel.
pub fn texel_values(texels: &Texels) -> Vec<f64> {
    match texels {
        Texels::Unorm(v) => v.iter().map(|x| *x as f64).collect(),
        Texels::Snorm(v) => v.iter().map(|x| *x as f64).collect(),
        Texels::Float(v) => v.iter().map(|x| *x as f64).collect(),
        Texels::Stencil(v) => v.iter().map(|x| *x as f64).collect(),
    }
}

fn describe_allowed(plane: &Plane, x: u32, y: u32) -> String {
    let t = plane.texel(x, y);
    let channels = plane.channels();
    let alts: Vec<String> = t
        .alternatives
        .iter()
        .map(|s| {
            let c: Vec<String> = s.value[..channels]
                .iter()
                .map(|r| crate::draw::show(*r))
                .collect();
            format!("({})", c.join(", "))
        })
        .collect();
    let rules: Vec<String> = t.rules.iter().map(|r| r.describe().to_string()).collect();
    if rules.is_empty() {
        alts.join(" or ")
    } else {
        format!("{} [{}]", alts.join(" or "), rules.join("; "))
    }
}

/// Judges `actual` against `expected`, or against the world of it [`judge_in_worlds`] picks.
pub fn judge(expected: &Prediction, actual: &RunOutput) -> Verdict {
    judge_in_worlds(expected, actual).1
}

/// Where `expected` has several worlds (worlds.rs), the one `actual` is judged against: the
/// first that passes, else the one that fails least (fewest problems, such as the statuses
/// reported at binds, then fewest texels outside the allowed set). `None` without worlds.
pub fn judged_world(expected: &Prediction, actual: &RunOutput) -> Option<usize> {
    judge_in_worlds(expected, actual).0
}

/// [`judged_world`] and the verdict in it, each world judged once.
pub fn judge_in_worlds(expected: &Prediction, actual: &RunOutput) -> (Option<usize>, Verdict) {
    let failing_least = |v: &Verdict| {
        let texels: usize = v.mismatches.iter().map(|m| m.count).sum();
        (v.problems.len(), texels)
    };
    let mut best: Option<(usize, Verdict)> = None;
    for (i, world) in expected.worlds.iter().enumerate() {
        let v = judge_one(world, actual);
        if v.passed() {
            return (Some(i), v);
        }
        if best
            .as_ref()
            .is_none_or(|(_, b)| failing_least(&v) < failing_least(b))
        {
            best = Some((i, v));
        }
    }
    match best {
        Some((i, v)) => (Some(i), v),
        None => (None, judge_one(expected, actual)),
    }
}

/// Judges `actual` against one prediction's read-backs and diagnostics.
fn judge_one(expected: &Prediction, actual: &RunOutput) -> Verdict {
    let mut v = Verdict::default();
    for e in &expected.readbacks {
        let Some(a) = actual.readbacks.iter().find(|r| r.command == e.command) else {
            if !e.optional {
                v.problems
                    .push(format!("command {}: no read-back returned", e.command));
            }
            continue;
        };
        let e = e.observed(expected.model, a.observed);
        let channels = e.plane.channels();
        let (w, h) = (e.plane.width, e.plane.height);
        if a.image.width != w || a.image.height != h || a.image.channels as usize != channels {
            v.problems.push(format!(
                "command {}: read back {}x{}x{}, expected {}x{}x{}",
                e.command, a.image.width, a.image.height, a.image.channels, w, h, channels
            ));
            continue;
        }
        let values = texel_values(&a.image.texels);
        if values.len() != (w * h) as usize * channels {
            v.problems.push(format!(
                "command {}: {} values for {}x{}x{}",
                e.command,
                values.len(),
                w,
                h,
                channels
            ));
            continue;
        }
        let mut first: Option<PixelMismatch> = None;
        let mut count = 0;
        // The plane's texels run row-major from the bottom row, as the read-back's values do.
        let (texels, uniform) = (&e.plane.texels, e.plane.is_uniform());
        for i in 0..e.plane.pixels() {
            let texel = &texels[if uniform { 0 } else { i }];
            let got = &values[i * channels..(i + 1) * channels];
            v.compared += 1;
            let exact = texel.is_exact();
            if !exact {
                v.open += 1;
                v.open_rules = v.open_rules.union(texel.rules);
            }
            // An exact texel admits its one value (`lo <= v <= hi` with lo == hi is `lo == v`).
            let admitted = if exact {
                let value = &texel.alternatives[0].value;
                got.iter().zip(value).all(|(g, r)| *g == r.lo)
            } else {
                texel.admits(got, channels)
            };
            if !admitted {
                count += 1;
                if first.is_none() {
                    let (x, y) = (i as u32 % w, i as u32 / w);
                    first = Some(PixelMismatch {
                        command: e.command,
                        x,
                        y,
                        expected: describe_allowed(&e.plane, x, y),
                        actual: got.to_vec(),
                        count: 0,
                    });
                }
            }
        }
        if let Some(mut m) = first {
            m.count = count;
            v.mismatches.push(m);
        }
    }
    for r in &actual.readbacks {
        if !expected.readbacks.iter().any(|e| e.command == r.command) {
            v.problems.push(format!(
                "command {}: a read-back was returned where the oracle expects none (the command should have failed)",
                r.command
            ));
        }
    }
    let mut commands: Vec<usize> = actual.diagnostics.iter().map(|(c, _)| *c).collect();
    commands.extend(expected.diagnostics.iter().map(|d| d.command));
    commands.sort_unstable();
    commands.dedup();
    for c in commands {
        let got: Vec<Diagnostic> = actual
            .diagnostics
            .iter()
            .filter(|(i, _)| *i == c)
            .map(|(_, d)| d.clone())
            .collect();
        let allowed = expected.diagnostics_of(c);
        if !allowed.contains(&got) {
            v.problems.push(format!(
                "command {c}: diagnostics {got:?}, expected one of {allowed:?}"
            ));
        }
    }
    v
}
