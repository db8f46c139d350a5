//! The rectangle Mesa draws for a blit through u_blitter (blit.rs module docs), shared by the
//! softpipe and gallivm (llvmpipe, zink) profiles: st_cb_blit.c's rectangles in the driver's rows,
//! u_blitter's four corners and texture coordinates, and the draw module's clip of a triangle
//! reaching beyond the view volume.

use super::{Axis, Job};

/// How the draw module maps a corner's clip position to the window: the C pipeline's
/// `p * (size / 2) + size / 2`, two roundings (softpipe), or draw_llvm.c's viewport, whose
/// multiply-add LLVM fuses (`fmuladd`, one rounding: llvmpipe, and zink through lavapipe).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Viewport {
    Separate,
    Fused,
}

/// The row `y` of the destination in the driver's rows (a top-down framebuffer's GL row `y` is
/// its row `height - 1 - y`).
pub(super) fn driver_row(job: &Job, y: i64) -> i64 {
    if job.top_down.1 {
        job.dst_size.1 as i64 - 1 - y
    } else {
        y
    }
}

/// u_blitter's rectangle for `job`, corners in fan order: (d0, d0), (d1, d0), (d1, d1), (d0, d1)
/// of the destination box run forwards, in the driver's rows.
pub(super) fn corners(job: &Job, viewport: Viewport) -> [BlitVertex; 4] {
    let src = (job.src.width, job.src.height);
    let dst = job.dst_size;
    // st_cb_blit.c inverts y for a top-down framebuffer: `height - y`, in the driver's rows.
    let invert = |v: i64, height: u32, on: bool| if on { height as i64 - v } else { v };
    let (sd, dd) = job.top_down;
    let ay = Axis {
        s0: invert(job.ay.s0, src.1, sd),
        s1: invert(job.ay.s1, src.1, sd),
        d0: invert(job.ay.d0, dst.1, dd),
        d1: invert(job.ay.d1, dst.1, dd),
    };
    let ax = job.ax;
    // st_cb_blit.c: rectangles reversed on y in both swap ends, then the destination box runs
    // forwards on each axis (the source box keeps the matching end, its extent maybe negative).
    let ay = if ay.s0 > ay.s1 && ay.d0 > ay.d1 {
        Axis {
            s0: ay.s1,
            s1: ay.s0,
            d0: ay.d1,
            d1: ay.d0,
        }
    } else {
        ay
    };
    let forwards = |a: Axis| {
        if a.d0 < a.d1 {
            a
        } else {
            Axis {
                s0: a.s1,
                s1: a.s0,
                d0: a.d1,
                d1: a.d0,
            }
        }
    };
    let (ax, ay) = (forwards(ax), forwards(ay));
    // u_blitter's get_texcoords: each source end divided by the level's size in binary32.
    let tex = |v: i64, size: u32| v as f32 / size as f32;
    let (s1, s2) = (tex(ax.s0, src.0), tex(ax.s1, src.0));
    let (t1, t2) = (tex(ay.s0, src.1), tex(ay.s1, src.1));
    // blitter_set_rectangle's clip position `v / size * 2 - 1`, each operation rounded to
    // binary32, then the draw module's viewport transform.
    let ndc = |v: i64, size: u32| v as f32 / size as f32 * 2.0 - 1.0;
    let window = |c: f32, size: u32| {
        let half = 0.5 * size as f32;
        match viewport {
            Viewport::Separate => c * half + half,
            Viewport::Fused => c.mul_add(half, half),
        }
    };
    let corner = |dx: i64, dy: i64, st: [f32; 2]| {
        let clip = [ndc(dx, dst.0), ndc(dy, dst.1)];
        BlitVertex {
            clip,
            x: window(clip[0], dst.0),
            y: window(clip[1], dst.1),
            st,
        }
    };
    [
        corner(ax.d0, ay.d0, [s1, t1]),
        corner(ax.d1, ay.d0, [s2, t1]),
        corner(ax.d1, ay.d1, [s2, t2]),
        corner(ax.d0, ay.d1, [s1, t2]),
    ]
}

/// The rectangle drawn as a triangle fan: (v0, v1, v2) then (v0, v2, v3), each clipped to the
/// view volume (draw_pipe_clip.c), in the order the driver receives them.
pub(super) fn fan(v: [BlitVertex; 4], dst: (u32, u32)) -> Vec<[BlitVertex; 3]> {
    [[v[0], v[1], v[2]], [v[0], v[2], v[3]]]
        .into_iter()
        .flat_map(|t| clip_triangle(t, dst))
        .collect()
}

