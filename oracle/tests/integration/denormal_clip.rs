//! Denormal clip coordinates: GLSL 4.60 §4.7.1 lets the vertex shader flush them to zero, so a
//! triangle at z_c = -1e-45 may be clipped (GL 4.6 §13.7) or drawn.

use umbra_cases::conformance;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Driver, Model};

const RED: [f64; 4] = [255.0, 0.0, 0.0, 255.0];
const BLACK: [f64; 4] = [0.0, 0.0, 0.0, 255.0];

fn scene() -> umbra_cases::ir::Scene {
    conformance::all()
        .into_iter()
        .find(|s| s.name == "raster-denormal-clip-z")
        .expect("raster-denormal-clip-z")
}

#[test]
fn spec_admits_a_flushed_denormal_clip_z() {
    let p = predict(&scene(), Model::GL_SPEC);
    let t = |x| p.readbacks[0].plane.texel(x, 0);
    // z_c = -1e-45: clipped as given, drawn once flushed to 0.
    assert!(t(0).admits(&RED, 4) && t(0).admits(&BLACK, 4), "{:?}", t(0));
    assert!(t(0).rules.contains(Rule::FloatConversion), "{:?}", t(0));
    // z_c = 1e-45 is inside either way; -1e-30 is a normal value outside: clipped; 0 drawn.
    for (x, want) in [(1, RED), (2, BLACK), (3, RED)] {
        assert!(t(x).is_exact() && t(x).admits(&want, 4), "{x}: {:?}", t(x));
    }
}

#[test]
fn mesa_profiles_draw_a_denormal_clip_z() {
    // Measured on all five stacks: the triangle at z_c = -1e-45 is drawn (flushed to 0).
    for d in [
        Driver::Llvmpipe,
        Driver::Softpipe,
        Driver::Zink,
        Driver::Lavapipe,
    ] {
        let p = predict(&scene(), Model::profile(d));
        for (x, want) in [(0, RED), (1, RED), (2, BLACK), (3, RED)] {
            let t = p.readbacks[0].plane.texel(x, 0);
            assert!(t.is_exact() && t.admits(&want, 4), "{d:?} {x}: {t:?}");
        }
    }
}

#[test]
fn a_flushed_denormal_clip_z_moves_the_depth_by_z_over_w() {
    // z_c = -1e-45 at w_c = 1e-30 (x_c, y_c scaled with it): as given, z_ndc = z_c / w_c is
    // about -1.4e-15, outside; flushed, 0, drawn. The flush moves the depth by |z_c / w_c|,
    // not by |z_c|, so spec mode admits both.
    use umbra_cases::conformance::kit::{clear, column, flat, test_scene};
    use umbra_cases::ir::{Command, ReadBuffer};
    let mut triangles = column(1, 1, 0, -1e-45);
    for v in &mut triangles {
        v.position = [v.position[0] * 1e-30, v.position[1] * 1e-30, -1e-45, 1e-30];
    }
    let scene = test_scene(
        1,
        1,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
            flat(triangles, [1.0, 0.0, 0.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&scene, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.admits(&RED, 4) && t.admits(&BLACK, 4), "{t:?}");
    assert!(t.rules.contains(Rule::FloatConversion), "{t:?}");
}
