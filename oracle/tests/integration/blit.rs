//! glBlitFramebuffer: mapping, ties, clipping, LINEAR clamp, conversion, raw copies, scissor.
//! Every expectation is derived in its comment from u = s0 + (i + 1/2 - d0) (s1 - s0) / (d1 - d0).

use crate::sweep::DRIVERS;
use umbra_cases::ir::{Filter, Format, Rect};
use umbra_oracle::blit::blit;
use umbra_oracle::model::{Driver, Model};
use umbra_oracle::range::{Range, Rgba};
use umbra_oracle::rule::{Rule, Rules};
use umbra_oracle::store::{Aspect, Plane, Texel};

const UNTOUCHED: f64 = 238.0;

fn rgba8(v: f64) -> Rgba {
    [v, 0.0, 0.0, 255.0].map(Range::exact)
}

/// An RGBA8 `w` x `h` plane whose red channel is `f(x, y)`.
fn plane(w: u32, h: u32, f: impl Fn(u32, u32) -> f64) -> Plane {
    let mut p = Plane::filled(Format::Rgba8, Aspect::Color, w, h, rgba8(0.0));
    for y in 0..h {
        for x in 0..w {
            *p.texel_mut(x, y) = Texel::exact(rgba8(f(x, y)));
        }
    }
    p
}

fn untouched(w: u32, h: u32) -> Plane {
    plane(w, h, |_, _| UNTOUCHED)
}

/// Red channel of every texel of row `y`, for exact texels.
fn row(p: &Plane, y: u32) -> Vec<f64> {
    (0..p.width)
        .map(|x| {
            let t = p.texel(x, y);
            assert!(t.is_exact(), "texel ({x}, {y}) not exact: {t:?}");
            t.alternatives[0].value[0].lo
        })
        .collect()
}

fn run(model: Model, src: &Plane, s: [i32; 4], dst: &Plane, d: [i32; 4], f: Filter) -> Plane {
    let mut out = dst.clone();
    blit(model, src, s, &mut out, d, f, None);
    out
}

const GALLIVM: [Driver; 2] = [Driver::Llvmpipe, Driver::Zink];

#[test]
fn nearest_16_to_6_ties_per_driver() {
    // u = (2i + 1) * 16 / 12 = 1.33, 4, 6.67, 9.33, 12, 14.67: ties at i = 1 (u = 4) and i = 4
    // (u = 12). Measured (blit.rs docs): llvmpipe/zink 1 3 6 9 12 14, softpipe 1 4 6 9 12 14.
    let src = plane(16, 1, |x, _| x as f64);
    let dst = untouched(6, 1);
    let (s, d) = ([0, 0, 16, 1], [0, 0, 6, 1]);
    for drv in GALLIVM {
        let out = run(Model::profile(drv), &src, s, &dst, d, Filter::Nearest);
        assert_eq!(row(&out, 0), [1.0, 3.0, 6.0, 9.0, 12.0, 14.0], "{drv:?}");
    }
    let out = run(
        Model::profile(Driver::Softpipe),
        &src,
        s,
        &dst,
        d,
        Filter::Nearest,
    );
    assert_eq!(row(&out, 0), [1.0, 4.0, 6.0, 9.0, 12.0, 14.0]);
    // Spec: both neighbours at the ties, exactly floor(u) elsewhere.
    let out = run(Model::GL_SPEC, &src, s, &dst, d, Filter::Nearest);
    for (i, want) in [
        (0, vec![1.0]),
        (1, vec![3.0, 4.0]),
        (2, vec![6.0]),
        (4, vec![11.0, 12.0]),
    ] {
        let t = out.texel(i, 0);
        let got: Vec<f64> = t.alternatives.iter().map(|s| s.value[0].lo).collect();
        let mut got_sorted = got.clone();
        got_sorted.sort_by(f64::total_cmp);
        assert_eq!(got_sorted, want, "pixel {i}");
        assert_eq!(
            t.rules.contains(Rule::BlitNearestTie),
            want.len() == 2,
            "pixel {i}"
        );
    }
}

#[test]
fn nearest_scale_up_and_down() {
    // Up 4 -> 8: u = (i + 1/2) / 2 = 0.25, 0.75, 1.25, ...: texel floor(i / 2), no ties.
    // Down 9 -> 3: u = (i + 1/2) * 3 = 1.5, 4.5, 7.5: texels 1, 4, 7, no ties.
    let models = [
        Model::GL_SPEC,
        Model::profile(Driver::Llvmpipe),
        Model::profile(Driver::Softpipe),
        Model::profile(Driver::Lavapipe),
    ];
    for m in models {
        let out = run(
            m,
            &plane(4, 1, |x, _| x as f64),
            [0, 0, 4, 1],
            &untouched(8, 1),
            [0, 0, 8, 1],
            Filter::Nearest,
        );
        assert_eq!(
            row(&out, 0),
            [0.0, 0.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0],
            "{m:?}"
        );
        let out = run(
            m,
            &plane(9, 1, |x, _| x as f64),
            [0, 0, 9, 1],
            &untouched(3, 1),
            [0, 0, 3, 1],
            Filter::Nearest,
        );
        assert_eq!(row(&out, 0), [1.0, 4.0, 7.0], "{m:?}");
    }
}

