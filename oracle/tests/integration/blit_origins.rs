//! Blits whose source reaches outside the read buffer on a scaled axis (Mesa's clipping, GL
//! profiles only), depth blits under Vulkan spec mode, and the origin a copied depth sample
//! keeps (GL 4.6 Appendix A Rule 1: invariance holds for the same pixel only). Expectations are
//! worked out from u = s0 + (i + 1/2 - d0) (s1 - s0) / (d1 - d0).

use umbra_cases::ir::{Filter, Format};
use umbra_oracle::blit::blit;
use umbra_oracle::model::{Api, Driver, Model};
use umbra_oracle::range::{Range, Rgba};
use umbra_oracle::rule::Rule;
use umbra_oracle::store::{Alternatives, Aspect, Origin, Plane, Sample, Texel};

const UNTOUCHED: f64 = 238.0;

fn rgba8(v: f64) -> Rgba {
    [v, 0.0, 0.0, 255.0].map(Range::exact)
}

/// An RGBA8 plane whose red channel is 10 + 10 * (x + y).
fn ramp(w: u32, h: u32) -> Plane {
    let mut p = Plane::filled(Format::Rgba8, Aspect::Color, w, h, rgba8(0.0));
    for y in 0..h {
        for x in 0..w {
            *p.texel_mut(x, y) = Texel::exact(rgba8(10.0 + 10.0 * (x + y) as f64));
        }
    }
    p
}

fn untouched(w: u32, h: u32) -> Plane {
    Plane::filled(Format::Rgba8, Aspect::Color, w, h, rgba8(UNTOUCHED))
}

const VULKAN_SPEC: Model = Model::spec(Api::Vulkan);

/// Magnified 1 : 2 from [-2, 2) onto [0, 8) on one axis: u = -2 + (i + 1/2) / 2 = -1.75,
/// -1.25, ..., 1.75, so pixels 0..4 read texels -2, -2, -1, -1 (outside) and pixels 4..8 read
/// texels 0, 0, 1, 1 (red 10, 10, 20, 20). `vertical` runs it along y in a 1-wide column.
fn magnified(model: Model, vertical: bool) -> Plane {
    let (src, mut dst) = if vertical {
        (ramp(1, 2), untouched(1, 8))
    } else {
        (ramp(2, 1), untouched(8, 1))
    };
    let (s, d) = if vertical {
        ([0, -2, 1, 2], [0, 0, 1, 8])
    } else {
        ([-2, 0, 2, 1], [0, 0, 8, 1])
    };
    blit(model, &src, s, &mut dst, d, Filter::Nearest, None);
    dst
}

fn at(p: &Plane, i: u32, vertical: bool) -> &Texel {
    if vertical {
        p.texel(0, i)
    } else {
        p.texel(i, 0)
    }
}

const INSIDE: [f64; 4] = [10.0, 10.0, 20.0, 20.0];

#[test]
fn gl_profiles_admit_the_untouched_value_on_a_clipped_scaled_axis() {
    // Mesa clips the rectangles in binary32 on a scaled axis whose source reaches outside
    // (blit.rs docs, measured): the GL profiles admit the untouched pixel everywhere.
    for vertical in [false, true] {
        for d in [Driver::Llvmpipe, Driver::Softpipe, Driver::Zink] {
            let out = magnified(Model::profile(d), vertical);
            for i in 0..8 {
                let t = at(&out, i, vertical);
                assert!(t.rules.contains(Rule::Unmodelled), "{d:?} {i}: {t:?}");
                assert!(t.admits(&[UNTOUCHED], 1), "{d:?} {i}: {t:?}");
                if i >= 4 {
                    assert!(t.admits(&[INSIDE[i as usize - 4]], 1), "{d:?} {i}: {t:?}");
                }
            }
        }
    }
}

#[test]
fn lavapipe_and_spec_mode_do_not_clip_like_mesa() {
    // umbra's wgpu backend discards pixels whose texel is outside and reads floor(u) elsewhere.
    for vertical in [false, true] {
        let out = magnified(Model::profile(Driver::Lavapipe), vertical);
        for i in 0..8 {
            let t = at(&out, i, vertical);
            let want = if i < 4 {
                UNTOUCHED
            } else {
                INSIDE[i as usize - 4]
            };
            assert!(t.is_exact() && t.admits(&[want], 1), "lavapipe {i}: {t:?}");
            assert!(!t.rules.contains(Rule::Unmodelled));
        }
        // Spec: any value outside (§18.2.6), the texel inside, nothing unmodelled.
        for model in [Model::GL_SPEC, VULKAN_SPEC] {
            let out = magnified(model, vertical);
            for i in 0..8 {
                let t = at(&out, i, vertical);
                assert!(!t.rules.contains(Rule::Unmodelled), "{model:?} {i}: {t:?}");
                if i < 4 {
                    assert!(t.rules.contains(Rule::BlitSourceOutside), "{i}: {t:?}");
                    assert!(t.admits(&[77.0], 1), "{model:?} {i}: {t:?}");
                } else {
                    let want = INSIDE[i as usize - 4];
                    assert!(t.is_exact() && t.admits(&[want], 1), "{model:?} {i}: {t:?}");
                }
            }
        }
    }
}

