//! textureLod NEAREST/LINEAR with CLAMP_TO_EDGE, texelFetch, depth textures.

use crate::sweep::DRIVERS;
use umbra_cases::ir::{Filter, Format};
use umbra_oracle::model::{Driver, Model};
use umbra_oracle::range::Range;
use umbra_oracle::rule::Rule;
use umbra_oracle::sampling::{fetch_rules, sample};
use umbra_oracle::store::{Aspect, Plane, Texel};

/// A 4x1 RGBA8 row with red raw 0, 10, 20, 30.
fn row4() -> Plane {
    let mut p = Plane::filled(Format::Rgba8, Aspect::Color, 4, 1, [Range::exact(0.0); 4]);
    for x in 0..4 {
        *p.texel_mut(x, 0) = Texel::exact([10.0 * x as f64, 0.0, 0.0, 255.0].map(Range::exact));
    }
    p
}

/// A texel whose red may be anything in `[lo, hi]`, green and blue 0, alpha `alpha`.
fn open_red(lo: f64, hi: f64, alpha: f64) -> [Range; 4] {
    [
        Range::new(lo, hi),
        Range::exact(0.0),
        Range::exact(0.0),
        Range::exact(alpha),
    ]
}

fn at(u: f64) -> [Range; 2] {
    [Range::exact(u), Range::exact(0.5)]
}

/// For the RGBA8 value `raw`: profiles exactly `raw / 255` or its binary32 rounding (softpipe
/// filters in binary32) or gallivm's read `fl(raw * fl(1 / 255))`. Spec: `raw / 255` within
/// GL's floating-point accuracy (1 part in 10^5, and at most its binary32 neighbours when
/// binary32 holds it).
fn same(m: Model, r: Range, raw: f64) -> bool {
    let want = raw / 255.0;
    let f = want as f32 as f64;
    if m.is_spec() {
        let e = if f == want { 0.0 } else { 2e-5 * want.abs() };
        r.contains(want)
            && r.hi - r.lo
                <= e + 2.0 * (want.abs() * f32::EPSILON as f64).max(f32::MIN_POSITIVE as f64)
    } else {
        let gallivm = umbra_oracle::convert::unorm_read_reciprocal(raw, 8);
        r.is_exact() && (r.lo == want || r.lo == f || r.lo == gallivm)
    }
}

fn all_models() -> Vec<Model> {
    let mut m = vec![Model::GL_SPEC];
    m.extend(DRIVERS.map(Model::profile));
    m
}

#[test]
fn nearest_centres_and_edges() {
    // Centre of texel x: u = (x + 1/2) / 4, floor(u * 4) = x, red 10x / 255 on every model.
    // Outside: u = -0.3 and 1.2 clamp to texels 0 and 3.
    let p = row4();
    for m in all_models() {
        for x in 0..4 {
            let (v, _) = sample(m, &p, at((x as f64 + 0.5) / 4.0), Filter::Nearest);
            assert!(same(m, v[0], 10.0 * x as f64), "{m:?} texel {x}: {v:?}");
        }
        assert!(same(m, sample(m, &p, at(-0.3), Filter::Nearest).0[0], 0.0));
        assert!(same(m, sample(m, &p, at(1.2), Filter::Nearest).0[0], 30.0));
    }
}

#[test]
fn nearest_boundary() {
    // u = 0.25: u * 4 = 1 exactly, between texels 0 and 1. Spec: either, TexelSelection;
    // profiles: floor(fl(0.25 * 4)) = 1, read as each driver decodes 10.
    let p = row4();
    let (v, r) = sample(Model::GL_SPEC, &p, at(0.25), Filter::Nearest);
    assert!(v[0].contains(0.0) && v[0].contains(10.0 / 255.0) && v[0].hi < 10.001 / 255.0);
    assert!(r.contains(Rule::TexelSelection));
    for d in DRIVERS {
        let (v, _) = sample(Model::profile(d), &p, at(0.25), Filter::Nearest);
        assert!(same(Model::profile(d), v[0], 10.0), "{d:?}: {v:?}");
    }
}

