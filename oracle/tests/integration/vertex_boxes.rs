//! Spec-mode coverage and facing over the vertex boxes (GL 4.6 §14.6.1: SUBPIXEL_BITS >= 4, so
//! a vertex off the 1/16 grid may snap anywhere within 1/32 pixel): decided exactly where every
//! position in the boxes agrees, open only where some positions disagree. Derived by hand.

use umbra_oracle::model::Model;
use umbra_oracle::raster::{self, Coverage, DriverView, Facing};
use umbra_oracle::transform::WindowVertex;

fn window(x: f64, y: f64) -> WindowVertex {
    WindowVertex {
        x,
        y,
        z: 0.5,
        inv_w: 1.0,
    }
}

/// The counter-clockwise triangle (0.03, y), (16.03, y), (0.03, 16.03): every coordinate is off
/// the 1/16 grid, so each vertex lies anywhere in a box of half-width 1/32.
fn coverage_of_pixel_15_0(y: f64) -> Option<Coverage> {
    let v = [window(0.03, y), window(16.03, y), window(0.03, 16.03)];
    let view = DriverView::framebuffer_object(&v);
    raster::setup(Model::GL_SPEC, &v, view, &[None; 3])
        .expect("a triangle")
        .coverage(15, 0)
}

/// The bottom edge at y = 0.44 lies 0.06 below the centre (15.5, 0.5); moving its ends by 1/32
/// in y moves it by at most 1/32 there (x moves slide it along itself): always below, so the
/// centre is inside. (Bounding the edge function by interval arithmetic loses that: it treats
/// the ends' coordinates in the two products as independent and opened the centre.)
#[test]
fn a_centre_beyond_the_boxes_reach_is_decided() {
    assert_eq!(coverage_of_pixel_15_0(0.44), Some(Coverage::Inside));
}

/// At y = 0.48 the edge lies 0.02 below the centre, less than 1/32: some snapped positions put
/// the centre outside, others inside. Open.
#[test]
fn a_centre_within_the_boxes_reach_stays_open() {
    assert!(matches!(
        coverage_of_pixel_15_0(0.48),
        Some(Coverage::Tie { .. })
    ));
}

/// A sliver: base (0.03, 0.03) to (16.03, 0.03), apex (8.03, 0.11), height 0.08. Snapping can
/// lower the height by at most 1/32 + 1/32 = 1/16 < 0.08 (x moves tilt the base by at most
/// 1/16 over its 16 px, under 0.004 at the apex): counter-clockwise for every position, so it
/// is front-facing under CCW. A height of 0.05 can flip: either face.
#[test]
fn a_sliver_taller_than_the_boxes_has_a_decided_facing() {
    let facing = |h: f64| {
        let v = [
            window(0.03, 0.03),
            window(16.03, 0.03),
            window(8.03, 0.03 + h),
        ];
        let view = DriverView::framebuffer_object(&v);
        raster::setup(Model::GL_SPEC, &v, view, &[None; 3]).map(|s| s.facing(true))
    };
    assert_eq!(facing(0.08), Some(Facing::Front));
    assert_eq!(facing(0.05), Some(Facing::Either));
}
