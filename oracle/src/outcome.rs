//! A pixel as a draw sees it: the set of joint outcomes, each a colour sample per draw buffer,
//! a depth sample and a stencil value that hold together. The planes keep each aspect's values
//! (the marginals of the outcomes); [`JointRecord`]s keep the tuples where they are correlated.

use std::collections::hash_map::Entry;
use std::hash::Hasher;

use rustc_hash::{FxHashMap, FxHasher};
use smallvec::SmallVec;

use crate::memory::{ImageId, Memory};
use crate::range::Range;
use crate::rule::{Rule, Rules};
use crate::store::{Aspect, Origin, Sample, Texel};

/// Most outcomes one pixel tracks: past it, the aspect with the most values is merged into its
/// hull (Rule::MergedAlternatives), as [`Texel::push`] does for one aspect.
pub const MAX_OUTCOMES: usize = 32;

/// Which of a shared-edge pair produced the pixel's fragment, by the pair's geometry: the same
/// geometry decides the same way when drawn again (GL 4.6 Appendix A, Rule 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tag {
    pub pair: u64,
    pub state: PairState,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairState {
    /// The first was not applied; the second is yet to come.
    Pending,
    FirstTaken,
    SecondTaken,
    /// Neither (a shared vertex: at most one).
    Neither,
}

/// One state the pixel may be in.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PixelOutcome {
    /// By draw buffer; `None` where the buffer has no colour image.
    pub colors: SmallVec<[Option<Sample>; 1]>,
    pub depth: Option<Sample>,
    /// The stencil index, in channel 0.
    pub stencil: Option<Sample>,
    /// The rules of the splits that made this outcome one of several.
    pub why: Rules,
    pub tags: SmallVec<[Tag; 1]>,
}

pub type Outcomes = SmallVec<[PixelOutcome; 1]>;

/// The images of a draw whose texels an outcome holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TargetSet {
    pub colors: SmallVec<[Option<ImageId>; 1]>,
    pub depth: Option<ImageId>,
    pub stencil: Option<ImageId>,
}

impl TargetSet {
    fn images(&self) -> impl Iterator<Item = ImageId> + '_ {
        self.colors
            .iter()
            .flatten()
            .chain(self.depth.iter())
            .chain(self.stencil.iter())
            .copied()
    }
}

/// The outcomes of one pixel of `targets`, valid while no image of them has been written other
/// than by draws since (`stamps`: each image's write count when it was made).
#[derive(Debug, Clone)]
pub struct JointRecord {
    targets: TargetSet,
    stamps: SmallVec<[u64; 3]>,
    pub outcomes: Outcomes,
}

/// The pixels whose outcomes are correlated, by position (FxHash: the keys are small integers
/// no adversary picks, so SipHash's cost buys nothing).
pub type JointTable = FxHashMap<(u32, u32), JointRecord>;

fn stamps(memory: &Memory, targets: &TargetSet) -> SmallVec<[u64; 3]> {
    targets.images().map(|id| memory.image(id).writes).collect()
}

/// The marginal texel of one aspect, if the image has that plane.
fn texel(memory: &Memory, id: ImageId, aspect: Aspect, x: u32, y: u32) -> Option<&Texel> {
    memory.image(id).plane(aspect).map(|p| p.texel(x, y))
}

/// The pixel's joint record, if it is still valid: made for these targets, none of whose images
/// has been written other than by a draw since.
fn valid_record<'a>(
    memory: &'a Memory,
    targets: &TargetSet,
    x: u32,
    y: u32,
) -> Option<&'a JointRecord> {
    memory
        .joint
        .get(&(x, y))
        .filter(|r| r.targets == *targets && r.stamps == stamps(memory, targets))
}

