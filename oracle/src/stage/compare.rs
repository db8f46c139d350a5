//! The stencil test (GL 4.6 §17.3.3) and the depth test (§17.3.4) of each outcome.

use smallvec::SmallVec;

use super::{FragmentRecord, Lanes};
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
    pub(super) fn stencil_compare(&self, rec: &mut FragmentRecord, lanes: Lanes) -> Lanes {
        let Some((_, bits)) = rec.stencil else {
            return self.face_split(rec, lanes);
        };
        let mut out = Lanes::new();
        for lane in lanes {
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
        out
    }

    /// Without a stencil test, an undecidable facing still splits the outcomes by face.
    fn face_split(&self, rec: &FragmentRecord, lanes: Lanes) -> Lanes {
        if rec.faces.len() == 1 {
            return lanes;
        }
        let mut out = Lanes::new();
        for lane in lanes {
            for k in 0..rec.faces.len() {
                let mut l = lane.clone();
                l.face = k;
                l.outcome.why = l.outcome.why.with(Rule::FillRuleTie);
                out.push(l);
            }
        }
        out
    }

    /// GL 4.6 §17.3.4: `incoming func stored` for the outcomes that passed the stencil test; an
    /// open comparison splits the outcome into pass and fail.
    pub(super) fn depth_compare(&self, rec: &mut FragmentRecord, lanes: Lanes) -> Lanes {
        if rec.depth.is_none() {
            return lanes;
        }
        let state = self.ctx.depth;
        let mut out = Lanes::new();
        for mut lane in lanes {
            let stored = match lane.outcome.depth {
                Some(stored) if lane.stencil_pass => stored,
                _ => {
                    lane.depth_pass = lane.stencil_pass;
                    out.push(lane);
                    continue;
                }
            };
            let f = rec.fragment;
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
                Outcome::Either => {
                    // Appendix A: other geometry's depth may differ; else the conversion.
                    lane.outcome.why =
                        lane.outcome
                            .why
                            .with(if stored.origin != Origin::default() {
                                Rule::DepthNotInvariant
                            } else {
                                Rule::DepthConversion
                            });
                    &[true, false]
                }
            };
            for &pass in passes {
                if let Some(notes) = rec.notes.as_mut() {
                    notes.push(crate::trace::depth_line(
                        &state,
                        rec.incoming,
                        stored.value[0],
                        pass,
                    ));
                }
                let mut l = lane.clone();
                l.depth_pass = pass;
                out.push(l);
            }
        }
        out
    }
}
