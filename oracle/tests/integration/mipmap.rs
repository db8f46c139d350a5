//! glGenerateMipmap: spec hull of the parent footprint; llvmpipe's 8-bit LINEAR blit per level.

use crate::sweep::DRIVERS;
use umbra_cases::ir::Format;
use umbra_oracle::mipmap::{footprint, generate};
use umbra_oracle::model::{Driver, Model};
use umbra_oracle::range::Range;
use umbra_oracle::rule::{Rule, Rules};
use umbra_oracle::store::{Aspect, Plane, Texel};

/// Levels of an RGBA8 texture whose level 0 red channel is `f(x, y)` (g = b = 0, a = 255).
fn chain(w: u32, h: u32, f: impl Fn(u32, u32) -> f64) -> Vec<Plane> {
    let px = |v: f64| [v, 0.0, 0.0, 255.0].map(Range::exact);
    let mut levels = vec![];
    let (mut lw, mut lh) = (w, h);
    loop {
        levels.push(Plane::filled(Format::Rgba8, Aspect::Color, lw, lh, px(0.0)));
        if lw == 1 && lh == 1 {
            break;
        }
        lw = (lw / 2).max(1);
        lh = (lh / 2).max(1);
    }
    for y in 0..h {
        for x in 0..w {
            *levels[0].texel_mut(x, y) = Texel::exact(px(f(x, y)));
        }
    }
    levels
}

fn red(p: &Plane, x: u32, y: u32) -> f64 {
    let t = p.texel(x, y);
    assert!(t.is_exact(), "({x}, {y}): {t:?}");
    t.alternatives[0].value[0].lo
}

#[test]
fn footprints() {
    // 4 -> 2: texel x covers parent [2x, 2x + 1]. 5 -> 2: [0, 2.5) and [2.5, 5): 0..=2, 2..=4.
    // 3 -> 1: 0..=2. 1 -> 1: 0..=0.
    assert_eq!((footprint(0, 4, 2), footprint(1, 4, 2)), ((0, 1), (2, 3)));
    assert_eq!((footprint(0, 5, 2), footprint(1, 5, 2)), ((0, 2), (2, 4)));
    assert_eq!((footprint(0, 3, 1), footprint(0, 1, 1)), ((0, 2), (0, 0)));
    // Every level size: the footprints cover the parent without a gap, in order, 2 or 3
    // texels each (1 under a 1-wide parent), none past its last texel.
    for parent in 1..=67u32 {
        let child = (parent / 2).max(1);
        let mut covered_to = 0;
        for i in 0..child {
            let (lo, hi) = footprint(i, parent, child);
            assert!(
                lo <= covered_to && hi < parent,
                "{parent} -> {child}, texel {i}: {lo}..={hi}"
            );
            let width = hi - lo + 1;
            assert!(
                width == 2 || width == 3 || parent == 1,
                "{parent}, texel {i}: {width}"
            );
            covered_to = hi + 1;
        }
        assert_eq!(footprint(child - 1, parent, child).1, parent - 1);
    }
}