/// The pixel's outcomes, for a fragment that will [`store`] them again: its joint record's if
/// one is valid, moved out, not copied (the record stays, emptied, until `store` replaces or
/// removes it; nothing reads the pixel in between), else every combination of the marginals
/// (merged past [`MAX_OUTCOMES`]).
pub fn take(memory: &mut Memory, targets: &TargetSet, x: u32, y: u32) -> Outcomes {
    if valid_record(memory, targets, x, y).is_none() {
        return product(memory, targets, x, y);
    }
    match memory.joint.get_mut(&(x, y)) {
        Some(record) => std::mem::take(&mut record.outcomes),
        None => unreachable!("a valid record is in the table"),
    }
}

/// The pixel's outcome written into `into` when it holds exactly one (no valid joint record,
/// one value in every aspect: the common case, and every profile's); `false` when it holds
/// several ([`take`] gives them; `into` holds nothing of use). Written field by field where
/// the caller keeps it: the record is large, and copying it cost more than reading it.
pub fn read_single(
    memory: &Memory,
    targets: &TargetSet,
    x: u32,
    y: u32,
    into: &mut PixelOutcome,
) -> bool {
    if valid_record(memory, targets, x, y).is_some() {
        return false;
    }
    // The texel's one value (or none) into `slot`; false when it holds several.
    let put = |id: Option<ImageId>, aspect, slot: &mut Option<Sample>| -> bool {
        match id.and_then(|id| texel(memory, id, aspect, x, y)) {
            None => *slot = None,
            Some(t) => match t.alternatives.as_slice() {
                [] => *slot = None,
                [one] => *slot = Some(*one),
                _ => return false,
            },
        }
        true
    };
    if !put(targets.depth, Aspect::Depth, &mut into.depth)
        || !put(targets.stencil, Aspect::Stencil, &mut into.stencil)
    {
        return false;
    }
    into.colors.resize(targets.colors.len(), None);
    for (id, slot) in targets.colors.iter().zip(into.colors.iter_mut()) {
        if !put(*id, Aspect::Color, slot) {
            return false;
        }
    }
    into.why = Rules::NONE;
    into.tags.clear();
    true
}

/// One aspect's values as the product ranges over them: the texel's, or their hull once
/// merged.
struct Marginal<'a> {
    texel: Option<&'a Texel>,
    merged: Option<Sample>,
}

impl Marginal<'_> {
    fn values(&self) -> &[Sample] {
        match (&self.merged, self.texel) {
            (Some(m), _) => std::slice::from_ref(m),
            (None, Some(t)) => &t.alternatives,
            (None, None) => &[],
        }
    }

    fn count(&self) -> usize {
        self.values().len().max(1)
    }
}

/// Every combination of the aspects' values; the reasons an aspect holds several values are
/// the reasons its combinations differ.
fn product(memory: &Memory, targets: &TargetSet, x: u32, y: u32) -> Outcomes {
    let plane = |id: Option<ImageId>, aspect| Marginal {
        texel: id.and_then(|id| texel(memory, id, aspect, x, y)),
        merged: None,
    };
    let mut colors: SmallVec<[Marginal; 1]> = targets
        .colors
        .iter()
        .map(|id| plane(*id, Aspect::Color))
        .collect();
    let mut depth = plane(targets.depth, Aspect::Depth);
    let mut stencil = plane(targets.stencil, Aspect::Stencil);
    let single = |m: &Marginal| m.values().len() <= 1;
    // Every aspect holds one value: the common case, and every profile's.
    if colors.iter().all(single) && single(&depth) && single(&stencil) {
        return smallvec::smallvec![first_values(&colors, &depth, &stencil, Rules::NONE)];
    }
    let count = |c: &[Marginal], d: &Marginal, s: &Marginal| {
        c.iter().map(Marginal::count).product::<usize>() * d.count() * s.count()
    };
    let mut why = Rules::NONE;
    while count(&colors, &depth, &stencil) > MAX_OUTCOMES {
        let widest = colors
            .iter_mut()
            .chain([&mut depth, &mut stencil])
            .max_by_key(|m| m.values().len())
            .expect("a pixel has aspects");
        let hull = widest.texel.map(Texel::hull).expect("several values");
        widest.merged = Some(Sample {
            value: hull,
            origin: Origin::default(),
        });
        why = why.with(Rule::MergedAlternatives);
    }
    let why = colors
        .iter()
        .chain([&depth, &stencil])
        .filter(|m| m.values().len() > 1)
        .fold(why, |r, m| {
            r.union(m.texel.map_or(Rules::NONE, |t| t.rules))
        });
    // Each aspect of one value (a merged one's hull) as every outcome holds it; then the
    // outcomes split by each aspect of several.
    let mut out: Outcomes = smallvec::smallvec![first_values(&colors, &depth, &stencil, why)];
    let buffers = colors.len();
    for (i, m) in colors.iter().chain([&depth, &stencil]).enumerate() {
        if single(m) {
            continue;
        }
        let mut next = Outcomes::new();
        for o in &out {
            for v in m.values() {
                let mut o = o.clone();
                match i {
                    _ if i < buffers => o.colors[i] = Some(*v),
                    _ if i == buffers => o.depth = Some(*v),
                    _ => o.stencil = Some(*v),
                }
                next.push(o);
            }
        }
        out = next;
    }
    out
}

