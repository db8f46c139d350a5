//! The blit coordinate mapping on one axis, in exact rationals (Vulkan 1.3 §20.5
//! vkCmdBlitImage states it; GL 4.6 §18.3.1 implies it): for destination pixel `i`,
//! `u = s0 + (i + 1/2 - d0) * (s1 - s0) / (d1 - d0)`.

/// One axis of a blit: source and destination bounds as given (reversed allowed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Axis {
    pub s0: i64,
    pub s1: i64,
    pub d0: i64,
    pub d1: i64,
}

/// A non-negative-denominator rational `num / den`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ratio {
    pub num: i64,
    pub den: i64,
}

impl Ratio {
    pub fn floor(self) -> i64 {
        self.num.div_euclid(self.den)
    }

    /// True when the value is an integer.
    pub fn is_integer(self) -> bool {
        self.num.rem_euclid(self.den) == 0
    }

    /// Round-to-nearest-even of `self * scale`.
    pub fn round_even_scaled(self, scale: i64) -> i64 {
        let n = self.num * scale;
        let (q, r) = (n.div_euclid(self.den), n.rem_euclid(self.den));
        match (2 * r).cmp(&self.den) {
            std::cmp::Ordering::Less => q,
            std::cmp::Ordering::Greater => q + 1,
            std::cmp::Ordering::Equal => q + (q & 1),
        }
    }

    /// The fractional part as a real.
    pub fn fract(self) -> f64 {
        self.num.rem_euclid(self.den) as f64 / self.den as f64
    }

    /// The value rounded once to binary32.
    pub fn to_f32(self) -> f32 {
        // Both fit 53 bits, so the f64 quotient is correctly rounded; its rounding to binary32
        // can double-round only at values no blit of this size produces.
        (self.num as f64 / self.den as f64) as f32
    }
}

impl Axis {
    pub fn new(s0: i32, s1: i32, d0: i32, d1: i32) -> Axis {
        Axis {
            s0: s0 as i64,
            s1: s1 as i64,
            d0: d0 as i64,
            d1: d1 as i64,
        }
    }

    /// True when either rectangle has no extent on this axis.
    pub fn is_empty(self) -> bool {
        self.s0 == self.s1 || self.d0 == self.d1
    }

    /// The source coordinate `u` of destination pixel `i`.
    pub fn coord(self, i: i64) -> Ratio {
        let mut num =
            (2 * i + 1 - 2 * self.d0) * (self.s1 - self.s0) + 2 * self.s0 * (self.d1 - self.d0);
        let mut den = 2 * (self.d1 - self.d0);
        if den < 0 {
            num = -num;
            den = -den;
        }
        Ratio { num, den }
    }

    /// `u - 1/2`, the LINEAR cell coordinate (`den` is even, so this stays exact).
    pub fn linear_coord(self, i: i64) -> Ratio {
        let u = self.coord(i);
        Ratio {
            num: u.num - u.den / 2,
            den: u.den,
        }
    }

    /// Destination pixels `[lo, hi)` the rectangle covers.
    pub fn dst_span(self) -> (i64, i64) {
        (self.d0.min(self.d1), self.d0.max(self.d1))
    }

    /// Source texels `[lo, hi)` the rectangle covers.
    pub fn src_span(self) -> (i64, i64) {
        (self.s0.min(self.s1), self.s0.max(self.s1))
    }

    /// Source texels `[lo, hi]` of the source rectangle inside a buffer of `extent` texels
    /// (the optional LINEAR rectangle clamp).
    pub fn src_clamp(self, extent: u32) -> (i64, i64) {
        let lo = self.s0.min(self.s1).max(0);
        let hi = (self.s0.max(self.s1) - 1).min(extent as i64 - 1);
        (lo.min(hi), hi)
    }

    /// True when the source rectangle reaches outside a buffer of `extent` texels.
    pub fn src_outside(self, extent: u32) -> bool {
        self.s0.min(self.s1) < 0 || self.s0.max(self.s1) > extent as i64
    }

    /// True when one rectangle runs the other way (the blit flips this axis).
    pub fn is_reversed(self) -> bool {
        (self.s1 < self.s0) != (self.d1 < self.d0)
    }

    /// True when source and destination extents differ.
    pub fn is_scaled(self) -> bool {
        (self.s1 - self.s0).abs() != (self.d1 - self.d0).abs()
    }

    /// True when both rectangles are the whole of their buffers, unreversed: the class in
    /// which the Mesa tie models below were measured.
    pub fn is_whole(self, src_extent: u32, dst_extent: u32) -> bool {
        self.s0 == 0 && self.s1 == src_extent as i64 && self.d0 == 0 && self.d1 == dst_extent as i64
    }
}
