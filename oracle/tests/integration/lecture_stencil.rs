//! The lecture's two stencil snippets: expected stencil and colour contents derived by hand
//! from the geometry (EECS 487 lecture 31, "Stencil Test Example").
//!
//! The view spans world [-1, 1]^2 over 32x32 pixels, so world x maps to window x = 16 (x + 1):
//! the receiver [-0.75, 0.5] x [-0.5, 0.75] covers window [4, 24] x [8, 28], pixel columns
//! 4..24 and rows 8..28 (edges on pixel boundaries, no centre on an edge). The occluder
//! [-0.5, 0] x [-0.25, 0.25] at height 0.5, lit along (0.5, 0.25, -1), falls on the plane
//! shifted by 0.5 * (0.5, 0.25) = (0.25, 0.125): [-0.25, 0.25] x [-0.125, 0.375], window
//! [12, 20] x [14, 22].

use umbra_cases::ir::RunOutput;
use umbra_cases::scenes::lecture_stencil::StencilScene;
use umbra_oracle::lint::LintKind;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Driver, Model};

/// (0.25, 0.25, 0.25, 1) in UNORM8: 0.25 * 255 = 63.75, so 63 or 64 (GL 4.6 §2.3.5.2 allows
/// either neighbour); 1.0 is exactly 255.
const CLEAR: [f64; 4] = [64.0, 64.0, 64.0, 255.0];
const CLEAR_LOW: [f64; 4] = [63.0, 63.0, 63.0, 255.0];
/// (1.0, 0.75, 0.5, 1.0) in UNORM8: 0.75 * 255 = 191.25 -> 191; 0.5 * 255 = 127.5 -> 127 or
/// 128 (a tie the spec leaves to the implementation, GL 4.6 §2.3.5.2).
const LIT_R: f64 = 255.0;
const LIT_G: f64 = 191.0;

fn in_receiver(x: u32, y: u32) -> bool {
    (4..24).contains(&x) && (8..28).contains(&y)
}

fn in_shadow(x: u32, y: u32) -> bool {
    (12..20).contains(&x) && (14..22).contains(&y)
}

#[test]
fn snippet_one_marks_the_receiver_in_the_stencil_buffer() {
    let scene = StencilScene::default().receiver_scene();
    let p = predict(&scene, Model::GL_SPEC);
    assert!(p.lints.is_empty(), "{:?}", p.lints);
    let color = &p.readbacks[0].plane;
    let stencil = &p.readbacks[1].plane;
    for y in 0..32 {
        for x in 0..32 {
            let s = stencil.texel(x, y);
            let expected = if in_receiver(x, y) { 1.0 } else { 0.0 };
            assert!(
                s.is_exact() && s.admits(&[expected], 1),
                "stencil at ({x},{y}): {s:?}"
            );
            let c = color.texel(x, y);
            if in_receiver(x, y) {
                assert!(
                    c.admits(&[LIT_R, LIT_G, 127.0, 255.0], 4),
                    "({x},{y}) {c:?}"
                );
                assert!(
                    c.admits(&[LIT_R, LIT_G, 128.0, 255.0], 4),
                    "({x},{y}) {c:?}"
                );
                assert!(
                    !c.admits(&[LIT_R, LIT_G, 126.0, 255.0], 4),
                    "({x},{y}) {c:?}"
                );
                assert!(
                    !c.admits(&[LIT_R, 190.0, 127.0, 255.0], 4),
                    "({x},{y}) {c:?}"
                );
            } else {
                assert!(
                    c.admits(&CLEAR, 4) && c.admits(&CLEAR_LOW, 4),
                    "clear at ({x},{y}): {c:?}"
                );
                assert!(
                    !c.admits(&[62.0, 63.0, 63.0, 255.0], 4),
                    "clear at ({x},{y}): {c:?}"
                );
            }
        }
    }
}

#[test]
fn snippet_two_leaves_the_shadow_open_and_says_why() {
    let scene = StencilScene::default().shadow_scene();
    let p = predict(&scene, Model::GL_SPEC);
    assert!(
        p.lints
            .iter()
            .any(|l| matches!(l.kind, LintKind::DepthEqualNotInvariant { pixels } if pixels == 64)),
        "the 8x8 shadow pixels compare depth EQUAL against the receiver: {:?}",
        p.lints
    );
    let color = &p.readbacks[0].plane;
    let stencil = &p.readbacks[1].plane;
    for y in 0..32 {
        for x in 0..32 {
            let c = color.texel(x, y);
            // The second pass never writes stencil (KEEP everywhere).
            let s = stencil.texel(x, y);
            assert!(s.admits(&[if in_receiver(x, y) { 1.0 } else { 0.0 }], 1) && s.is_exact());
            if in_shadow(x, y) {
                // Black or lit: GL 4.6 Appendix A does not make the shadow's depth equal the
                // receiver's.
                assert!(c.admits(&[0.0, 0.0, 0.0, 255.0], 4), "({x},{y}) {c:?}");
                assert!(
                    c.admits(&[LIT_R, LIT_G, 127.0, 255.0], 4),
                    "({x},{y}) {c:?}"
                );
                assert!(c.rules.contains(Rule::DepthNotInvariant), "({x},{y}) {c:?}");
            } else if in_receiver(x, y) {
                assert!(!c.admits(&[0.0, 0.0, 0.0, 255.0], 4), "({x},{y}) {c:?}");
            } else {
                assert!(
                    c.admits(&CLEAR, 4) && c.admits(&CLEAR_LOW, 4),
                    "({x},{y}) {c:?}"
                );
            }
        }
    }
}

#[test]
fn drivers_pass_the_equal_test_on_constant_depth_and_conform() {
    let scene = StencilScene::default().shadow_scene();
    let spec = predict(&scene, Model::GL_SPEC);
    for d in [Driver::Llvmpipe, Driver::Softpipe] {
        let p = predict(&scene, Model::profile(d));
        let out: RunOutput = p.as_run_output().expect("a profile is exact");
        let verdict = umbra_oracle::verdict::judge(&spec, &out);
        assert!(
            verdict.passed(),
            "{d:?} profile against the spec: {verdict:?}"
        );
        // A constant-depth plane has dadx = dady = 0, so EQUAL passes: the shadow is black.
        let c = p.readbacks[0].plane.texel(16, 18);
        assert!(c.admits(&[0.0, 0.0, 0.0, 255.0], 4), "{d:?}: {c:?}");
    }
}
