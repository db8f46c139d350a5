//! The viewport transformation of each model (oracle/src/transform.rs), checked against values
//! worked out by hand in binary32 (each operation rounded to nearest even; fused where a driver
//! fuses) for one vertex that tells them apart: clip (0.1, 0.3, 0.55, 1.3), viewport
//! (2, 4, 6, 10), depth range [0.2, 0.9]. So p_x/2 = 3, p_y/2 = 5, o = (5, 9), f - n = 0.7, and
//! 1/w = 0.76923078 in binary32.

use umbra_cases::ir::{Rect, Vertex};
use umbra_oracle::transform::{
    driver_rows, driver_window_y_top_down, flush_denormal, to_window, Rows, ViewportScale,
    WindowVertex,
};
use umbra_oracle::{Api, Driver, Model};

const VIEWPORT: Rect = Rect {
    x: 2,
    y: 4,
    width: 6,
    height: 10,
};
const DEPTH_RANGE: [f32; 2] = [0.2, 0.9];
const INV_W: f64 = 0.7692307829856873;

fn vertex() -> Vertex {
    Vertex {
        position: [0.1, 0.3, 0.55, 1.3],
        varyings: vec![],
    }
}

fn window(model: Model) -> WindowVertex {
    to_window(model, &vertex(), VIEWPORT, DEPTH_RANGE)
}

/// wgpu's GL backend: the llvmpipe profile under Vulkan rules.
fn wgpu_gl() -> Model {
    Model {
        api: Api::Vulkan,
        ..Model::profile(Driver::Llvmpipe)
    }
}

/// Mesa's draw module: fma(x_c (1/w), p/2, o) and fma(z_c (1/w), f - n, n).
#[test]
fn gallivm_drivers_fuse_the_scale_and_offset() {
    let expected = WindowVertex {
        x: 5.230769157409668,
        y: 10.15384578704834,
        z: 0.496153861284256,
        inv_w: INV_W,
    };
    for driver in [Driver::Llvmpipe, Driver::Zink, Driver::Lavapipe] {
        assert_eq!(window(Model::profile(driver)), expected, "{driver:?}");
    }
}

/// softpipe: the same operations unfused, so y and z round twice: 10.153847 (fused 10.153846)
/// and 0.49615383 (fused 0.49615386).
#[test]
fn softpipe_rounds_the_product_before_the_offset() {
    let expected = WindowVertex {
        x: 5.230769157409668,
        y: 10.153846740722656,
        z: 0.4961538314819336,
        inv_w: INV_W,
    };
    assert_eq!(window(Model::profile(Driver::Softpipe)), expected);
}

/// wgpu's GL backend writes z as 2 z - w and GL maps z_d back by (f - n)/2 z_d + (n + f)/2:
/// (2 * 0.55 - 1.3) / 1.3 = -0.15384616, then fma with 0.35 and 0.55 gives 0.49615389, not the
/// 0.49615386 of the direct mapping; x and y are the gallivm drivers'.
#[test]
fn wgpu_gl_maps_depth_through_gl_clip_space() {
    let expected = WindowVertex {
        x: 5.230769157409668,
        y: 10.15384578704834,
        z: 0.49615389108657837,
        inv_w: INV_W,
    };
    assert_eq!(window(wgpu_gl()), expected);
}

/// Spec mode is the real-valued transformation: x_w = 3 x_c / w_c + 5 and so on, from the
/// binary32 inputs (only double rounding is left).
#[test]
fn spec_mode_is_the_real_transformation() {
    let (x, y, z, w) = (0.1f32 as f64, 0.3f32 as f64, 0.55f32 as f64, 1.3f32 as f64);
    let (n, f) = (0.2f32 as f64, 0.9f32 as f64);
    let v = window(Model::GL_SPEC);
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(close(v.x, 3.0 * x / w + 5.0), "{v:?}");
    assert!(close(v.y, 5.0 * y / w + 9.0), "{v:?}");
    assert!(close(v.z, (f - n) * z / w + n), "{v:?}");
    assert!(close(v.inv_w, 1.0 / w), "{v:?}");
    // Closer to the real values than binary32 allows: not any driver's.
    assert_ne!(v.y, window(Model::profile(Driver::Llvmpipe)).y);
}

/// Rows counted from the top (a height-20 target): y' = y_d (-p_y/2) + (20 - o_y), with
/// y_d = 0.3 (1/w) = 0.23076924; fused 9.846154, unfused (softpipe) 9.846153.
#[test]
fn rows_from_the_top_invert_the_viewport() {
    let v = vertex();
    let at = |model| driver_window_y_top_down(model, &v, VIEWPORT, 20);
    assert_eq!(at(Model::profile(Driver::Llvmpipe)), 9.846_154_f32);
    assert_eq!(at(Model::profile(Driver::Softpipe)), 9.846_153_f32);
    assert_eq!(9.846_154_f32 as f64, 9.84615421295166);
    assert_eq!(9.846_153_f32 as f64, 9.846153259277344);
}

#[test]
fn vulkan_and_window_system_buffers_count_rows_from_the_top() {
    let vulkan = Model::profile(Driver::Lavapipe);
    let gl = Model::profile(Driver::Llvmpipe);
    assert_eq!(driver_rows(vulkan, false, 8), Rows::TopDown { height: 8 });
    assert_eq!(driver_rows(vulkan, true, 8), Rows::TopDown { height: 8 });
    assert_eq!(driver_rows(gl, true, 8), Rows::TopDown { height: 8 });
    assert_eq!(driver_rows(gl, false, 8), Rows::BottomUp);
}

