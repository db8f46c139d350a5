//! softpipe's blit as it draws it (blit.rs module docs): u_blitter's textured rectangle, the
//! draw module's clip, sp_setup.c's planes, tgsi_exec's interpolation at the 2x2 quad corner,
//! and sp_tex_sample.c's NEAREST and LINEAR reads, every step in binary32 without FMA.

use umbra_cases::ir::ChannelType;

use super::rectangle::{corners, driver_row, fan, BlitVertex, Viewport};
use super::{wgpu_emulated, Drawn, Job};
use crate::model::Driver;
use crate::range::{Range, Rgba};
use crate::rule::Rules;
use crate::sampling::{decode_profile, unknown_block};
use crate::store::{Aspect, Plane};

impl Job<'_> {
    /// softpipe draws this blit as u_blitter's textured rectangle, LINEAR or NEAREST: a blit
    /// scaled on neither axis is a NEAREST copy, which the exact mapping predicts (module docs).
    pub(super) fn softpipe_blitter(&self) -> bool {
        self.model.driver() == Some(Driver::Softpipe)
            && !wgpu_emulated(self.model)
            && (self.ax.is_scaled() || self.ay.is_scaled())
    }

    /// The source texel softpipe's NEAREST blit reads at destination pixel `(x, y)`: the same
    /// rectangle and interpolated coordinate as LINEAR (module docs), then sp_tex_sample.c's
    /// CLAMP_TO_EDGE `floor(s * size)` clamped to the texture; `None` where no triangle covers
    /// the pixel.
    pub(super) fn softpipe_nearest(&self, x: i64, y: i64) -> Option<(i64, i64)> {
        let plane = self.src;
        let st = softpipe_texcoord(self, x, y)?;
        let texel =
            |s: f32, size: u32| ((s * size as f32).floor() as i64).clamp(0, size as i64 - 1);
        let (i, j) = (texel(st[0], plane.width), texel(st[1], plane.height));
        // A top-down source's driver row `j` is GL's `height - 1 - j`.
        let j = if self.top_down.0 {
            plane.height as i64 - 1 - j
        } else {
            j
        };
        Some((i, j))
    }

    /// softpipe's LINEAR value at destination pixel `(x, y)` (module docs), `None` where neither
    /// of the rectangle's triangles covers the pixel (it keeps its value).
    pub(super) fn softpipe_linear(&self, x: i64, y: i64) -> Option<(Rgba, Rules)> {
        let plane = self.src;
        let st = softpipe_texcoord(self, x, y)?;
        // sp_tex_sample.c's CLAMP_TO_EDGE: `u = clamp(s * size, 0, size) - 0.5`, then floor/frac.
        let cell = |s: f32, size: u32| {
            let u = (s * size as f32).clamp(0.0, size as f32) - 0.5;
            (u.floor() as i64, u - u.floor())
        };
        let (cx, cy) = (cell(st[0], plane.width), cell(st[1], plane.height));
        // The sampled rows are the driver's: a top-down source's row `j` is GL's `height - 1 - j`.
        let flip = self.top_down.0;
        let block_row = if flip {
            plane.height as i64 - 2 - cy.0
        } else {
            cy.0
        };
        if let Some(unknown) = unknown_block(plane, cx.0, block_row) {
            return Some(unknown);
        }
        Some((softpipe_bilinear(plane, cx, cy, flip), Rules::NONE))
    }
}

