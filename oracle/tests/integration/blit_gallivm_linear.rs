//! llvmpipe's and zink's LINEAR blit from a source gallivm filters in binary32, bit for bit
//! (blit.rs module docs: u_blitter's rectangle, lp_setup_tri.c's triangles or lp_setup_rect.c's
//! rectangle, lp_state_setup.c's planes, lp_bld_interp.c's fused interpolation,
//! lp_bld_sample_soa.c's filter). Every expected value below was measured on llvmpipe and on zink
//! (Mesa 22.3.6, EGL surfaceless, GALLIUM_DRIVER=llvmpipe or zink) with a C program that uploads
//! the source texels, blits with GL_LINEAR between two FBO textures (or into the pbuffer) and
//! reads the destination back raw; the previous model, the source filtered at `fl(u)` of the exact
//! coordinate, predicted another value at each of these pixels (given in the comments).

use umbra_cases::ir::{Filter, Format};
use umbra_oracle::blit::{blit, blit_framed, Frame};
use umbra_oracle::range::Range;
use umbra_oracle::store::{Aspect, Plane, Texel};
use umbra_oracle::{Driver, Model};

const GALLIVM: [Driver; 2] = [Driver::Llvmpipe, Driver::Zink];

/// An RGBA32F destination `w` x `h` holding zeros.
fn float_zeros(w: u32, h: u32) -> Plane {
    Plane::filled(
        Format::Rgba32f,
        Aspect::Color,
        w,
        h,
        [0.0; 4].map(Range::exact),
    )
}

/// A `format` plane `w` x `h` holding raw `texels` row by row from row 0.
fn source(format: Format, w: u32, h: u32, texels: &[[f64; 4]]) -> Plane {
    let mut p = Plane::filled(format, Aspect::Color, w, h, [0.0; 4].map(Range::exact));
    for (i, t) in texels.iter().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        *p.texel_mut(x, y) = Texel::exact(t.map(Range::exact));
    }
    p
}

/// The raw value the profile of `driver` predicts at pixel `(x, y)` of `dst` after blitting.
#[allow(clippy::too_many_arguments)]
fn blitted(
    driver: Driver,
    src: &Plane,
    s: [i32; 4],
    dst: &Plane,
    d: [i32; 4],
    frame: Option<Frame>,
    (x, y): (u32, u32),
) -> [f64; 4] {
    let mut out = dst.clone();
    let model = Model::profile(driver);
    match frame {
        Some(f) => blit_framed(model, src, s, &mut out, d, Filter::Linear, None, f),
        None => blit(model, src, s, &mut out, d, Filter::Linear, None),
    };
    let t = out.texel(x, y);
    assert!(t.is_exact(), "{driver:?} pixel ({x}, {y}): {t:?}");
    t.hull().map(|r| r.lo)
}

fn f32_bits(v: [f64; 4]) -> [u32; 4] {
    v.map(|c| (c as f32).to_bits())
}

#[test]
fn rgba32f_mirrored_column_reads_the_interpolated_coordinate() {
    // A 1x3 column blitted [0, 1, 1, 0] -> [5, 4, 1, 6] of a 7x6 RGBA32F buffer: mirrored on
    // both axes, 1 -> 4 on x, 1 -> 2 on y. Pixel (2, 4): the exact v = 1 - (4.5 - 4) / 2 = 0.75,
    // cell 0.25 into row 0 -> 1, so green mixes 0.5 and 0.75 at 1/4: fl(u) gives exactly
    // 0.5625 (bits 1058013184). llvmpipe interpolates t from the plane of the texcoords 1/3 and 0
    // in binary32, lands a few ulps above 1/4 of the way and stores 0.56250006 (1058013185).
    let texels = [
        [0.5, 0.5, 0.0, 0.5],
        [0.5, 0.75, 0.5, 0.75],
        [1.0, 1.0, 1.0, 0.75],
    ];
    let src = source(Format::Rgba32f, 1, 3, &texels);
    let dst = float_zeros(7, 6);
    for d in GALLIVM {
        let got = blitted(d, &src, [0, 1, 1, 0], &dst, [5, 4, 1, 6], None, (2, 4));
        assert_eq!(
            f32_bits(got),
            [1056964608, 1058013185, 1040187398, 1058013185],
            "{d:?}"
        );
    }
}

