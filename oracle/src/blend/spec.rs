//! Spec-mode blending (GL 4.6 §17.3.6): every value an implementation may store.
//!
//! The rule (Rule::BlendPrecision): blending "is performed with a precision and dynamic range no
//! lower than that used to represent destination components". The model takes this literally:
//! every operand (source colour, constant, factor) and every intermediate result (product, sum)
//! may be represented at the destination's precision, rounded to either neighbour on the
//! destination's grid (UNORM/SNORM steps, binary16 or binary32 values), or kept exact. The
//! interval of all such evaluations is the hull over the evaluation orders drivers use: the
//! canonical `s*Fs ± d*Fd`, the factored `(s ± d)*F` when both factors are the same, and the
//! lerp `d + Fs*(s - d)` when the factors are complementary.
//!
//! Fixed-point values are carried in integer units of one step (raw values), so the fixed-point
//! model is exact integer arithmetic; float values are carried as reals with directed rounding.

use umbra_cases::ir::{BlendComponent, BlendEquation, BlendState, ChannelType, Format};

use super::factor::{complementary, component, factor, FactorArith, Operands};
use crate::convert::{floor_ceil_product, half, snorm_max, unorm_max};
use crate::range::{Range, Rgba};
use crate::rule::{Rule, Rules};

/// The destination's grid.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Grid {
    /// Fixed point in raw units: values in `[min, max]` integers, `max` stands for 1.
    Fixed {
        min: f64,
        max: f64,
    },
    F16,
    F32,
}

impl Grid {
    fn of(ty: ChannelType) -> Grid {
        match ty {
            ChannelType::Unorm(b) => Grid::Fixed {
                min: 0.0,
                max: unorm_max(b),
            },
            ChannelType::Snorm(b) => Grid::Fixed {
                min: -snorm_max(b),
                max: snorm_max(b),
            },
            ChannelType::Float16 => Grid::F16,
            ChannelType::Float32 => Grid::F32,
        }
    }

    fn one(self) -> f64 {
        match self {
            Grid::Fixed { max, .. } => max,
            _ => 1.0,
        }
    }

    /// Either-way rounding of an interval (in units) onto the grid.
    fn snap(self, r: Range) -> Range {
        match self {
            Grid::Fixed { .. } => Range::new(r.lo.floor(), r.hi.ceil()),
            Grid::F16 => Range::new(half::neighbours(r.lo).0, half::neighbours(r.hi).1),
            Grid::F32 => Range::new(f32_down(r.lo), f32_up(r.hi)),
        }
    }

    /// A real (an input colour) as units on the grid; fixed point clamps it first (§17.3.6.1).
    fn to_units(self, r: Range) -> Range {
        match self {
            Grid::Fixed { min, max } => {
                let r = r.clamp(min / max, 1.0);
                Range::new(
                    floor_ceil_product(r.lo, max).0,
                    floor_ceil_product(r.hi, max).1,
                )
            }
            _ => self.snap(r),
        }
    }

    /// The blend constant in units. GL 4.6 §17.3.6.5 clamps it to [0, 1] only for an unsigned
    /// normalized destination; a signed one keeps it as set and clamps only the factors formed
    /// from it (§17.3.6.1), so ONE_MINUS_CONSTANT of 1.5 is -0.5. Vulkan 1.3 clamps no constant,
    /// which on a UNORM destination gives the same factors once they are clamped.
    fn constant_units(self, v: f32) -> Range {
        match self {
            Grid::Fixed { min, max } if min < 0.0 => {
                let (lo, hi) = floor_ceil_product(v as f64, max);
                Range::new(lo, hi)
            }
            _ => self.to_units(Range::exact(v as f64)),
        }
    }

    /// Fixed point clamps factors and results to its range; float does not.
    fn clamp(self, r: Range) -> Range {
        match self {
            Grid::Fixed { min, max } => r.clamp(min, max),
            _ => r,
        }
    }
}

fn f32_down(x: f64) -> f64 {
    let f = x as f32;
    if (f as f64) > x {
        f.next_down() as f64
    } else {
        f as f64
    }
}

fn f32_up(x: f64) -> f64 {
    let f = x as f32;
    if (f as f64) < x {
        f.next_up() as f64
    } else {
        f as f64
    }
}

/// `a + b` rounded down (`up` false) or up, from the exact two-sum residual.
fn add_dir(a: f64, b: f64, up: bool) -> f64 {
    let s = a + b;
    if !s.is_finite() {
        return s;
    }
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    match (up, err) {
        (true, e) if e > 0.0 => s.next_up(),
        (false, e) if e < 0.0 => s.next_down(),
        _ => s,
    }
}

/// `a * b` rounded down or up (from the FMA residual); zero times anything is zero.
fn mul_dir(a: f64, b: f64, up: bool) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    let p = a * b;
    if !p.is_finite() {
        return p;
    }
    let err = a.mul_add(b, -p);
    match (up, err) {
        (true, e) if e > 0.0 => p.next_up(),
        (false, e) if e < 0.0 => p.next_down(),
        _ => p,
    }
}

fn add(a: Range, b: Range) -> Range {
    Range::new(add_dir(a.lo, b.lo, false), add_dir(a.hi, b.hi, true))
}

