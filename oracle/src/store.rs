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
///
/// A plane is dense (one texel per pixel) or uniform: a single texel stands for every pixel,
/// which is how new storage and a whole-plane clear stay O(1). Read texels through
/// [`Plane::texel`] or [`Plane::iter`]; [`Plane::texel_mut`] makes a uniform plane dense first.
#[derive(Debug, Clone)]
pub struct Plane {
    pub format: Format,
    pub aspect: Aspect,
    pub width: u32,
    pub height: u32,
    /// Row-major, bottom row first; a single texel while the plane is uniform.
    pub texels: Vec<Texel>,
}

impl Plane {
    /// A plane whose texels are all `value` (GL leaves new storage undefined; scenes clear first,
    /// and the lint reports reads of storage never written). Dense.
    pub fn filled(format: Format, aspect: Aspect, width: u32, height: u32, value: Rgba) -> Plane {
        let mut plane = Plane::uniform(format, aspect, width, height, Texel::exact(value));
        plane.make_dense();
        plane
    }

    /// A plane whose every texel is `texel`, held once.
    pub fn uniform(format: Format, aspect: Aspect, width: u32, height: u32, texel: Texel) -> Plane {
        Plane {
            format,
            aspect,
            width,
            height,
            texels: vec![texel],
        }
    }

    /// Pixels of the plane.
    pub fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// True while one texel stands for every pixel.
    pub fn is_uniform(&self) -> bool {
        self.texels.len() < self.pixels()
    }

    /// Texels held: one per pixel, or one for a uniform plane.
    pub fn held(&self) -> usize {
        self.texels.len()
    }

    /// Holds one texel per pixel from now on.
    pub fn make_dense(&mut self) {
        if !self.is_uniform() {
            return;
        }
        let n = self.pixels();
        let t = &self.texels[0];
        // One inline value (the usual uniform plane: new storage, a clear) is written out
        // directly, without a clone's checks per texel.
        self.texels = match *t.alternatives.as_slice() {
            [one] => {
                let rules = t.rules;
                (0..n)
                    .map(|_| Texel {
                        alternatives: Alternatives::from_buf([one]),
                        rules,
                    })
                    .collect()
            }
            _ => vec![t.clone(); n],
        };
    }

    /// This plane with one texel per pixel.
    pub fn into_dense(mut self) -> Plane {
        self.make_dense();
        self
    }

    pub fn index(&self, x: u32, y: u32) -> usize {
        (y * self.width + x) as usize
    }

    pub fn texel(&self, x: u32, y: u32) -> &Texel {
        if self.is_uniform() {
            return &self.texels[0];
        }
        &self.texels[self.index(x, y)]
    }

    pub fn texel_mut(&mut self, x: u32, y: u32) -> &mut Texel {
        self.make_dense();
        let i = self.index(x, y);
        &mut self.texels[i]
    }

