//! LINEAR blits at the edges of what they read (GL 4.6 §18.3.1), on the scenes of
//! `umbra_cases::conformance::blit_linear_edges`, every expected value derived by hand:
//! `u = s0 + (i + 1/2 - d0) (s1 - s0) / (d1 - d0)`, LINEAR at `u - 1/2` (§8.14.2) with weights
//! on the 1/16 grid (4 subtexel bits), CLAMP_TO_EDGE at the read buffer's edges, the rectangle
//! clamp optional; UNORM8 conversion to either neighbour (§2.3.5.2).
//!
//! The R8 source holds 16 (4y + x) + 8 at texel (x, y); the default framebuffer is cleared blue.

use umbra_cases::conformance::blit_linear_edges::{all, checker, r8_level, snorm_levels};
use umbra_oracle::rule::Rule;
use umbra_oracle::store::Texel;
use umbra_oracle::{predict, Driver, Model};

const BLUE: [f64; 4] = [0.0, 0.0, 255.0, 255.0];

/// The read-back texel `(x, y)` of the family's scene `name` under `model`.
fn texel(name: &str, model: Model, x: u32, y: u32) -> Texel {
    let s = all()
        .into_iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no scene {name}"));
    let p = predict(&s, model);
    p.readbacks[0].plane.texel(x, y).clone()
}

fn red(r: f64) -> [f64; 4] {
    [r, 0.0, 0.0, 255.0]
}

#[test]
fn the_source_levels_are_as_the_derivations_below_assume() {
    assert_eq!(
        [r8_level(1, 0), r8_level(2, 0), r8_level(0, 3)],
        [24, 40, 200]
    );
    assert_eq!(snorm_levels(2, 2), [84, 78, 83, 79]);
}

/// 2x2 -> 7x3 inside the 2x2 intersection, pixel (6, 0): u = 13/7, u - 1/2 = 1 + 5/14, so
/// texels 1 and 2 of row 0 (v - 1/2 = -1/6 clamps to row 0) with weight 5/14 on texel 2, on
/// the grid [5/16, 6/16]: 24 + 16 [5/16, 6/16] = [29, 30], stored as either integer nearest
/// (§2.3.5.2; for an integer r, r - 1..r + 1): 28..31. Texel 2 lies beyond the intersection
/// but inside the read buffer, so it is read; the optional rectangle clamp reads texel 1
/// again: 24, so 23..25. The oracle before this rule cropped the read buffer to the
/// intersection and admitted 23..25 alone.
#[test]
fn a_linear_footprint_past_the_intersection_reads_the_read_buffer() {
    let t = texel("blit-linear-mixed-size-attachments", Model::GL_SPEC, 6, 0);
    for r in [28.0, 29.0, 30.0, 31.0, 23.0, 24.0, 25.0] {
        assert!(t.admits(&red(r), 4), "{r}: {t:?}");
    }
    for r in [22.0, 26.0, 27.0, 32.0, 40.0] {
        assert!(!t.admits(&red(r), 4), "{r}: {t:?}");
    }
    assert!(t.rules.contains(Rule::BlitLinearClamp), "{t:?}");
}

/// Mesa samples the read buffer beyond the intersection too (gen-1-326): the profiles read
/// texel 2, not the rectangle-clamped 24.
#[test]
fn the_profiles_read_past_the_intersection_as_mesa_does() {
    for d in [Driver::Llvmpipe, Driver::Softpipe] {
        let t = texel(
            "blit-linear-mixed-size-attachments",
            Model::profile(d),
            6,
            0,
        );
        assert!(t.is_exact(), "{d:?}: {t:?}");
        let r = t.hull()[0].lo;
        assert!((29.0..=30.0).contains(&r), "{d:?}: {t:?}");
    }
}

