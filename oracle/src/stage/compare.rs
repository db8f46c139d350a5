//! The stencil test (GL 4.6 §17.3.3) and the depth test (§17.3.4) of each outcome.

use smallvec::SmallVec;

use super::{FragmentRecord, Lane, Lanes};
use crate::depth::{self, Outcome};
use crate::execute::Executor;
use crate::outcome::{stencil_range_sample, stencil_sample, MAX_OUTCOMES};
use crate::rule::{Rule, Rules};
use crate::stencil;
use crate::store::{Aspect, Origin, Sample};
use umbra_cases::ir::CompareFunc;

/// The least and greatest stencil index a stored sample may be.
fn index_bounds(s: &Sample, bits: u8) -> (u32, u32) {
    let max = ((1u32 << bits) - 1) as f64;
    (s.value[0].lo.max(0.0) as u32, s.value[0].hi.min(max) as u32)
}

/// Past this many indices an open stored stencil value is tested as two classes, the indices
/// that pass and those that fail, each kept as its hull (Rule::MergedAlternatives): one lane
/// per index would be merged past [`MAX_OUTCOMES`] when stored anyway.
const ENUMERATED_INDICES: u32 = MAX_OUTCOMES as u32;

impl Executor<'_> {
    /// GL 4.6 §17.3.3: `(ref & mask) func (stored & mask)`, per face of an undecidable facing
    /// (one fragment of either face); with the test off or no stencil buffer it passes.
    pub(super) fn stencil_compare(&self, rec: &mut FragmentRecord, lanes: &mut Lanes) {
        let Some((_, bits)) = rec.stencil else {
            return self.face_split(rec, lanes);
        };
        // One face and one stored index each: decided in place.
        let single = |s: &Sample| s.value[0].lo == s.value[0].hi;
        if rec.faces.len() == 1
            && lanes
                .iter()
                .all(|l| l.outcome.stencil.as_ref().is_none_or(single))
        {
            let face = &rec.faces[0];
            let reference = stencil::effective_reference(self.model.api, face.reference, bits);
            for l in lanes.iter_mut() {
                let Some(stored) = l.outcome.stencil.as_mut() else {
                    continue;
                };
                let index = index_bounds(stored, bits).0;
                *stored = stencil_sample(index);
                l.stencil_pass = stencil::compare(face.func, reference, index, face.value_mask);
            }
            return;
        }
        let faces = rec.faces.iter().enumerate().map(|(k, face)| {
            let reference = stencil::effective_reference(self.model.api, face.reference, bits);
            (k, *face, reference)
        });
        let faces: SmallVec<[_; 2]> = faces.collect();
        let mut out = Lanes::new();
        for lane in lanes.drain(..) {
            let Some(stored) = lane.outcome.stencil else {
                out.push(lane);
                continue;
            };
            let (lo, hi) = index_bounds(&stored, bits);
            let mut split = |k: usize, stencil: Sample, pass: bool, why: Rules| {
                let mut l = lane.clone();
                l.face = k;
                l.outcome.why = l.outcome.why.union(why);
                l.outcome.stencil = Some(stencil);
                l.stencil_pass = pass;
                out.push(l);
            };
            // GL 4.6 §14.6.1: the facing is either.
            let either_face = if faces.len() > 1 {
                Rules::one(Rule::FillRuleTie)
            } else {
                Rules::NONE
            };
            if hi - lo < ENUMERATED_INDICES {
                for index in lo..=hi {
                    for &(k, face, reference) in &faces {
                        let pass = stencil::compare(face.func, reference, index, face.value_mask);
                        split(k, stencil_sample(index), pass, either_face);
                    }
                }
                continue;
            }
            let merged = either_face.with(Rule::MergedAlternatives);
            // The hulls stay open for what left the stored value open, and for the merge.
            let (id, (x, y)) = (rec.stencil.map(|s| s.0), (rec.fragment.x, rec.fragment.y));
            let stored_rules = id
                .and_then(|id| self.memory.image(id).plane(Aspect::Stencil))
                .map_or(Rules::NONE, |p| p.texel(x as u32, y as u32).rules);
            rec.stencil_rules = rec
                .stencil_rules
                .union(stored_rules)
                .with(Rule::MergedAlternatives);
            for &(k, face, reference) in &faces {
                for pass in [true, false] {
                    let mut class = (lo..=hi).filter(|&i| {
                        stencil::compare(face.func, reference, i, face.value_mask) == pass
                    });
                    if let Some(first) = class.next() {
                        let last = class.next_back().unwrap_or(first);
                        split(k, stencil_range_sample(first, last), pass, merged);
                    }
                }
            }
        }
        *lanes = out;
    }

    /// Without a stencil test, an undecidable facing still splits the outcomes by face.
    fn face_split(&self, rec: &FragmentRecord, lanes: &mut Lanes) {
        if rec.faces.len() == 1 {
            return;
        }
        let mut out = Lanes::new();
        for lane in lanes.drain(..) {
            for k in 0..rec.faces.len() {
                let mut l = lane.clone();
                l.face = k;
                l.outcome.why = l.outcome.why.with(Rule::FillRuleTie);
                out.push(l);
            }
        }
        *lanes = out;
    }

    /// GL 4.6 §17.3.4: `incoming func stored` for the outcomes that passed the stencil test; an
    /// open comparison splits the outcome into pass and fail.
    pub(super) fn depth_compare(&self, rec: &mut FragmentRecord, lanes: &mut Lanes) {
        if rec.depth.is_none() {
            return;
        }
        let state = self.ctx.depth;
        let f = rec.fragment;
        for k in 0..lanes.len() {
            let stored = match lanes[k].outcome.depth {
                Some(stored) if lanes[k].stencil_pass => stored,
                _ => {
                    lanes[k].depth_pass = lanes[k].stencil_pass;
                    continue;
                }
            };
            let same = stored.origin == f.origin;
            let result = depth::test(state.func, rec.incoming, stored.value[0], same);
            if !same
                && stored.origin != Origin::default()
                && matches!(state.func, CompareFunc::Equal | CompareFunc::NotEqual)
            {
                rec.equal_other_geometry = true;
            }
            let passes: &[bool] = match result {
                Outcome::Pass => &[true],
                Outcome::Fail => &[false],
                Outcome::Either => &[true, false],
            };
            if let Some(notes) = rec.notes.as_mut() {
                for &pass in passes {
                    notes.push(crate::trace::depth_line(
                        &state,
                        rec.incoming,
                        stored.value[0],
                        pass,
                    ));
                }
            }
            lanes[k].depth_pass = passes[0];
            if result == Outcome::Either {
                // Appendix A: other geometry's depth may differ; else the conversion.
                let why = if stored.origin != Origin::default() {
                    Rule::DepthNotInvariant
                } else {
                    Rule::DepthConversion
                };
                lanes[k].outcome.why = lanes[k].outcome.why.with(why);
                let failed = Lane {
                    depth_pass: false,
                    ..lanes[k].clone()
                };
                lanes.push(failed);
            }
        }
    }
}
