//! The value type of the oracle: a closed interval of reals.
//!
//! In a driver profile every interval is a single point (the value the driver computes, bit for
//! bit); in spec mode an interval is every value the spec allows. Binary32, binary16 and every
//! fixed-point integer the pipeline stores are exactly representable in an f64, so one type
//! carries them all.

use serde::{Deserialize, Serialize};

/// The closed interval `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
}

impl Range {
    /// Every real: a value the spec leaves entirely open.
    pub const ANY: Range = Range {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// The single value `v`.
    pub const fn exact(v: f64) -> Range {
        Range { lo: v, hi: v }
    }

    /// `[lo, hi]`; the bounds may come in either order.
    pub fn new(a: f64, b: f64) -> Range {
        Range {
            lo: a.min(b),
            hi: a.max(b),
        }
    }

    /// True when the interval holds one value.
    pub fn is_exact(self) -> bool {
        self.lo == self.hi
    }

    /// The value of an exact interval.
    pub fn value(self) -> Option<f64> {
        self.is_exact().then_some(self.lo)
    }

    /// True when `v` is in the interval; [`Range::ANY`] holds every value, NaN included (storage
    /// never written may hold any bit pattern, GL 4.6 §8.5).
    pub fn contains(self, v: f64) -> bool {
        (self.lo <= v && v <= self.hi) || (v.is_nan() && self == Range::ANY)
    }

    /// Smallest interval holding both.
    pub fn hull(self, other: Range) -> Range {
        Range {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Applies a monotonically non-decreasing function to both bounds (once when they are the
    /// same bits: `f` is a function, so both ends would give the same value).
    pub fn map_monotonic(self, f: impl Fn(f64) -> f64) -> Range {
        if self.is_one_value() {
            return Range::exact(f(self.lo));
        }
        Range::new(f(self.lo), f(self.hi))
    }

    /// True when both bounds are the same bits (unlike [`Range::is_exact`], `-0.0` and `0.0`
    /// differ, and a NaN is one value).
    pub fn is_one_value(self) -> bool {
        self.lo.to_bits() == self.hi.to_bits()
    }

    /// Clamps both bounds to `[lo, hi]`.
    pub fn clamp(self, lo: f64, hi: f64) -> Range {
        Range {
            lo: self.lo.clamp(lo, hi),
            hi: self.hi.clamp(lo, hi),
        }
    }

    /// Widens by `e` on both sides.
    pub fn widen(self, e: f64) -> Range {
        Range {
            lo: self.lo - e,
            hi: self.hi + e,
        }
    }

    pub fn min(self, o: Range) -> Range {
        Range::new(self.lo.min(o.lo), self.hi.min(o.hi))
    }

    pub fn max(self, o: Range) -> Range {
        Range::new(self.lo.max(o.lo), self.hi.max(o.hi))
    }
}

/// A colour value, four channels (r, g, b, a).
pub type Rgba = [Range; 4];

/// Four exact channels.
pub fn rgba_exact(c: [f32; 4]) -> Rgba {
    c.map(|v| Range::exact(v as f64))
}

impl std::ops::Add for Range {
    type Output = Range;

    fn add(self, o: Range) -> Range {
        Range::new(self.lo + o.lo, self.hi + o.hi)
    }
}

impl std::ops::Sub for Range {
    type Output = Range;

    fn sub(self, o: Range) -> Range {
        Range::new(self.lo - o.hi, self.hi - o.lo)
    }
}

impl std::ops::Mul for Range {
    type Output = Range;

    /// Product; an unbounded side times an exact zero is zero (the values are finite, only
    /// their bounds are unknown).
    fn mul(self, o: Range) -> Range {
        let m = |a: f64, b: f64| if a == 0.0 || b == 0.0 { 0.0 } else { a * b };
        let p = [
            m(self.lo, o.lo),
            m(self.lo, o.hi),
            m(self.hi, o.lo),
            m(self.hi, o.hi),
        ];
        Range {
            lo: p.iter().copied().fold(f64::INFINITY, f64::min),
            hi: p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Range;

    #[test]
    fn interval_arithmetic_takes_the_extreme_ends() {
        let (a, b) = (Range::new(1.0, 2.0), Range::new(0.5, 1.0));
        // [1, 2] - [0.5, 1]: the least is 1 - 1, the most 2 - 0.5.
        assert_eq!(a - b, Range::new(0.0, 1.5));
        assert_eq!(a + b, Range::new(1.5, 3.0));
        assert_eq!(b - a, Range::new(-1.5, 0.0));
        // A product's ends are among the four products of ends: [-1, 2] x [3, 4].
        assert_eq!(
            Range::new(-1.0, 2.0) * Range::new(3.0, 4.0),
            Range::new(-4.0, 8.0)
        );
    }

    #[test]
    fn an_unbounded_side_times_an_exact_zero_is_zero() {
        let zero = Range::exact(0.0);
        assert_eq!(Range::ANY * zero, zero);
        assert_eq!(zero * Range::new(f64::NEG_INFINITY, 1.0), zero);
    }
}
