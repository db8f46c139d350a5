//! The stencil test (GL 4.6 §17.3.3) and the depth test (§17.3.4) of each outcome.

use smallvec::SmallVec;

use super::{FragmentRecord, Lane, Lanes};
use crate::depth::{self, Outcome};
use crate::execute::Executor;
use crate::outcome::stencil_sample;
use crate::rule::Rule;
use crate::stencil;
use crate::store::{Origin, Sample};
use umbra_cases::ir::CompareFunc;

/// Every stencil index a stored sample may be (each index of an open range).
fn indices(s: &Sample, bits: u8) -> SmallVec<[u32; 1]> {
    let max = ((1u32 << bits) - 1) as f64;
    let (lo, hi) = (s.value[0].lo.max(0.0) as u32, s.value[0].hi.min(max) as u32);
    (lo..=hi).collect()
}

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
                let index = indices(stored, bits)[0];
                *stored = stencil_sample(index);
                l.stencil_pass = stencil::compare(face.func, reference, index, face.value_mask);
            }
            return;
        }
        let mut out = Lanes::new();
        for lane in lanes.drain(..) {
            let Some(stored) = lane.outcome.stencil else {
                out.push(lane);
                continue;
            };
            for index in indices(&stored, bits) {
                for (k, face) in rec.faces.iter().enumerate() {
                    let reference =
                        stencil::effective_reference(self.model.api, face.reference, bits);
                    let mut l = lane.clone();
                    l.face = k;
                    if rec.faces.len() > 1 {
                        // GL 4.6 §14.6.1: the facing is either.
                        l.outcome.why = l.outcome.why.with(Rule::FillRuleTie);
                    }
                    l.outcome.stencil = Some(stencil_sample(index));
                    l.stencil_pass = stencil::compare(face.func, reference, index, face.value_mask);
                    out.push(l);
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
