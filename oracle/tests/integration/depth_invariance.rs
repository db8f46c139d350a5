//! Which depths GL 4.6 Appendix A makes equal: the same pixel under the same state, never a
//! depth a blit moved from another pixel.

use umbra_cases::conformance;
use umbra_cases::ir::Scene;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Driver, Model};

const BLACK: [f64; 4] = [0.0, 0.0, 0.0, 255.0];
const GREEN: [f64; 4] = [0.0, 255.0, 0.0, 255.0];
const RED: [f64; 4] = [255.0, 0.0, 0.0, 255.0];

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

#[test]
fn equal_redraw_by_another_program_passes_where_the_same_program_would() {
    // Both scenes draw the same sloped triangles with LESS, then again with EQUAL in green: one
    // with the same flat program, one with a program of two varyings. gl_Position is invariant
    // in every backend's vertex stage and computed the same way (GLSL 4.60 §4.8.1), so both
    // second passes are decided and pass at the same pixels: exactly where the first
    // pass drew.
    let same = predict(
        &conformance_scene("depth-equal-second-pass-same-geometry"),
        Model::GL_SPEC,
    );
    let other = predict(
        &conformance_scene("depth-equal-second-pass-other-program"),
        Model::GL_SPEC,
    );
    let (a, b) = (&same.readbacks[0].plane, &other.readbacks[0].plane);
    let mut green = 0;
    for y in 0..a.height {
        for x in 0..a.width {
            let (ta, tb) = (a.texel(x, y), b.texel(x, y));
            // The same outcomes at every pixel (fill-rule ties admit several in both; the
            // varying may read 254, GL 4.6 §2.3.4.1), left open by the depth test only where
            // the same program's redraw is (another triangle's depth, where they overlap).
            assert_eq!(
                ta.rules.contains(Rule::DepthNotInvariant),
                tb.rules.contains(Rule::DepthNotInvariant),
                "({x},{y}) {tb:?}"
            );
            for c in [BLACK, RED, GREEN] {
                assert_eq!(ta.admits(&c, 4), tb.admits(&c, 4), "({x},{y}) {c:?} {tb:?}");
            }
            green +=
                (tb.admits(&GREEN, 4) && !tb.admits(&RED, 4) && !tb.admits(&BLACK, 4)) as usize;
        }
    }
    assert!(green > 40, "{green} green pixels");
}

#[test]
fn each_triangle_of_a_draw_is_its_own_geometry() {
    // One draw of three triangles at depth 0.5: triangles 0 and 2 (different shapes) cover
    // pixel (0, 0), triangle 1 covers (2, 2); under ALWAYS the pixel keeps triangle 2's depth.
    // The same draw again under EQUAL: its triangle 0 meets triangle 2's depth, other geometry
    // (Appendix A Rule 1 is about the same primitive), so the lint names it and the test is
    // open there.
    use umbra_cases::conformance::kit::{
        clear, depth_test, flat, pixel_triangle, test_scene, vertex,
    };
    use umbra_cases::ir::{Command, CompareFunc, ReadBuffer};
    use umbra_oracle::lint::LintKind;
    let mut triangles = pixel_triangle(4, 4, 0, 0, 0.5, &[]);
    triangles.extend(pixel_triangle(4, 4, 2, 2, 0.5, &[]));
    triangles.extend([
        vertex(4, 4, 0.0, 0.0, 0.5, vec![]),
        vertex(4, 4, 3.0, 0.0, 0.5, vec![]),
        vertex(4, 4, 0.0, 1.5, 0.5, vec![]),
    ]);
    let scene = test_scene(
        4,
        4,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None),
            depth_test(CompareFunc::Always, true),
            flat(triangles.clone(), [0.0, 1.0, 0.0, 1.0]),
            depth_test(CompareFunc::Equal, false),
            flat(triangles, [1.0, 0.0, 0.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&scene, Model::GL_SPEC);
    assert!(
        p.lints
            .iter()
            .any(|l| l.command == 4 && matches!(l.kind, LintKind::DepthEqualNotInvariant { .. })),
        "{:?}",
        p.lints
    );
    // Triangle 2 passes at (0, 0) after it (the same primitive): red either way; where only
    // triangle 1 drew, its redraw is the same primitive too: exactly red.
    let t = p.readbacks[0].plane.texel(2, 2);
    assert!(t.is_exact() && t.admits(&RED, 4), "{t:?}");
    assert!(p.readbacks[0].plane.texel(0, 0).admits(&RED, 4));
}
