//! The depth-of-field program reads its D24 depth as the shader holds it: spec mode admits
//! `raw / (2^24 - 1)` to about 1 part in 10^5 (GL 4.6 §2.3.5.1, §2.3.4.1), so where the radius
//! product crosses an integer within that both radii are allowed; gallivm's reading (llvmpipe)
//! gives the larger one. Means worked out by hand from the family's 0/1 pattern: at pixel (5, 4)
//! radius 1 averages the 3x3 box to (113, 113, 142, 255) and radius 2 the 5x5 box to
//! (122, 112, 122, 255); at pixel (1, 4) (depth 0.25, radius 1.33 floors to 1) radius 1 gives
//! (113, 113, 85, 255) and radius 2 would give (115, 115, 115, 255).

use umbra_cases::conformance::depth_read;
use umbra_cases::ir::Scene;
use umbra_oracle::rule::Rule;
use umbra_oracle::store::Texel;
use umbra_oracle::{predict, Driver, Model};

const RADIUS_1: [f64; 4] = [113.0, 113.0, 142.0, 255.0];
const RADIUS_2: [f64; 4] = [122.0, 112.0, 122.0, 255.0];

fn scene() -> Scene {
    depth_read::all().remove(0)
}

fn texel(model: Model, x: u32, y: u32) -> Texel {
    let p = predict(&scene(), model);
    p.readbacks
        .last()
        .expect("one read-back")
        .plane
        .texel(x, y)
        .clone()
}

#[test]
fn spec_dof_admits_both_radii_where_the_d24_reading_is_open() {
    let t = texel(Model::GL_SPEC, 5, 4);
    assert!(t.admits(&RADIUS_1, 4), "{t:?}");
    assert!(t.admits(&RADIUS_2, 4), "{t:?}");
    assert!(t.rules.contains(Rule::FloatPrecision), "{t:?}");
    assert!(!t.admits(&[0.0, 0.0, 255.0, 255.0], 4), "{t:?}");
}

#[test]
fn spec_dof_stays_decided_where_the_reading_floors_to_one_radius() {
    let t = texel(Model::GL_SPEC, 1, 4);
    assert!(t.admits(&[113.0, 113.0, 85.0, 255.0], 4), "{t:?}");
    assert!(!t.admits(&[115.0, 115.0, 115.0, 255.0], 4), "{t:?}");
}

#[test]
fn llvmpipe_dof_reads_d24_through_gallivm_reciprocal() {
    // fl(6291456 * fl(1 / (2^24 - 1))) = 0.37500006; times 5.3333325 is 2.0000001: radius 2.
    let t = texel(Model::profile(Driver::Llvmpipe), 5, 4);
    assert!(t.is_exact(), "{t:?}");
    assert!(t.admits(&RADIUS_2, 4), "{t:?}");
    // softpipe rounds the quotient: 0.37500003, 1.9999999, radius 1.
    let t = texel(Model::profile(Driver::Softpipe), 5, 4);
    assert!(t.is_exact() && t.admits(&RADIUS_1, 4), "{t:?}");
}

#[test]
fn dof_box_is_clipped_at_the_top_and_right_edges() {
    // Pixel (1, 7), left half (radius 1): the box x 0..=2, y 6..=7 (row 8 is outside) holds
    // patterns 3, 4, 5 and 6, 7, 8: r 3, g 3, b 4 of 6 texels, (768 / 6, 768 / 6, 1023 / 6) =
    // (128, 128, 170). Counting row 7 again instead of clipping gives (113, 127, 170).
    let top = [128.0, 128.0, 170.0, 255.0];
    for model in [Model::GL_SPEC, Model::profile(Driver::Llvmpipe)] {
        let t = texel(model, 1, 7);
        assert!(t.admits(&top, 4), "{model:?}: {t:?}");
        assert!(
            !t.admits(&[113.0, 127.0, 170.0, 255.0], 4),
            "{model:?}: {t:?}"
        );
    }
    // Pixel (7, 4), llvmpipe's radius 2: the box x 5..=7, y 2..=6 holds 7 of 15 in each of
    // r, g and b: 1792 / 15 = 119. Counting column 7 again gives 128.
    let t = texel(Model::profile(Driver::Llvmpipe), 7, 4);
    assert!(
        t.is_exact() && t.admits(&[119.0, 119.0, 119.0, 255.0], 4),
        "{t:?}"
    );
}
