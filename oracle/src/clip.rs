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
    if driver == Driver::Softpipe || vertices.len() != 9 {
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
