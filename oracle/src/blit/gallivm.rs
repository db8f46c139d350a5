//! llvmpipe's LINEAR blit as it draws it (blit.rs module docs), zink's too (its blit runs on
//! lavapipe's llvmpipe): u_blitter's rectangle through draw_llvm.c's fused viewport, either
//! lp_setup_tri.c's two triangles (fixed-point edges, bottom-left fill rule) or, into a
//! window-system buffer, lp_setup_rect.c's one rectangle, lp_state_setup.c's binary32 planes,
//! lp_bld_interp.c's fused interpolation at the pixel, and lp_bld_sample_soa.c's binary32
//! CLAMP_TO_EDGE filter with fused lerps. Measured bit for bit with a C program running this
//! chain beside the driver (blit.rs module docs): 8000 random blits on llvmpipe and 1200 on zink
//! from RGBA8_SNORM, RGBA16F and RGBA32F into RGBA8, RGBA32F, RGBA16F, RGB32F and the
//! window-system buffer, 0 mismatching pixels.

use umbra_cases::ir::ChannelType;

use super::rectangle::{corners, driver_row, fan, BlitVertex, Viewport};
use super::{wgpu_emulated, Drawn, Job};
use crate::model::Driver;
use crate::range::Rgba;
use crate::rule::Rules;
use crate::sampling::{bilinear_f32, unknown_block};
use crate::store::Aspect;

/// lp_setup_tri.c's sub-pixel precision: positions snap to 1/256 of a pixel.
const FIXED_ONE: f32 = 256.0;

impl Job<'_> {
    /// llvmpipe and zink draw this LINEAR blit as u_blitter's textured rectangle and filter in
    /// binary32: a blit scaled on either axis (u_blitter takes one scaled on neither as NEAREST)
    /// from a source gallivm does not filter in 8 bits (UNORM8 keeps blit.rs's 8-bit path, which
    /// takes the exact coordinate). A window-system source is UNORM8, so its rows never reach here.
    pub(super) fn gallivm_blitter(&self) -> bool {
        let unorm8 = self.src.aspect == Aspect::Color
            && self.src.format.color_type() == Some(ChannelType::Unorm(8));
        matches!(self.model.driver(), Some(Driver::Llvmpipe | Driver::Zink))
            && !wgpu_emulated(self.model)
            && (self.ax.is_scaled() || self.ay.is_scaled())
            && !unorm8
            && !self.top_down.0
    }

    /// The LINEAR value llvmpipe's blit writes at destination pixel `(x, y)` (module docs),
    /// `None` where the rectangle does not cover the pixel (it keeps its value).
    pub(super) fn gallivm_linear(&self, x: i64, y: i64) -> Option<(Rgba, Rules)> {
        let plane = self.src;
        let d = self.model.driver()?;
        let st = gallivm_texcoord(self, x, y)?;
        // lp_bld_sample_soa.c's CLAMP_TO_EDGE: `p = min(s * size, size) - 0.5`, clamped to 0,
        // then truncated; the weight is `p - trunc(p)`. The texels' clamp to the image is
        // bilinear_f32's.
        let cell = |s: f32, size: u32| {
            let p = ((s * size as f32).min(size as f32) - 0.5).max(0.0);
            let i = p.trunc();
            (i as i64, p - i)
        };
        let (cx, cy) = (cell(st[0], plane.width), cell(st[1], plane.height));
        if let Some(unknown) = unknown_block(plane, cx.0, cy.0) {
            return Some(unknown);
        }
        Some((bilinear_f32(d, plane, cx, cy, true), Rules::NONE))
    }
}

/// What llvmpipe draws for a blit, set up once per blit: one rectangle (or nothing), or the
/// triangles of the fan in order.
pub(super) enum LpDraw {
    Rect(Option<Rect>),
    Triangles(Vec<LpTriangle>),
}

impl LpDraw {
    pub(super) fn of(job: &Job) -> LpDraw {
        let v = corners(job, Viewport::Fused);
        // A window-system buffer is B8G8R8A8, for which llvmpipe permits its linear rasterizer
        // (lp_state_derived.c): the draw module then clips within a guard band only (a blit
        // never reaches it), and a fan of four vertices is tried as one rectangle.
        let guard_band = job.top_down.1;
        if guard_band {
            if let Some(rect) = Rect::setup(&v) {
                return LpDraw::Rect(rect);
            }
        }
        let triangles = if guard_band {
            vec![[v[0], v[1], v[2]], [v[0], v[2], v[3]]]
        } else {
            fan(v, job.dst_size)
        };
        LpDraw::Triangles(triangles.iter().filter_map(LpTriangle::setup).collect())
    }