fn neg(a: Range) -> Range {
    Range::new(-a.hi, -a.lo)
}

/// Exact product in units (fixed point divides by the unit), as a rigorous interval.
fn mul(g: Grid, a: Range, b: Range) -> Range {
    // The products of the ends, each pair once: an exact operand repeats its pairs, and the
    // least and greatest of a repeated product are those of one.
    let ends = |r: Range| if r.is_one_value() { 1 } else { 2 };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &x in &[a.lo, a.hi][..ends(a)] {
        for &y in &[b.lo, b.hi][..ends(b)] {
            lo = lo.min(mul_dir(x, y, false));
            hi = hi.max(mul_dir(x, y, true));
        }
    }
    match g {
        // Integer products are exact; p / max is exact when integral and at least 1/max from
        // an integer otherwise, so flooring the f64 quotient is exact.
        Grid::Fixed { max, .. } => Range::new((lo / max).floor(), (hi / max).ceil()),
        _ => Range::new(lo, hi),
    }
}

/// An operand of factor selection: every value it may take, in units of its grid.
#[derive(Clone, Copy)]
struct GridUnits {
    units: Range,
    grid: Grid,
}

impl GridUnits {
    fn on(grid: Grid, units: Range) -> GridUnits {
        GridUnits { units, grid }
    }
}

impl FactorArith for GridUnits {
    fn zero() -> GridUnits {
        GridUnits::on(Grid::F32, Range::exact(0.0))
    }
    fn one() -> GridUnits {
        GridUnits::on(Grid::F32, Range::exact(1.0))
    }
    fn one_minus(self) -> GridUnits {
        let g = self.grid;
        let one = Range::exact(g.one());
        GridUnits::on(g, g.clamp(g.snap(add(one, neg(self.units)))))
    }
    fn min(self, o: GridUnits) -> GridUnits {
        GridUnits::on(self.grid, self.units.min(o.units))
    }
}

/// A factor's value in units (ZERO and ONE come back grid-less and are rescaled here).
fn factor_units(
    g: Grid,
    f: umbra_cases::ir::BlendFactor,
    ch: usize,
    o: &Operands<GridUnits>,
) -> Range {
    use umbra_cases::ir::BlendFactor::{One, SrcAlphaSaturate, Zero};
    match f {
        Zero => Range::exact(0.0),
        One => Range::exact(g.one()),
        SrcAlphaSaturate if ch == 3 => Range::exact(g.one()),
        _ => g.clamp(factor(f, ch, o).units),
    }
}

/// Every value of one channel, in units.
fn channel(g: Grid, comp: &BlendComponent, ch: usize, o: &Operands<GridUnits>) -> Range {
    let (s, d) = (o.s[ch].units, o.d[ch].units);
    let fs = factor_units(g, comp.src, ch, o);
    let fd = factor_units(g, comp.dst, ch, o);
    let sf = g.snap(mul(g, s, fs));
    let df = g.snap(mul(g, d, fd));
    let r = match comp.equation {
        BlendEquation::Min => return s.min(d),
        BlendEquation::Max => return s.max(d),
        BlendEquation::Add => g.snap(add(sf, df)),
        BlendEquation::Subtract => g.snap(add(sf, neg(df))),
        BlendEquation::ReverseSubtract => g.snap(add(df, neg(sf))),
    };
    let mut r = r;
    if comp.src == comp.dst {
        let sum = match comp.equation {
            BlendEquation::Add => add(s, d),
            BlendEquation::Subtract => add(s, neg(d)),
            _ => add(d, neg(s)),
        };
        r = r.hull(g.snap(mul(g, g.snap(sum), fs)));
    }
    if comp.equation == BlendEquation::Add && complementary(comp) {
        let diff = g.snap(add(s, neg(d)));
        r = r.hull(g.snap(add(d, g.snap(mul(g, fs, diff)))));
    }
    r
}

/// Spec-mode blend of one fragment; see the module documentation for the rule.
pub fn output(
    format: Format,
    ty: ChannelType,
    state: &BlendState,
    src: Rgba,
    dst_raw: Rgba,
    constant: [f32; 4],
) -> (Rgba, Rules) {
    let g = Grid::of(ty);
    // Destination alpha of a format without alpha reads 1 (GL 4.6 Table 15.1).
    let mut d = [GridUnits::on(g, Range::exact(0.0)); 4];
    d[3] = GridUnits::on(g, Range::exact(g.one()));
    for (c, v) in d.iter_mut().enumerate().take(format.color_channels()) {
        *v = GridUnits::on(g, g.clamp(dst_raw[c]));
    }
    let o = Operands {
        s: src.map(|v| GridUnits::on(g, g.to_units(v))),
        d,
        c: constant.map(|v| GridUnits::on(g, g.constant_units(v))),
    };
    let mut out = [Range::exact(0.0); 4];
    let mut rules = Rules::NONE;
    for (c, v) in out.iter_mut().enumerate().take(format.color_channels()) {
        *v = g.clamp(channel(g, component(state, c), c, &o));
        if !v.is_exact() {
            rules = rules.with(Rule::BlendPrecision);
        }
    }
    (out, rules)
}