/// 2x4 -> 7x4, pixel (0, 3): u = 1/7, u - 1/2 < 0 clamps to column 0; y is unscaled, v = 3.5,
/// v - 1/2 = 3: texel (0, 3), 200, stored as 199..201. That texel is beyond the 2x2
/// intersection but inside the read buffer, so the pixel is written; the oracle before this
/// rule admitted any value there (source outside the read framebuffer).
#[test]
fn a_source_texel_past_the_intersection_is_inside_the_read_buffer() {
    let name = "blit-linear-mixed-size-attachments-past-intersection";
    assert_eq!(r8_level(0, 3), 200);
    let t = texel(name, Model::GL_SPEC, 0, 3);
    for r in [199.0, 200.0, 201.0] {
        assert!(t.admits(&red(r), 4), "{r}: {t:?}");
    }
    for v in [red(198.0), red(202.0), BLUE] {
        assert!(!t.admits(&v, 4), "{v:?}: {t:?}");
    }
    assert!(!t.rules.contains(Rule::BlitSourceOutside), "{t:?}");
    // Mesa clips the source rectangle to the framebuffer's 2x2 (a driver bug the profiles
    // model): the pixel keeps its blue.
    for d in [Driver::Llvmpipe, Driver::Softpipe, Driver::Zink] {
        let t = texel(name, Model::profile(d), 0, 3);
        assert!(t.is_exact() && t.admits(&BLUE, 4), "{d:?}: {t:?}");
    }
    // umbra's wgpu backend blits from the attachment's own texture: it writes the pixel.
    let t = texel(name, Model::profile(Driver::Lavapipe), 0, 3);
    assert!(t.is_exact() && t.admits(&red(200.0), 4), "{t:?}");
}

/// §2.3.5.2: the two integers nearest `r` (for an integer, it and either neighbour).
fn nearest_two(r: f64) -> (f64, f64) {
    if r.fract() == 0.0 {
        (r - 1.0, r + 1.0)
    } else {
        (r.floor(), r.ceil())
    }
}

/// The level a clear of `fl32(k / 127)` stores in RGBA8_SNORM (§2.3.5.2, signed: the two
/// integers nearest `fl32(k / 127) * 127`, which is k within one binary32 rounding, so k and
/// the neighbour on the side of that rounding).
fn cleared_snorm(k: i32) -> (f64, f64) {
    let r = (k as f32 / 127.0) as f64 * 127.0;
    nearest_two(r)
}

/// `(v0 + v1) / 2` over ranges, rounded outward to whole levels (a fixed-point filter may keep
/// only the source's precision: sampling.rs, GL 4.6 §8.14.2's unspecified arithmetic).
fn half_sum(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (((a.0 + b.0) / 2.0).floor(), ((a.1 + b.1) / 2.0).ceil())
}