    fn texcoord(&self, x: i64, y: i64) -> Option<[f32; 2]> {
        match self {
            LpDraw::Rect(rect) => rect.as_ref().and_then(|r| r.texcoord(x, y)),
            // Each pixel lies in one triangle at most (the fill rule); a later one would win.
            LpDraw::Triangles(t) => t.iter().rev().find_map(|t| t.texcoord(x, y)),
        }
    }
}

/// The normalized texture coordinate llvmpipe interpolates at destination pixel `(x, y)` of
/// `job`, `None` where the rectangle does not cover it.
fn gallivm_texcoord(job: &Job, x: i64, y: i64) -> Option<[f32; 2]> {
    let y = driver_row(job, y);
    match job.drawn {
        Drawn::Gallivm(d) => d.texcoord(x, y),
        _ => LpDraw::of(job).texcoord(x, y),
    }
}

/// lp_setup_tri.c's `subpixel_snap(v - 0.5)`: `fl(fl(v - 0.5) * 256)` rounded to the nearest
/// integer, ties to even (cvtps2dq).
fn snap(v: f32) -> i64 {
    ((v - 0.5) * FIXED_ONE).round_ties_even() as i64
}

/// lp_state_setup.c's plane of each texture coordinate over the triangle `(v0, v1, v2)`, at the
/// pixel centre offset 0.5: every operation rounded to binary32 (no fusion), `[a0, dadx, dady]`.
fn planes(v0: &BlitVertex, v1: &BlitVertex, v2: &BlitVertex) -> [[f32; 3]; 2] {
    let (x0c, y0c) = (v0.x - 0.5, v0.y - 0.5);
    let (dx01, dy01) = (v0.x - v1.x, v0.y - v1.y);
    let (dx20, dy20) = (v2.x - v0.x, v2.y - v0.y);
    let ooa = 1.0 / (dx01 * dy20 - dy01 * dx20);
    let (dx20, dy20, dx01, dy01) = (dx20 * ooa, dy20 * ooa, dx01 * ooa, dy01 * ooa);
    std::array::from_fn(|c| {
        let (da01, da20) = (v0.st[c] - v1.st[c], v2.st[c] - v0.st[c]);
        let dadx = da01 * dy20 - da20 * dy01;
        let dady = da20 * dx01 - da01 * dx20;
        let a0 = v0.st[c] - (dadx * x0c + dady * y0c);
        [a0, dadx, dady]
    })
}

/// lp_bld_interp.c: `fma(dady, y, fma(dadx, x, a0))` at the pixel's integer position.
fn interpolate(planes: &[[f32; 3]; 2], x: i64, y: i64) -> [f32; 2] {
    planes.map(|[a0, dadx, dady]| dady.mul_add(y as f32, dadx.mul_add(x as f32, a0)))
}

/// A triangle as lp_setup_tri.c bins it: its three edge functions in fixed point and the planes.
pub(super) struct LpTriangle {
    /// Per edge: `c`, `dcdx`, `dcdy` (fill rule applied to `c`).
    edges: [(i64, i64, i64); 3],
    planes: [[f32; 3]; 2],
}

impl LpTriangle {
    /// triangle_both: positions snapped, the fixed-point area's sign decides the winding; a
    /// clockwise triangle is set up as `(v1, v0, v2)`. `None` for a zero area.
    fn setup(v: &[BlitVertex; 3]) -> Option<LpTriangle> {
        let mut p = v.map(|v| (snap(v.x), snap(v.y)));
        let area = (p[0].0 - p[1].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[0].1 - p[1].1);
        let mut v = *v;
        match area.signum() {
            0 => return None,
            -1 => {
                v.swap(0, 1);
                p.swap(0, 1);
            }
            _ => {}
        }
        // do_triangle_ccw: edge i runs from vertex i to i + 1; `c = dcdx * x_i - dcdy * y_i`, plus
        // one on a left edge or (u_blitter's bottom_edge_rule) a bottom one.
        let edges = std::array::from_fn(|i| {
            let (a, b) = (p[i], p[(i + 1) % 3]);
            let (dcdx, dcdy) = (a.1 - b.1, a.0 - b.0);
            let bias = (dcdx < 0 || (dcdx == 0 && dcdy < 0)) as i64;
            (dcdx * a.0 - dcdy * a.1 + bias, dcdx, dcdy)
        });
        Some(LpTriangle {
            edges,
            planes: planes(&v[0], &v[1], &v[2]),
        })
    }