#[test]
fn snorm8_row_into_float_reads_the_interpolated_coordinate() {
    // A 3x1 RGBA8_SNORM row blitted [1, 0, 3, 1] -> [0, 3, 7, 0] of an 8x8 RGBA32F buffer:
    // 2 -> 7 on x, 1 -> 3 mirrored on y. Texels read `fl(raw * fl(1/127))`. Pixel (0, 0): the
    // exact u = 1 + 0.5 * 2/7, texels 0 and 1 at weight 9/14; fl(u) gives bits [1056549424,
    // 1058332828, 3193021255, 3187812577]. llvmpipe's interpolated s moves the weight.
    let raw = [
        [105.0, 79.0, -17.0, -65.0],
        [38.0, 71.0, -31.0, 11.0],
        [122.0, 92.0, -123.0, 53.0],
    ];
    let src = source(Format::Rgba8Snorm, 3, 1, &raw);
    let dst = float_zeros(8, 8);
    for d in GALLIVM {
        let got = blitted(d, &src, [1, 0, 3, 1], &dst, [0, 3, 7, 0], None, (0, 0));
        assert_eq!(
            f32_bits(got),
            [1056549426, 1058332828, 3193021254, 3187812582],
            "{d:?}"
        );
    }
}

#[test]
fn window_system_destination_draws_one_rectangle() {
    // A 1x2 RGBA32F column blitted [1, 2, 0, 0] -> [44, 8, 39, 31] of the 64x48 window-system
    // buffer (B8G8R8A8: llvmpipe's rectangle path, one plane for the whole box). Pixel (41, 19):
    // red mixes 0.75 and 0.25 at the exact weight 1/2 (0.5 * 255 = 127.5, stored 128 by fl(u) and
    // by the two triangles' planes); the rectangle's plane moves the weight off 1/2 toward the
    // 0.25 texel and llvmpipe stores 127.
    let texels = [[0.75, 0.25, 0.25, 0.5], [0.25, 0.5, 0.25, 0.25]];
    let src = source(Format::Rgba32f, 1, 2, &texels);
    let dst = Plane::filled(
        Format::Rgba8,
        Aspect::Color,
        64,
        48,
        [0.0; 4].map(Range::exact),
    );
    let frame = Frame {
        top_down: (false, true),
        ..Frame::of(&src, &dst)
    };
    for d in GALLIVM {
        let got = blitted(
            d,
            &src,
            [1, 2, 0, 0],
            &dst,
            [44, 8, 39, 31],
            Some(frame),
            (41, 19),
        );
        assert_eq!(got, [127.0, 96.0, 64.0, 96.0], "{d:?}");
    }
}

#[test]
fn unorm8_into_float_reads_the_reciprocal() {
    // UNORM8 keeps gallivm's 8-bit filter; its result reaches a float destination as
    // fl(r * fl(1/255)) (measured: 300 RGBA8 -> RGBA32F blits, 0 mismatches; fl(r / 255): 33749
    // of 321230 pixels). A 2x1 source of r = 3 blitted to 4x1: every pixel 0.011764707 on
    // llvmpipe and zink (fl(3/255) is 0.0117647061).
    let src = source(Format::Rgba8, 2, 1, &[[3.0, 3.0, 3.0, 255.0]; 2]);
    let dst = float_zeros(4, 1);
    let k = 1.0f32 / 255.0;
    for d in GALLIVM {
        let got = blitted(d, &src, [0, 0, 2, 1], &dst, [0, 0, 4, 1], None, (1, 0));
        assert_eq!(f32_bits(got)[0], (3.0f32 * k).to_bits(), "{d:?}");
        assert_ne!(f32_bits(got)[0], (3.0f32 / 255.0).to_bits());
        assert_eq!(got[3], 1.0, "{d:?}");
    }
}