#[test]
fn an_unscaled_or_inside_blit_is_not_clipped() {
    // Unscaled with the source outside: no Mesa clipping, outside pixels stay untouched.
    let mut dst = untouched(4, 1);
    let m = Model::profile(Driver::Llvmpipe);
    blit(
        m,
        &ramp(2, 1),
        [-2, 0, 2, 1],
        &mut dst,
        [0, 0, 4, 1],
        Filter::Nearest,
        None,
    );
    for (x, want) in [UNTOUCHED, UNTOUCHED, 10.0, 20.0].into_iter().enumerate() {
        let t = dst.texel(x as u32, 0);
        assert!(t.is_exact() && t.admits(&[want], 1), "{x}: {t:?}");
    }
    // Scaled and inside: u = (i + 1/2) / 2 reads 0, 0, 1, 1.
    let mut dst = untouched(4, 1);
    blit(
        m,
        &ramp(2, 1),
        [0, 0, 2, 1],
        &mut dst,
        [0, 0, 4, 1],
        Filter::Nearest,
        None,
    );
    for (x, want) in INSIDE.into_iter().enumerate() {
        let t = dst.texel(x as u32, 0);
        assert!(t.is_exact() && t.admits(&[want], 1), "{x}: {t:?}");
    }
}

fn depth_plane(w: u32, raw: f64, origin: Origin) -> Plane {
    let mut p = Plane::filled(
        Format::Depth24Stencil8,
        Aspect::Depth,
        w,
        1,
        [Range::exact(0.0); 4],
    );
    for x in 0..w {
        *p.texel_mut(x, 0) = Texel {
            alternatives: Alternatives::from_buf([Sample {
                value: [raw, 0.0, 0.0, 1.0].map(Range::exact),
                origin,
            }]),
            rules: Default::default(),
        };
    }
    p
}

#[test]
fn vulkan_spec_copies_depth_raw() {
    // Spec mode copies a same-format depth blit raw (GL 4.6 §18.3.1, Vulkan 1.3 §20.5): raw
    // 15728639 stays 15728639, flipped or not.
    let src = depth_plane(2, 15_728_639.0, Origin(7));
    for (s, d) in [([0, 0, 2, 1], [0, 0, 2, 1]), ([2, 0, 0, 1], [0, 0, 2, 1])] {
        let mut dst = depth_plane(2, 0.0, Origin::default());
        blit(VULKAN_SPEC, &src, s, &mut dst, d, Filter::Nearest, None);
        for x in 0..2 {
            let t = dst.texel(x, 0);
            assert!(
                t.is_exact() && t.admits(&[15_728_639.0], 1),
                "{s:?} {x}: {t:?}"
            );
        }
    }
}

#[test]
fn a_depth_copy_keeps_its_origin_only_at_the_same_pixel() {
    let src = depth_plane(4, 4_194_304.0, Origin(12));
    // Same rectangle: every pixel copies itself and keeps origin 12.
    let mut same = depth_plane(4, 0.0, Origin::default());
    blit(
        Model::GL_SPEC,
        &src,
        [0, 0, 4, 1],
        &mut same,
        [0, 0, 4, 1],
        Filter::Nearest,
        None,
    );
    for x in 0..4 {
        let t = same.texel(x, 0);
        assert_eq!(t.alternatives.len(), 1, "{t:?}");
        assert_eq!(t.alternatives[0].origin, Origin(12), "pixel {x}");
    }
    // Shifted by one: each copy moved, so it gets an origin of its own, neither 12 nor none.
    let mut moved = depth_plane(4, 0.0, Origin::default());
    blit(
        Model::GL_SPEC,
        &src,
        [0, 0, 3, 1],
        &mut moved,
        [1, 0, 4, 1],
        Filter::Nearest,
        None,
    );
    for x in 1..4 {
        let o = moved.texel(x, 0).alternatives[0].origin;
        assert!(
            o != Origin(12) && o != Origin::default(),
            "pixel {x}: {o:?}"
        );
        assert_eq!(moved.texel(x, 0).alternatives[0].value[0].lo, 4_194_304.0);
    }
    // A sample with no origin stays without one when it moves.
    let plain = depth_plane(4, 4_194_304.0, Origin::default());
    let mut out = depth_plane(4, 0.0, Origin(3));
    blit(
        Model::GL_SPEC,
        &plain,
        [0, 0, 3, 1],
        &mut out,
        [1, 0, 4, 1],
        Filter::Nearest,
        None,
    );
    for x in 1..4 {
        assert_eq!(out.texel(x, 0).alternatives[0].origin, Origin::default());
    }
}
