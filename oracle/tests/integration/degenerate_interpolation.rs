//! Attributes at a fragment of a triangle of zero area in real arithmetic, covered only once its
//! vertices snap (GL 4.6 §14.6.1): barycentric coordinates are undefined, any of them weigh the
//! vertices non-negatively, so the value lies in the hull of the vertices' values.

use umbra_oracle::{predict, Model};

#[test]
fn a_covered_fragment_of_a_zero_area_triangle_takes_a_value_in_the_hull() {
    let scene = umbra_cases::conformance::kit::corpus_scene("zero-area-triangle-tie-varying.ron");
    let p = predict(&scene, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(20, 30);
    // Triangle 0's vertex alphas are 0, 0 and 1 (the colour channels 0): not covered leaves
    // the cleared (0, 0, 0, 0); covered gives alpha anywhere in [0, 1], SwiftShader's 44 among
    // them. NaN would admit nothing.
    assert!(t.admits(&[0.0, 0.0, 0.0, 0.0], 4), "{t:?}");
    assert!(t.admits(&[0.0, 0.0, 0.0, 44.0], 4), "{t:?}");
    assert!(!t.admits(&[1.0, 0.0, 0.0, 44.0], 4), "{t:?}");
    for s in &t.alternatives {
        assert!(
            s.value.iter().all(|r| !r.lo.is_nan() && !r.hi.is_nan()),
            "{t:?}"
        );
    }
}