/// The outcome holding each aspect's first value.
fn first_values(
    colors: &[Marginal],
    depth: &Marginal,
    stencil: &Marginal,
    why: Rules,
) -> PixelOutcome {
    let first = |m: &Marginal| m.values().first().copied();
    PixelOutcome {
        colors: colors.iter().map(first).collect(),
        depth: first(depth),
        stencil: first(stencil),
        why,
        tags: SmallVec::new(),
    }
}

/// Adds `o` unless an equal outcome is there (their reasons joined).
pub fn push_unique(set: &mut Outcomes, o: PixelOutcome) {
    match set.iter_mut().find(|p| same_outcome(p, &o)) {
        Some(p) => p.why = p.why.union(o.why),
        None => set.push(o),
    }
}

/// Values up to which a set is kept distinct by comparing each new one with every kept one;
/// past it, only with the kept ones whose values hash alike (a pixel's outcomes reach the
/// hundreds): [`extend_unique`] and, for a texel's values, `write_back` with
/// [`distinct_hashed`].
pub const LINEAR_DISTINCT: usize = 8;

/// [`push_unique`] of every outcome of `items`, in order: the same set, in the same order.
pub fn extend_unique(set: &mut Outcomes, items: impl ExactSizeIterator<Item = PixelOutcome>) {
    // Room for every item at once: growing by doubling copies each ~300-byte outcome again.
    set.reserve(items.len());
    if set.len() + items.len() <= LINEAR_DISTINCT {
        items.for_each(|o| push_unique(set, o));
        return;
    }
    extend_hashed(set, items, value_hash, same_outcome, |kept, o| {
        kept.why = kept.why.union(o.why)
    });
}

/// `kept` (distinct values, none equal to `first`) and the values of `values` other than
/// `first` that it does not hold, each once, in the order met: what comparing each with
/// `first` and every kept one gives.
pub fn distinct_hashed(
    first: &Sample,
    mut kept: SmallVec<[Sample; 1]>,
    values: impl Iterator<Item = Sample>,
) -> SmallVec<[Sample; 1]> {
    let hash = |v: &Sample| {
        let mut h = FxHasher::default();
        hash_sample(&mut h, &Some(*v));
        h.finish()
    };
    let others = values.filter(|v| v != first);
    extend_hashed(&mut kept, others, hash, |a, b| a == b, |_, _| {});
    kept
}

/// Adds each item of `items` to `set` unless `same` finds it there, in order, comparing it only
/// with the items whose `hash` it shares (equal items must hash alike); `merge` is given each
/// item found, with the one it equals. The same set, in the same order, as comparing each item
/// with every one kept.
fn extend_hashed<T>(
    set: &mut SmallVec<[T; 1]>,
    items: impl Iterator<Item = T>,
    hash: impl Fn(&T) -> u64,
    same: impl Fn(&T, &T) -> bool,
    mut merge: impl FnMut(&mut T, T),
) {
    let mut index: FxHashMap<u64, SmallVec<[usize; 1]>> = FxHashMap::default();
    for (i, kept) in set.iter().enumerate() {
        index.entry(hash(kept)).or_default().push(i);
    }
    for item in items {
        let slot = index.entry(hash(&item)).or_default();
        match slot.iter().copied().find(|&i| same(&set[i], &item)) {
            Some(i) => merge(&mut set[i], item),
            None => {
                slot.push(set.len());
                set.push(item);
            }
        }
    }
}

