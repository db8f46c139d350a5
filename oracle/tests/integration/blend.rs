//! Blending (GL 4.6 §17.3.6): spec mode and the llvmpipe / softpipe profiles. Expectations are
//! derived in each test from the rule it names, never from the oracle's own code.

use umbra_cases::ir::{BlendComponent, BlendEquation, BlendFactor, BlendState, Format};
use umbra_oracle::blend::output;
use umbra_oracle::model::{Driver, Model};
use umbra_oracle::range::{rgba_exact, Range};
use umbra_oracle::rule::Rule;

use crate::sweep::{COLOR_FORMATS, DRIVERS};
use BlendEquation::*;
use BlendFactor::*;

/// Blending on, `eq` with `src` and `dst` for both RGB and alpha.
pub(crate) fn state(eq: BlendEquation, src: BlendFactor, dst: BlendFactor) -> BlendState {
    let c = BlendComponent {
        equation: eq,
        src,
        dst,
    };
    BlendState {
        enabled: true,
        color: c,
        alpha: c,
    }
}

fn run(m: Model, f: Format, st: &BlendState, s: [f32; 4], d: [f32; 4], k: [f32; 4]) -> [Range; 4] {
    output(m, f, st, rgba_exact(s), rgba_exact(d), k).0
}

fn values(r: [Range; 4]) -> [f64; 4] {
    r.map(|v| v.value().expect("a profile gives one value"))
}

// RGBA8 operands on the 8-bit grid: source 0.2, 0.4, 0.6, 0.8 quantize to 51, 102, 153, 204
// (fl32(0.2f * 255) = 51.0000007 rounds to 51, and so on), the constant likewise.
const S: [f32; 4] = [0.2, 0.4, 0.6, 0.8];
const S8: [i64; 4] = [51, 102, 153, 204];
const D8: [i64; 4] = [255, 0, 128, 64];

/// Table 17.2 by hand for the operands above, in 8-bit units per channel (r, g, b, a).
fn factor8(f: BlendFactor) -> [i64; 4] {
    match f {
        Zero => [0; 4],
        One => [255; 4],
        SrcColor | ConstantColor => S8,
        OneMinusSrcColor | OneMinusConstantColor => [204, 153, 102, 51],
        DstColor => D8,
        OneMinusDstColor => [0, 255, 127, 191],
        SrcAlpha | ConstantAlpha => [204; 4],
        OneMinusSrcAlpha | OneMinusConstantAlpha => [51; 4],
        DstAlpha => [64; 4],
        OneMinusDstAlpha => [191; 4],
        // min(As, 1 - Ad) = min(204, 191) for colour, 1 for alpha.
        SrcAlphaSaturate => [191, 191, 191, 255],
    }
}

/// round(a * b / 255); never a tie, since 2ab is even and 255 * odd is odd.
fn round_mul(a: i64, b: i64) -> i64 {
    (2 * a * b + 255) / 510
}

fn pairs() -> Vec<(BlendFactor, BlendFactor)> {
    let mut v = vec![];
    for f in BlendFactor::ALL {
        v.extend([(f, Zero), (f, OneMinusSrcAlpha), (One, f), (SrcAlpha, f)]);
    }
    v
}

#[test]
fn disabled_is_plain_conversion() {
    let st = BlendState::default();
    let (v, rules) = output(
        Model::GL_SPEC,
        Format::Rgba8,
        &st,
        rgba_exact([0.5; 4]),
        rgba_exact([9.0; 4]),
        [0.0; 4],
    );
    assert_eq!(v[0], Range::new(127.0, 128.0));
    assert!(rules.contains(Rule::NormalizedConversion));
}