#[test]
fn linear_centre_midpoint_and_edges() {
    let p = row4();
    for m in all_models() {
        // Centre of texel 1: u * 4 - 1/2 = 1, alpha 0: exactly 10 / 255.
        let (v, _) = sample(m, &p, at(1.5 / 4.0), Filter::Linear);
        assert!(same(m, v[0], 10.0), "{m:?} {v:?}");
        // Below the first centre (u = 0.05: 0.2 - 0.5 < 0) taps 0 and clamped -1: both texel 0.
        assert!(
            same(m, sample(m, &p, at(0.05), Filter::Linear).0[0], 0.0),
            "{m:?}"
        );
        assert!(
            same(m, sample(m, &p, at(0.99), Filter::Linear).0[0], 30.0),
            "{m:?}"
        );
    }
    // Midway, u = 0.25: t = 0.5, taps 0 and 1, alpha 1/2 (on the 1/16 grid, exact): 5 / 255.
    // llvmpipe: s = rne(1 * 256) - 128 = 128, w = 128: 0 + ((128 * 10 + 128) >> 8) = 5.
    // softpipe: 0 + 0.5 * (10/255) in binary32, = fl(5/255).
    let (v, _) = sample(Model::GL_SPEC, &p, at(0.25), Filter::Linear);
    assert!(v[0].contains(5.0 / 255.0));
    for d in [Driver::Llvmpipe, Driver::Zink, Driver::Lavapipe] {
        assert_eq!(
            sample(Model::profile(d), &p, at(0.25), Filter::Linear).0[0],
            Range::exact(5.0 / 255.0)
        );
    }
    let soft = sample(
        Model::profile(Driver::Softpipe),
        &p,
        at(0.25),
        Filter::Linear,
    )
    .0[0];
    assert_eq!(soft, Range::exact((0.5f32 * (10.0f32 / 255.0)) as f64));
    // u = 0.3: t = 0.7, alpha in [11/16, 12/16]: 10 * [0.6875, 0.75] = [6.875, 7.5], quantized
    // to [6, 8] raw (binary32-rounded outward); never 5 or 9.
    let (v, r) = sample(Model::GL_SPEC, &p, at(0.3), Filter::Linear);
    assert!(v[0].contains(6.0 / 255.0) && v[0].contains(8.0 / 255.0));
    assert!(!v[0].contains(5.0 / 255.0) && !v[0].contains(9.0 / 255.0));
    assert!(r.contains(Rule::TexelSelection));
}

#[test]
fn depth_texture() {
    // D24 raw 0x800000 samples as (0x800000 / 0xFFFFFF, 0, 0, 1), no comparison.
    let p = Plane::filled(
        Format::Depth24Stencil8,
        Aspect::Depth,
        2,
        2,
        [Range::exact(0x800000 as f64); 4],
    );
    let want = 0x800000 as f64 / 0xFFFFFF as f64;
    for m in all_models() {
        for f in [Filter::Nearest, Filter::Linear] {
            let (v, _) = sample(m, &p, [Range::exact(0.3), Range::exact(0.6)], f);
            assert!(
                (v[0].lo - want).abs() < 1e-7 && v[0].is_exact()
                    || m.is_spec() && v[0].contains(want),
                "{m:?} {f:?} {v:?}"
            );
            assert_eq!([v[1], v[2], v[3]], [0.0, 0.0, 1.0].map(Range::exact));
        }
    }
}

#[test]
fn fetch_clamps() {
    let p = row4();
    assert_eq!(fetch_rules(&p, 2, 0).0[0], Range::exact(20.0 / 255.0));
    assert_eq!(fetch_rules(&p, -5, 3).0[0], Range::exact(0.0));
    assert_eq!(fetch_rules(&p, 9, -1).0[0], Range::exact(30.0 / 255.0));
}

