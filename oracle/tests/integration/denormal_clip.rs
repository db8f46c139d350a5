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
