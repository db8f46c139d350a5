//! The pixel's planes after a fragment: each aspect's texel holds the values its outcomes hold
//! (their marginals), with the rules that made them several.

use smallvec::SmallVec;

use super::FragmentRecord;
use crate::draw::Targets;
use crate::execute::Executor;
use crate::memory::ImageId;
use crate::outcome::{self, PixelOutcome};
use crate::rule::Rules;
use crate::store::{Aspect, Sample};

/// The aspects of a pixel whose marginal is written back.
#[derive(Debug, Clone, Copy)]
pub(super) struct Changed {
    pub color: bool,
    pub depth: bool,
    pub stencil: bool,
}

impl Changed {
    /// Every aspect: the outcomes after may differ from the texels in any of them.
    pub const ALL: Changed = Changed {
        color: true,
        depth: true,
        stencil: true,
    };

    /// What the stages may change of one outcome read from texels of one value each: colour
    /// where it passed, depth where it passed with the test on and writes enabled, stencil
    /// with the test on.
    pub fn by_stages(rec: &FragmentRecord, writes_color: bool, depth_write: bool) -> Changed {
        Changed {
            color: writes_color,
            depth: writes_depth(rec, writes_color, depth_write),
            stencil: rec.stencil.is_some(),
        }
    }
}

/// GL 4.6 §17.3.4: the fragment's depth is written (it passed, the test is on, writes are).
fn writes_depth(rec: &FragmentRecord, writes_color: bool, depth_write: bool) -> bool {
    writes_color && rec.depth.is_some() && depth_write
}

impl Executor<'_> {
    /// Writes the marginal of `after` of each aspect in `changed` where it differs from what
    /// the texel holds; `writes_color`: some outcome passed the tests.
    pub(super) fn write_back(
        &mut self,
        targets: &Targets,
        (x, y): (u32, u32),
        after: &[PixelOutcome],
        rec: &FragmentRecord,
        (writes_color, changed): (bool, Changed),
    ) {
        let why = after.iter().fold(Rules::NONE, |r, o| r.union(o.why));
        if changed.color {
            for (i, id) in targets.set.colors.iter().enumerate() {
                let Some(id) = *id else { continue };
                let values = after.iter().filter_map(|o| o.colors[i]);
                let rules = writes_color.then_some(rec.color_rules[i]);
                self.write_marginal(id, Aspect::Color, (x, y), values, (why, rules));
            }
        }
        if let Some(id) = targets.set.depth.filter(|_| changed.depth) {
            let values = after.iter().filter_map(|o| o.depth);
            let written = writes_depth(rec, writes_color, self.ctx.depth.write);
            let rules = written.then_some(rec.incoming_rules);
            self.write_marginal(id, Aspect::Depth, (x, y), values, (why, rules));
        }
        if let Some(id) = targets.set.stencil.filter(|_| changed.stencil) {
            let values = after.iter().filter_map(|o| o.stencil);
            let rules = rec.stencil.is_some().then_some(rec.stencil_rules);
            self.write_marginal(id, Aspect::Stencil, (x, y), values, (why, rules));
        }
    }

    fn write_marginal(
        &mut self,
        id: ImageId,
        aspect: Aspect,
        (x, y): (u32, u32),
        mut values: impl Iterator<Item = Sample>,
        (why, written): (Rules, Option<Rules>),
    ) {
        let Some(first) = values.next() else {
            return;
        };
        // The distinct values after the first, in the order met (none in the common case: one
        // outcome, or outcomes that agree on this aspect).
        let mut others: SmallVec<[Sample; 1]> = SmallVec::new();
        while let Some(v) = values.next() {
            if v == first || others.contains(&v) {
                continue;
            }
            others.push(v);
            if others.len() == outcome::LINEAR_DISTINCT {
                // A pixel's outcomes reach the hundreds: the rest found through a hash.
                others = outcome::distinct_hashed(&first, others, &mut values);
            }
        }
        let Some(plane) = self.memory.image_mut_by_draw(id).plane_mut(aspect) else {
            return;
        };
        let old = plane.texel(x, y);
        let held = |v: &Sample| old.alternatives.iter().any(|o| same_bits(o, v));
        let same =
            old.alternatives.len() == 1 + others.len() && held(&first) && others.iter().all(held);
        // The values' own rules; where they are several, or carried over from the pixel's
        // outcomes rather than written (an aspect merged into its hull past MAX_OUTCOMES), the
        // splits' and the old ones too.
        let several = !others.is_empty();
        let rules = written
            .unwrap_or(Rules::NONE)
            .union(if several || written.is_none() {
                why.union(old.rules)
            } else {
                Rules::NONE
            });
        if same {
            // Written again with the values it held: what leaves the new ones open counts too.
            if written.is_some() && !old.is_exact() && old.rules.union(rules) != old.rules {
                plane.texel_mut(x, y).rules = old.rules.union(rules);
            }
            return;
        }
        // Rewritten where it lies (a new texel moved into place cost a copy of it).
        let next = plane.texel_mut(x, y);
        next.alternatives.clear();
        next.alternatives.push(first);
        next.rules = Rules::NONE;
        for v in others {
            next.push(v);
        }
        if !next.is_exact() {
            next.rules = next.rules.union(rules);
        }
    }
}

/// Equal to the bit (a stored -0 is not the stored +0 it compares equal to).
fn same_bits(a: &Sample, b: &Sample) -> bool {
    a.origin == b.origin
        && a.value
            .iter()
            .zip(&b.value)
            .all(|(p, q)| (p.lo.to_bits(), p.hi.to_bits()) == (q.lo.to_bits(), q.hi.to_bits()))
}
