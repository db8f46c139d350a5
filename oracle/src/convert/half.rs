//! Binary16 (GL 4.6 §2.3.4.2) arithmetic on f64: neighbours and round-to-nearest-even, with the
//! values carried as the f64 they denote (every binary16 value is exact in an f64).

/// Largest finite binary16 value.
pub const MAX: f64 = 65504.0;
/// Smallest positive normal binary16 value, 2^-14.
pub const MIN_NORMAL: f64 = 1.0 / 16384.0;

/// Spacing of binary16 values in the binade of `m` (m >= 0, finite): 2^(e-10), e >= -14.
fn ulp(m: f64) -> f64 {
    let e = if m < MIN_NORMAL {
        -14
    } else {
        m.log2().floor() as i32
    };
    // `log2` may be off by one next to a power of two: fix the binade exactly.
    let e = if m >= MIN_NORMAL && 2f64.powi(e) > m {
        e - 1
    } else if m >= MIN_NORMAL && 2f64.powi(e + 1) <= m {
        e + 1
    } else {
        e
    };
    2f64.powi(e - 10)
}

/// The greatest binary16 value <= `x` and the least >= `x` (both `x` when it is one); past the
/// largest finite value the upper neighbour is infinity. NaN gives NaN.
pub fn neighbours(x: f64) -> (f64, f64) {
    if x.is_nan() || x.is_infinite() {
        return (x, x);
    }
    let m = x.abs();
    let (down, up) = if m > MAX {
        (MAX, f64::INFINITY)
    } else {
        let u = ulp(m);
        // Division and multiplication by a power of two are exact.
        ((m / u).floor() * u, (m / u).ceil() * u)
    };
    if x < 0.0 {
        (-up, -down)
    } else {
        (down, up)
    }
}

/// IEEE round-to-nearest-even of `x` to binary16, overflowing to infinity at MAX + ulp/2.
pub fn round_nearest_even(x: f64) -> f64 {
    if x.is_nan() || x.is_infinite() {
        return x;
    }
    let m = x.abs();
    let r = if m >= MAX + 16.0 {
        f64::INFINITY
    } else {
        let u = ulp(m.min(MAX));
        (m / u).round_ties_even() * u
    };
    r.copysign(x)
}

/// Round-toward-zero of `x` to binary16; past the largest finite value it gives that value
/// (IEEE RTZ overflow). Infinities and NaN pass through.
pub fn round_toward_zero(x: f64) -> f64 {
    if x.is_nan() || x.is_infinite() {
        return x;
    }
    let m = x.abs();
    let r = if m >= MAX {
        MAX
    } else {
        let u = ulp(m);
        (m / u).trunc() * u
    };
    r.copysign(x)
}