/// A vertex of u_blitter's rectangle: clip-space x and y (z is 0, w is 1), window x and y, and
/// its texture coordinate.
#[derive(Clone, Copy)]
pub(super) struct BlitVertex {
    pub clip: [f32; 2],
    pub x: f32,
    pub y: f32,
    pub st: [f32; 2],
}

/// The draw module's distance of `v` to view-volume plane `p` (0: x <= w, 1: x >= -w, 2: y <= w,
/// 3: y >= -w), its dot product summed in order; the z planes never clip a blit (z is 0).
fn clip_dist(v: &BlitVertex, p: usize) -> f32 {
    let n = [[-1.0f32, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]][p];
    v.clip[0] * n[0] + v.clip[1] * n[1] + 1.0
}

/// draw_cliptest's clip mask: bit `p` where `v` lies outside plane `p` (no guard band).
fn clip_mask(v: &BlitVertex) -> u32 {
    (0..4)
        .filter(|&p| {
            let d = clip_dist(v, p);
            d < 0.0 || d.is_nan()
        })
        .fold(0, |m, p| m | 1 << p)
}

/// draw_pipe_clip.c's interp: the vertex `t` of the way from `out` to `in`, its window position
/// from the interpolated clip position, and (the blitter's texcoord is LINEAR) its texcoord at
/// the window-space fraction recomputed on the first of x, y that differs.
fn clip_interp(t: f32, out: &BlitVertex, inn: &BlitVertex, dst: (u32, u32)) -> BlitVertex {
    let clip: [f32; 2] = std::array::from_fn(|k| out.clip[k] + t * (inn.clip[k] - out.clip[k]));
    // The viewport transform `p * (1 / w) * scale + translate`, w being 1.
    let window = |c: f32, size: u32| c * (0.5 * size as f32) + 0.5 * size as f32;
    let tn = (0..2)
        .find(|&k| inn.clip[k] != out.clip[k])
        .map_or(t, |k| (clip[k] - out.clip[k]) / (inn.clip[k] - out.clip[k]));
    BlitVertex {
        clip,
        x: window(clip[0], dst.0),
        y: window(clip[1], dst.1),
        st: std::array::from_fn(|c| out.st[c] + tn * (inn.st[c] - out.st[c])),
    }
}