    /// The interpolated coordinate at pixel `(x, y)` when the triangle covers it: every edge
    /// function `c + dcdy * Y - dcdx * X` at the pixel (in fixed point) is positive (lp_rast).
    fn texcoord(&self, x: i64, y: i64) -> Option<[f32; 2]> {
        let (fx, fy) = (x * FIXED_ONE as i64, y * FIXED_ONE as i64);
        self.edges
            .iter()
            .all(|&(c, dcdx, dcdy)| c + dcdy * fy - dcdx * fx > 0)
            .then(|| interpolate(&self.planes, x, y))
    }
}

/// A rectangle as lp_setup_rect.c bins it: an inclusive pixel box and one plane.
pub(super) struct Rect {
    box_: [i64; 4],
    planes: [[f32; 3]; 2],
}

/// lp_setup_rect.c's winding of `(a, b, c)` from the binary32 determinant: 1 counter-clockwise,
/// -1 clockwise, 0 none.
fn winding(a: &BlitVertex, b: &BlitVertex, c: &BlitVertex) -> i32 {
    let (ex, ey, fx, fy) = (a.x - c.x, a.y - c.y, b.x - c.x, b.y - c.y);
    let det = ex * fy - ey * fx;
    if det < 0.0 {
        1
    } else if det > 0.0 {
        -1
    } else {
        0
    }
}

impl Rect {
    /// setup_rect_both and do_rect_ccw on the fan `(v0, v1, v2)`, `(v0, v2, v3)`: `None` when
    /// they fall back to two triangles, `Some(None)` when nothing is drawn (no winding, or
    /// try_rect_cw culls it).
    fn setup(v: &[BlitVertex; 4]) -> Option<Option<Rect>> {
        let w = winding(&v[0], &v[1], &v[2]);
        if w != winding(&v[0], &v[2], &v[3]) {
            return None;
        }
        // The corners counter-clockwise from the one after the shared diagonal's far end.
        let mut r = match w {
            0 => return Some(None),
            1 => [v[3], v[0], v[1], v[2]],
            _ => [v[3], v[2], v[1], v[0]],
        };
        if r[0].y == r[1].y {
            r.rotate_left(1);
        }
        let rectangle =
            r[0].x == r[1].x && r[2].x == r[3].x && r[0].y == r[3].y && r[1].y == r[2].y;
        let coplanar = (0..2).all(|c| {
            r[0].st[c] - r[3].st[c] == r[1].st[c] - r[2].st[c]
                && r[0].st[c] - r[1].st[c] == r[3].st[c] - r[2].st[c]
        });
        if !rectangle || !coplanar {
            return None;
        }
        // lp_rect_cw(rv0, rv2, rv1) and try_rect_cw's box: inclusive, the bottom-left rule's
        // one-unit adjustment on y.
        let (p0, p1, p2) = (r[0], r[2], r[1]);
        let (x, y) = ([p0.x, p1.x, p2.x].map(snap), [p0.y, p1.y, p2.y].map(snap));
        if (x[2] < x[1]) ^ (y[0] < y[2]) {
            return Some(None);
        }
        let min = |a: [i64; 3]| a[0].min(a[1]).min(a[2]);
        let max = |a: [i64; 3]| a[0].max(a[1]).max(a[2]);
        let box_ = [
            (min(x) + 255) >> 8,
            (min(y) + 256) >> 8,
            ((max(x) + 255) >> 8) - 1,
            ((max(y) + 256) >> 8) - 1,
        ];
        Some(Some(Rect {
            box_,
            planes: planes(&p0, &p1, &p2),
        }))
    }

    fn texcoord(&self, x: i64, y: i64) -> Option<[f32; 2]> {
        let [x0, y0, x1, y1] = self.box_;
        ((x0..=x1).contains(&x) && (y0..=y1).contains(&y)).then(|| interpolate(&self.planes, x, y))
    }
}
