//! The driver profiles' clipper: what Mesa's draw module (draw_pipe_clip.c, shared by
//! llvmpipe, softpipe, and lavapipe under zink and wgpu) rasterizes for a triangle that leaves
//! the clip volume (GL 4.6 §13.7; Vulkan 1.3 "Primitive Clipping"). None of these drivers has a
//! guard band for triangles: a triangle with a vertex outside any of the six planes is cut
//! against each plane in turn, in binary32, and the polygon left is drawn as a fan of
//! triangles, each set up and rasterized on its own. The facts and how they were measured:
//! docs/drivers.md, "Clipping".
//!
//! Spec mode does not come here: it keeps the triangle whole and bounds what clipping may do
//! (`transform::clip_edge`, `Rule::ClippedVertex`).

use std::borrow::Cow;

use smallvec::{smallvec, SmallVec};
use umbra_cases::ir::{Rect, Vertex};

use crate::driver_bug::DriverBug;
use crate::model::{Api, Driver, Model};
use crate::transform::{self, Corner, Rows, ViewportScale, WindowVertex};

/// The view volume's planes in the draw module's order (draw_context.c: x <= w, x >= -w,
/// y <= w, y >= -w, near, far), each as (x, y, z, w) coefficients of the signed distance, with
/// glClipControl's ZERO_TO_ONE near plane z >= 0 (draw_pt_post_vs.c under clip_halfz).
const PLANES: [[f32; 4]; 6] = [
    [-1.0, 0.0, 0.0, 1.0],
    [1.0, 0.0, 0.0, 1.0],
    [0.0, -1.0, 0.0, 1.0],
    [0.0, 1.0, 0.0, 1.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, -1.0, 1.0],
];

/// The triangles a draw's triangle `tri` is rasterized as under `model`: itself when every
/// vertex is inside the clip volume (and always in spec mode), none when clipping leaves less
/// than a triangle, else the fan of the clipped polygon.
pub fn triangles<'a>(
    model: Model,
    tri: [&'a Vertex; 3],
    viewport: Rect,
    depth_range: [f32; 2],
    rows: Rows,
) -> SmallVec<[[Corner<'a>; 3]; 1]> {
    let whole = || tri.map(|v| Corner::of(model, v, viewport, depth_range, rows));
    let Some(driver) = model.driver() else {
        return smallvec![whole()];
    };
    let stack = Stack::of(model, driver);
    // The vertex stage flushes denormal outputs to zero, so clipping sees the flushed position.
    let positions = tri.map(|v| stack.clip_position(v.position.map(transform::flush_denormal)));
    let masks = positions.map(|p| outside_mask(p, stack));
    // draw_pipe_clip.c clip_tri: inside every plane, as is; outside one plane, nothing.
    let mask = masks[0] | masks[1] | masks[2];
    if mask == 0 {
        return smallvec![whole()];
    }
    if masks[0] & masks[1] & masks[2] != 0 {
        return SmallVec::new();
    }
    let start: Vec<Node> = (0..3)
        .map(|k| Node {
            position: positions[k],
            varyings: Cow::Borrowed(&tri[k].varyings[..]),
            original: Some(k),
        })
        .collect();
    let Some(polygon) = cut(start, mask, stack) else {
        return SmallVec::new();
    };
    let corner = |n: &Node<'a>| match n.original {
        Some(k) => Corner::of(model, tri[k], viewport, depth_range, rows),
        None => new_corner(n, viewport, depth_range, rows, stack),
    };
    let corners: Vec<Corner<'a>> = polygon.iter().map(corner).collect();
    fan(stack, &corners)
}

/// How a stack hands its clip coordinates to the draw module.
#[derive(Debug, Clone, Copy)]
struct Stack {
    /// wgpu's GL backend (the llvmpipe profile under Vulkan rules): its vertex stage writes
    /// (x, -y, 2 z - w, w) in binary32 and GL's default -w <= z <= w volume applies.
    wgpu_gl: bool,
    /// Vulkan's first-vertex provoking convention (lavapipe); GL's is the last vertex.
    first_vertex: bool,
}

