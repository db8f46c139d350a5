//! The profiles clip as Mesa's draw module does (oracle/src/clip.rs): a triangle crossing the far
//! plane is cut in binary32, the new vertex goes through the clipper's own viewport
//! transformation and is snapped like any other, so the clipped edge can own or miss pixel
//! centres that a per-fragment depth test would decide otherwise.

use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::model::Driver;
use umbra_oracle::{predict, Model};

const W: u32 = 16;
const H: u32 = 4;

/// The far plane's real crossing: window x = 4.5 + 2^-12, a sixteenth of a subpixel step right
/// of the centres of column 4.
const CROSSING: f32 = 4.5 + 1.0 / 4096.0;

/// The triangle (0, 0), (16, 0), (0, 4) in window pixels, its clip z `z(x_w)` at each vertex
/// (w = 1), drawn with depth ALWAYS and stencil INCR after clearing, the stencil read back.
fn counting_scene(z: impl Fn(f32) -> f32) -> Scene {
    let p = |x: f32, y: f32| vertex(W, H, x, y, z(x), vec![]);
    test_scene(
        W,
        H,
        vec![
            clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
            depth_test(CompareFunc::Always, true),
            stencil_both(StencilFace {
                dppass: StencilOp::Incr,
                ..StencilFace::default()
            }),
            flat(vec![p(0.0, 0.0), p(16.0, 0.0), p(0.0, 4.0)], [1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    )
}

/// z_c = 1 + (x_w - CROSSING) / 16 at the vertices (w = 1); every vertex inside x and y.
fn far_plane_scene() -> Scene {
    counting_scene(|x| 1.0 + (x - CROSSING) / 16.0)
}

/// The new vertex on edge v0 -> v1 by draw_pipe_clip.c's formulas in binary32: far-plane
/// distances d = w - z, the edge going out, t from the end nearer the plane, the clip x
/// interpolated, then x_w = x_c * (1/w) * 8 + 8. Its 24.8 snap lies on column 4's centres.
#[test]
fn the_new_vertex_lands_on_the_centres_of_column_4() {
    let scene = far_plane_scene();
    let Command::Draw(draw) = &scene.commands[3] else {
        panic!("command 3 is the draw");
    };
    let (v0, v1) = (draw.vertices[0].position, draw.vertices[1].position);
    let (dp_prev, dp) = (v0[3] - v0[2], v1[3] - v1[2]);
    assert!(dp_prev >= 0.0 && dp < 0.0);
    let denom = dp - dp_prev;
    // |dp| > |dp_prev|: interpolated from v0.
    assert!(-dp >= dp_prev);
    let t = -dp_prev / denom;
    let lerp = |c: usize| v0[c] + t * (v1[c] - v0[c]);
    let oow = 1.0 / lerp(3);
    let x_w = lerp(0) * oow * 8.0 + 8.0;
    assert_eq!(x_w, CROSSING);
    // lp_setup_tri.c: RNE((x_w - 1/2) * 256), pixel centres at multiples of 256.
    assert_eq!(((x_w - 0.5) * 256.0).round_ties_even(), 4.0 * 256.0);
    // The interpolated depth at column 4's centres is inside the far plane: a per-fragment
    // clip would keep them.
    let z_at_centre = 1.0 + (4.5 - CROSSING as f64) / 16.0;
    assert!(z_at_centre < 1.0);
}

/// On the gallivm drivers the clipped edge is the polygon's right edge through column 4's
/// centres, which the fill rule gives to the pixels on its right (outside): column 4 is not
/// drawn, column 3 is. softpipe does not snap: its span ends at (int)(x + 0.5) = 5, so it draws
/// column 4.
#[test]
fn the_clipped_edge_owns_pixel_centres_as_the_driver_snaps_it() {
    let scene = far_plane_scene();
    for driver in [
        Driver::Llvmpipe,
        Driver::Zink,
        Driver::Lavapipe,
        Driver::Softpipe,
    ] {
        let p = predict(&scene, Model::profile(driver));
        let stencil = |x: u32, y: u32| {
            let t = p.readbacks[0].plane.texel(x, y);
            assert!(t.is_exact(), "{driver:?} ({x},{y}) {t:?}");
            t.hull()[0].lo
        };
        let column_4 = if driver == Driver::Softpipe { 1.0 } else { 0.0 };
        for y in 0..3 {
            assert_eq!(stencil(3, y), 1.0, "{driver:?} (3,{y})");
            assert_eq!(stencil(4, y), column_4, "{driver:?} (4,{y})");
            assert_eq!(stencil(5, y), 0.0, "{driver:?} (5,{y})");
        }
    }
}

/// A triangle wholly beyond one plane gives no fragment, one wholly inside is drawn as given.
#[test]
fn triangles_wholly_outside_are_dropped_and_wholly_inside_kept() {
    let scene = |z: f32| counting_scene(|_| z);
    for driver in [Driver::Llvmpipe, Driver::Softpipe, Driver::Lavapipe] {
        let model = Model::profile(driver);
        let beyond = predict(&scene(1.5), model);
        assert!(beyond.readbacks[0]
            .plane
            .iter()
            .all(|t| t.hull()[0].lo == 0.0));
        let inside = predict(&scene(0.5), model);
        assert_eq!(inside.readbacks[0].plane.texel(0, 0).hull()[0].lo, 1.0);
    }
}

/// wgpu's GL backend draws with the viewport moved to the top of the target (its y flip): a
/// clipped triangle's new vertices must land where its unclipped vertices would. In the corpus
/// scene a 1x1 viewport sits at the bottom-left of a 32x32 R8 texture and a triangle crossing
/// x = w and y = w covers it: after the blend (R = 0.71 * (1 - 1), a missing destination alpha
/// reads 1) pixel (0, 0) holds 0 and every other pixel keeps the clear's 255.
#[test]
fn wgpu_gl_puts_a_clipped_triangle_in_its_viewport() {
    let scene =
        umbra_cases::conformance::kit::corpus_scene("softpipe-r8-blend-reads-cleared-alpha.ron");
    let wgpu_gl = Model {
        api: umbra_oracle::Api::Vulkan,
        ..Model::profile(Driver::Llvmpipe)
    };
    let color = &predict(&scene, wgpu_gl).readbacks[0].plane;
    for y in 0..color.height {
        for x in 0..color.width {
            let want = if (x, y) == (0, 0) { 0.0 } else { 255.0 };
            assert_eq!(color.texel(x, y).hull()[0].lo, want, "({x},{y})");
        }
    }
}
