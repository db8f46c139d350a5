//! A pixel as a draw sees it: the set of joint outcomes, each a colour sample per draw buffer,
//! a depth sample and a stencil value that hold together. The planes keep each aspect's values
//! (the marginals of the outcomes); [`JointRecord`]s keep the tuples where they are correlated.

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
#[derive(Debug, Clone, PartialEq)]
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

/// The pixels whose outcomes are correlated, by position.
pub type JointTable = std::collections::HashMap<(u32, u32), JointRecord>;

fn stamps(memory: &Memory, targets: &TargetSet) -> SmallVec<[u64; 3]> {
    targets.images().map(|id| memory.image(id).writes).collect()
}

/// The marginal texel of one aspect, if the image has that plane.
fn texel(memory: &Memory, id: ImageId, aspect: Aspect, x: u32, y: u32) -> Option<&Texel> {
    memory.image(id).plane(aspect).map(|p| p.texel(x, y))
}

/// The pixel's outcomes: its joint record if one is valid, else every combination of the
/// marginals (merged past [`MAX_OUTCOMES`]).
pub fn read(memory: &Memory, targets: &TargetSet, x: u32, y: u32) -> Outcomes {
    if let Some(record) = memory.joint.get(&(x, y)) {
        if record.targets == *targets && record.stamps == stamps(memory, targets) {
            return record.outcomes.clone();
        }
    }
    product(memory, targets, x, y)
}

/// One aspect's values as the product ranges over them.
struct Marginal<'a> {
    values: SmallVec<[Sample; 1]>,
    rules: Rules,
    texel: Option<&'a Texel>,
}

fn marginal(texel: Option<&Texel>) -> Marginal<'_> {
    match texel {
        None => Marginal {
            values: SmallVec::new(),
            rules: Rules::NONE,
            texel: None,
        },
        Some(t) => Marginal {
            values: t.alternatives.iter().copied().collect(),
            rules: t.rules,
            texel: Some(t),
        },
    }
}

/// Every combination of the aspects' values; the reasons an aspect holds several values are
/// the reasons its combinations differ.
fn product(memory: &Memory, targets: &TargetSet, x: u32, y: u32) -> Outcomes {
    let mut aspects: SmallVec<[Marginal; 3]> = targets
        .colors
        .iter()
        .map(|id| marginal(id.and_then(|id| texel(memory, id, Aspect::Color, x, y))))
        .collect();
    let buffers = aspects.len();
    aspects.push(marginal(
        targets
            .depth
            .and_then(|id| texel(memory, id, Aspect::Depth, x, y)),
    ));
    aspects.push(marginal(
        targets
            .stencil
            .and_then(|id| texel(memory, id, Aspect::Stencil, x, y)),
    ));
    let count = |a: &[Marginal]| a.iter().map(|m| m.values.len().max(1)).product::<usize>();
    let mut merged = Rules::NONE;
    while count(&aspects) > MAX_OUTCOMES {
        let widest = (0..aspects.len())
            .max_by_key(|&i| aspects[i].values.len())
            .expect("a pixel has aspects");
        let hull = aspects[widest]
            .texel
            .map(Texel::hull)
            .expect("several values");
        aspects[widest].values = smallvec::smallvec![Sample {
            value: hull,
            origin: Origin::default(),
        }];
        merged = merged.with(Rule::MergedAlternatives);
    }
    let why = aspects
        .iter()
        .filter(|m| m.values.len() > 1)
        .fold(merged, |r, m| r.union(m.rules));
    let mut out: Outcomes = smallvec::smallvec![PixelOutcome {
        colors: SmallVec::new(),
        depth: None,
        stencil: None,
        why: if count(&aspects) > 1 { why } else { merged },
        tags: SmallVec::new(),
    }];
    for (i, m) in aspects.iter().enumerate() {
        let set = |o: &mut PixelOutcome, v: Option<Sample>| match i {
            _ if i < buffers => o.colors.push(v),
            _ if i == buffers => o.depth = v,
            _ => o.stencil = v,
        };
        if m.values.len() <= 1 {
            for o in &mut out {
                set(o, m.values.first().copied());
            }
            continue;
        }
        let mut next = Outcomes::new();
        for o in &out {
            for v in &m.values {
                let mut o = o.clone();
                set(&mut o, Some(*v));
                next.push(o);
            }
        }
        out = next;
    }
    out
}

/// Adds `o` unless an equal outcome is there (their reasons joined).
pub fn push_unique(set: &mut Outcomes, o: PixelOutcome) {
    match set.iter_mut().find(|p| {
        (&p.colors, p.depth, p.stencil, &p.tags) == (&o.colors, o.depth, o.stencil, &o.tags)
    }) {
        Some(p) => p.why = p.why.union(o.why),
        None => set.push(o),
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
/// else forgets any record of the pixel.
pub fn store(memory: &mut Memory, targets: &TargetSet, x: u32, y: u32, outcomes: Outcomes) {
    if outcomes.len() > 1 && outcomes.len() <= MAX_OUTCOMES {
        let record = JointRecord {
            targets: targets.clone(),
            stamps: stamps(memory, targets),
            outcomes,
        };
        memory.joint.insert((x, y), record);
    } else if !memory.joint.is_empty() {
        memory.joint.remove(&(x, y));
    }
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