#[test]
fn reversed_rectangles_flip() {
    // x reversed, 16 -> 8: u = 16 + (i + 1/2) * (-16) / 8 = 15 - 2i, a tie at every pixel:
    // spec allows 14 - 2i and 15 - 2i; Mesa measured 15, 13, ..., 1, which is floor(u), the
    // profile's choice off whole axes.
    let src = plane(16, 1, |x, _| x as f64);
    let spec = run(
        Model::GL_SPEC,
        &src,
        [16, 0, 0, 1],
        &untouched(8, 1),
        [0, 0, 8, 1],
        Filter::Nearest,
    );
    let llvmpipe = run(
        Model::profile(Driver::Llvmpipe),
        &src,
        [16, 0, 0, 1],
        &untouched(8, 1),
        [0, 0, 8, 1],
        Filter::Nearest,
    );
    for i in 0..8u32 {
        let hi = 15.0 - 2.0 * i as f64;
        let t = spec.texel(i, 0);
        assert!(
            t.admits(&[hi], 1) && t.admits(&[hi - 1.0], 1),
            "spec pixel {i}: {t:?}"
        );
        assert!(!t.admits(&[hi + 1.0], 1));
        let t = llvmpipe.texel(i, 0);
        assert!(
            t.is_exact() && t.admits(&[hi], 1),
            "llvmpipe pixel {i}: {t:?}"
        );
    }
}

#[test]
fn source_outside_the_read_buffer() {
    // src rect [-4, 12) of an 8-wide buffer onto [0, 16), unscaled: u = i - 4 + 1/2, texel
    // i - 4: pixels 0..4 and 12..16 read outside. Profiles leave them untouched (Mesa measured
    // 238 238 238 238 0 1 ... 7 238 ...); spec admits anything there.
    let src = plane(8, 1, |x, _| x as f64);
    let dst = untouched(16, 1);
    let out = run(
        Model::profile(Driver::Llvmpipe),
        &src,
        [-4, 0, 12, 1],
        &dst,
        [0, 0, 16, 1],
        Filter::Nearest,
    );
    let mut want = vec![UNTOUCHED; 4];
    want.extend((0..8).map(|v| v as f64));
    want.extend([UNTOUCHED; 4]);
    assert_eq!(row(&out, 0), want);
    let out = run(
        Model::GL_SPEC,
        &src,
        [-4, 0, 12, 1],
        &dst,
        [0, 0, 16, 1],
        Filter::Nearest,
    );
    assert!(out.texel(0, 0).admits(&[17.0], 1) && out.texel(15, 0).admits(&[UNTOUCHED], 1));
    assert_eq!(
        row_exact(&out, 4..12),
        (0..8).map(|v| v as f64).collect::<Vec<_>>()
    );
}

fn row_exact(p: &Plane, xs: std::ops::Range<u32>) -> Vec<f64> {
    xs.map(|x| {
        let t = p.texel(x, 0);
        assert!(t.is_exact(), "pixel {x}: {t:?}");
        t.alternatives[0].value[0].lo
    })
    .collect()
}

#[test]
fn destination_outside_the_draw_buffer() {
    // dst rect [-2, 6) of a 4-wide buffer from src [0, 8): u = i + 2 + 1/2: pixel x takes
    // texel x + 2; scaling is as if nothing were clipped.
    let src = plane(8, 1, |x, _| x as f64);
    for m in [
        Model::GL_SPEC,
        Model::profile(Driver::Llvmpipe),
        Model::profile(Driver::Lavapipe),
    ] {
        let out = run(
            m,
            &src,
            [0, 0, 8, 1],
            &untouched(4, 1),
            [-2, 0, 6, 1],
            Filter::Nearest,
        );
        assert_eq!(row(&out, 0), [2.0, 3.0, 4.0, 5.0], "{m:?}");
    }
}