#[test]
fn llvmpipe_rgba8_every_factor_and_equation() {
    // llvmpipe: sat(mul8(s, Fs) ± mul8(d, Fd)) with mul8 = round(a*b/255), saturating at 0 and
    // 255; MIN/MAX ignore the factors.
    let d = D8.map(|x| x as f32);
    for (fs, fd) in pairs() {
        for eq in [Add, Subtract, ReverseSubtract] {
            let got = values(run(
                Model::profile(Driver::Llvmpipe),
                Format::Rgba8,
                &state(eq, fs, fd),
                S,
                d,
                S,
            ));
            for c in 0..4 {
                let a = round_mul(S8[c], factor8(fs)[c]);
                let b = round_mul(D8[c], factor8(fd)[c]);
                let want = match eq {
                    Add => a + b,
                    Subtract => a - b,
                    _ => b - a,
                }
                .clamp(0, 255);
                assert_eq!(got[c], want as f64, "{eq:?} {fs:?} {fd:?} channel {c}");
            }
        }
    }
    let min = values(run(
        Model::profile(Driver::Llvmpipe),
        Format::Rgba8,
        &state(Min, SrcAlpha, One),
        S,
        d,
        S,
    ));
    assert_eq!(min, [51.0, 0.0, 128.0, 64.0]);
    let max = values(run(
        Model::profile(Driver::Llvmpipe),
        Format::Rgba8,
        &state(Max, Zero, Zero),
        S,
        d,
        S,
    ));
    assert_eq!(max, [255.0, 102.0, 153.0, 204.0]);
}

/// Table 17.2 with the real f32 operands (in 8-bit units): the source 0.2f is 51.0000007
/// units, not 51, so source-derived factors are off the grid.
fn factor_real(f: BlendFactor, c: usize) -> f64 {
    let s = S.map(|x| x as f64 * 255.0);
    let d = D8.map(|x| x as f64);
    match f {
        Zero => 0.0,
        One => 255.0,
        SrcColor | ConstantColor => s[c],
        OneMinusSrcColor | OneMinusConstantColor => 255.0 - s[c],
        DstColor => d[c],
        OneMinusDstColor => 255.0 - d[c],
        SrcAlpha | ConstantAlpha => s[3],
        OneMinusSrcAlpha | OneMinusConstantAlpha => 255.0 - s[3],
        DstAlpha => d[3],
        OneMinusDstAlpha => 255.0 - d[3],
        SrcAlphaSaturate if c == 3 => 255.0,
        SrcAlphaSaturate => s[3].min(255.0 - d[3]),
    }
}

#[test]
fn spec_rgba8_every_factor_and_equation() {
    // The exact real result in 8-bit units, (s*Fs ± d*Fd) / 255 clamped, must be allowed with
    // both its closest integers. Width bound from the rule (every operand and product at 8-bit
    // precision, either neighbour): per product, the source-side operand may move 1 unit
    // (changing s*F/255 by at most 1), the factor 1 unit (at most 1 more), the rounding 1: 3;
    // two products: 6 values apart at most.
    let d = D8.map(|x| x as f32);
    for (fs, fd) in pairs() {
        for eq in BlendEquation::ALL {
            let (got, rules) = output(
                Model::GL_SPEC,
                Format::Rgba8,
                &state(eq, fs, fd),
                rgba_exact(S),
                rgba_exact(d),
                S,
            );
            for c in 0..4 {
                let s = S[c] as f64 * 255.0;
                let (a, b) = (
                    s * factor_real(fs, c) / 255.0,
                    D8[c] as f64 * factor_real(fd, c) / 255.0,
                );
                let exact = match eq {
                    Add => a + b,
                    Subtract => a - b,
                    ReverseSubtract => b - a,
                    Min => s.min(D8[c] as f64),
                    Max => s.max(D8[c] as f64),
                }
                .clamp(0.0, 255.0);
                let r = got[c];
                assert!(
                    r.lo <= exact.floor() && exact.ceil() <= r.hi,
                    "{eq:?} {fs:?} {fd:?} {c}: {exact} vs {r:?}"
                );
                assert!(r.hi - r.lo <= 6.0, "{eq:?} {fs:?} {fd:?} {c}: {r:?}");
            }
            assert!(rules.is_empty() || rules.contains(Rule::BlendPrecision));
        }
    }
    // Destination-only terms are on the grid: ZERO / DST_ALPHA over d = 255 is 255*64/255 = 64
    // exactly, one value; ZERO / DST_COLOR on channel b: 128*128/255 = 64.25 -> 64 or 65.
    let st = state(Add, Zero, DstAlpha);
    assert_eq!(
        run(Model::GL_SPEC, Format::Rgba8, &st, S, d, S)[0],
        Range::exact(64.0)
    );
    let st = state(Add, Zero, DstColor);
    assert_eq!(
        run(Model::GL_SPEC, Format::Rgba8, &st, S, d, S)[2],
        Range::new(64.0, 65.0)
    );
    // ONE / ZERO: the source conversion alone, 0.2f * 255 = 51.0000007 -> 51 or 52.
    let st = state(Add, One, Zero);
    assert_eq!(
        run(Model::GL_SPEC, Format::Rgba8, &st, S, d, S)[0],
        Range::new(51.0, 52.0)
    );
}

