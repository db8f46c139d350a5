//! A failure traced to a modelled driver bug, whatever command it shows in: the driver's output
//! is its profile's prediction at every failing texel, and that output with the bug's work
//! undone (every texel the profile predicts otherwise with the bug fixed,
//! `umbra_oracle::Model::fixed`, given the fixed value) conforms. The failing texels are then
//! the bug's, seen through a blit, a texture read or another aspect no signature of it names.

use umbra_cases::ir::{Observation, RunOutput, Scene, Texels};
use umbra_oracle::range::Range;
use umbra_oracle::store::Texel;
use umbra_oracle::verdict::judge;
use umbra_oracle::{DriverBug, DriverBugs, Prediction};

use super::judge::predict_bounded;

/// Sets channel value `i` of `texels`.
fn set(texels: &mut Texels, i: usize, v: f64) -> Option<()> {
    match texels {
        Texels::Unorm(t) => *t.get_mut(i)? = v as u32,
        Texels::Snorm(t) => *t.get_mut(i)? = v as i32,
        Texels::Float(t) => *t.get_mut(i)? = v as f32,
        Texels::Stencil(t) => *t.get_mut(i)? = v as u8,
    }
    Some(())
}

/// What undoing a bug's work does to an output.
struct Undone {
    /// Some read-back texel of the fixed prediction differs from the profile's.
    changed: bool,
    /// The output with the bug's work undone is one the spec allows.
    conforms: bool,
}

/// A value `fixed` holds that `spec` allows: its one value when exact, else a point that an
/// alternative of each allows in every channel (the fixed driver may hold it: an open texel is
/// storage never written, or a value the profile leaves open); `None` when there is none.
fn held_value(fixed: &Texel, spec: Option<&Texel>, channels: usize) -> Option<[f64; 4]> {
    if fixed.is_exact() {
        return Some(fixed.alternatives[0].value.map(|r| r.lo));
    }
    let spec = spec?;
    let both = |f: &[Range; 4], s: &[Range; 4]| {
        let mut v = [0.0; 4];
        for c in 0..channels {
            let (lo, hi) = (f[c].lo.max(s[c].lo), f[c].hi.min(s[c].hi));
            if lo > hi {
                return None;
            }
            v[c] = [lo, hi].into_iter().find(|b| b.is_finite()).unwrap_or(0.0);
        }
        Some(v)
    };
    fixed.alternatives.iter().find_map(|f| {
        spec.alternatives
            .iter()
            .find_map(|s| both(&f.value, &s.value))
    })
}

/// `out` with every texel where `fixed` differs from `profile` set to a value `fixed` holds
/// there ([`held_value`]), judged against `spec`. `None` where there is no such value, the texel
/// lies in a read-back observed through a shader, or the predictions differ in their
/// read-backs' shape or their diagnostics.
fn undo(
    spec: &Prediction,
    profile: &Prediction,
    fixed: &Prediction,
    out: &RunOutput,
) -> Option<Undone> {
    if profile.diagnostics != fixed.diagnostics || profile.readbacks.len() != fixed.readbacks.len()
    {
        return None;
    }
    let mut undone = out.clone();
    let mut changed = false;
    for (p, f) in profile.readbacks.iter().zip(&fixed.readbacks) {
        let (pp, fp) = (&p.plane, &f.plane);
        if p.command != f.command || (pp.width, pp.height) != (fp.width, fp.height) {
            return None;
        }
        let Some(a) = undone.readbacks.iter_mut().find(|r| r.command == p.command) else {
            continue;
        };
        let allowed = spec.readbacks.iter().find(|e| e.command == p.command);
        let channels = pp.channels();
        for y in 0..pp.height {
            for x in 0..pp.width {
                let (pt, ft) = (pp.texel(x, y), fp.texel(x, y));
                if pt == ft {
                    continue;
                }
                changed = true;
                if a.observed != Observation::Stored {
                    return None;
                }
                let spec_texel = allowed.map(|e| e.plane.texel(x, y));
                let v = held_value(ft, spec_texel, channels)?;
                let at = (y * pp.width + x) as usize * channels;
                for (c, v) in v.iter().enumerate().take(channels) {
                    set(&mut a.image.texels, at + c, *v)?;
                }
            }
        }
    }
    Some(Undone {
        changed,
        conforms: judge(spec, &undone).passed(),
    })
}

/// The bugs of `candidates` that explain a failure of `out` whose failing texels the `profile`
/// predicts: each whose work undone alone makes `out` conform to `spec`; when none does alone
/// but undoing every candidate's does (one bug's work may hide behind another's: a blend that
/// clamps anyway reads the tile cache's unclamped value), each without which it no longer does
/// (or, where none is needed on its own, every one whose fix changes the prediction). Empty
/// when no set of them explains it (or a prediction is refused). A candidate the profile does
/// not model is passed over.
pub fn explaining_bugs(
    scene: &Scene,
    spec: &Prediction,
    profile: &Prediction,
    out: &RunOutput,
    candidates: &[DriverBug],
) -> Vec<DriverBug> {
    let model = profile.model;
    let undone_with = |fixed: DriverBugs| {
        let p = predict_bounded(scene, model.fixing(fixed)).ok()?;
        undo(spec, profile, &p, out)
    };
    let conforms = |fixed: DriverBugs| undone_with(fixed).is_some_and(|u| u.conforms);
    let modelled: Vec<DriverBug> = candidates
        .iter()
        .copied()
        .filter(|b| b.modelled_by(model))
        .collect();
    let mut alone = Vec::new();
    let mut changing = Vec::new();
    for &bug in &modelled {
        match undone_with(DriverBugs::one(bug)) {
            Some(u) if u.conforms && u.changed => alone.push(bug),
            Some(u) if u.changed => changing.push(bug),
            _ => {}
        }
    }
    if !alone.is_empty() || modelled.len() < 2 || !conforms(modelled.iter().copied().collect()) {
        return alone;
    }
    let needed: Vec<DriverBug> = modelled
        .iter()
        .copied()
        .filter(|&b| !conforms(modelled.iter().copied().filter(|o| *o != b).collect()))
        .collect();
    if needed.is_empty() {
        changing
    } else {
        needed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_oracle::store::{Origin, Sample};

    fn texel(values: &[[f64; 2]]) -> Texel {
        let mut t = Texel::exact([Range::new(values[0][0], values[0][1]); 4]);
        for v in &values[1..] {
            t.push(Sample {
                value: [Range::new(v[0], v[1]); 4],
                origin: Origin::default(),
            });
        }
        t
    }

    /// An open fixed texel gives a value one of its alternatives and the spec both allow, never
    /// one between two of its alternatives.
    #[test]
    fn a_held_value_lies_in_one_alternative_and_the_spec() {
        let either = texel(&[[0.0, 0.0], [255.0, 255.0]]);
        assert_eq!(
            held_value(&either, Some(&texel(&[[100.0, 150.0]])), 1),
            None
        );
        let near_top = texel(&[[250.0, 255.0]]);
        assert_eq!(
            held_value(&either, Some(&near_top), 1),
            Some([255.0, 0.0, 0.0, 0.0])
        );
        let any = Texel::exact([Range::ANY; 4]);
        assert_eq!(held_value(&any, Some(&near_top), 4), Some([250.0; 4]));
        assert_eq!(held_value(&any, Some(&any), 1).map(|v| v[0]), Some(0.0));
        assert_eq!(held_value(&any, None, 1), None);
    }
}