#[test]
fn linear_rectangle_clamp_is_optional() {
    // src row r = 20 i (12 texels), src rect [4, 8) onto [0, 10): u = 4 + (i + 1/2) * 0.4.
    // Pixel 0: u = 4.2, llvmpipe s = rne(4.2 * 256) - 128 = 1075 - 128 = 947: i0 = 3, w = 179,
    // 60 + ((179 * 20 + 128) >> 8) = 60 + 14 = 74 (measured 74); clamped to the rectangle both
    // taps are texel 4: 80. Pixel 9: u = 7.8, s = 1997 - 128 = 1869: i0 = 7, w = 77,
    // 140 + ((77 * 20 + 128) >> 8) = 146 (measured); clamped: 140. Pixel 5: u = 6.2, taps 5 and
    // 6 inside: one alternative, 100 + 0.7 * 20 = 114 (llvmpipe w = 179: 100 + 14 = 114).
    let src = plane(12, 1, |x, _| 20.0 * x as f64);
    let dst = untouched(10, 1);
    let (s, d) = ([4, 0, 8, 1], [0, 0, 10, 1]);
    let out = run(
        Model::profile(Driver::Llvmpipe),
        &src,
        s,
        &dst,
        d,
        Filter::Linear,
    );
    let r = row(&out, 0);
    assert_eq!((r[0], r[5], r[9]), (74.0, 114.0, 146.0));
    let spec = run(Model::GL_SPEC, &src, s, &dst, d, Filter::Linear);
    for (i, clamped) in [(0u32, 80.0), (9, 140.0)] {
        let t = spec.texel(i, 0);
        assert!(
            t.admits(&[r[i as usize]], 1) && t.admits(&[clamped], 1),
            "pixel {i}: {t:?}"
        );
        assert!(t.rules.contains(Rule::BlitLinearClamp));
    }
    let t = spec.texel(5, 0);
    assert!(!t.rules.contains(Rule::BlitLinearClamp) && t.admits(&[114.0], 1));
    // Spec at pixel 5: alpha = 0.7 lies in [11/16, 12/16], so 100 + 20 * [0.6875, 0.75] =
    // [113.75, 115]; quantized outward and converted: 113 ..= 115, never 112 or 116.
    assert!(!t.admits(&[112.0], 1) && !t.admits(&[116.0], 1), "{t:?}");
}

#[test]
fn format_converting_blit() {
    // RGBA32F 0.5 to RGBA8: 0.5 * 255 = 127.5, RNE gives 128 on llvmpipe (and softpipe); the
    // spec allows either neighbour, 127 or 128.
    let mut src = Plane::filled(
        Format::Rgba32f,
        Aspect::Color,
        1,
        1,
        [0.5, 0.25, 1.0, 1.0].map(Range::exact),
    );
    src.texel_mut(0, 0).rules = Default::default();
    let dst = untouched(2, 1);
    let out = run(
        Model::profile(Driver::Llvmpipe),
        &src,
        [0, 0, 1, 1],
        &dst,
        [0, 0, 2, 1],
        Filter::Nearest,
    );
    let t = out.texel(1, 0);
    assert_eq!(
        t.alternatives[0].value.map(|r| r.lo),
        [128.0, 64.0, 255.0, 255.0]
    );
    let out = run(
        Model::GL_SPEC,
        &src,
        [0, 0, 1, 1],
        &dst,
        [0, 0, 2, 1],
        Filter::Nearest,
    );
    let t = out.texel(0, 0);
    assert!(t.admits(&[127.0, 63.0, 255.0, 255.0], 4) && t.admits(&[128.0, 64.0, 255.0, 255.0], 4));
    assert!(!t.admits(&[126.0, 64.0, 255.0, 255.0], 4));
}

#[test]
fn depth_and_stencil_copy_raw() {
    // D24 raw 0x123456 and stencil 0xA5 copy unchanged (2 -> 4 NEAREST: texel floor(i / 2)).
    for (fmt, aspect, a, b) in [
        (
            Format::Depth24Stencil8,
            Aspect::Depth,
            0x123456 as f64,
            0xFFFFFF as f64,
        ),
        (
            Format::Depth24Stencil8,
            Aspect::Stencil,
            0xA5 as f64,
            0x5A as f64,
        ),
    ] {
        let mut src = Plane::filled(fmt, aspect, 2, 1, [Range::exact(a); 4]);
        *src.texel_mut(1, 0) = Texel::exact([Range::exact(b); 4]);
        let dst = Plane::filled(fmt, aspect, 4, 1, [Range::exact(0.0); 4]);
        for m in [Model::GL_SPEC, Model::profile(Driver::Softpipe)] {
            let out = run(m, &src, [0, 0, 2, 1], &dst, [0, 0, 4, 1], Filter::Nearest);
            assert_eq!(row(&out, 0), [a, a, b, b], "{m:?} {aspect:?}");
        }
    }
}

#[test]
fn scissor_bounds_the_destination() {
    // Unscaled 8 -> 8 with the scissor x in [2, 5): only pixels 2, 3, 4 change.
    let src = plane(8, 1, |x, _| x as f64);
    let mut out = untouched(8, 1);
    let sc = Rect {
        x: 2,
        y: 0,
        width: 3,
        height: 1,
    };
    blit(
        Model::GL_SPEC,
        &src,
        [0, 0, 8, 1],
        &mut out,
        [0, 0, 8, 1],
        Filter::Nearest,
        Some(sc),
    );
    let u = UNTOUCHED;
    assert_eq!(row(&out, 0), [u, u, 2.0, 3.0, 4.0, u, u, u]);
}