impl Stack {
    fn of(model: Model, driver: Driver) -> Stack {
        Stack {
            wgpu_gl: driver == Driver::Llvmpipe && model.api == Api::Vulkan,
            first_vertex: driver == Driver::Lavapipe,
        }
    }

    /// The position the draw module sees for clip coordinates `p` of the scene.
    fn clip_position(self, p: [f32; 4]) -> [f32; 4] {
        let [x, y, z, w] = p;
        if self.wgpu_gl {
            [x, -y, z * 2.0 - w, w]
        } else {
            p
        }
    }
}

/// Whether llvmpipe's setup drops a whole Draw (lp_setup_analysis.c, a shortcut for a Windows
/// compositor's rectangles, shared by lavapipe under zink and wgpu): a draw of exactly three
/// triangles whose last one has three equal window y, emitted whole (no vertex outside the clip
/// volume, which would send it through the clipper instead), is taken as a rectangle drawn as two
/// triangles, and draws nothing unless its first two triangles are that rectangle's (then they
/// draw as they would). GL 4.6 §14.6.1 requires every covered centre's fragment: a driver bug
/// (cases/corpus/llvmpipe-zero-area-*.ron). `window`: each vertex's window x and y as the
/// driver computes them.
pub fn gallivm_drops_draw(
    model: Model,
    vertices: &[Vertex],
    window: impl Fn(&Vertex) -> (f32, f32),
) -> bool {
    let Some(driver) = model.driver() else {
        return false;
    };
    if !model.has(DriverBug::GallivmDrawShortcut) || vertices.len() != 9 {
        return false;
    }
    let stack = Stack::of(model, driver);
    let clipped = vertices.iter().any(|v| {
        let p = stack.clip_position(v.position.map(transform::flush_denormal));
        outside_mask(p, stack) != 0
    });
    let (x, y): (Vec<f32>, Vec<f32>) = vertices.iter().map(window).unzip();
    if clipped || !(y[8] == y[7] && y[8] == y[6]) {
        return false;
    }
    // The rectangle it looks for: (x0, y0) (x0, y1) (x1, y1), then (x1, y0) (x1, y1) (x0, y0).
    let rectangle = x[0] == x[1]
        && x[0] == x[5]
        && x[2] == x[3]
        && x[2] == x[4]
        && y[0] == y[3]
        && y[0] == y[5]
        && y[1] == y[2]
        && y[1] == y[4];
    !rectangle
}

/// A vertex of the polygon being clipped: an original one (its index) or one clipping made.
#[derive(Debug, Clone)]
struct Node<'a> {
    position: [f32; 4],
    varyings: Cow<'a, [[f32; 4]]>,
    original: Option<usize>,
}

/// The planes `p` is outside of, bit k for plane k: the vertex stage's cliptest
/// (draw_cliptest_tmp.h, draw_llvm.c generate_clipmask), `-x + w < 0` and so on in binary32.
fn outside_mask(p: [f32; 4], stack: Stack) -> u32 {
    let [x, y, z, w] = p;
    let near = if stack.wgpu_gl { z + w } else { z };
    let outside = [
        w - x < 0.0,
        x + w < 0.0,
        w - y < 0.0,
        y + w < 0.0,
        near < 0.0,
        w - z < 0.0,
    ];
    (0..6).filter(|&k| outside[k]).fold(0, |m, k| m | 1 << k)
}

/// The signed distance of `p` to plane `k`, as draw_pipe_clip.c's dot4 computes it in binary32
/// (left to right, unfused: every product is exact, so only the sums round).
fn distance(p: [f32; 4], k: usize, stack: Stack) -> f32 {
    let c = if k == 4 && stack.wgpu_gl {
        // GL's near plane z >= -w (draw_context.c).
        [0.0, 0.0, 1.0, 1.0]
    } else {
        PLANES[k]
    };
    p[0] * c[0] + p[1] * c[1] + p[2] * c[2] + p[3] * c[3]
}

