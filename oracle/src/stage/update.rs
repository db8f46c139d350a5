//! The stencil operations (GL 4.6 §17.3.3) and the depth write (§17.3.4) of each outcome.

use super::{FragmentRecord, Lanes};
use crate::execute::Executor;
use crate::outcome::stencil_range_sample;
use crate::range::Range;
use crate::stencil;
use crate::store::Sample;

impl Executor<'_> {
    /// GL 4.6 §17.3.3: sfail, dpfail or dppass by the tests' results, through the write mask.
    pub(super) fn stencil_update(&self, rec: &mut FragmentRecord, lanes: &mut Lanes) {
        let Some((_, bits)) = rec.stencil else {
            return;
        };
        let state = self.ctx.stencil;
        for lane in lanes.iter_mut() {
            let Some(stored) = lane.outcome.stencil else {
                continue;
            };
            // An index, or the hull of a class of indices (compare.rs): every index's result.
            let stored = (stored.value[0].lo as u32, stored.value[0].hi as u32);
            let face = &rec.faces[lane.face];
            let reference = stencil::effective_reference(self.model.api, face.reference, bits);
            let op = stencil::op_for(face, lane.stencil_pass, lane.depth_pass);
            let write = |old| {
                let new = stencil::apply_op(op, old, reference, bits);
                stencil::write(old, new, face.write_mask, bits)
            };
            let written = (stored.0..=stored.1)
                .map(write)
                .fold((u32::MAX, 0), |(lo, hi), w| (lo.min(w), hi.max(w)));
            if let Some(notes) = rec.notes.as_mut() {
                let which = crate::trace::face_name(&state.front, &state.back, face);
                notes.push(crate::trace::stencil_line(
                    face,
                    which,
                    reference,
                    stored,
                    lane.stencil_pass,
                    lane.depth_pass,
                    written,
                ));
            }
            lane.outcome.stencil = Some(stencil_range_sample(written.0, written.1));
        }
    }

    /// GL 4.6 §17.3.4: a fragment that passed both tests writes its depth if the mask allows.
    pub(super) fn depth_write(&self, rec: &FragmentRecord, lanes: &mut Lanes) {
        if rec.depth.is_none() || !self.ctx.depth.write {
            return;
        }
        for lane in lanes.iter_mut().filter(|l| l.passes()) {
            lane.outcome.depth = Some(Sample {
                value: [
                    rec.incoming,
                    Range::exact(0.0),
                    Range::exact(0.0),
                    Range::exact(1.0),
                ],
                origin: rec.fragment.origin,
            });
        }
    }
}