#[test]
fn spec_admits_every_profile() {
    // Sweep of sizes, offsets and flips (source inside the read buffer), both filters: every
    // profile's value is one the spec allows.
    let models = DRIVERS;
    let src = plane(7, 5, |x, y| ((x * 37 + y * 91) % 256) as f64);
    let rects = [[0, 0, 7, 5], [1, 1, 6, 4], [7, 5, 0, 0], [2, 4, 5, 1]];
    let dsts = [
        [0, 0, 9, 6],
        [8, 1, 1, 7],
        [0, 0, 3, 2],
        [-2, -1, 11, 4],
        [1, 0, 6, 5],
    ];
    for f in [Filter::Nearest, Filter::Linear] {
        for s in rects {
            for d in dsts {
                let base = untouched(9, 7);
                let spec = run(Model::GL_SPEC, &src, s, &base, d, f);
                for drv in models {
                    let p = run(Model::profile(drv), &src, s, &base, d, f);
                    for (i, (ts, tp)) in spec.texels.iter().zip(&p.texels).enumerate() {
                        for a in &tp.alternatives {
                            let v = a.value.map(|r| r.lo);
                            assert!(
                                ts.admits(&v, 4),
                                "{f:?} {s:?} {d:?} {drv:?} texel {i}: {v:?} not in {ts:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn linear_blit_of_storage_never_written_is_open_in_every_profile() {
    // GL 4.6 §8.5: new storage is undefined; a profile cannot filter unknown values, so every
    // destination texel is every RGBA8 value (before this, the binary32 filter turned the
    // unbounded bounds into NaN and the profile expected NaN).
    let src = Plane {
        texels: vec![
            Texel {
                rules: umbra_oracle::rule::Rules::one(Rule::UndefinedContents),
                ..Texel::exact([Range::ANY; 4])
            };
            4
        ],
        ..Plane::filled(Format::R8, Aspect::Color, 2, 2, rgba8(0.0))
    };
    let dst = untouched(2, 8);
    for drv in DRIVERS {
        let out = run(
            Model::profile(drv),
            &src,
            [0, 0, 2, 2],
            &dst,
            [1, 0, 0, 8],
            Filter::Linear,
        );
        // The reversed one-column destination [1, 0) writes column 0 only.
        for t in (0..8).map(|y| out.texel(0, y)) {
            let v = t.hull()[0];
            assert!(v.lo <= 0.0 && v.hi >= 255.0, "{drv:?}: {t:?}");
            assert!(t.rules.contains(Rule::UndefinedContents), "{drv:?}: {t:?}");
        }
    }
}

#[test]
fn d24_blits_through_a_shader_round_trip_the_float_read() {
    // cases/corpus/measured-blit-d24-reversed.ron: raw 15728639 blitted reversed (2 -> 2, x
    // flipped) stores 15728640 on gl-llvmpipe, gl-zink and wgpu-vulkan (umbra's wgpu backend
    // blits depth with a shader: read as a float, converted back) and 15728639 on gl-softpipe.
    let raw = 15728639.0;
    let src = Plane::filled(
        Format::Depth24Stencil8,
        Aspect::Depth,
        2,
        1,
        [Range::exact(raw); 4],
    );
    let dst = Plane::filled(
        Format::Depth24Stencil8,
        Aspect::Depth,
        2,
        1,
        [Range::exact(0.0); 4],
    );
    for (drv, stored) in [
        (Driver::Llvmpipe, 15728640.0),
        (Driver::Zink, 15728640.0),
        (Driver::Lavapipe, 15728640.0),
        (Driver::Softpipe, raw),
    ] {
        let out = run(
            Model::profile(drv),
            &src,
            [0, 0, 2, 1],
            &dst,
            [2, 0, 0, 1],
            Filter::Nearest,
        );
        assert_eq!(row(&out, 0), [stored, stored], "{drv:?}");
    }
}

#[test]
fn nearest_within_float_accuracy_of_a_boundary_reads_either_texel() {
    // 3 -> 100000: u = (2i + 1) * 3 / 200000. GL 4.6 §18.3.1 fixes no arithmetic for u, which
    // is then accurate to 1 part in 10^5 (§2.3.4.1). Pixel 33333: u = 1.000005, 5e-6 above the
    // boundary between texels 0 and 1 (within 1e-5 u): either texel. Pixel 33332: u = 0.999975,
    // 2.5e-5 below it: texel 0 only. Profiles read floor(u): texel 1, then texel 0.
    let src = plane(3, 1, |x, _| 10.0 * (x + 1) as f64);
    let dst = untouched(100_000, 1);
    let (s, d) = ([0, 0, 3, 1], [0, 0, 100_000, 1]);
    let out = run(Model::GL_SPEC, &src, s, &dst, d, Filter::Nearest);
    let near = out.texel(33_333, 0);
    assert!(near.admits(&[10.0, 0.0, 0.0, 255.0], 4), "{near:?}");
    assert!(near.admits(&[20.0, 0.0, 0.0, 255.0], 4), "{near:?}");
    assert!(near.rules.contains(Rule::BlitNearestTie));
    let off = out.texel(33_332, 0);
    assert!(
        off.is_exact() && off.admits(&[10.0, 0.0, 0.0, 255.0], 4),
        "{off:?}"
    );
    for drv in DRIVERS {
        let out = run(Model::profile(drv), &src, s, &dst, d, Filter::Nearest);
        assert_eq!(
            out.texel(33_333, 0).hull()[0].value(),
            Some(20.0),
            "{drv:?}"
        );
        assert_eq!(
            out.texel(33_332, 0).hull()[0].value(),
            Some(10.0),
            "{drv:?}"
        );
    }
}

#[test]
fn empty_rectangles_write_nothing() {
    // A rectangle with no extent on an axis covers no pixels or selects no texels there:
    // nothing is written, whatever the other axis and rectangle are.
    let src = plane(4, 4, |x, _| x as f64);
    for (s, d) in [
        ([2, 0, 2, 4], [0, 0, 4, 4]),
        ([0, 1, 4, 1], [0, 0, 4, 4]),
        ([0, 0, 4, 4], [3, 0, 3, 4]),
        ([0, 0, 4, 4], [0, 2, 4, 2]),
    ] {
        for m in [Model::GL_SPEC, Model::profile(Driver::Llvmpipe)] {
            let out = run(m, &src, s, &untouched(4, 4), d, Filter::Nearest);
            for y in 0..4 {
                assert_eq!(row(&out, y), [UNTOUCHED; 4], "{m:?} {s:?} -> {d:?}");
            }
        }
    }
    // A read buffer with no texels on one axis gives nothing to read.
    for (w, h) in [(0, 2), (2, 0)] {
        let empty = Plane::filled(Format::Rgba8, Aspect::Color, w, h, rgba8(0.0));
        let out = run(
            Model::GL_SPEC,
            &empty,
            [0, 0, 2, 2],
            &untouched(2, 2),
            [0, 0, 2, 2],
            Filter::Nearest,
        );
        assert_eq!(row(&out, 0), [UNTOUCHED; 2], "{w} x {h}");
    }
}

#[test]
fn the_wgpu_emulation_takes_floor_at_every_tie() {
    // wgpu-gl runs llvmpipe under the Vulkan API: umbra's wgpu backend emulates the blit with a
    // shader taking floor(num / den) (blit.rs docs), so the whole-axis ties of 16 -> 6 (u = 4
    // and 12) read texels 4 and 12, not gallivm's 3.
    let wgpu_gl = Model {
        api: umbra_oracle::Api::Vulkan,
        ..Model::profile(Driver::Llvmpipe)
    };
    let src = plane(16, 1, |x, _| x as f64);
    for m in [wgpu_gl, Model::profile(Driver::Lavapipe)] {
        let out = run(
            m,
            &src,
            [0, 0, 16, 1],
            &untouched(6, 1),
            [0, 0, 6, 1],
            Filter::Nearest,
        );
        assert_eq!(row(&out, 0), [1.0, 4.0, 6.0, 9.0, 12.0, 14.0], "{m:?}");
    }
}

#[test]
fn nearest_just_below_a_boundary_far_from_zero_reads_either_texel() {
    // 841 -> 60: u = (2i + 1) * 841 / 120. Pixel 59: u = 100079/120 = 833.99166..., 1/120 below
    // 834, within GL's float accuracy 1e-5 |u| = 0.00834 of the boundary (§2.3.4.1): texel 833
    // or 834 (red 83 or 84). Pixel 0: u = 7.0083, 0.0083 above 7, beyond 1e-5 * 7: texel 7.
    let src = plane(841, 1, |x, _| (x % 250) as f64);
    let out = run(
        Model::GL_SPEC,
        &src,
        [0, 0, 841, 1],
        &untouched(60, 1),
        [0, 0, 60, 1],
        Filter::Nearest,
    );
    let t = out.texel(59, 0);
    assert!(t.admits(&[83.0], 1) && t.admits(&[84.0], 1), "{t:?}");
    assert!(t.rules.contains(Rule::BlitNearestTie), "{t:?}");
    let t = out.texel(0, 0);
    assert!(t.is_exact() && t.admits(&[7.0], 1), "{t:?}");
}

#[test]
fn d24_blits_scaled_on_one_axis_also_go_through_the_shader() {
    // llvmpipe and zink blit scaled or flipped D24 with a shader (blit.rs docs): raw 15728639
    // reads as a float and converts back to 15728640 whichever axis alone is scaled (1 -> 2);
    // an unscaled, unflipped blit copies it raw.
    let raw = 15728639.0;
    let src = Plane::filled(
        Format::Depth24Stencil8,
        Aspect::Depth,
        1,
        1,
        [Range::exact(raw); 4],
    );
    let dst = |w, h| {
        Plane::filled(
            Format::Depth24Stencil8,
            Aspect::Depth,
            w,
            h,
            [Range::exact(0.0); 4],
        )
    };
    let m = Model::profile(Driver::Llvmpipe);
    let out = run(
        m,
        &src,
        [0, 0, 1, 1],
        &dst(2, 1),
        [0, 0, 2, 1],
        Filter::Nearest,
    );
    assert_eq!(row(&out, 0), [15728640.0; 2], "x scaled");
    let out = run(
        m,
        &src,
        [0, 0, 1, 1],
        &dst(1, 2),
        [0, 0, 1, 2],
        Filter::Nearest,
    );
    assert_eq!(
        [row(&out, 0), row(&out, 1)],
        [[15728640.0], [15728640.0]],
        "y scaled"
    );
    let out = run(
        m,
        &src,
        [0, 0, 1, 1],
        &dst(1, 1),
        [0, 0, 1, 1],
        Filter::Nearest,
    );
    assert_eq!(row(&out, 0), [raw], "unscaled");
}

#[test]
fn linear_float_blits_filter_in_binary32_on_llvmpipe() {
    // RGBA32F texels 0.25 and 0.75 magnified 2 -> 4: u - 1/2 = -0.25, 0.25, 0.75, 1.25, so
    // (§8.14.2, edges clamped) 0.25, 0.25 + 0.25 * 0.5 = 0.375, 0.625, 0.75, all exact in
    // binary32; the 8-bit filter of UNORM8 sources does not apply to float ones.
    let mut src = Plane::filled(Format::Rgba32f, Aspect::Color, 2, 1, rgba8(0.0));
    *src.texel_mut(0, 0) = Texel::exact([0.25, 0.0, 0.0, 1.0].map(Range::exact));
    *src.texel_mut(1, 0) = Texel::exact([0.75, 0.0, 0.0, 1.0].map(Range::exact));
    let dst = Plane::filled(Format::Rgba32f, Aspect::Color, 4, 1, rgba8(0.0));
    for d in [Driver::Llvmpipe, Driver::Softpipe] {
        let out = run(
            Model::profile(d),
            &src,
            [0, 0, 2, 1],
            &dst,
            [0, 0, 4, 1],
            Filter::Linear,
        );
        assert_eq!(row(&out, 0), [0.25, 0.375, 0.625, 0.75], "{d:?}");
    }
}

#[test]
fn linear_blits_carry_the_rules_of_every_texel_they_filter() {
    // An unscaled LINEAR blit of a 4 x 2 buffer filters pixel (x, y) at u - 1/2 = (x, y): the
    // footprint {x, x + 1} x {y, y + 1}, clamped to the buffer (§8.14.2). A texel that is
    // open under a rule passes that rule to exactly the pixels whose footprint holds it.
    for (rx, ry) in [(2, 0), (2, 1), (0, 1), (3, 0)] {
        let mut src = plane(4, 2, |x, y| (10 * x + y) as f64);
        src.texel_mut(rx, ry).rules = Rules::one(Rule::NormalizedConversion);
        let out = run(
            Model::GL_SPEC,
            &src,
            [0, 0, 4, 2],
            &untouched(4, 2),
            [0, 0, 4, 2],
            Filter::Linear,
        );
        for y in 0..2 {
            for x in 0..4 {
                let holds = (rx == x || rx == (x + 1).min(3)) && (ry == y || ry == (y + 1).min(1));
                let t = out.texel(x, y);
                assert_eq!(
                    t.rules.contains(Rule::NormalizedConversion),
                    holds,
                    "rule at ({rx}, {ry}), pixel ({x}, {y}): {t:?}"
                );
            }
        }
    }
}

/// Red of read-back `k`'s texel `(x, 0)` of corpus scene `file` under `model`.
fn corpus_red(file: &str, k: usize, x: u32, model: Model) -> Range {
    let s = umbra_cases::conformance::kit::corpus_scene(file);
    umbra_oracle::predict(&s, model).readbacks[k]
        .plane
        .texel(x, 0)
        .hull()[0]
}

#[test]
fn a_float_linear_blit_is_mixed_in_floating_point() {
    // Taps 0.30126765 and 0.031011751, weight 0.75 on the second: the exact mix rounded once
    // is the fused result, 0.0985757336; rounding the product first gives 0.0985757411.
    let (v0, v1) = (0.301_267_65_f32, 0.031_011_75_f32);
    let fused = 0.75f32.mul_add(v1 - v0, v0) as f64;
    let twice = (v0 + 0.75 * (v1 - v0)) as f64;
    assert_ne!(fused, twice);
    let file = "measured-blit-linear-float-fused.ron";
    for (d, want) in [
        (Driver::Llvmpipe, fused),
        (Driver::Zink, fused),
        (Driver::Softpipe, twice),
        // umbra's emulated blit shader on lavapipe (wgpu-vulkan) rounds twice.
        (Driver::Lavapipe, twice),
    ] {
        assert_eq!(
            corpus_red(file, 1, 2, Model::profile(d)),
            Range::exact(want),
            "{d:?}"
        );
    }
    let spec = corpus_red(file, 1, 2, Model::GL_SPEC);
    assert!(spec.contains(fused) && spec.contains(twice), "{spec:?}");
    // Spec mode: u = 1.25 (2 -> 4, pixel 2) is computed in floating point, within 1e-5 |u|
    // (GL 4.6 §2.3.4.1): the weight is 0.75 +- 1.25e-5, the mix then accurate to about 1 part
    // in 10^5 (and the weight's bounds rounded outward to 2^-24).
    let mix = |w: f64| v0 as f64 + w * (v1 as f64 - v0 as f64);
    let (lo, hi) = (mix(0.75 + 1.25e-5), mix(0.75 - 1.25e-5));
    assert!(spec.lo <= lo && spec.hi >= hi, "{spec:?}");
    let slack = |v: f64| 1e-5 * v + 1e-7;
    assert!(
        spec.lo >= lo - slack(lo) && spec.hi <= hi + slack(hi),
        "{spec:?}"
    );
}

#[test]
fn a_normalized_texel_blitted_to_float_converts_in_floating_point() {
    // Raw 9 of RGBA8_SNORM, NEAREST to RGBA32F (pixel 0 of the third read-back): every Mesa
    // stack stores fl(9 * fl(1/127)), one binary32 step below fl(9/127).
    let file = "measured-blit-snorm-to-float.ron";
    let reciprocal = (9.0f32 * (1.0f32 / 127.0)) as f64;
    let spec = corpus_red(file, 2, 0, Model::GL_SPEC);
    assert!(
        spec.contains(reciprocal) && spec.contains((9.0f64 / 127.0) as f32 as f64),
        "{spec:?}"
    );
    for d in DRIVERS {
        assert_eq!(
            corpus_red(file, 2, 0, Model::profile(d)),
            Range::exact(reciprocal),
            "{d:?}"
        );
    }
}

/// A scene: texture 0 (`src`, 2x1) cleared to `a` then its texel 1 to `b`, blitted `filter`
/// from `[0, 2) x [0, 1)` to `dst` of texture 1 (`dst_format`, 4x2), which is read back.
fn two_texel_blit(
    src: &str,
    dst_format: &str,
    a: f32,
    b: f32,
    filter: &str,
    dst: &str,
) -> umbra_cases::ir::Scene {
    let text = format!(
        "(name: \"two-texel-blit\", group: \"blit\", default_framebuffer: (width: 4, height: 2),
          textures: [(format: {src}, width: 2, height: 1, levels: 1),
                     (format: {dst_format}, width: 4, height: 2, levels: 1)],
          framebuffers: [(attachments: [(Color(0), Texture(texture: 0, level: 0))]),
                         (attachments: [(Color(0), Texture(texture: 1, level: 0))])],
          commands: [BindFramebuffer(Fbo(0)), Viewport((x: 0, y: 0, width: 2, height: 1)),
            Clear((color: Some(({a}, {a}, {a}, 1.0)))),
            Scissor(Some((x: 1, y: 0, width: 1, height: 1))), Clear((color: Some(({b}, {b}, {b}, 1.0)))),
            Scissor(None), BindReadFramebuffer(Fbo(0)), BindDrawFramebuffer(Fbo(1)),
            Blit((src: (0, 0, 2, 1), dst: {dst}, mask: (color: true), filter: {filter})),
            BindFramebuffer(Fbo(1)), ReadBack(Color)])"
    );
    umbra_cases::load::parse(&text, "two_texel_blit").expect("the scene parses")
}

#[test]
fn an_unscaled_float_linear_blit_reads_each_tap_exactly() {
    // 2x1 onto 2x1 (pixels 0 and 1 of row 0): every cell coordinate is a texel centre, weight
    // 0, so each pixel is its tap exactly in any floating-point arithmetic.
    let s = two_texel_blit("Rgba32f", "Rgba32f", 0.3, 0.7, "Linear", "(0, 0, 2, 1)");
    let p = umbra_oracle::predict(&s, Model::GL_SPEC);
    for (x, want) in [(0, 0.3f32), (1, 0.7f32)] {
        let t = p.readbacks[0].plane.texel(x, 0);
        assert_eq!(t.hull()[0], Range::exact(want as f64), "{x}: {t:?}");
    }
}

#[test]
fn a_normalized_blit_to_another_fixed_point_format_keeps_its_conversion() {
    // R8 raw 200 (cleared to 200/255) NEAREST into RGBA8: GL 4.6 §2.3.5.2's two nearest
    // integers of 200/255 * 255 in binary64 (199..201, as blit_linear_edges.rs derives), not
    // a float destination's extra accuracy slack.
    let s = two_texel_blit("R8", "Rgba8", 200.0 / 255.0, 0.0, "Nearest", "(0, 0, 2, 1)");
    let t = umbra_oracle::predict(&s, Model::GL_SPEC).readbacks[0]
        .plane
        .texel(0, 0)
        .clone();
    for r in [199.0, 200.0, 201.0] {
        assert!(t.admits(&[r, 0.0, 0.0, 255.0], 4), "{r}: {t:?}");
    }
    assert!(!t.admits(&[202.0, 0.0, 0.0, 255.0], 4), "{t:?}");
}

#[test]
fn a_spec_linear_weight_may_be_rounded_either_way_to_four_subtexel_bits() {
    // Taps 0 and 255 (RGBA8), 2 -> 5: pixel 1's u is 0.6, so the weight on texel 1 is 0.1, off
    // the 1/16 grid (GL 4.6 §8.14.2 lets it be rounded to 1/16 or 2/16, MIN_SUBTEXEL_BITS = 4):
    // 255 w spans 15.94..31.88 before conversion, not just 25.5's neighbours.
    let s = two_texel_blit("Rgba8", "Rgba8", 0.0, 1.0, "Linear", "(0, 0, 5, 1)");
    let p = umbra_oracle::predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(1, 0).clone();
    for r in [16.0, 25.0, 26.0, 31.0] {
        assert!(t.admits(&[r, r, r, 255.0], 4), "{r}: {t:?}");
    }
    for r in [14.0, 33.0] {
        assert!(!t.admits(&[r, r, r, 255.0], 4), "{r}: {t:?}");
    }
}

#[test]
fn a_float_linear_blit_at_a_texel_centre_reads_that_texel_within_float_accuracy() {
    // 2x1 -> 2x2 into RGBA32F: y scaled, so u carries float error on x too (GL 4.6 §2.3.4.1).
    // Pixel 0's x sits on texel 0's centre: u within 1e-5 |u| of 1/2 may fall in the cell to
    // its left (texel 0 clamped twice) or its own (texel 0 with a weight under 1e-5 on texel
    // 1), never in the cell to its right (texel 1); the mix is then accurate to 1e-5 |a|.
    let (a, b) = (0.3f32, 0.7f32);
    let s = two_texel_blit("Rgba32f", "Rgba32f", a, b, "Linear", "(0, 0, 2, 2)");
    let p = umbra_oracle::predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(0, 0).clone();
    let red = t.hull()[0];
    assert!(red.contains(a as f64), "{t:?}");
    assert!(
        red.lo >= a as f64 - 1e-5 && red.hi <= a as f64 + 1e-5,
        "{t:?}"
    );
    assert!(!t.admits(&[b as f64, b as f64, b as f64, 1.0], 4), "{t:?}");
}

#[test]
fn a_float_linear_blit_of_equal_taps_is_exact() {
    // Both texels 0.3, scaled 2x: every pixel mixes 0.3 with 0.3, exactly 0.3 in any
    // floating-point arithmetic.
    let s = two_texel_blit("Rgba32f", "Rgba32f", 0.3, 0.3, "Linear", "(0, 0, 4, 1)");
    let p = umbra_oracle::predict(&s, Model::GL_SPEC);
    for x in 0..4 {
        let t = p.readbacks[0].plane.texel(x, 0);
        assert_eq!(t.hull()[0], Range::exact(0.3f32 as f64), "{x}: {t:?}");
    }
}

#[test]
fn softpipe_takes_a_scaled_nearest_blits_texel_from_its_interpolated_coordinate() {
    // 8x8 -> [7, 3, 15, 15], pixel (7, 13): x unscaled, u = 1/2 (texel 0); v = (13 + 1/2 - 3)
    // 8/12 = 7,
    // a boundary: floor(v) is row 7 (green 56), as llvmpipe and zink read; softpipe's binary32
    // coordinate (blit.rs module docs) falls just below it, row 6 (green 48): measured, the
    // corpus scene has no profile finding on gl-softpipe, gl-llvmpipe or gl-zink.
    let s = umbra_cases::conformance::kit::corpus_scene(
        "measured-softpipe-nearest-blit-interpolated.ron",
    );
    let green = |m: Model| {
        let p = umbra_oracle::predict(&s, m);
        let t = p.readbacks[0].plane.texel(7, 13).clone();
        assert!(m.is_spec() || t.is_exact(), "{m:?}: {t:?}");
        t
    };
    assert_eq!(green(Model::profile(Driver::Softpipe)).hull()[1].lo, 48.0);
    for d in [Driver::Llvmpipe, Driver::Zink] {
        assert_eq!(green(Model::profile(d)).hull()[1].lo, 56.0, "{d:?}");
    }
    let spec = green(Model::GL_SPEC);
    assert!(spec.admits(&[0.0, 48.0, 0.0, 255.0], 4) && spec.admits(&[0.0, 56.0, 0.0, 255.0], 4));
}