/// draw_pipe_clip.c do_clip_tri: the polygon cut against each plane of `mask` in turn (lowest
/// first), keeping the vertices at distance >= 0 and making one where an edge changes side,
/// interpolated from the end nearer the plane. `None` when a distance is not a number (the
/// triangle is discarded) or fewer than three vertices are left.
fn cut(mut polygon: Vec<Node<'_>>, mask: u32, stack: Stack) -> Option<Vec<Node<'_>>> {
    for k in (0..6).filter(|k| mask >> k & 1 == 1) {
        if polygon.len() < 3 {
            break;
        }
        let mut out = Vec::with_capacity(polygon.len() + 1);
        let n = polygon.len();
        let mut prev = &polygon[0];
        let mut dp_prev = distance(prev.position, k, stack);
        if dp_prev.is_nan() || dp_prev.is_infinite() {
            return None;
        }
        for i in 1..=n {
            let vert = &polygon[i % n];
            let dp = distance(vert.position, k, stack);
            if dp.is_nan() || dp.is_infinite() {
                return None;
            }
            let different_sign = if dp_prev >= 0.0 {
                out.push(prev.clone());
                dp < 0.0
            } else {
                dp >= 0.0
            };
            if different_sign {
                let denom = dp - dp_prev;
                // Going out (dp < 0) or coming back in: t from the end nearer the plane.
                let from_vert = if dp < 0.0 {
                    -dp < dp_prev
                } else {
                    dp <= -dp_prev
                };
                out.push(if from_vert {
                    interpolate(dp / denom, vert, prev)
                } else {
                    interpolate(-dp_prev / denom, prev, vert)
                });
            }
            prev = vert;
            dp_prev = dp;
        }
        polygon = out;
    }
    (polygon.len() >= 3).then_some(polygon)
}

/// draw_pipe_clip.c interp: the vertex at `t` from `out` towards `in_`, every clip coordinate
/// and (perspective-correct) varying as `out + t * (in - out)` in binary32.
fn interpolate<'a>(t: f32, out: &Node<'a>, in_: &Node<'a>) -> Node<'a> {
    let lerp = |o: f32, i: f32| o + t * (i - o);
    Node {
        position: [0, 1, 2, 3].map(|c| lerp(out.position[c], in_.position[c])),
        varyings: Cow::Owned(
            out.varyings
                .iter()
                .zip(in_.varyings.iter())
                .map(|(o, i)| [0, 1, 2, 3].map(|c| lerp(o[c], i[c])))
                .collect(),
        ),
        original: None,
    }
}

/// A vertex clipping made, through draw_pipe_clip.c interp's own perspective division and
/// viewport transformation: `pos * (1 / w) * scale + translate` in binary32, unfused (C code,
/// not the vertex stage's fused multiply-add), in the driver's rows.
fn new_corner<'a>(
    n: &Node<'a>,
    viewport: Rect,
    depth_range: [f32; 2],
    rows: Rows,
    stack: Stack,
) -> Corner<'a> {
    let [xc, yc, zc, wc] = n.position;
    let ViewportScale {
        half_w,
        half_h,
        ox,
        oy,
        near,
        far,
    } = ViewportScale::of(viewport, depth_range);
    let oow = 1.0 / wc;
    let x = xc * oow * half_w + ox;
    // wgpu's GL backend: GL's depth transformation z_w = z_d (f - n) / 2 + (n + f) / 2.
    let (z_scale, z_translate) = if stack.wgpu_gl {
        ((far - near) * 0.5, (near + far) * 0.5)
    } else {
        (far - near, near)
    };
    let z = zc * oow * z_scale + z_translate;
    let (y, driver_y) = match rows {
        // wgpu's GL backend flipped y itself and draws with the viewport moved to the top
        // (GL y = height - o_y at its centre), into rows the oracle numbers top-down.
        Rows::TopDown { height } if stack.wgpu_gl => {
            let y = yc * oow * half_h + (height as f32 - oy);
            (height as f64 - y as f64, y)
        }
        Rows::BottomUp => {
            let y = yc * oow * half_h + oy;
            (y as f64, y)
        }
        // The viewport inverted, as for every vertex of a top-down target
        // (transform::driver_window_y_top_down); GL's row of that position.
        Rows::TopDown { height } => {
            let translate = height as f32 - oy;
            let y = yc * oow * -half_h + translate;
            (height as f64 - y as f64, y)
        }
    };
    Corner {
        vertex: Cow::Owned(Vertex {
            position: n.position,
            varyings: n.varyings.to_vec(),
        }),
        window: WindowVertex {
            x: x as f64,
            y,
            z: z as f64,
            inv_w: oow as f64,
        },
        driver_y,
    }
}