#[test]
fn spec_admits_every_profile() {
    // 5x3 RGBA8 and RGBA32F textures, coordinates on a 1/64 grid over [-0.2, 1.2]^2.
    for fmt in [Format::Rgba8, Format::Rgba32f] {
        let mut p = Plane::filled(fmt, Aspect::Color, 5, 3, [Range::exact(0.0); 4]);
        for y in 0..3u32 {
            for x in 0..5u32 {
                let raw = ((x * 71 + y * 113 + 3) % 256) as f64;
                let v = if fmt == Format::Rgba8 {
                    raw
                } else {
                    raw / 256.0
                };
                *p.texel_mut(x, y) = Texel::exact([v, 255.0 - raw, v, 255.0].map(Range::exact));
            }
        }
        for i in -13..=77 {
            for j in (-13..=77).step_by(5) {
                let c = [Range::exact(i as f64 / 64.0), Range::exact(j as f64 / 64.0)];
                for f in [Filter::Nearest, Filter::Linear] {
                    let (s, _) = sample(Model::GL_SPEC, &p, c, f);
                    for d in DRIVERS {
                        let (v, _) = sample(Model::profile(d), &p, c, f);
                        for ch in 0..4 {
                            assert!(
                                s[ch].contains(v[ch].lo),
                                "{fmt:?} {f:?} {d:?} {c:?} ch {ch}: {v:?} vs {s:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn linear_sampling_of_storage_never_written_is_open_in_every_profile() {
    // GL 4.6 §8.5: a texel never written is undefined; a profile cannot filter it, so LINEAR
    // next to it is every value (not the NaN that filtering unbounded bounds gives).
    let mut p = row4();
    *p.texel_mut(2, 0) = Texel {
        rules: umbra_oracle::rule::Rules::one(Rule::UndefinedContents),
        ..Texel::exact([Range::ANY; 4])
    };
    for drv in DRIVERS {
        // u = 0.5 puts the sample on texel 2's centre: both LINEAR cells include it.
        let (v, rules) = sample(Model::profile(drv), &p, at(0.5), Filter::Linear);
        assert!(
            v.iter()
                .all(|r| !r.lo.is_nan() && r.lo == f64::NEG_INFINITY),
            "{drv:?}: {v:?}"
        );
        assert!(rules.contains(Rule::UndefinedContents), "{drv:?}");
        // Away from it the profile stays exact: u = 1/8 reads texels 0 and 1 only.
        let (v, _) = sample(Model::profile(drv), &p, at(0.125), Filter::Linear);
        assert!(v.iter().all(|r| r.is_exact()), "{drv:?}: {v:?}");
    }
}

#[test]
fn nearest_d24_lookup_admits_the_float_accuracy_of_the_conversion() {
    // cases/corpus/measured-sample-d24.ron: raw 6291456 = 0.375 * (2^24 - 1) + 0.375, so the value
    // is c / (2^24 - 1) = 0.37500002235 (GL 4.6 §2.3.5.1), between the binary32 values 0.375
    // and 0x3EC00001 = 0.37500003 (softpipe's fl(raw / (2^24 - 1))). The conversion is accurate
    // to about 1 part in 10^5 (§2.3.4.1), so gallivm's fl(raw * fl(1 / (2^24 - 1))) =
    // 0x3EC00002 = 0.37500006 (measured on llvmpipe, zink, lavapipe) is admitted too; 0.376
    // (2.7e-3 off) is not.
    let raw = 6_291_456.0;
    let p = Plane::filled(
        Format::Depth24Stencil8,
        Aspect::Depth,
        1,
        1,
        [Range::exact(raw); 4],
    );
    let (v, rules) = sample(Model::GL_SPEC, &p, at(0.5), Filter::Nearest);
    let gallivm = f32::from_bits(0x3EC0_0002) as f64;
    assert_eq!(gallivm as f32, 0.375_000_06_f32);
    assert!(v[0].contains(gallivm), "{v:?}");
    assert!(v[0].contains(f32::from_bits(0x3EC0_0001) as f64), "{v:?}");
    assert!(!v[0].contains(0.376), "{v:?}");
    assert!(rules.contains(Rule::FloatPrecision));
    let (lp, _) = sample(
        Model::profile(Driver::Lavapipe),
        &p,
        at(0.5),
        Filter::Nearest,
    );
    assert_eq!(lp[0], Range::exact(gallivm));
}

#[test]
fn every_profile_reads_an_snorm8_texel_through_the_binary32_reciprocal() {
    // Raw 9 is the smallest positive SNORM8 value where fl(9 * fl(1/127)) differs from 9/127
    // rounded to binary32; raw -128 reads -1 either way. Every Mesa driver multiplies by the
    // binary32 reciprocal (measured: cases/corpus/measured-sample-snorm8.ron); spec mode admits
    // both within GL 4.6 §2.3.4.1's accuracy.
    let p = Plane::filled(
        Format::Rgba8Snorm,
        Aspect::Color,
        1,
        1,
        [9.0, -128.0, 0.0, 127.0].map(Range::exact),
    );
    let reciprocal = (9.0f32 * (1.0f32 / 127.0)) as f64;
    assert_ne!(reciprocal, (9.0f64 / 127.0) as f32 as f64);
    for d in DRIVERS {
        let (v, _) = sample(Model::profile(d), &p, at(0.5), Filter::Nearest);
        assert_eq!(v[0], Range::exact(reciprocal), "{d:?}");
        assert_eq!(v[1], Range::exact(-1.0), "{d:?}");
    }
    let (v, _) = sample(Model::GL_SPEC, &p, at(0.5), Filter::Nearest);
    assert!(
        v[0].contains(reciprocal) && v[0].contains(9.0 / 127.0),
        "{:?}",
        v[0]
    );
}

#[test]
fn gallivm_fuses_the_linear_lerp_of_float_texels() {
    // The corpus scene's red: taps 0.30126765 and 0.031011751, weight 0.75 on the second.
    let s = umbra_cases::conformance::kit::corpus_scene("measured-sample-linear-float-fused.ron");
    let red = |m: Model| {
        umbra_oracle::predict(&s, m).readbacks[0]
            .plane
            .texel(0, 0)
            .hull()[0]
    };
    let (v0, v1) = (0.301_267_65_f32, 0.031_011_75_f32);
    let fused = 0.75f32.mul_add(v1 - v0, v0) as f64;
    let twice = (v0 + 0.75 * (v1 - v0)) as f64;
    assert_ne!(fused, twice);
    for d in [Driver::Llvmpipe, Driver::Zink, Driver::Lavapipe] {
        assert_eq!(red(Model::profile(d)), Range::exact(fused), "{d:?}");
    }
    assert_eq!(red(Model::profile(Driver::Softpipe)), Range::exact(twice));
    let spec = red(Model::GL_SPEC);
    assert!(spec.contains(fused) && spec.contains(twice), "{spec:?}");
}

#[test]
fn every_profile_reads_a_unorm8_texel_through_the_binary32_reciprocal() {
    // Raw 214: fl(214 * fl(1/255)) is one binary32 step off 214/255 rounded (measured:
    // RGBA8 214 and 15 filtered half-way store 115 on lavapipe). Every Mesa driver's NEAREST
    // read multiplies by the reciprocal (gallivm's 8-bit LINEAR filters the raw integers);
    // spec mode admits both.
    let p = Plane::filled(
        Format::Rgba8,
        Aspect::Color,
        1,
        1,
        [214.0, 15.0, 0.0, 255.0].map(Range::exact),
    );
    let reciprocal = (214.0f32 * (1.0f32 / 255.0)) as f64;
    assert_ne!(reciprocal, (214.0f64 / 255.0) as f32 as f64);
    for d in DRIVERS {
        let (v, _) = sample(Model::profile(d), &p, at(0.5), Filter::Nearest);
        assert_eq!(v[0], Range::exact(reciprocal), "{d:?}");
        assert_eq!(v[3], Range::exact(1.0), "{d:?}");
    }
    // GL 4.6 §2.3.5.1 divides in floating point, to 1 part in 10^5 (§2.3.4.1).
    let (v, r) = sample(Model::GL_SPEC, &p, at(0.5), Filter::Nearest);
    let want = 214.0 / 255.0;
    assert!(
        v[0].lo <= want * (1.0 - 1e-5) && v[0].hi >= want * (1.0 + 1e-5),
        "{v:?}"
    );
    assert!(v[0].contains(reciprocal) && r.contains(Rule::FloatPrecision));
    // An open texel, raw 0 or 214: the end binary32 does not hold is widened too.
    let open = open_red(0.0, 214.0, 255.0);
    let p = Plane::filled(Format::Rgba8, Aspect::Color, 1, 1, open);
    let (v, _) = sample(Model::GL_SPEC, &p, at(0.5), Filter::Nearest);
    assert!(v[0].lo <= 0.0 && v[0].hi >= want * (1.0 + 1e-5), "{v:?}");
}

#[test]
fn nearest_keeps_an_open_float_texel_as_it_is_stored() {
    // An RGBA32F texel that may hold anything in [0.25, 0.5] (binary32 ends): NEAREST reads it
    // as stored, without the floating-point accuracy that filtering (LINEAR) adds; LINEAR at
    // the texel's centre widens it by GL's 1 part in 10^5.
    let open = open_red(0.25, 0.5, 1.0);
    let p = Plane::filled(Format::Rgba32f, Aspect::Color, 1, 1, open);
    let (v, r) = sample(Model::GL_SPEC, &p, at(0.5), Filter::Nearest);
    assert_eq!(v[0], Range::new(0.25, 0.5));
    assert!(!r.contains(Rule::FloatPrecision));
    let (v, r) = sample(Model::GL_SPEC, &p, at(0.5), Filter::Linear);
    assert!(
        v[0].lo < 0.25 && v[0].hi > 0.5 && v[0].hi < 0.5 + 1e-5,
        "{v:?}"
    );
    assert!(r.contains(Rule::FloatPrecision));
    // One cell at weight 0 on each axis: no texel was chosen among others.
    assert!(!r.contains(Rule::TexelSelection));
}

#[test]
fn nearest_inside_one_texel_names_no_texel_selection() {
    // u = 3/8 (texel 1's centre) and a range inside texel 2: one texel, no choice to name.
    let p = row4();
    for u in [Range::exact(0.375), Range::new(0.55, 0.7)] {
        let (_, r) = sample(Model::GL_SPEC, &p, [u, Range::exact(0.5)], Filter::Nearest);
        assert!(!r.contains(Rule::TexelSelection), "{u:?}: {r:?}");
    }
    // A range reaching into texel 3 may select either.
    let (_, r) = sample(
        Model::GL_SPEC,
        &p,
        [Range::new(0.55, 0.8), Range::exact(0.5)],
        Filter::Nearest,
    );
    assert!(r.contains(Rule::TexelSelection));
}

#[test]
fn linear_far_beyond_an_edge_reads_the_edge_texel_alone() {
    // GL 4.6 §8.14.2, CLAMP_TO_EDGE: left of the first centre both taps clamp to texel 0, right
    // of the last to texel 3, at any distance and any weight.
    let p = row4();
    for m in all_models() {
        for (u, raw) in [(-3.0, 0.0), (-0.3, 0.0), (1.2, 30.0), (5.0, 30.0)] {
            let (v, _) = sample(m, &p, at(u), Filter::Linear);
            assert!(same(m, v[0], raw), "{m:?} u = {u}: {v:?}");
        }
    }
    let spec = |u: Range| sample(Model::GL_SPEC, &p, [u, Range::exact(0.5)], Filter::Linear).0[0];
    // A range wholly beyond one edge reads that edge's texel; one across the whole row, or
    // unbounded, any mix of them; NaN anything.
    assert!(same(Model::GL_SPEC, spec(Range::new(-9.0, -2.0)), 0.0));
    assert!(same(Model::GL_SPEC, spec(Range::new(1.5, 1e30)), 30.0));
    for u in [Range::new(-9.0, 9.0), Range::ANY] {
        let v = spec(u);
        assert!(
            v.contains(0.0) && v.contains(30.0 / 255.0) && v.hi < 30.001 / 255.0,
            "{v:?}"
        );
    }
    let nan = spec(Range::exact(f64::NAN));
    assert!(nan.contains(0.0) && nan.contains(30.0 / 255.0), "{nan:?}");
}

#[test]
fn linear_names_texel_selection_where_a_weight_is_open_on_either_axis() {
    // RGBA32F texels 0, 0.25, 0.5, 0.75 along x (a row) and along y (a column): at a centre
    // one cell and weight 0 (exact, no rule); a quarter of the way (t = 0.7) the weight is
    // [11/16, 12/16] on the 1/16 grid, on whichever axis runs along the texels.
    let values = [0.0, 0.25, 0.5, 0.75];
    let texel = |v: f64| Texel::exact([v, 0.0, 0.0, 1.0].map(Range::exact));
    let zero = [Range::exact(0.0); 4];
    let mut row = Plane::filled(Format::Rgba32f, Aspect::Color, 4, 1, zero);
    let mut column = Plane::filled(Format::Rgba32f, Aspect::Color, 1, 4, zero);
    for (k, v) in values.into_iter().enumerate() {
        *row.texel_mut(k as u32, 0) = texel(v);
        *column.texel_mut(0, k as u32) = texel(v);
    }
    let along = |plane: &Plane, t: f64, on_x: bool| {
        let (u, c) = (Range::exact(t), Range::exact(0.5));
        let coord = if on_x { [u, c] } else { [c, u] };
        sample(Model::GL_SPEC, plane, coord, Filter::Linear)
    };
    for (plane, on_x) in [(&row, true), (&column, false)] {
        let (v, r) = along(plane, 1.5 / 4.0, on_x);
        assert_eq!(v[0], Range::exact(0.25));
        assert!(r.is_empty(), "{r:?}");
        let (v, r) = along(plane, 0.3, on_x);
        assert!(v[0].contains(0.25 * 11.0 / 16.0) && v[0].contains(0.25 * 12.0 / 16.0));
        assert!(r.contains(Rule::TexelSelection), "on x: {on_x}");
    }
}

#[test]
fn a_profile_filter_is_open_only_where_its_2x2_block_meets_an_unknown_texel() {
    // Texel (2, 2) of a 4x4 RGBA8 image may hold anything. LINEAR at texel centre (i + 1/2,
    // j + 1/2) filters cell (i, j) at weight 0: its block holds (i..=i+1, j..=j+1), so cells
    // (1..=2, 1..=2) meet the open texel, each at another corner of the block, and give every
    // value; the cells around them give one value.
    let unknown = open_red(0.0, 255.0, 255.0);
    let mut p = Plane::filled(Format::Rgba8, Aspect::Color, 4, 4, [Range::exact(0.0); 4]);
    *p.texel_mut(2, 2) = Texel::exact(unknown);
    for d in [Driver::Llvmpipe, Driver::Softpipe] {
        for (i, j) in [
            (0, 0),
            (0, 2),
            (2, 0),
            (1, 1),
            (1, 2),
            (2, 1),
            (2, 2),
            (3, 3),
        ] {
            let coord = [i, j].map(|k| Range::exact((k as f64 + 0.5) / 4.0));
            let v = sample(Model::profile(d), &p, coord, Filter::Linear).0[0];
            let meets = (1..=2).contains(&i) && (1..=2).contains(&j);
            assert_eq!(v == Range::ANY, meets, "{d:?} cell ({i}, {j}): {v:?}");
            assert_eq!(v.is_exact(), !meets, "{d:?} cell ({i}, {j}): {v:?}");
        }
    }
}