/// Equal values and tags (what [`push_unique`] merges).
fn same_outcome(p: &PixelOutcome, o: &PixelOutcome) -> bool {
    (&p.colors, p.depth, p.stencil, &p.tags) == (&o.colors, o.depth, o.stencil, &o.tags)
}

/// A hash of an outcome's values that equal outcomes share: zeros of either sign hash alike,
/// as they compare equal.
fn value_hash(o: &PixelOutcome) -> u64 {
    let mut h = FxHasher::default();
    o.colors.iter().for_each(|s| hash_sample(&mut h, s));
    hash_sample(&mut h, &o.depth);
    hash_sample(&mut h, &o.stencil);
    h.finish()
}

/// Adds a sample, or its absence, to `h`: equal samples (zeros of either sign) add alike.
fn hash_sample(h: &mut FxHasher, s: &Option<Sample>) {
    match s {
        None => h.write_u64(0),
        Some(s) => {
            h.write_u64(1);
            for r in &s.value {
                h.write_u64(bits(r.lo));
                h.write_u64(bits(r.hi));
            }
            h.write_u64(s.origin.0);
        }
    }
}

fn bits(v: f64) -> u64 {
    if v == 0.0 {
        0
    } else {
        v.to_bits()
    }
}

/// Forgets pair `pair`'s tag where the outcomes it tells apart hold the same values (both
/// members applied, each on its own branch): one untagged outcome stands for them. Sound: an
/// untagged outcome meets a redraw of the pair as undecided.
pub fn settle(set: &mut Outcomes, pair: u64) {
    let untagged = |o: &PixelOutcome| {
        let mut o = o.clone();
        o.tags.retain(|t| t.pair != pair);
        o
    };
    let mut out = Outcomes::new();
    for (i, o) in set.iter().enumerate() {
        let plain = untagged(o);
        let twin = set
            .iter()
            .enumerate()
            .any(|(j, p)| j != i && same_values(&untagged(p), &plain));
        push_unique(&mut out, if twin { plain } else { o.clone() });
    }
    *set = out;
}

fn same_values(a: &PixelOutcome, b: &PixelOutcome) -> bool {
    (&a.colors, a.depth, a.stencil, &a.tags) == (&b.colors, b.depth, b.stencil, &b.tags)
}

/// Keeps `outcomes` as the pixel's joint record when they are several (and not too many),
/// else forgets any record of the pixel. The pixel's record, if it has one, is rewritten in
/// place.
pub fn store(memory: &mut Memory, targets: &TargetSet, x: u32, y: u32, outcomes: Outcomes) {
    if outcomes.len() > 1 && outcomes.len() <= MAX_OUTCOMES {
        let stamps = stamps(memory, targets);
        match memory.joint.entry((x, y)) {
            Entry::Occupied(mut e) => {
                let record = e.get_mut();
                if record.targets != *targets {
                    record.targets = targets.clone();
                }
                record.stamps = stamps;
                record.outcomes = outcomes;
            }
            Entry::Vacant(e) => {
                e.insert(JointRecord {
                    targets: targets.clone(),
                    stamps,
                    outcomes,
                });
            }
        }
    } else if !memory.joint.is_empty() {
        memory.joint.remove(&(x, y));
    }
}

/// The stencil indices `lo..=hi` as one sample (their hull).
pub fn stencil_range_sample(lo: u32, hi: u32) -> Sample {
    let mut s = stencil_sample(lo);
    s.value[0] = Range::new(lo as f64, hi as f64);
    s
}

