//! Which depths GL 4.6 Appendix A makes equal: the same pixel under the same state, never a
//! depth a blit moved from another pixel.

use umbra_cases::conformance;
use umbra_cases::ir::Scene;
use umbra_oracle::{predict, Driver, Model};

const BLACK: [f64; 4] = [0.0, 0.0, 0.0, 255.0];
const GREEN: [f64; 4] = [0.0, 255.0, 0.0, 255.0];

fn conformance_scene(name: &str) -> Scene {
    conformance::all()
        .into_iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no conformance scene {name}"))
}

/// The colour row 0 must read in every model, exactly.
fn assert_row(name: &str, want: [[f64; 4]; 8]) {
    let scene = conformance_scene(name);
    for model in [
        Model::GL_SPEC,
        Model::profile(Driver::Llvmpipe),
        Model::profile(Driver::Softpipe),
    ] {
        let p = predict(&scene, model);
        for (x, want) in want.iter().enumerate() {
            let t = p.readbacks[0].plane.texel(x as u32, 0);
            assert!(
                t.is_exact() && t.admits(want, 4),
                "{name} {model:?} pixel {x}: {t:?}"
            );
        }
    }
}

#[test]
fn equal_after_an_offset_depth_blit_compares_other_pixels_depths() {
    // Window z at pixel x is 0.125 + 0.75 (x + 1/2) / 8 (0.09375 apart per pixel). Blitted one
    // pixel right, pixel x holds z(x - 1) and pixel 0 the cleared 1.0: EQUAL fails everywhere,
    // so the row stays black. Taking the copy for the same geometry would make it green.
    assert_row("depth-equal-after-offset-depth-blit", [BLACK; 8]);
}

#[test]
fn equal_after_a_flipped_depth_blit_compares_other_pixels_depths() {
    // Reversed, pixel x holds z(7 - x), never z(x) for an integer x: black everywhere.
    assert_row("depth-equal-after-flipped-depth-blit", [BLACK; 8]);
}

#[test]
fn equal_after_a_scaled_depth_blit_passes_only_where_a_pixel_got_its_own_depth() {
    // Doubled: pixel x reads texel floor((x + 1/2) / 2) = floor(x / 2), its own only at x = 0,
    // copied to the same pixel under the same state: EQUAL passes there (green) exactly.
    let mut want = [BLACK; 8];
    want[0] = GREEN;
    assert_row("depth-equal-after-scaled-depth-blit", want);
}