/// RGBA8_SNORM 4x4 -> 7x1, pixel (3, 0): u = 2, v = 2, so texels 1, 2 of rows 1, 2, all at
/// weight 1/2 per axis (exact on any grid). Levels (47, 89, 43, 103), (77, 69, 43, 92), (54, 98,
/// 83, 90), (84, 78, 83, 79); exact arithmetic averages them to (65.5, 83.5, 63, 91), / 127
/// (§2.3.5.1, linear above -128) x 255 to UNORM8: 131.52, 167.66, 126.50, 182.72. The allowed
/// set adds the clears' rounding and the filter's rounding to whole levels: r 130..135, g
/// 164..171, b 124..127, a 180..185 (gen-1-314's alpha 185 is inside this class of set).
/// RGBA8_SNORM need not be renderable (GL 4.6 §9.4.2), so the blit may also fail on an
/// incomplete read framebuffer and leave the cleared blue.
#[test]
fn an_snorm_blit_between_rows_averages_the_rows() {
    let name = "blit-linear-snorm-between-rows";
    let t = texel(name, Model::GL_SPEC, 3, 0);
    assert_eq!(t.alternatives.len(), 2, "{t:?}");
    assert!(t.admits(&BLUE, 4) && t.rules.contains(Rule::IncompleteFramebuffer));
    let blitted = t.alternatives.iter().find(|a| a.value[2].hi < 255.0);
    let h = blitted
        .unwrap_or_else(|| panic!("no blitted value: {t:?}"))
        .value;
    let levels = [(1, 1), (2, 1), (1, 2), (2, 2)].map(|(x, y)| snorm_levels(x, y));
    for c in 0..4 {
        let v = levels.map(|l| cleared_snorm(l[c]));
        let m = half_sum(half_sum(v[0], v[1]), half_sum(v[2], v[3]));
        let lo = nearest_two(m.0 / 127.0 * 255.0).0;
        let hi = nearest_two(m.1 / 127.0 * 255.0).1;
        assert_eq!((h[c].lo, h[c].hi), (lo, hi), "channel {c}: {t:?}");
    }
    assert_eq!(
        h.map(|r| (r.lo, r.hi)),
        [
            (130.0, 135.0),
            (164.0, 171.0),
            (124.0, 127.0),
            (180.0, 185.0)
        ]
    );
    assert!(t.admits(&[132.0, 168.0, 126.0, 183.0], 4), "{t:?}");
    // The profiles' one value lies inside it.
    for d in [Driver::Llvmpipe, Driver::Softpipe, Driver::Lavapipe] {
        let p = texel(name, Model::profile(d), 3, 0);
        assert!(p.is_exact(), "{d:?}: {p:?}");
        let v = p.hull().map(|r| r.lo);
        assert!(t.admits(&v, 4), "{d:?}: {v:?} outside {t:?}");
    }
    // Pixels 7.. are outside the destination: blue.
    let t = texel(name, Model::GL_SPEC, 7, 0);
    assert!(t.is_exact() && t.admits(&BLUE, 4), "{t:?}");
}

/// RGBA32F 8x8 [0, 2, 5, 7] -> [2, 0, 12, 5], pixel (2, 0): u = 1/4, u - 1/2 < 0: column 0 (both
/// taps clamp there); v = 2.5, v - 1/2 = 2: row 2 at weight 1, row 3 at weight 0 exactly. x is
/// scaled, so the blit filters and v is computed in floating point (GL 4.6 §2.3.4.1), within
/// 1e-5 |v| = 2.5e-5 of 2.5: row 1 or row 3 may take a weight up to 2.5e-5. Texel (0, 2) is red
/// (1, 0, 0, 1), its neighbours (0.25, 0.5, 0.75, 1): r in [1 - 0.75 w, 1], g in [0, 0.5 w],
/// b in [0, 0.75 w], a 1, w = 2.5e-5, each to about 1 part in 10^5. llvmpipe and zink store g
/// 2.4e-7 there (measured; spec mode said exactly 0 before).
#[test]
fn an_unscaled_axis_of_a_scaled_float_blit_is_read_in_floating_point() {
    let name = "blit-linear-float-unscaled-axis-in-floating-point";
    assert_eq!(
        (checker(0, 2), checker(0, 1)),
        ([1.0, 0.0, 0.0, 1.0], [0.25, 0.5, 0.75, 1.0])
    );
    let h = texel(name, Model::GL_SPEC, 2, 0).hull();
    let w = 2.5e-5;
    // Each bound widened by 1e-5 of the channel's largest magnitude, the weight's by 2^-24.
    let near = |got: f64, want: f64| (got - want).abs() <= 1e-5 * want.abs().max(w) + 1e-7;
    let want = [
        (1.0 - 0.75 * w, 1.0),
        (0.0, 0.5 * w),
        (0.0, 0.75 * w),
        (1.0, 1.0),
    ];
    for (c, (lo, hi)) in want.into_iter().enumerate() {
        assert!(near(h[c].lo, lo) && near(h[c].hi, hi), "channel {c}: {h:?}");
    }
    assert!(h[1].contains(2.384185791015625e-7), "{h:?}");
}