/// A stencil index as the sample a plane stores.
pub fn stencil_sample(index: u32) -> Sample {
    Sample {
        value: [
            Range::exact(index as f64),
            Range::exact(0.0),
            Range::exact(0.0),
            Range::exact(0.0),
        ],
        origin: Origin::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_depth(z: f64, why: Rule) -> PixelOutcome {
        PixelOutcome {
            depth: Some(Sample {
                value: [Range::exact(z); 4],
                origin: Origin::default(),
            }),
            why: Rules::one(why),
            ..PixelOutcome::default()
        }
    }

    #[test]
    fn extending_by_hash_gives_what_pushing_one_by_one_gives() {
        // Past the linear bound, with repeats and both signs of zero (equal outcomes).
        let items: Vec<PixelOutcome> = (0..40)
            .map(|k| match k % 5 {
                0 => with_depth(0.0, Rule::FillRuleTie),
                1 => with_depth(-0.0, Rule::FloatPrecision),
                _ => with_depth((k % 7) as f64, Rule::ClippedVertex),
            })
            .collect();
        let mut pushed = Outcomes::new();
        for o in items.clone() {
            push_unique(&mut pushed, o);
        }
        let mut extended = Outcomes::new();
        extend_unique(&mut extended, items.into_iter());
        assert_eq!(extended, pushed);
        // One zero outcome, with the reasons of both signs joined.
        let zeros = extended
            .iter()
            .filter(|o| o.depth.unwrap().value[0].lo == 0.0);
        let zeros: Vec<&PixelOutcome> = zeros.collect();
        assert_eq!(zeros.len(), 1);
        assert!(
            zeros[0].why.contains(Rule::FillRuleTie) && zeros[0].why.contains(Rule::FloatPrecision)
        );
    }

    fn sample(v: f64, origin: u64) -> Sample {
        Sample {
            value: [Range::exact(v); 4],
            origin: Origin(origin),
        }
    }

    #[test]
    fn distinct_by_hash_gives_what_comparing_with_every_kept_one_gives() {
        // Past the linear bound: repeats, both signs of zero (equal), NaN (equal to nothing),
        // the same value from other geometry (not equal), and the first value again.
        let first = sample(1.0, 0);
        let values: Vec<Sample> = (0..60)
            .map(|k| match k % 6 {
                0 => sample(0.0, 0),
                1 => sample(-0.0, 0),
                2 => sample(f64::NAN, 0),
                3 => sample((k % 13) as f64, 1),
                4 => first,
                _ => sample((k % 11) as f64, 0),
            })
            .collect();
        let mut naive: Vec<Sample> = Vec::new();
        for v in &values {
            if *v != first && !naive.contains(v) {
                naive.push(*v);
            }
        }
        // As write_back does: compared with every kept one up to the bound, then by hash.
        let (mut rest, mut hashed) = (values.iter().copied(), SmallVec::<[Sample; 1]>::new());
        while let Some(v) = rest.next() {
            if v != first && !hashed.contains(&v) {
                hashed.push(v);
                if hashed.len() == LINEAR_DISTINCT {
                    hashed = distinct_hashed(&first, hashed, &mut rest);
                }
            }
        }
        let same = |a: &Sample, b: &Sample| {
            a.origin == b.origin
                && a.value
                    .iter()
                    .zip(&b.value)
                    .all(|(p, q)| p.lo.to_bits() == q.lo.to_bits())
        };
        assert_eq!(hashed.len(), naive.len(), "{hashed:?}");
        assert!(
            hashed.iter().zip(&naive).all(|(a, b)| same(a, b)),
            "{hashed:?}"
        );
        // One zero of either sign from the same geometry, and a NaN each time one is met.
        let zeros = hashed
            .iter()
            .filter(|s| s.value[0].lo == 0.0 && s.origin == Origin(0));
        assert_eq!(zeros.count(), 1);
        assert_eq!(hashed.iter().filter(|s| s.value[0].lo.is_nan()).count(), 10);
    }
}