#[test]
fn constant_alpha_0_3_times_5() {
    // Source 5/255, factor CONSTANT_ALPHA 0.3, ZERO: exactly 1.5 units. llvmpipe quantizes the
    // constant first (fl(0.3f*255f) = 76.5 -> 76), mul8(5, 76) = round(1.49) = 1; softpipe keeps
    // 0.3 and gets fl(fl(5/255) * 0.3) * 255 just above 1.5 -> 2. The spec admits both.
    let st = state(Add, ConstantAlpha, Zero);
    let s = [5.0 / 255.0; 4];
    let k = [0.0, 0.0, 0.0, 0.3];
    assert_eq!(
        values(run(
            Model::profile(Driver::Llvmpipe),
            Format::Rgba8,
            &st,
            s,
            [0.0; 4],
            k
        ))[0],
        1.0
    );
    assert_eq!(
        values(run(
            Model::profile(Driver::Softpipe),
            Format::Rgba8,
            &st,
            s,
            [0.0; 4],
            k
        ))[0],
        2.0
    );
    let spec = run(Model::GL_SPEC, Format::Rgba8, &st, s, [0.0; 4], k)[0];
    assert!(spec.contains(1.0) && spec.contains(2.0));
}

#[test]
fn softpipe_rgba8_is_binary32() {
    // softpipe: d = raw * (1/255f), fl(fl(s*As) + fl(d*fl(1 - As))), clamp, RNE(fl(x*255)).
    let st = state(Add, SrcAlpha, OneMinusSrcAlpha);
    let (s, a, raw) = (0.7f32, 0.35f32, 200.0f32);
    let d = raw * (1.0 / 255.0);
    let want = ((s * a + d * (1.0 - a)).clamp(0.0, 1.0) * 255.0).round_ties_even();
    let got = values(run(
        Model::profile(Driver::Softpipe),
        Format::Rgba8,
        &st,
        [s, s, s, a],
        [raw; 4],
        [0.0; 4],
    ));
    assert_eq!(got[0], want as f64);
}

#[test]
fn r8_complementary_add_takes_the_lerp() {
    // llvmpipe one-channel, complementary factors, ADD: d + ((x'*(s-d)*128 + 0x4000) >> 15),
    // x' = A + (A >> 7). A = 128 (alpha 128/255), s = 255, d = 0: x' = 129,
    // (129*255*128 + 16384) >> 15 = 4226944 >> 15 = 128 (the two-product path also gives 128).
    // A = 204, s = 0, d = 255: x' = 205, (205*(-255)*128 + 16384) >> 15 = floor(-203.7) = -204
    // -> 51, while mul8(255, 51) = 51 too; A = 100, s = 10, d = 250: x' = 100,
    // (100*(-240)*128 + 16384) >> 15 = floor(-93.25) = -94 -> 156; two products would give
    // round(1000/255) + round(250*155/255) = 4 + 152 = 156.
    let st = state(Add, SrcAlpha, OneMinusSrcAlpha);
    let case = |s: f32, a: f32, d: f32| {
        values(run(
            Model::profile(Driver::Llvmpipe),
            Format::R8,
            &st,
            [s, 0.0, 0.0, a],
            [d, 0.0, 0.0, 0.0],
            [0.0; 4],
        ))[0]
    };
    assert_eq!(case(1.0, 128.0 / 255.0, 0.0), 128.0);
    assert_eq!(case(0.0, 204.0 / 255.0, 255.0), 51.0);
    assert_eq!(case(10.0 / 255.0, 100.0 / 255.0, 250.0), 156.0);
}