/// draw_pipe_clip.c's do_clip_tri: triangle `v` clipped plane by plane (lowest set bit of the
/// vertices' masks first), then emitted as a fan `(p[i - 1], p[i], p[0])`; none when every
/// vertex lies outside one plane, itself when none lies outside any.
fn clip_triangle(v: [BlitVertex; 3], dst: (u32, u32)) -> Vec<[BlitVertex; 3]> {
    let masks = v.map(|v| clip_mask(&v));
    let mut todo = masks[0] | masks[1] | masks[2];
    if todo == 0 {
        return vec![v];
    }
    if masks[0] & masks[1] & masks[2] != 0 {
        return Vec::new();
    }
    let mut poly = v.to_vec();
    while todo != 0 && poly.len() >= 3 {
        let p = todo.trailing_zeros() as usize;
        todo &= !(1 << p);
        let mut out = Vec::new();
        let mut prev = poly[0];
        let mut dp_prev = clip_dist(&prev, p);
        for i in 1..=poly.len() {
            let vert = poly[i % poly.len()];
            let dp = clip_dist(&vert, p);
            let crosses = if dp_prev >= 0.0 {
                out.push(prev);
                dp < 0.0
            } else {
                dp >= 0.0 || dp.is_nan()
            };
            if crosses {
                let denom = dp - dp_prev;
                // The fraction is taken from the vertex nearer the plane's far side.
                let new = if dp < 0.0 {
                    if -dp < dp_prev {
                        clip_interp(dp / denom, &vert, &prev, dst)
                    } else {
                        clip_interp(-dp_prev / denom, &prev, &vert, dst)
                    }
                } else if -dp_prev < dp {
                    clip_interp(-dp_prev / denom, &prev, &vert, dst)
                } else {
                    clip_interp(dp / denom, &vert, &prev, dst)
                };
                out.push(new);
            }
            prev = vert;
            dp_prev = dp;
        }
        poly = out;
    }
    (2..poly.len().max(2))
        .map(|i| [poly[i - 1], poly[i], poly[0]])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const DST: (u32, u32) = (8, 8);

    fn vertex(x: f32, y: f32, s: f32) -> BlitVertex {
        let window = |c: f32, size: u32| c * (0.5 * size as f32) + 0.5 * size as f32;
        BlitVertex {
            clip: [x, y],
            x: window(x, DST.0),
            y: window(y, DST.1),
            st: [s, 0.25],
        }
    }

    fn bits(v: &BlitVertex) -> [u32; 6] {
        [v.clip[0], v.clip[1], v.x, v.y, v.st[0], v.st[1]].map(f32::to_bits)
    }

    #[test]
    fn a_vertex_on_a_plane_is_inside_it() {
        // draw_cliptest: outside a plane only where the distance is below zero.
        assert_eq!(clip_mask(&vertex(1.0, -1.0, 0.0)), 0);
        assert_eq!(clip_mask(&vertex(-1.0, 1.0, 0.0)), 0);
        assert_eq!(clip_mask(&vertex(1.5, 0.0, 0.0)), 0b0001);
        assert_eq!(clip_mask(&vertex(-1.5, 1.5, 0.0)), 0b0110);
    }

    /// The edge from `from` to `to` crossing plane x <= w, interpolated as do_clip_tri does
    /// from the end nearer the plane, at a tie from the end inside it: `t = d_near / (d_near -
    /// d_far)` of the way from that end.
    fn from_nearer(from: &BlitVertex, to: &BlitVertex) -> (BlitVertex, BlitVertex) {
        let (df, dt) = (clip_dist(from, 0), clip_dist(to, 0));
        let near_first = df.abs() < dt.abs() || (df.abs() == dt.abs() && df >= 0.0);
        let (near, far, dn, dfar) = if near_first {
            (from, to, df, dt)
        } else {
            (to, from, dt, df)
        };
        let nearer = clip_interp(dn / (dn - dfar), near, far, DST);
        let other = clip_interp(dfar / (dfar - dn), far, near, DST);
        (nearer, other)
    }

    #[test]
    fn a_crossing_is_interpolated_from_the_end_nearer_the_plane() {
        // Triangles (a, b, c) with b alone beyond x = w: the polygon is a, the crossing of a-b
        // (going out), the crossing of b-c (going in), c; its fan starts (a-b, b-c, a).
        let cases = [
            // b just beyond the plane: b is the nearer end of both edges.
            (
                vertex(-0.83, -0.61, 0.1),
                vertex(1.13, 0.07, 0.7),
                vertex(-0.37, 0.89, 0.3),
            ),
            // b far beyond it, a and c just inside: they are the nearer ends.
            (
                vertex(0.91, -0.61, 0.1),
                vertex(3.71, 0.13, 0.7),
                vertex(0.97, 0.89, 0.3),
            ),
            // b and c equally far from the plane: do_clip_tri takes c, the end inside.
            (
                vertex(-0.83, -0.61, 0.1),
                vertex(1.25, 0.07, 0.7),
                vertex(0.75, 0.41, 0.3),
            ),
            // a and b equally far from it: a, the end inside.
            (
                vertex(0.75, 0.41, 0.3),
                vertex(1.25, 0.07, 0.7),
                vertex(-0.6, 0.9, 0.2),
            ),
        ];
        let mut directions_differ = false;
        for (a, b, c) in cases {
            let out = clip_triangle([a, b, c], DST);
            assert_eq!(out.len(), 2);
            let (ab, ab_other) = from_nearer(&a, &b);
            let (bc, bc_other) = from_nearer(&b, &c);
            assert_eq!(bits(&out[0][0]), bits(&ab));
            assert_eq!(bits(&out[0][1]), bits(&bc));
            assert_eq!(bits(&out[0][2]), bits(&a));
            assert_eq!(bits(&out[1][1]), bits(&c));
            // Each crossing lies on the plane, to binary32.
            for v in [&out[0][0], &out[0][1]] {
                assert!((v.clip[0] - 1.0).abs() < 1e-6, "{:?}", v.clip);
            }
            directions_differ |= bits(&ab) != bits(&ab_other) || bits(&bc) != bits(&bc_other);
        }
        // The other direction rounds otherwise somewhere: the test tells the two apart.
        assert!(directions_differ);
    }
}