/// sp_tex_sample.c's 2x2 filter at cell `(i0, a)`, `(j0, b)`: texels read as util_format unpacks
/// them, `lerp(b, lerp(a, t00, t10), lerp(a, t01, t11))` with `lerp(w, p, q) = p + w * (q - p)`,
/// all in binary32 (no FMA).
fn softpipe_bilinear(plane: &Plane, (i0, a): (i64, f32), (j0, b): (i64, f32), flip: bool) -> Rgba {
    let snorm8 =
        plane.aspect == Aspect::Color && plane.format.color_type() == Some(ChannelType::Snorm(8));
    let texel = |i: i64, j: i64| -> [f32; 4] {
        let i = i.clamp(0, plane.width as i64 - 1) as u32;
        let j = j.clamp(0, plane.height as i64 - 1) as u32;
        let j = if flip { plane.height - 1 - j } else { j };
        let raw = plane.texel(i, j).hull();
        if snorm8 {
            // util_format's SNORM8 unpack does not clamp: raw -128 reads fl(-128 * fl(1/127)),
            // below -1 (measured: 2300 RGBA8_SNORM blits, 0 mismatches; clamped, 38 in 300).
            let k = 1.0f32 / 127.0;
            let mut v = decode_profile(Driver::Softpipe, plane, raw).map(|r| r.lo as f32);
            for (c, out) in v.iter_mut().enumerate().take(plane.format.color_channels()) {
                *out = raw[c].lo as f32 * k;
            }
            v
        } else {
            decode_profile(Driver::Softpipe, plane, raw).map(|r| r.lo as f32)
        }
    };
    let (t00, t10, t01, t11) = (
        texel(i0, j0),
        texel(i0 + 1, j0),
        texel(i0, j0 + 1),
        texel(i0 + 1, j0 + 1),
    );
    let lerp = |w: f32, p: f32, q: f32| p + w * (q - p);
    std::array::from_fn(|c| {
        let r0 = lerp(a, t00[c], t10[c]);
        let r1 = lerp(a, t01[c], t11[c]);
        Range::exact(lerp(b, r0, r1) as f64)
    })
}

/// The triangles softpipe draws for a blit, set up once per blit: the clipped fan, in order.
pub(super) struct SpDraw(Vec<SpTriangle>);

impl SpDraw {
    pub(super) fn of(job: &Job) -> SpDraw {
        let v = corners(job, Viewport::Separate);
        SpDraw(
            fan(v, job.dst_size)
                .iter()
                .filter_map(SpTriangle::setup)
                .collect(),
        )
    }
}

/// The normalized texture coordinate softpipe interpolates at destination pixel `(x, y)` of
/// `job`, `None` where no triangle covers it (module docs): a later triangle of the fan wins a
/// pixel an earlier one covers too.
fn softpipe_texcoord(job: &Job, x: i64, y: i64) -> Option<[f32; 2]> {
    let y = driver_row(job, y);
    let texcoord = |d: &SpDraw| d.0.iter().rev().find_map(|t| t.texcoord(x, y));
    match job.drawn {
        Drawn::Softpipe(d) => texcoord(d),
        _ => texcoord(&SpDraw::of(job)),
    }
}

/// sp_setup.c's triangle: vertices sorted by y, edges, and plane coefficients of `st`.
struct SpTriangle {
    /// Per component of `st`: `a0`, `dadx`, `dady`.
    planes: [[f32; 3]; 2],
    /// The left and right edges of each half (bottom, top): start row, rows, start x, dx/dy.
    halves: [([SpEdge; 2], i64, i64); 2],
}

/// One edge of a half as sp_setup.c's subtriangle steps it.
#[derive(Clone, Copy)]
struct SpEdge {
    sx: f32,
    dxdy: f32,
}