#[test]
fn blend_constant_clamping_per_format() {
    // §17.3.6: fixed-point targets clamp the constant to [0, 1]; float targets do not.
    // CONSTANT_COLOR x source 1.0: RGBA8 stores the clamped constant (1.5 -> 255, -0.5 -> 0,
    // 0.5 -> 127 or 128), RGBA32F the constant itself.
    let st = state(Add, ConstantColor, Zero);
    let k = [1.5, -0.5, 0.5, 2.0];
    let spec = run(Model::GL_SPEC, Format::Rgba8, &st, [1.0; 4], [0.0; 4], k);
    assert_eq!(
        spec,
        [
            Range::exact(255.0),
            Range::exact(0.0),
            Range::new(127.0, 128.0),
            Range::exact(255.0)
        ]
    );
    for d in [Driver::Llvmpipe, Driver::Softpipe] {
        assert_eq!(
            values(run(
                Model::profile(d),
                Format::Rgba8,
                &st,
                [1.0; 4],
                [0.0; 4],
                k
            )),
            [255.0, 0.0, 128.0, 255.0]
        );
        assert_eq!(
            values(run(
                Model::profile(d),
                Format::Rgba32f,
                &st,
                [1.0; 4],
                [0.0; 4],
                k
            )),
            k.map(|x| x as f64)
        );
    }
    assert_eq!(
        run(Model::GL_SPEC, Format::Rgba32f, &st, [1.0; 4], [0.0; 4], k),
        rgba_exact(k)
    );
}

// Float operands whose every product, sum and 1 - x is a short dyadic: exact in binary16 and
// binary32, so the result is exact on every model and is the real result.
const FS: [f32; 4] = [0.25, 0.5, -1.5, 0.75];
const FD: [f32; 4] = [2.0, -0.5, 0.125, 0.5];
const FK: [f32; 4] = [0.5, 1.5, -0.25, 0.25];

fn factor_f(f: BlendFactor, c: usize, d: [f32; 4]) -> f64 {
    let (s, k) = (FS.map(f64::from), FK.map(f64::from));
    let d = d.map(f64::from);
    match f {
        Zero => 0.0,
        One => 1.0,
        SrcColor => s[c],
        OneMinusSrcColor => 1.0 - s[c],
        DstColor => d[c],
        OneMinusDstColor => 1.0 - d[c],
        SrcAlpha => s[3],
        OneMinusSrcAlpha => 1.0 - s[3],
        DstAlpha => d[3],
        OneMinusDstAlpha => 1.0 - d[3],
        ConstantColor => k[c],
        OneMinusConstantColor => 1.0 - k[c],
        ConstantAlpha => k[3],
        OneMinusConstantAlpha => 1.0 - k[3],
        SrcAlphaSaturate if c == 3 => 1.0,
        SrcAlphaSaturate => s[3].min(1.0 - d[3]),
    }
}