#[test]
fn mipmap_4x4() {
    // Level 0: (0,0) = 0, (1,0) = 100, (0,1) = 50, (1,1) = 51, every other texel 200.
    let f = |x, y| match (x, y) {
        (0, 0) => 0.0,
        (1, 0) => 100.0,
        (0, 1) => 50.0,
        (1, 1) => 51.0,
        _ => 200.0,
    };
    // llvmpipe, 4 -> 2: u = (x + 1/2) * 2 = 1 or 3, s = 256 - 128 = 128: i0 = 2x, w = 128, the
    // same in y. lerp8(128, a, b) = a + ((128 (b - a) + 128) >> 8). Texel (0,0): rows
    // lerp8(0, 100) = 50, lerp8(50, 51) = 51; then lerp8(50, 51) = 51. Others: 200.
    // 2 -> 1: rows lerp8(51, 200) = 51 + 75 = 126, lerp8(200, 200) = 200; lerp8(126, 200) =
    // 126 + 37 = 163.
    let mut lv = chain(4, 4, f);
    generate(Model::profile(Driver::Llvmpipe), &mut lv);
    assert_eq!(
        [
            red(&lv[1], 0, 0),
            red(&lv[1], 1, 0),
            red(&lv[1], 0, 1),
            red(&lv[1], 1, 1)
        ],
        [51.0, 200.0, 200.0, 200.0]
    );
    assert_eq!(red(&lv[2], 0, 0), 163.0);
    // Spec: texel (0,0) of level 1 is anything in the hull [0, 100]; uniform footprints exact.
    let mut spec = chain(4, 4, f);
    let rules = generate(Model::GL_SPEC, &mut spec);
    assert!(rules.contains(Rule::MipmapFilter));
    // The rule is named where a footprint holds different values, not where it is uniform.
    assert!(spec[1].texel(0, 0).rules.contains(Rule::MipmapFilter));
    assert!(!spec[1].texel(1, 1).rules.contains(Rule::MipmapFilter));
    let mut uniform = chain(4, 4, |_, _| 200.0);
    assert_eq!(generate(Model::GL_SPEC, &mut uniform), Rules::NONE);
    let t = spec[1].texel(0, 0);
    assert!(t.admits(&[0.0], 1) && t.admits(&[100.0], 1) && !t.admits(&[101.0], 1));
    assert_eq!(red(&spec[1], 1, 1), 200.0);
    // Level 2: the hull of level 1's ranges, [0, 200].
    assert!(spec[2].texel(0, 0).admits(&[163.0], 1) && spec[2].texel(0, 0).admits(&[0.0], 1));
}

#[test]
fn mipmap_5x3() {
    // Level 0 red = 10x + 100y. llvmpipe 5 -> 2: u = 1.25 -> s = 320 - 128 = 192 (i0 0, w 192);
    // u = 3.75 -> s = 832 (i0 3, w 64). 3 -> 1: v = 1.5 -> s = 256 (j0 1, w 0): row 1 only.
    // Texel 0: 100 + ((192 * 10 + 128) >> 8) = 108. Texel 1: 130 + ((64 * 10 + 128) >> 8) = 133.
    // 2 -> 1: u = 1, w = 128: 108 + ((128 * 25 + 128) >> 8) = 121; v = 0.5 -> s = 0, w 0.
    let f = |x: u32, y: u32| (10 * x + 100 * y) as f64;
    let mut lv = chain(5, 3, f);
    generate(Model::profile(Driver::Llvmpipe), &mut lv);
    assert_eq!((lv[1].width, lv[1].height, lv[2].width), (2, 1, 1));
    assert_eq!(
        [red(&lv[1], 0, 0), red(&lv[1], 1, 0), red(&lv[2], 0, 0)],
        [108.0, 133.0, 121.0]
    );
    // Spec: texel 0 covers x 0..=2, y 0..=2: [0, 220]; texel 1 x 2..=4: [20, 240].
    let mut spec = chain(5, 3, f);
    generate(Model::GL_SPEC, &mut spec);
    let (t0, t1) = (spec[1].texel(0, 0), spec[1].texel(1, 0));
    assert!(t0.admits(&[0.0], 1) && t0.admits(&[220.0], 1) && !t0.admits(&[221.0], 1));
    assert!(t1.admits(&[20.0], 1) && t1.admits(&[240.0], 1) && !t1.admits(&[19.0], 1));
}

#[test]
fn spec_admits_profiles() {
    // Every profile's chain lies within the spec's, for several shapes.
    for (w, h) in [(4, 4), (5, 3), (7, 5), (3, 1), (6, 6)] {
        let f = |x: u32, y: u32| ((x * 53 + y * 101 + 7) % 256) as f64;
        let mut spec = chain(w, h, f);
        generate(Model::GL_SPEC, &mut spec);
        for d in DRIVERS {
            let mut p = chain(w, h, f);
            generate(Model::profile(d), &mut p);
            for (l, (ls, lp)) in spec.iter().zip(&p).enumerate() {
                for (i, (ts, tp)) in ls.texels.iter().zip(&lp.texels).enumerate() {
                    let v = tp.alternatives[0].value.map(|r| r.lo);
                    assert!(
                        ts.admits(&v, 4),
                        "{w}x{h} {d:?} level {l} texel {i}: {v:?} vs {ts:?}"
                    );
                }
            }
        }
    }
}
