//! softpipe's LINEAR blit, bit for bit (blit.rs module docs: u_blitter's rectangle, sp_setup.c's
//! planes, tgsi_exec's interpolation, sp_tex_sample.c's filter). Every expected value below was
//! measured on softpipe (Mesa 22.3.6, EGL surfaceless, GALLIUM_DRIVER=softpipe) with a C program
//! that uploads the source texels, clears the destination to (0.25, 0.5, 0.75, 1) (raw 64, 128,
//! 191, 255), blits with GL_LINEAR between two FBO textures and reads the destination back.

use umbra_cases::ir::{Filter, Format};
use umbra_oracle::blit::blit;
use umbra_oracle::range::Range;
use umbra_oracle::store::{Aspect, Plane, Texel};
use umbra_oracle::{Driver, Model};

const CLEARED: [f64; 4] = [64.0, 128.0, 191.0, 255.0];

/// softpipe's blit of a one-row `format` source holding `texels` into a one-row RGBA8 destination
/// `width` wide, read back raw.
fn blit_row(
    format: Format,
    texels: &[[f64; 4]],
    src: [i32; 4],
    width: u32,
    dst: [i32; 4],
) -> Vec<[f64; 4]> {
    let mut s = Plane::filled(
        format,
        Aspect::Color,
        texels.len() as u32,
        1,
        [0.0; 4].map(Range::exact),
    );
    for (x, t) in texels.iter().enumerate() {
        *s.texel_mut(x as u32, 0) = Texel::exact(t.map(Range::exact));
    }
    let mut d = Plane::filled(
        Format::Rgba8,
        Aspect::Color,
        width,
        1,
        CLEARED.map(Range::exact),
    );
    blit(
        Model::profile(Driver::Softpipe),
        &s,
        src,
        &mut d,
        dst,
        Filter::Linear,
        None,
    );
    (0..width)
        .map(|x| {
            let t = d.texel(x, 0);
            assert!(t.is_exact(), "pixel {x}: {t:?}");
            t.hull().map(|r| r.lo)
        })
        .collect()
}

#[test]
fn interpolated_weight_rounds_below_one_half() {
    // Mirrored 2 -> 3 on x. Pixel 2's exact u is 1/2 into its cell: a weight of exactly 0.5 gives
    // green fl(133/255 + 0.5 * (50/255 - 133/255)) * 255 < 91.5, stored 91. softpipe interpolates
    // s = 0.24999997 from the triangle's plane, a weight of 0.49999988, and stores 92.
    let texels = [
        [186.0, 133.0, 87.0, 12.0],
        [148.0, 50.0, 47.0, 127.0],
        [182.0, 89.0, 94.0, 98.0],
        [237.0, 214.0, 144.0, 240.0],
    ];
    let got = blit_row(Format::Rgba8, &texels, [2, 1, 0, 0], 4, [1, 0, 4, 1]);
    let measured = vec![
        CLEARED,
        [154.0, 56.0, 55.0, 122.0],
        [167.0, 92.0, 67.0, 69.0],
        [186.0, 133.0, 87.0, 12.0],
    ];
    assert_eq!(got, measured);
}

#[test]
fn snorm8_minus_128_reads_below_minus_one() {
    // 2 -> 5 on x, both rectangles reversed on y. Pixel 3 weighs texel 1 by 0.100000024: blue
    // 56/127 lerped towards raw -128 read as fl(-128 * fl(1/127)) = -1.00787401 is 0.29606295,
    // stored 75; read as -1 (clamped) it would be 0.29685, stored 76.
    let texels = [[-65.0, -128.0, 56.0, -102.0], [87.0, 23.0, -128.0, 84.0]];
    let got = blit_row(Format::Rgba8Snorm, &texels, [0, 1, 2, 0], 8, [2, 1, 7, 0]);
    let measured = vec![
        CLEARED,
        CLEARED,
        [0.0, 0.0, 112.0, 0.0],
        [0.0, 0.0, 75.0, 0.0],
        [22.0, 0.0, 0.0, 0.0],
        [144.0, 16.0, 0.0, 131.0],
        [175.0, 46.0, 0.0, 169.0],
        CLEARED,
    ];
    assert_eq!(got, measured);
}

#[test]
fn rectangle_beyond_the_destination_is_clipped_by_the_draw_module() {
    // Mirrored 4 -> 18 on x into a 3-pixel destination, its ends at -8 and 10: the draw module
    // clips the rectangle's triangles to the view volume and interpolates new vertices, whose
    // planes give pixel 2 a weight of 0.166666508 (blue 28); the unclipped triangles' planes give
    // 0.166666746 (blue 29; the older `fl(u)` model happens to store 28 here).
    let texels = [
        [81.0, 254.0, 120.0, 72.0],
        [78.0, 255.0, 20.0, 46.0],
        [212.0, 186.0, 71.0, 197.0],
        [175.0, 11.0, 188.0, 71.0],
    ];
    let got = blit_row(Format::Rgba8, &texels, [4, 1, 0, 0], 3, [-8, 2, 10, -1]);
    let measured = vec![
        [160.0, 213.0, 51.0, 138.0],
        [130.0, 228.0, 40.0, 105.0],
        [100.0, 244.0, 28.0, 71.0],
    ];
    assert_eq!(got, measured);
}

/// Through the executor, NEAREST, into the default framebuffer (a pbuffer softpipe keeps
/// top-down) from a framebuffer object's texture (bottom-up): the conformance scenes'
/// read-backs, measured (in session 23 neither has a profile finding on gl-softpipe; 16 -> 6 by
/// 8 -> 3 had one before softpipe's NEAREST followed its interpolated coordinate). Green varies
/// with y alone.
#[test]
fn a_nearest_blit_to_the_window_system_buffer_flips_rows_as_softpipe_does() {
    let greens = |name: &str| -> Vec<f64> {
        let s = umbra_cases::conformance::blit::all()
            .into_iter()
            .find(|s| s.name == name)
            .unwrap_or_else(|| panic!("no scene {name}"));
        let p = umbra_oracle::predict(&s, Model::profile(Driver::Softpipe));
        let plane = &p.readbacks.last().expect("a read-back").plane;
        (0..plane.height)
            .map(|y| {
                let t = plane.texel(1, y);
                assert!(t.is_exact(), "{name} (1, {y}): {t:?}");
                t.hull()[1].lo
            })
            .collect()
    };
    assert_eq!(greens("blit-nearest-2x-down"), [48.0, 112.0, 176.0, 240.0]);
    assert_eq!(
        greens("blit-nearest-16-to-6-by-8-to-3"),
        [48.0, 112.0, 208.0, 0.0]
    );
}
