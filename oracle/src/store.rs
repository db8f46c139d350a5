//! The oracle's memory: every image as planes of texels, each texel the set of values it may
//! hold. A plane stores raw values: UNORM/SNORM integers, float values, D16/D24 integers or
//! binary32 depth, stencil indices (in channel 0).

use umbra_cases::ir::Format;

use crate::range::{Range, Rgba};
use crate::rule::{Rule, Rules};

/// Most alternatives one texel tracks before they are merged into their hull.
pub const MAX_ALTERNATIVES: usize = 8;

/// Which geometry produced a depth value, for the invariance rule (GL 4.6 Appendix A): two
/// fragments with the same origin have the same depth. `Origin(0)` matches nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Origin(pub u64);

/// One value a texel may hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub value: Rgba,
    pub origin: Origin,
}

/// The values a texel may hold; one, inline, in the common case.
pub type Alternatives = smallvec::SmallVec<[Sample; 1]>;

/// A texel: the values it may hold and the rules that allow more than one.
#[derive(Debug, PartialEq)]
pub struct Texel {
    pub alternatives: Alternatives,
    pub rules: Rules,
}

/// By hand: `SmallVec`'s clone collects through an iterator even for one inline value, and
/// planes are cloned texel by texel (new storage, every read-back).
impl Clone for Texel {
    fn clone(&self) -> Texel {
        let alternatives = match *self.alternatives.as_slice() {
            [one] => Alternatives::from_buf([one]),
            _ => self.alternatives.clone(),
        };
        Texel {
            alternatives,
            rules: self.rules,
        }
    }
}

impl Texel {
    /// A texel that holds exactly `value`.
    pub fn exact(value: Rgba) -> Texel {
        Texel {
            alternatives: smallvec::smallvec![Sample {
                value,
                origin: Origin::default(),
            }],
            rules: Rules::NONE,
        }
    }

    /// Per-channel hull of every alternative.
    pub fn hull(&self) -> Rgba {
        let mut h = self.alternatives[0].value;
        for s in &self.alternatives[1..] {
            for (hc, v) in h.iter_mut().zip(s.value) {
                *hc = hc.hull(v);
            }
        }
        h
    }

    /// True when the texel holds one exact value.
    pub fn is_exact(&self) -> bool {
        self.alternatives.len() == 1 && self.alternatives[0].value.iter().all(|r| r.is_exact())
    }

    /// Adds an alternative, dropping duplicates and merging past [`MAX_ALTERNATIVES`].
    pub fn push(&mut self, s: Sample) {
        if self.alternatives.contains(&s) {
            return;
        }
        self.alternatives.push(s);
        if self.alternatives.len() > MAX_ALTERNATIVES {
            let value = self.hull();
            self.alternatives = smallvec::smallvec![Sample {
                value,
                origin: Origin::default(),
            }];
            self.rules = self.rules.with(Rule::MergedAlternatives);
        }
    }

    /// True when some alternative holds `value` in its first `channels` channels.
    pub fn admits(&self, value: &[f64], channels: usize) -> bool {
        self.alternatives
            .iter()
            .any(|s| (0..channels).all(|c| s.value[c].contains(value[c])))
    }
}

/// Which part of an image a plane holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Aspect {
    Color,
    Depth,
    Stencil,
}

/// One aspect of one image.
#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    pub format: Format,
    pub aspect: Aspect,
    pub width: u32,
    pub height: u32,
    /// Row-major, bottom row first.
    pub texels: Vec<Texel>,
}

impl Plane {
    /// A plane whose texels are all `value` (GL leaves new storage undefined; scenes clear first,
    /// and the lint reports reads of storage never written).
    pub fn filled(format: Format, aspect: Aspect, width: u32, height: u32, value: Rgba) -> Plane {
        Plane {
            format,
            aspect,
            width,
            height,
            texels: vec![Texel::exact(value); (width * height) as usize],
        }
    }

    pub fn index(&self, x: u32, y: u32) -> usize {
        (y * self.width + x) as usize
    }

    pub fn texel(&self, x: u32, y: u32) -> &Texel {
        &self.texels[self.index(x, y)]
    }

    pub fn texel_mut(&mut self, x: u32, y: u32) -> &mut Texel {
        let i = self.index(x, y);
        &mut self.texels[i]
    }

    /// Channels that a verdict compares for this plane.
    pub fn channels(&self) -> usize {
        match self.aspect {
            Aspect::Color => self.format.color_channels(),
            Aspect::Depth | Aspect::Stencil => 1,
        }
    }
}

/// Zero in every channel, alpha included.
pub const ZERO: Rgba = [Range::exact(0.0); 4];