#[test]
fn float_targets_every_factor_and_equation() {
    // Float targets clamp nothing: result = s*Fs ± d*Fd (MIN/MAX: min/max of s and d), exact
    // here. RGB32F has no alpha: destination alpha reads 1 and the stored alpha is 0.
    for f in [Format::Rgba16f, Format::Rgba32f, Format::Rgb32f] {
        let n = f.color_channels();
        let mut d = FD;
        if n == 3 {
            d[3] = 1.0;
        }
        for (fs, fd) in pairs() {
            for eq in BlendEquation::ALL {
                let st = state(eq, fs, fd);
                let want: Vec<f64> = (0..4)
                    .map(|c| {
                        if c >= n {
                            return 0.0;
                        }
                        let (s, dd) = (FS[c] as f64, d[c] as f64);
                        let (a, b) = (s * factor_f(fs, c, d), dd * factor_f(fd, c, d));
                        match eq {
                            Add => a + b,
                            Subtract => a - b,
                            ReverseSubtract => b - a,
                            Min => s.min(dd),
                            Max => s.max(dd),
                        }
                    })
                    .collect();
                for m in [
                    Model::GL_SPEC,
                    Model::profile(Driver::Llvmpipe),
                    Model::profile(Driver::Softpipe),
                ] {
                    let got = run(m, f, &st, FS, FD, FK);
                    for c in 0..4 {
                        assert_eq!(
                            got[c],
                            Range::exact(want[c]),
                            "{f:?} {m:?} {eq:?} {fs:?} {fd:?} {c}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn r32f_fma_and_separate_rounding_are_both_allowed() {
    // s = 0.1, a = 0.3, d = 0.7 on R32F with SRC_ALPHA / ONE_MINUS_SRC_ALPHA:
    // llvmpipe one-channel complementary: fma(a, s - d, d); softpipe: fl(fl(s*a) + fl(d*fl(1-a))).
    let (s, a, d) = (0.1f32, 0.3f32, 0.7f32);
    let st = state(Add, SrcAlpha, OneMinusSrcAlpha);
    let lp = a.mul_add(s - d, d);
    let sp = s * a + d * (1.0 - a);
    let run1 = |m| {
        run(
            m,
            Format::R32f,
            &st,
            [s, 0.0, 0.0, a],
            [d, 0.0, 0.0, 0.0],
            [0.0; 4],
        )[0]
    };
    assert_eq!(
        run1(Model::profile(Driver::Llvmpipe)).value(),
        Some(lp as f64)
    );
    assert_eq!(
        run1(Model::profile(Driver::Softpipe)).value(),
        Some(sp as f64)
    );
    let spec = run1(Model::GL_SPEC);
    assert!(spec.contains(lp as f64) && spec.contains(sp as f64));
    // The exact real result lies inside, and the set spans a few binary32 steps at most.
    let exact = 0.1f32 as f64 * 0.3f32 as f64 + 0.7f32 as f64 * (1.0 - 0.3f32 as f64);
    assert!(spec.contains(exact));
    assert!(spec.hi - spec.lo <= 8.0 * f32::EPSILON as f64);
}

#[test]
fn snorm8_spec_clamps_to_minus_one_one() {
    // §17.3.6.1: SNORM clamps source, destination and factors to [-1, 1]. Source -1.5 -> -1
    // (-127 units); ONE_MINUS_SRC_COLOR = 1 - (-1) = 2 -> clamped to 1; so s*Fs = -127.
    // Destination -64 with ZERO: result -127 exactly.
    let st = state(Add, OneMinusSrcColor, Zero);
    let got = run(
        Model::GL_SPEC,
        Format::Rgba8Snorm,
        &st,
        [-1.5; 4],
        [-64.0; 4],
        [0.0; 4],
    );
    assert_eq!(got[0], Range::exact(-127.0));
    // ONE / ONE over -64 with source -0.5 (-63.5 units, either -64 or -63): -128 or -127 ->
    // clamped to -127 either way.
    let got = run(
        Model::GL_SPEC,
        Format::Rgba8Snorm,
        &state(Add, One, One),
        [-0.5; 4],
        [-64.0; 4],
        [0.0; 4],
    );
    assert_eq!(got[0], Range::exact(-127.0));
    // softpipe clamps the source and the result to [0, 1] (measured with raw read-backs): it
    // stores 0, which the spec rejects.
    let mesa = run(
        Model::profile(Driver::Softpipe),
        Format::Rgba8Snorm,
        &state(Add, One, One),
        [-0.5; 4],
        [-64.0; 4],
        [0.0; 4],
    );
    assert_eq!(mesa[0].value(), Some(0.0));
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn f(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * (self.next() as f32 / (1u64 << 31) as f32)
    }
}

#[test]
fn spec_contains_every_profile_over_a_sweep() {
    let formats = COLOR_FORMATS;
    let drivers = DRIVERS;
    let mut rng = Rng(1);
    for i in 0..20_000 {
        let pick = |r: &mut Rng, n: usize| r.next() as usize % n;
        let comp = |r: &mut Rng| BlendComponent {
            equation: BlendEquation::ALL[pick(r, 5)],
            src: BlendFactor::ALL[pick(r, 15)],
            dst: BlendFactor::ALL[pick(r, 15)],
        };
        let st = BlendState {
            enabled: true,
            color: comp(&mut rng),
            alpha: comp(&mut rng),
        };
        let f = formats[i % formats.len()];
        let s: [f32; 4] = std::array::from_fn(|_| rng.f(-0.3, 1.3));
        let k: [f32; 4] = std::array::from_fn(|_| rng.f(-0.5, 1.5));
        let d: [f32; 4] = std::array::from_fn(|_| match f {
            Format::Rgba8 | Format::R8 => (rng.next() % 256) as f32,
            Format::Rgba8Snorm => (rng.next() % 256) as f32 - 128.0,
            Format::Rgba16f => {
                umbra_oracle::convert::half::round_toward_zero(rng.f(-2.0, 2.0) as f64) as f32
            }
            _ => rng.f(-2.0, 2.0),
        });
        let spec = run(Model::GL_SPEC, f, &st, s, d, k);
        for drv in drivers {
            // Mesa's GL SNORM blending breaks §17.3.6.1 (softpipe clamps to [0, 1]; llvmpipe and
            // zink are not modelled): blend_snorm.rs checks those by hand.
            if f == Format::Rgba8Snorm && drv != Driver::Lavapipe {
                continue;
            }
            // softpipe and zink take SRC_ALPHA_SATURATE as ZERO on RGB32F (a driver bug their
            // profiles model): softpipe_and_zink_take_src_alpha_saturate_as_zero_on_rgb32f.
            let saturate = [st.color.src, st.color.dst].contains(&SrcAlphaSaturate);
            if f == Format::Rgb32f && saturate && matches!(drv, Driver::Softpipe | Driver::Zink) {
                continue;
            }
            let p = values(run(Model::profile(drv), f, &st, s, d, k));
            for c in 0..f.color_channels() {
                assert!(
                    spec[c].contains(p[c]),
                    "{f:?} {drv:?} {st:?} s {s:?} d {d:?} k {k:?} ch {c}: {} not in {:?}",
                    p[c],
                    spec[c]
                );
            }
        }
    }
}

#[test]
fn llvmpipe_lerp_and_two_products_differ_by_one() {
    // A = 51 (alpha 0.2), s = 17, d = 150, SRC_ALPHA / ONE_MINUS_SRC_ALPHA. The one-channel lerp:
    // x' = 51 + (51 >> 7) = 51, (51 * (17 - 150) * 128 + 0x4000) >> 15 = floor(-25.996) = -26,
    // so 150 - 26 = 124. Two products on RGBA8: mul8(17, 51) = round(3.4) = 3 and
    // mul8(150, 204) = round(120) = 120: 123.
    let st = state(Add, SrcAlpha, OneMinusSrcAlpha);
    let s = [17.0 / 255.0, 17.0 / 255.0, 17.0 / 255.0, 0.2];
    let lp = Model::profile(Driver::Llvmpipe);
    let r8 = values(run(lp, Format::R8, &st, s, [150.0; 4], [0.0; 4]));
    assert_eq!(r8[0], 124.0);
    let rgba8 = values(run(lp, Format::Rgba8, &st, s, [150.0; 4], [0.0; 4]));
    assert_eq!(rgba8[0], 123.0);
}

#[test]
fn llvmpipe_float_factoring_differs_from_separate_products() {
    // The gallivm float path (docs/drivers.md, "Blending"): equal factors blend as
    // (s ± d) * F, one-channel complementary ADD as fma(Fs, s - d, d); softpipe always takes
    // separate products. On R32F the operands below make the two roundings differ.
    let r32f = |m: Model, st: &BlendState, s: f32, d: f32, a: f32| {
        values(run(
            m,
            Format::R32f,
            st,
            [s, 0.0, 0.0, a],
            [d, 0.0, 0.0, 0.0],
            [0.0; 4],
        ))[0]
    };
    let lp = Model::profile(Driver::Llvmpipe);
    let sp = Model::profile(Driver::Softpipe);
    let cases: [(BlendEquation, f32, f32, f32, f32, f32); 3] = [
        (Add, 0.1, 0.2, 0.9, (0.1 + 0.2) * 0.9, 0.1 * 0.9 + 0.2 * 0.9),
        (
            Subtract,
            0.1,
            0.3,
            0.1,
            (0.1 - 0.3) * 0.1,
            0.1 * 0.1 - 0.3 * 0.1,
        ),
        (
            ReverseSubtract,
            0.1,
            0.3,
            0.1,
            (0.3 - 0.1) * 0.1,
            0.3 * 0.1 - 0.1 * 0.1,
        ),
    ];
    for (eq, s, d, a, factored, separate) in cases {
        assert_ne!(factored, separate, "{eq:?}: the case must tell them apart");
        let st = state(eq, SrcAlpha, SrcAlpha);
        assert_eq!(r32f(lp, &st, s, d, a), factored as f64, "{eq:?}");
        assert_eq!(r32f(sp, &st, s, d, a), separate as f64, "{eq:?}");
    }
    // fma(0.1, 0.1 - 0.1, 0.1) = 0.1; separately 0.1 * 0.1 + 0.1 * 0.9 = 0.099999994.
    let st = state(Add, SrcAlpha, OneMinusSrcAlpha);
    let (s, d, a) = (0.1f32, 0.1f32, 0.1f32);
    let separate = s * a + d * (1.0 - a);
    assert_ne!(separate, 0.1);
    assert_eq!(r32f(lp, &st, s, d, a), 0.1f32 as f64);
    assert_eq!(r32f(sp, &st, s, d, a), separate as f64);
}

#[test]
fn binary16_blend_results_truncate_on_the_profiles() {
    // The drivers convert a blended binary32 value to binary16 by truncation (measured,
    // convert.rs): 0.0176471 = 1156.52 * 2^-16 stores 1156 * 2^-16 (nearest would be 1157).
    let st = state(Add, One, Zero);
    for d in [Driver::Llvmpipe, Driver::Softpipe] {
        let got = values(run(
            Model::profile(d),
            Format::Rgba16f,
            &st,
            [0.017_647_06; 4],
            [0.0; 4],
            [0.0; 4],
        ));
        assert_eq!(got[0], 1156.0 / 65536.0, "{d:?}");
    }
}

#[test]
fn snorm8_spec_clamps_the_source_before_adding() {
    // §17.3.6.1: the source -1.5 clamps to -1 (-127 units) before ONE / ONE adds the
    // destination 64: -63 exactly. Unclamped it would be -190.5 + 64 = -126.5.
    let got = run(
        Model::GL_SPEC,
        Format::Rgba8Snorm,
        &state(Add, One, One),
        [-1.5; 4],
        [64.0; 4],
        [0.0; 4],
    );
    assert_eq!(got[0], Range::exact(-63.0));
}

/// A profile is exact, but its blend is a monotone function of each input, so an input
/// interval (a destination left open by an earlier rule) is blended at both ends: ONE, ONE ADD
/// of 0.2 (51) onto red 10..20 gives 61..71, whichever input is the open one.
#[test]
fn a_profile_blends_an_open_input_at_both_ends() {
    let m = Model::profile(Driver::Llvmpipe);
    let st = state(Add, One, One);
    let open = [
        Range::new(10.0, 20.0),
        Range::exact(0.0),
        Range::exact(0.0),
        Range::exact(0.0),
    ];
    let src = rgba_exact([0.2, 0.0, 0.0, 0.0]);
    let (out, _) = output(m, Format::Rgba8, &st, src, open, [0.0; 4]);
    assert_eq!((out[0].lo, out[0].hi), (61.0, 71.0), "{out:?}");
    // The source open instead: 10/255..20/255 quantize to 10..20.
    let src = [
        Range::new(10.0 / 255.0, 20.0 / 255.0),
        Range::exact(0.0),
        Range::exact(0.0),
        Range::exact(0.0),
    ];
    let dst = [51.0, 0.0, 0.0, 0.0].map(Range::exact);
    let (out, _) = output(m, Format::Rgba8, &st, src, dst, [0.0; 4]);
    assert_eq!((out[0].lo, out[0].hi), (61.0, 71.0), "{out:?}");
}

#[test]
fn softpipe_and_zink_take_src_alpha_saturate_as_zero_on_rgb32f() {
    // GL 4.6 §17.3.6: SRC_ALPHA_SATURATE's RGB factor is min(As, 1 - Ad), Ad = 1 without an
    // alpha channel: min(-0.5, 0) = -0.5. Source (1, 1, 1, -0.5) with factor SAS over 0.25 with
    // ONE: 1 * -0.5 + 0.25 = -0.25; as the destination factor, 0.5 + 0.25 * -0.5 = 0.375.
    // softpipe and zink blend RGB32F as RGBX with the factor taken as 0 (measured): 0.25 and 0.5.
    let with = |src: BlendFactor, dst: BlendFactor| BlendState {
        enabled: true,
        color: BlendComponent {
            equation: Add,
            src,
            dst,
        },
        alpha: BlendComponent {
            equation: Add,
            src: One,
            dst: Zero,
        },
    };
    let (as_src, as_dst) = (with(SrcAlphaSaturate, One), with(One, SrcAlphaSaturate));
    let (s, d, k) = ([1.0, 1.0, 1.0, -0.5], [0.25, 0.25, 0.25, 1.0], [0.0; 4]);
    let half = [0.5, 0.5, 0.5, -0.5];
    for (driver, fixed) in [
        (Driver::Llvmpipe, false),
        (Driver::Softpipe, true),
        (Driver::Zink, true),
    ] {
        let m = Model::profile(driver);
        let (src_side, dst_side) = if fixed { (0.25, 0.5) } else { (-0.25, 0.375) };
        let r = values(run(m, Format::Rgb32f, &as_src, s, d, k));
        assert_eq!(r[..3], [src_side; 3], "{driver:?} SAS as source");
        let r = values(run(m, Format::Rgb32f, &as_dst, half, d, k));
        assert_eq!(r[..3], [dst_side; 3], "{driver:?} SAS as destination");
        // A one-channel float target is blended as GL says.
        let r = values(run(m, Format::R32f, &as_src, s, d, k));
        assert_eq!(r[0], -0.25, "{driver:?} R32F");
    }
}

/// GL 4.6 §8.5: storage never written holds some value of its format, so a driver's blend
/// over it is finite: with a ZERO destination factor the source alone, exactly (51 for 0.2 in
/// UNORM8, 25 for 0.2 in SNORM8: fl32(0.2) x 127 = 25.4); with ONE, within the format's levels
/// and up to its top one. gen-4-1 (seed 4): the softpipe profile predicted NaN here.
#[test]
fn a_profile_blends_over_undefined_storage_within_the_formats_levels() {
    for d in DRIVERS {
        let m = Model::profile(d);
        // Top level scaled by the source alpha (204/255 in UNORM8, 102/127 in SNORM8): 204, 102.
        for (format, source, levels, top) in [
            (Format::Rgba8, 51.0, (0.0, 255.0), 204.0),
            (Format::Rgba8Snorm, 25.0, (-127.0, 127.0), 102.0),
        ] {
            let over_undefined = |src, dst| {
                let st = state(Add, src, dst);
                output(m, format, &st, rgba_exact(S), [Range::ANY; 4], [0.0; 4]).0[0]
            };
            let zero = over_undefined(One, Zero);
            assert_eq!(
                zero,
                Range::exact(source),
                "{d:?} {format:?} ZERO: {zero:?}"
            );
            let scaled = over_undefined(Zero, SrcAlpha);
            assert_eq!(scaled.hi, top, "{d:?} {format:?} SRC_ALPHA: {scaled:?}");
            let one = over_undefined(One, One);
            assert!(
                one.lo >= levels.0 && one.hi == levels.1 && one.lo <= source,
                "{d:?} {format:?} ONE: {one:?}"
            );
        }
    }
}