/// GL 4.6 §13.8.1: half the viewport's size, its centre, and the depth range clamped to [0, 1].
#[test]
fn the_viewport_scale_halves_the_size_and_clamps_the_depth_range() {
    let s = ViewportScale::of(VIEWPORT, [-0.5, 1.5]);
    let got = (s.half_w, s.half_h, s.ox, s.oy, s.near, s.far);
    assert_eq!(got, (3.0, 5.0, 5.0, 9.0, 0.0, 1.0));
    let s = ViewportScale::of(VIEWPORT, [0.75, 0.25]);
    assert_eq!((s.near, s.far), (0.75, 0.25));
}

#[test]
fn only_denormals_are_flushed() {
    let denormal = f32::from_bits(1);
    assert_eq!(flush_denormal(denormal), 0.0);
    assert_eq!(flush_denormal(-denormal), 0.0);
    for x in [f32::MIN_POSITIVE, -f32::MIN_POSITIVE, 1.5, -0.0, 0.0] {
        assert_eq!(flush_denormal(x).to_bits(), x.to_bits(), "{x}");
    }
}

fn at(position: [f32; 4]) -> Vertex {
    Vertex {
        position,
        varyings: vec![],
    }
}

/// An 8x8 viewport at the origin: x_w = 4 x_c / w_c + 4.
const SQUARE: Rect = Rect {
    x: 0,
    y: 0,
    width: 8,
    height: 8,
};

/// GL 4.6 §13.7 for one edge: the part inside -w <= x, y <= w, 0 <= z <= w, each end the volume
/// cut off given in window coordinates, with the slack of snapping (1/32) and of computing it
/// (1e-5 per operation, 8 operations, times the largest window offset the edge reaches).
#[test]
fn clipping_an_edge_gives_its_cut_ends_in_window_coordinates() {
    use umbra_oracle::transform::clip_edge;
    let inside = at([0.0, 0.0, 0.5, 1.0]);
    // Wholly inside, or wholly beyond one plane: no cut.
    assert_eq!(clip_edge(&inside, &at([1.0, -1.0, 1.0, 1.0]), SQUARE), None);
    let beyond = (at([2.0, 0.0, 0.5, 1.0]), at([3.0, 1.0, 0.5, 1.0]));
    assert_eq!(clip_edge(&beyond.0, &beyond.1, SQUARE), None);
    // Out through x = w at t = 1/3 (distances 1 and -2): x_w = 8; it reaches 4 * 3 = 12.
    let out = clip_edge(&inside, &at([3.0, 0.0, 0.5, 1.0]), SQUARE).unwrap();
    assert_eq!(out.ends, [None, Some([8.0, 4.0])]);
    assert_eq!(out.slack, 1.0 / 32.0 + 1e-5 * 8.0 * 12.0);
    // The same edge the other way round: the first end is cut.
    let back = clip_edge(&at([3.0, 0.0, 0.5, 1.0]), &inside, SQUARE).unwrap();
    assert_eq!(back.ends, [Some([8.0, 4.0]), None]);
    // (-4, -1) -> (4, 3) in clip x, y with w = 2: in through x = -w at t = 1/4, at (-2, 0),
    // and out through x = w and y = w at once at t = 3/4, at (2, 2); it reaches 4 * 4 / 2.
    let across = clip_edge(
        &at([-4.0, -1.0, 0.5, 2.0]),
        &at([4.0, 3.0, 0.5, 2.0]),
        SQUARE,
    )
    .unwrap();
    assert_eq!(across.ends, [Some([0.0, 4.0]), Some([8.0, 8.0])]);
    assert_eq!(across.slack, 1.0 / 32.0 + 1e-5 * 8.0 * 8.0);
    // Through the near plane z = 0 at t = 1/2, in an offset viewport: centre (6, 9).
    let offset = Rect {
        x: 2,
        y: 4,
        width: 8,
        height: 10,
    };
    let near = clip_edge(
        &at([0.5, 0.5, -0.5, 1.0]),
        &at([0.5, -0.5, 0.5, 1.0]),
        offset,
    )
    .unwrap();
    assert_eq!(near.ends, [Some([8.0, 9.0]), None]);
    // Beyond the far plane z = w at the second end: cut at z_c = w, t = 1/2.
    let far = clip_edge(&inside, &at([0.0, 1.0, 1.5, 1.0]), SQUARE).unwrap();
    assert_eq!(far.ends, [None, Some([4.0, 6.0])]);
    // Out through y = -w at t = 1/3: y_w = 0.
    let below = clip_edge(&inside, &at([0.0, -3.0, 0.5, 1.0]), SQUARE).unwrap();
    assert_eq!(below.ends, [None, Some([4.0, 0.0])]);
    // Along the plane x = w (distance 0 at both ends, which is inside), out through y = w at
    // t = 1/3.
    let along = clip_edge(&at([1.0, 0.0, 0.5, 1.0]), &at([1.0, 3.0, 0.5, 1.0]), SQUARE).unwrap();
    assert_eq!(along.ends, [None, Some([8.0, 8.0])]);
    // Touching the volume only at its corner (1, 1): entering and leaving at t = 1/2.
    assert_eq!(
        clip_edge(&at([2.0, 0.0, 0.5, 1.0]), &at([0.0, 2.0, 0.5, 1.0]), SQUARE),
        None
    );
}