/// draw_pipe_clip.c emit_poly: the polygon as a fan from its first vertex, each triangle's
/// vertices ordered for the provoking vertex: last under GL's convention (llvmpipe, softpipe,
/// zink), first under Vulkan's (lavapipe).
fn fan<'a>(stack: Stack, polygon: &[Corner<'a>]) -> SmallVec<[[Corner<'a>; 3]; 1]> {
    let first = stack.first_vertex;
    (2..polygon.len())
        .map(|i| {
            let (a, b, c) = (&polygon[0], &polygon[i - 1], &polygon[i]);
            if first {
                [a.clone(), b.clone(), c.clone()]
            } else {
                [b.clone(), c.clone(), a.clone()]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const GL: Stack = Stack {
        wgpu_gl: false,
        first_vertex: false,
    };
    const WGPU_GL: Stack = Stack {
        wgpu_gl: true,
        first_vertex: false,
    };
    /// An 8x8 viewport at the origin: x_w = 4 x_d + 4, y_w = 4 y_d + 4.
    const VIEWPORT: Rect = Rect {
        x: 0,
        y: 0,
        width: 8,
        height: 8,
    };

    fn vertex(position: [f32; 4]) -> Vertex {
        Vertex {
            position,
            varyings: vec![],
        }
    }

    /// Window (x, y, z) of each corner of each triangle.
    fn windows(tris: &[[Corner<'_>; 3]]) -> Vec<[[f64; 3]; 3]> {
        tris.iter()
            .map(|t| t.clone().map(|c| [c.window.x, c.window.y, c.window.z]))
            .collect()
    }

    fn clipped(model: Model, tri: [[f32; 4]; 3], rows: Rows) -> Vec<[[f64; 3]; 3]> {
        let tri = tri.map(vertex);
        let corners = triangles(
            model,
            [&tri[0], &tri[1], &tri[2]],
            VIEWPORT,
            [0.0, 1.0],
            rows,
        );
        windows(&corners)
    }

    #[test]
    fn each_plane_has_its_own_bit_and_a_point_on_a_plane_is_inside() {
        let cases = [
            ([2.0, 0.0, 0.5, 1.0], 1 << 0),
            ([-2.0, 0.0, 0.5, 1.0], 1 << 1),
            ([0.0, 2.0, 0.5, 1.0], 1 << 2),
            ([0.0, -2.0, 0.5, 1.0], 1 << 3),
            ([0.0, 0.0, -0.5, 1.0], 1 << 4),
            ([0.0, 0.0, 2.0, 1.0], 1 << 5),
            ([2.0, -2.0, 2.0, 1.0], (1 << 0) | (1 << 3) | (1 << 5)),
            // On three planes at once (x = w, y = -w, z = 0; then x = -w, y = w, z = w):
            // a distance of 0 is inside.
            ([1.0, -1.0, 0.0, 1.0], 0),
            ([-1.0, 1.0, 1.0, 1.0], 0),
        ];
        for (p, mask) in cases {
            assert_eq!(outside_mask(p, GL), mask, "{p:?}");
        }
    }

    /// dot4 of (x, y, z, w) = (0.25, 0.5, 0.75, 2) with each plane: w - x, x + w, w - y,
    /// y + w, z (GL's near plane; z + w under wgpu's GL backend), w - z.
    #[test]
    fn each_plane_distance_is_its_dot_product() {
        let p = [0.25, 0.5, 0.75, 2.0];
        let gl = (0..6).map(|k| distance(p, k, GL)).collect::<Vec<_>>();
        assert_eq!(gl, [1.75, 2.25, 1.5, 2.5, 0.75, 1.25]);
        let wgpu_gl = (0..6).map(|k| distance(p, k, WGPU_GL)).collect::<Vec<_>>();
        assert_eq!(wgpu_gl, [1.75, 2.25, 1.5, 2.5, 2.75, 1.25]);
    }

    #[test]
    fn wgpu_gl_clips_against_the_gl_volume_of_its_own_z() {
        // The draw module sees (x, -y, 2 z - w, w).
        assert_eq!(
            WGPU_GL.clip_position([1.0, 0.5, 0.75, 1.0]),
            [1.0, -0.5, 0.5, 1.0]
        );
        assert_eq!(
            GL.clip_position([1.0, 0.5, 0.75, 1.0]),
            [1.0, 0.5, 0.75, 1.0]
        );
        // Near plane z >= -w there: z = -0.5 is inside, -1.5 outside; GL's is z >= 0.
        assert_eq!(outside_mask([0.0, 0.0, -0.5, 1.0], WGPU_GL), 0);
        assert_eq!(outside_mask([0.0, 0.0, -1.5, 1.0], WGPU_GL), 1 << 4);
        assert_eq!(distance([0.0, 0.0, -0.5, 1.0], 4, WGPU_GL), 0.5);
        assert_eq!(distance([0.0, 0.0, -0.5, 1.0], 4, GL), -0.5);
        // The other planes are GL's: w - z for the far plane.
        assert_eq!(distance([0.0, 0.0, 0.25, 1.0], 5, WGPU_GL), 0.75);
    }

    #[test]
    fn the_stacks_that_take_the_first_vertex_and_flip_y() {
        let of = |model: Model| Stack::of(model, model.driver().unwrap());
        let llvmpipe = Model::profile(Driver::Llvmpipe);
        let wgpu_gl = Model {
            api: Api::Vulkan,
            ..llvmpipe
        };
        assert!(!of(llvmpipe).wgpu_gl && !of(llvmpipe).first_vertex);
        assert!(of(wgpu_gl).wgpu_gl && !of(wgpu_gl).first_vertex);
        let lavapipe = of(Model::profile(Driver::Lavapipe));
        assert!(!lavapipe.wgpu_gl && lavapipe.first_vertex);
        for d in [Driver::Zink, Driver::Softpipe] {
            let s = of(Model::profile(d));
            assert!(!s.wgpu_gl && !s.first_vertex, "{d:?}");
        }
    }

    /// v0 inside, v1 and v2 beyond x = w: the polygon left is v0 and the two points where its
    /// edges reach x_c = 1 (x_w = 8), at t = 1/3 from v0 (d = 1 at v0, -2 at the others).
    #[test]
    fn two_vertices_beyond_one_plane_leave_one_triangle_of_new_vertices() {
        let llvmpipe = Model::profile(Driver::Llvmpipe);
        let tri = [
            [0.0, -0.5, 0.5, 1.0],
            [3.0, -0.5, 0.5, 1.0],
            [3.0, 0.5, 0.5, 1.0],
        ];
        let t = 1.0f32 / 3.0;
        let y2 = -0.5 + t * 1.0;
        // GL's provoking vertex last: the fan triangle (p1, p2, p0) of polygon (v0, a, b).
        let expected = vec![[
            [8.0, 2.0, 0.5],
            [8.0, (y2 * 4.0 + 4.0) as f64, 0.5],
            [4.0, 2.0, 0.5],
        ]];
        assert_eq!(clipped(llvmpipe, tri, Rows::BottomUp), expected);
        // The same triangle from each vertex: the same three corners, in the fan's order.
        for turn in 1..3 {
            let turned: [[f32; 4]; 3] = std::array::from_fn(|k| tri[(k + turn) % 3]);
            let tris = clipped(llvmpipe, turned, Rows::BottomUp);
            assert_eq!(tris.len(), 1, "turned by {turn}");
            let mut corners = tris[0].to_vec();
            let mut want = expected[0].to_vec();
            corners.sort_by(|a, b| a.partial_cmp(b).unwrap());
            want.sort_by(|a, b| a.partial_cmp(b).unwrap());
            assert_eq!(corners, want, "turned by {turn}");
        }
    }

    /// v0 beyond x = w, the others inside: a quadrilateral, drawn as a fan of two triangles
    /// from its first vertex, ordered for the provoking vertex.
    #[test]
    fn one_vertex_beyond_a_plane_leaves_a_fan_of_two() {
        let tri = [
            [3.0, -0.5, 0.5, 1.0],
            [0.0, 0.5, 0.5, 1.0],
            [0.0, -0.5, 0.5, 1.0],
        ];
        // d = -2, 1, 1: the edge v0 -> v1 comes in at t = 2/3 from v0 taken from v1's end
        // (1 <= 2): v1 + (1/3)(v0 - v1); the edge v2 -> v0 goes out at 1/3 from v2.
        let t = 1.0f32 / 3.0;
        let a = [t * 3.0, 0.5 - t];
        let b = [t * 3.0, -0.5];
        let w = |p: [f32; 2]| [(p[0] * 4.0 + 4.0) as f64, (p[1] * 4.0 + 4.0) as f64, 0.5];
        let (a, v1, v2, b) = (w(a), [4.0, 6.0, 0.5], [4.0, 2.0, 0.5], w(b));
        // The polygon is (a, v1, v2, b): the first vertex made where the loop came back in.
        let gl = clipped(Model::profile(Driver::Llvmpipe), tri, Rows::BottomUp);
        assert_eq!(gl, vec![[v1, v2, a], [v2, b, a]]);
        // lavapipe (Vulkan rows, top down: window y as GL numbers the rows is the same).
        let vk = clipped(
            Model::profile(Driver::Lavapipe),
            tri,
            Rows::TopDown { height: 8 },
        );
        assert_eq!(vk, vec![[a, v1, v2], [a, v2, b]]);
    }

    #[test]
    fn triangles_inside_are_kept_whole_and_outside_one_plane_dropped() {
        let llvmpipe = Model::profile(Driver::Llvmpipe);
        let inside = [
            [0.0, 0.0, 0.5, 1.0],
            [1.0, 0.0, 0.5, 1.0],
            [0.0, 1.0, 0.5, 1.0],
        ];
        assert_eq!(
            clipped(llvmpipe, inside, Rows::BottomUp),
            vec![[[4.0, 4.0, 0.5], [8.0, 4.0, 0.5], [4.0, 8.0, 0.5]]]
        );
        // Beyond the far plane at every vertex, though inside x and y.
        let beyond = inside.map(|[x, y, _, w]| [x, y, 1.5, w]);
        assert!(clipped(llvmpipe, beyond, Rows::BottomUp).is_empty());
        // Each vertex outside a different plane, the triangle around the volume: cut, not
        // dropped, into the whole viewport (corners at x_w, y_w = 0 or 8).
        let around = [
            [3.0, 0.0, 0.5, 1.0],
            [0.0, 3.0, 0.5, 1.0],
            [-3.0, -3.0, 0.5, 1.0],
        ];
        let cut = clipped(llvmpipe, around, Rows::BottomUp);
        assert!(!cut.is_empty());
        for corner in cut.iter().flatten() {
            assert!((0.0..=8.0).contains(&corner[0]) && (0.0..=8.0).contains(&corner[1]));
        }
        // Outside different planes but beside the volume (x + y >= 3 > 2): nothing is left.
        let beside = [
            [3.0, 0.0, 0.5, 1.0],
            [0.0, 3.0, 0.5, 1.0],
            [3.0, 3.0, 0.5, 1.0],
        ];
        assert!(clipped(llvmpipe, beside, Rows::BottomUp).is_empty());
        // Spec mode keeps every triangle whole.
        let spec = clipped(Model::GL_SPEC, beyond, Rows::BottomUp);
        assert_eq!(spec.len(), 1);
    }

    /// The far plane under wgpu's GL backend: z = 1.5 becomes 2 z - w = 2 > w and is cut where
    /// 2 z - w = w, i.e. z_w = 1 through GL's depth transformation (f - n)/2 z_d + (n + f)/2.
    #[test]
    fn wgpu_gl_cuts_its_far_plane_and_maps_the_new_depth_back() {
        let wgpu_gl = Model {
            api: Api::Vulkan,
            ..Model::profile(Driver::Llvmpipe)
        };
        let tri = [
            [0.0, 0.0, 1.5, 1.0],
            [1.0, 0.0, 0.5, 1.0],
            [0.0, 1.0, 0.5, 1.0],
        ];
        let tris = clipped(wgpu_gl, tri, Rows::TopDown { height: 8 });
        assert_eq!(tris.len(), 2);
        let depths: Vec<f64> = tris.iter().flatten().map(|c| c[2]).collect();
        assert!(depths.iter().all(|&z| z == 1.0 || z == 0.5), "{depths:?}");
        assert_eq!(depths.iter().filter(|&&z| z == 1.0).count(), 3);
        // Under GL rules the same triangle is cut at z_c = w too, z_w = z_c.
        let gl = clipped(Model::profile(Driver::Llvmpipe), tri, Rows::BottomUp);
        assert_eq!(gl.len(), 2);
    }

    /// A new vertex through the clipper's own viewport transformation, in each row order:
    /// clip (2, 0.5, 1, 2) is (1, 0.25, 0.5) after the division, at x_w = 4 + 4 = 8; depth
    /// range [0.25, 0.75].
    #[test]
    fn a_new_vertex_goes_through_the_rows_and_depth_of_its_driver() {
        let n = Node {
            position: [2.0, 0.5, 1.0, 2.0],
            varyings: Cow::Owned(vec![]),
            original: None,
        };
        let at = |rows: Rows, stack: Stack| {
            let c = new_corner(&n, VIEWPORT, [0.25, 0.75], rows, stack);
            (
                c.window.x,
                c.window.y,
                c.driver_y,
                c.window.z,
                c.window.inv_w,
            )
        };
        // GL rows: y_w = 4 * 0.25 + 4 = 5; z_w = (f - n) z_d + n = 0.5 * 0.5 + 0.25.
        assert_eq!(at(Rows::BottomUp, GL), (8.0, 5.0, 5.0, 0.5, 0.5));
        // Top-down rows: the viewport inverted, driver y = 0.25 * -4 + (8 - 4) = 3, GL's 8 - 3.
        assert_eq!(
            at(Rows::TopDown { height: 8 }, GL),
            (8.0, 5.0, 3.0, 0.5, 0.5)
        );
        // wgpu's GL backend flipped clip y itself: driver y = 0.25 * 4 + 4 = 5, GL's 8 - 5;
        // its z_d = 0.5 is GL's, taken to (f - n) / 2 * 0.5 + (n + f) / 2 = 0.625.
        assert_eq!(
            at(Rows::TopDown { height: 8 }, WGPU_GL),
            (8.0, 3.0, 5.0, 0.625, 0.5)
        );
    }

    /// `cut` of a triangle against the planes of `mask`: each vertex's clip position and
    /// which original vertex it is.
    fn cut_of(tri: [[f32; 4]; 3], mask: u32) -> Option<Vec<([f32; 4], Option<usize>)>> {
        let nodes = (0..3)
            .map(|k| Node {
                position: tri[k],
                varyings: Cow::Owned(vec![]),
                original: Some(k),
            })
            .collect();
        let polygon = cut(nodes, mask, GL)?;
        Some(polygon.iter().map(|n| (n.position, n.original)).collect())
    }

    /// Where an edge's ends are as far from the plane (x = w) as each other, the new vertex is
    /// interpolated from the inside end going out and from the inside end coming back in:
    /// v0 = (0, 0.1) inside (d = 1), v1 = (2, 0.3) and v2 = (2, 0.7) outside (d = -1), t = 1/2.
    /// In binary32 0.1 + (0.3 - 0.1) / 2 = 0.20000002 and 0.1 + (0.7 - 0.1) / 2 = 0.39999998;
    /// from the outside ends they would be 0.20000000 and 0.40000001.
    #[test]
    fn an_edge_cut_halfway_is_interpolated_from_its_inside_end() {
        let tri = [
            [0.0, 0.1, 0.5, 1.0],
            [2.0, 0.3, 0.5, 1.0],
            [2.0, 0.7, 0.5, 1.0],
        ];
        let expected = vec![
            (tri[0], Some(0)),
            ([1.0, 0.200_000_02, 0.5, 1.0], None),
            ([1.0, 0.399_999_98, 0.5, 1.0], None),
        ];
        assert_eq!(cut_of(tri, 1), Some(expected));
    }

    /// Otherwise from the end nearer the plane: v0 = (-1, 0.1) at d = 2, v1 = (1.5, -0.3) and
    /// v2 = (1.5, -0.7) at d = -0.5, t = 0.2 from the outside end both ways:
    /// -0.3 + 0.2 (0.1 + 0.3) = -0.22 and -0.7 + 0.2 (0.1 + 0.7) = -0.53999996 in binary32
    /// (from v0: -0.22000003 and -0.54000002).
    #[test]
    fn an_edge_is_interpolated_from_the_end_nearer_the_plane() {
        let tri = [
            [-1.0, 0.1, 0.5, 1.0],
            [1.5, -0.3, 0.5, 1.0],
            [1.5, -0.7, 0.5, 1.0],
        ];
        let expected = vec![
            (tri[0], Some(0)),
            ([1.0, -0.22, 0.5, 1.0], None),
            ([1.0, -0.539_999_96, 0.5, 1.0], None),
        ];
        assert_eq!(cut_of(tri, 1), Some(expected));
    }

    /// A vertex on the plane (d = 0) is kept, and where the edge next to it crosses the plane
    /// the cut point is the vertex itself (t = 0 from it), whichever side the edge comes from:
    /// the polygon has four vertices, two of them at the vertex on the plane.
    #[test]
    fn a_vertex_on_the_plane_is_kept_and_is_its_edges_cut_point() {
        let (inside, on, outside) = (
            [0.0, -0.5, 0.5, 1.0],
            [1.0, 0.1, 0.5, 1.0],
            [3.0, 0.7, 0.5, 1.0],
        );
        // The other cut: t = 1/3 from `inside` towards `outside`, -0.5 + 1.2 / 3 in binary32.
        let third = [1.0, -0.099_999_964, 0.5, 1.0];
        // Inside, on the plane, outside: the cut point after the kept vertex.
        assert_eq!(
            cut_of([inside, on, outside], 1),
            Some(vec![
                (inside, Some(0)),
                (on, Some(1)),
                (on, None),
                (third, None)
            ])
        );
        // Outside, on the plane, inside: the cut point first (from the vertex on the plane,
        // not 0.7 + (0.1 - 0.7) = 0.10000002 from the outside end).
        assert_eq!(
            cut_of([outside, on, inside], 1),
            Some(vec![
                (on, None),
                (on, Some(1)),
                (inside, Some(2)),
                (third, None)
            ])
        );
    }

    /// A distance that is not a finite number discards the triangle (draw_pipe_clip.c).
    #[test]
    fn a_vertex_at_infinity_or_nan_being_clipped_discards_the_triangle() {
        let llvmpipe = Model::profile(Driver::Llvmpipe);
        let tri = [
            [f32::INFINITY, 0.0, 0.5, 1.0],
            [0.0, 0.5, 0.5, 1.0],
            [0.0, -0.5, 0.5, 1.0],
        ];
        assert!(clipped(llvmpipe, tri, Rows::BottomUp).is_empty());
        // NaN is outside no plane (every comparison is false), so a NaN vertex alone leaves
        // the triangle whole; with another vertex outside, its distance discards the triangle
        // (here after an outside vertex and before an inside one, where a cut point would
        // otherwise be interpolated from it).
        let nan = [f32::NAN, 0.0, 0.5, 1.0];
        assert_eq!(outside_mask(nan, GL), 0);
        assert_eq!(
            clipped(llvmpipe, [tri[1], tri[2], nan], Rows::BottomUp).len(),
            1
        );
        let through = [[3.0, 0.5, 0.5, 1.0], nan, [0.0, -0.5, 0.5, 1.0]];
        assert!(clipped(llvmpipe, through, Rows::BottomUp).is_empty());
    }
}