impl SpTriangle {
    /// sp_setup.c's setup_sort_vertices, setup_tri_coefficients and setup_tri_edges (pixel
    /// offset 0.5, u_blitter's half-pixel centres); `None` for a degenerate triangle.
    fn setup(v: &[BlitVertex; 3]) -> Option<SpTriangle> {
        // setup_sort_vertices: vmin, vmid, vmax by y, ties as its comparisons fall.
        let (y0, y1, y2) = (v[0].y, v[1].y, v[2].y);
        let (lo, mid, hi) = if y0 <= y1 {
            if y1 <= y2 {
                (v[0], v[1], v[2])
            } else if y2 <= y0 {
                (v[2], v[0], v[1])
            } else {
                (v[0], v[2], v[1])
            }
        } else if y0 <= y2 {
            (v[1], v[0], v[2])
        } else if y2 <= y1 {
            (v[2], v[1], v[0])
        } else {
            (v[1], v[2], v[0])
        };
        let (bot, maj, top) = (
            (mid.x - lo.x, mid.y - lo.y),
            (hi.x - lo.x, hi.y - lo.y),
            (hi.x - mid.x, hi.y - mid.y),
        );
        let area = maj.0 * bot.1 - bot.0 * maj.1;
        let oneoverarea = 1.0 / area;
        if !oneoverarea.is_finite() {
            return None;
        }
        let offset = 0.5f32;
        // tri_linear_coeff (w is 1, so tri_persp_coeff computes the same).
        let planes = std::array::from_fn(|c| {
            let (botda, majda) = (mid.st[c] - lo.st[c], hi.st[c] - lo.st[c]);
            let dadx = (bot.1 * majda - botda * maj.1) * oneoverarea;
            let dady = (maj.0 * botda - majda * bot.0) * oneoverarea;
            let a0 = lo.st[c] - (dadx * (lo.x - offset) + dady * (lo.y - offset));
            [a0, dadx, dady]
        });
        // setup_tri_edges: each edge starts on the first row centre at or above its lower end.
        let (min_x, mid_x) = (lo.x + offset, mid.x + offset);
        let (min_y, mid_y, max_y) = (lo.y - offset, mid.y - offset, hi.y - offset);
        let edge = |x0: f32, y0: f32, y_end: f32, (dx, dy): (f32, f32)| {
            let sy = y0.ceil();
            let lines = (y_end - sy).ceil() as i64;
            let dxdy = if dy != 0.0 { dx / dy } else { 0.0 };
            (
                SpEdge {
                    sx: x0 + (sy - y0) * dxdy,
                    dxdy,
                },
                sy,
                lines,
            )
        };
        let (emaj, sy, _) = edge(min_x, min_y, max_y, maj);
        let (ebot, _, bot_lines) = edge(min_x, min_y, mid_y, bot);
        let (etop, _, top_lines) = edge(mid_x, mid_y, max_y, top);
        // subtriangle advances the major edge over the bottom half's rows for the top half.
        let emaj_top = SpEdge {
            sx: emaj.sx + bot_lines as f32 * emaj.dxdy,
            ..emaj
        };
        let left_major = oneoverarea < 0.0;
        let pair = |major: SpEdge, minor: SpEdge| {
            if left_major {
                [major, minor]
            } else {
                [minor, major]
            }
        };
        Some(SpTriangle {
            planes,
            halves: [
                (pair(emaj, ebot), sy as i64, bot_lines),
                (pair(emaj_top, etop), sy as i64 + bot_lines, top_lines),
            ],
        })
    }

    /// The interpolated `st` at pixel `(x, y)` when the triangle covers it: a row's span is
    /// `[(int)(sx_l + r * dxdy_l), (int)(sx_r + r * dxdy_r))`; tgsi_exec evaluates the planes at
    /// the 2x2 quad's corner and adds `dadx`, `dady` for the other pixels.
    fn texcoord(&self, x: i64, y: i64) -> Option<[f32; 2]> {
        let covered = self.halves.iter().any(|&([l, r], sy, lines)| {
            let row = y - sy;
            (0..lines).contains(&row) && {
                let left = (l.sx + row as f32 * l.dxdy) as i64;
                let right = (r.sx + row as f32 * r.dxdy) as i64;
                (left..right).contains(&x)
            }
        });
        if !covered {
            return None;
        }
        let (qx, qy) = ((x & !1) as f32, (y & !1) as f32);
        Some(self.planes.map(|[a0, dadx, dady]| {
            let a = a0 + dadx * qx + dady * qy;
            match (x & 1, y & 1) {
                (0, 0) => a,
                (1, 0) => a + dadx,
                (0, _) => a + dady,
                _ => a + dadx + dady,
            }
        }))
    }
}