    /// Every texel, row-major from the bottom row (a uniform plane's one texel per pixel).
    pub fn iter(&self) -> impl Iterator<Item = &Texel> + '_ {
        let repeat = if self.is_uniform() { self.pixels() } else { 1 };
        self.texels
            .iter()
            .flat_map(move |t| std::iter::repeat_n(t, repeat))
    }

    /// Runs `f` on every texel in the rectangle `[x0, x1) x [y0, y1)`. `f` must not depend on
    /// where the texel is: a rectangle that covers a uniform plane changes its one texel.
    pub fn for_each_in(&mut self, [x0, y0, x1, y1]: [u32; 4], mut f: impl FnMut(&mut Texel)) {
        let whole = x0 == 0 && y0 == 0 && x1 >= self.width && y1 >= self.height;
        if whole && self.is_uniform() {
            f(&mut self.texels[0]);
            return;
        }
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        self.make_dense();
        let width = self.width as usize;
        for row in self
            .texels
            .chunks_exact_mut(width)
            .take(y1 as usize)
            .skip(y0 as usize)
        {
            row[x0 as usize..(x1 as usize).min(width)]
                .iter_mut()
                .for_each(&mut f);
        }
    }

    /// Runs `f` on every texel; see [`Plane::for_each_in`].
    pub fn for_each_mut(&mut self, f: impl FnMut(&mut Texel)) {
        self.for_each_in([0, 0, self.width, self.height], f);
    }

    /// Every texel that differs from `before`'s (the same plane earlier) may also hold what it
    /// held then, by `rule`.
    pub fn admit(&mut self, before: &Plane, rule: Rule) {
        if *self == *before {
            return;
        }
        self.make_dense();
        for (now, was) in self.texels.iter_mut().zip(before.iter()) {
            if now != was {
                for s in &was.alternatives {
                    now.push(*s);
                }
                now.rules = now.rules.union(was.rules).with(rule);
            }
        }
    }

    /// Channels that a verdict compares for this plane.
    pub fn channels(&self) -> usize {
        match self.aspect {
            Aspect::Color => self.format.color_channels(),
            Aspect::Depth | Aspect::Stencil => 1,
        }
    }
}

/// Planes are equal when they hold the same texel at every pixel, uniform or not.
impl PartialEq for Plane {
    fn eq(&self, other: &Plane) -> bool {
        (self.format, self.aspect, self.width, self.height)
            == (other.format, other.aspect, other.width, other.height)
            && self.iter().eq(other.iter())
    }
}

/// Zero in every channel, alpha included.
pub const ZERO: Rgba = [Range::exact(0.0); 4];

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(v: f64) -> Sample {
        Sample {
            value: [Range::exact(v); 4],
            origin: Origin::default(),
        }
    }

    fn plane(width: u32, height: u32, v: f64) -> Plane {
        Plane::uniform(
            Format::Rgba8,
            Aspect::Color,
            width,
            height,
            Texel::exact([Range::exact(v); 4]),
        )
    }

    #[test]
    fn planes_are_equal_by_size_format_and_every_texel_however_held() {
        let uniform = plane(4, 2, 1.0);
        assert_eq!(uniform, uniform.clone().into_dense());
        let mut one_texel = uniform.clone();
        one_texel.texel_mut(3, 1).alternatives[0].value[0] = Range::exact(2.0);
        assert_ne!(uniform, one_texel);
        assert_ne!(uniform, plane(2, 4, 1.0));
        let depth = Plane {
            aspect: Aspect::Depth,
            ..uniform.clone()
        };
        assert_ne!(uniform, depth);
    }

    #[test]
    fn an_empty_rectangle_leaves_a_uniform_plane_as_it_is_held() {
        // Nothing to change: no texel visited, and the plane keeps its one texel (what a
        // prediction's memory peak counts).
        let mut p = plane(4, 2, 1.0);
        for rect in [[2, 0, 2, 2], [0, 1, 4, 1], [3, 0, 1, 2]] {
            p.for_each_in(rect, |_| panic!("{rect:?} holds no texel"));
            assert_eq!(p.held(), 1, "{rect:?}");
        }
    }

    #[test]
    fn a_texel_keeps_max_alternatives_apart_and_merges_one_more_into_their_hull() {
        let mut t = Texel::exact([Range::exact(0.0); 4]);
        for v in 1..MAX_ALTERNATIVES {
            t.push(sample(v as f64));
        }
        // A value held already is not pushed again.
        t.push(sample(0.0));
        assert_eq!(t.alternatives.len(), MAX_ALTERNATIVES, "{t:?}");
        assert_eq!(t.rules, Rules::NONE);
        t.push(sample(20.0));
        assert_eq!(t.alternatives.len(), 1, "{t:?}");
        assert_eq!(t.alternatives[0].value, [Range::new(0.0, 20.0); 4]);
        assert!(t.rules.contains(Rule::MergedAlternatives), "{t:?}");
    }
}
