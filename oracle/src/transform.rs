//! Coordinate transformations (GL 4.6 §13.8): clip coordinates to window coordinates, with
//! glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE), the convention of every umbra backend.

use std::borrow::Cow;

use umbra_cases::ir::{Rect, Vertex};

use crate::model::{Api, Driver, Model};

/// A vertex after the viewport transformation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowVertex {
    /// Window x, y (pixel centres at half-integers) and depth z_w.
    pub x: f64,
    pub y: f64,
    pub z: f64,
    /// 1 / w_c, for perspective-correct interpolation (GL 4.6 §14.6.1, eq. 14.9).
    pub inv_w: f64,
}

/// `x` with a denormal flushed to zero, as every Mesa driver's vertex stage does (GLSL 4.60
/// §4.7.1 allows it; measured: a triangle at z_c = -1e-45 is drawn on all five stacks, not
/// clipped; docs/drivers.md, "Denormal clip coordinates").
pub fn flush_denormal(x: f32) -> f32 {
    if x.is_subnormal() {
        0.0
    } else {
        x
    }
}

/// The parameters of the viewport transformation (GL 4.6 §13.8.1) in binary32: p_x/2, p_y/2,
/// the centre (o_x, o_y) and the depth range n, f.
#[derive(Debug, Clone, Copy)]
pub struct ViewportScale {
    pub half_w: f32,
    pub half_h: f32,
    pub ox: f32,
    pub oy: f32,
    pub near: f32,
    pub far: f32,
}

impl ViewportScale {
    pub fn of(viewport: Rect, depth_range: [f32; 2]) -> ViewportScale {
        let half_w = viewport.width as f32 / 2.0;
        let half_h = viewport.height as f32 / 2.0;
        ViewportScale {
            half_w,
            half_h,
            ox: viewport.x as f32 + half_w,
            oy: viewport.y as f32 + half_h,
            // GL 4.6 §13.8.1: the depth range is clamped to [0, 1].
            near: depth_range[0].clamp(0.0, 1.0),
            far: depth_range[1].clamp(0.0, 1.0),
        }
    }
}

/// The viewport transformation of one vertex (GL 4.6 §13.8.1, eq. 13.2 with the ZERO_TO_ONE
/// depth mode: x_w = (p_x/2) x_d + o_x, y_w = (p_y/2) y_d + o_y, z_w = (f - n) z_d + n).
pub fn to_window(model: Model, v: &Vertex, viewport: Rect, depth_range: [f32; 2]) -> WindowVertex {
    let [xc, yc, zc, wc] = v.position;
    let ViewportScale {
        half_w,
        half_h,
        ox,
        oy,
        near: n,
        far: f,
    } = ViewportScale::of(viewport, depth_range);
    match model.driver() {
        // llvmpipe, zink and lavapipe share Mesa's draw module: fma(x * (1/w), scale, trans) in
        // binary32 (docs/drivers.md, "Depth conversion and interpolation").
        // wgpu's GL backend (llvmpipe under Vulkan rules): its vertex stage writes z as
        // 2 z - w, and GL's depth transformation takes z_d back to (f - n) / 2 z_d + (n + f) / 2.
        Some(Driver::Llvmpipe) if model.api == Api::Vulkan => {
            let inv_w = 1.0 / wc;
            let zd = (zc * 2.0 - wc) * inv_w;
            WindowVertex {
                x: (xc * inv_w).mul_add(half_w, ox) as f64,
                y: (yc * inv_w).mul_add(half_h, oy) as f64,
                z: zd.mul_add((f - n) * 0.5, (n + f) * 0.5) as f64,
                inv_w: inv_w as f64,
            }
        }
        Some(Driver::Llvmpipe | Driver::Zink | Driver::Lavapipe) => {
            let inv_w = 1.0 / wc;
            WindowVertex {
                x: (xc * inv_w).mul_add(half_w, ox) as f64,
                y: (yc * inv_w).mul_add(half_h, oy) as f64,
                z: (zc * inv_w).mul_add(f - n, n) as f64,
                inv_w: inv_w as f64,
            }
        }
        // softpipe: the same draw module without fused multiply-add.
        Some(Driver::Softpipe) => {
            let inv_w = 1.0 / wc;
            WindowVertex {
                x: (xc * inv_w * half_w + ox) as f64,
                y: (yc * inv_w * half_h + oy) as f64,
                z: (zc * inv_w * (f - n) + n) as f64,
                inv_w: inv_w as f64,
            }
        }
        // Spec: the real-valued transformation; its rounding is accounted for in rasterization.
        None => {
            let inv_w = 1.0 / wc as f64;
            WindowVertex {
                x: xc as f64 * inv_w * half_w as f64 + ox as f64,
                y: yc as f64 * inv_w * half_h as f64 + oy as f64,
                z: zc as f64 * inv_w * (f as f64 - n as f64) + n as f64,
                inv_w,
            }
        }
    }
}

/// The order in which a driver numbers a target's pixel rows. Drivers set up their attribute
/// planes in their own window coordinates, so the order decides how the planes round.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rows {
    /// Row 0 is GL's bottom row.
    BottomUp,
    /// Row 0 is GL's top row of a target `height` rows high.
    TopDown { height: u32 },
}

/// How a driver numbers the rows of a `height`-row target. Vulkan's framebuffer origin is the
/// upper left (Vulkan 1.3 §24.1; wgpu keeps it on its GL backend too, flipping clip y), and
/// Mesa's GL frontend keeps window-system buffers, the pbuffer included, top row first and
/// inverts the viewport for them (st_atom_viewport.c); FBO images are bottom row first. Measured:
/// llvmpipe's and zink's depth on the pbuffer matches planes set up top-down, bit for bit.
pub fn driver_rows(model: Model, default_framebuffer: bool, height: u32) -> Rows {
    if runs_top_down(model, default_framebuffer) {
        Rows::TopDown { height }
    } else {
        Rows::BottomUp
    }
}

/// Whether [`driver_rows`] runs top-down: Vulkan's images and GL's window-system buffers.
pub fn runs_top_down(model: Model, default_framebuffer: bool) -> bool {
    model.api == Api::Vulkan || default_framebuffer
}

/// Window y of `v` as a driver computes it when its rows run top-down: the viewport inverted,
/// `y' = y_d * (-p_y/2) + (height - o_y)` (GL 4.6 §13.8.1 with the origin at the top).
pub fn driver_window_y_top_down(model: Model, v: &Vertex, viewport: Rect, height: u32) -> f32 {
    let [_, yc, _, wc] = v.position;
    let half_h = viewport.height as f32 / 2.0;
    let translate = height as f32 - (viewport.y as f32 + half_h);
    let yd = yc * (1.0 / wc);
    match model.driver() {
        Some(Driver::Softpipe) => yd * -half_h + translate,
        _ => yd.mul_add(-half_h, translate),
    }
}

/// A vertex as rasterization receives it: its attributes, its window position (GL rows, y up)
/// and its window y in the rows the driver sets its planes up in ([`driver_rows`]).
#[derive(Debug, Clone)]
pub struct Corner<'a> {
    pub vertex: Cow<'a, Vertex>,
    pub window: WindowVertex,
    pub driver_y: f32,
}

impl<'a> Corner<'a> {
    /// Vertex `v` of a draw, transformed as `model` transforms it (GL 4.6 §13.8.1).
    pub fn of(
        model: Model,
        v: &'a Vertex,
        viewport: Rect,
        depth_range: [f32; 2],
        rows: Rows,
    ) -> Corner<'a> {
        let window = to_window(model, v, viewport, depth_range);
        let driver_y = match rows {
            Rows::BottomUp => window.y as f32,
            Rows::TopDown { height } => driver_window_y_top_down(model, v, viewport, height),
        };
        Corner {
            vertex: Cow::Borrowed(v),
            window,
            driver_y,
        }
    }
}

/// Relative accuracy of the floating-point operations that make a clipped vertex (GL 4.6
/// §2.3.4.1) times their number: the plane distances, the parameter, the interpolation, the
/// perspective division and the viewport transformation.
const CLIP_OPS: f64 = 8.0;

/// Where clipping cuts one edge of a triangle (GL 4.6 §13.7; Vulkan 1.3 "Primitive Clipping").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeClip {
    /// Window (x, y) of each end the clip volume cut off, in the edge's direction; `None` keeps
    /// the vertex.
    pub ends: [Option<[f64; 2]>; 2],
    /// How far from its real position a new end may land: half a 1/16 pixel of snapping
    /// (SUBPIXEL_BITS >= 4) plus the floating-point error of computing it (§2.3.4.1).
    pub slack: f64,
}

/// The part of edge `a` -> `b` inside the clip volume -w_c <= x_c, y_c <= w_c, 0 <= z_c <= w_c
/// (GL 4.6 §13.7, with glClipControl's ZERO_TO_ONE depth mode), in window coordinates of
/// `viewport`; `None` when the edge is not cut (wholly inside, or wholly outside, where it is
/// no edge of the clipped polygon and the original line still bounds the triangle). Both w_c
/// must be positive.
pub fn clip_edge(a: &Vertex, b: &Vertex, viewport: Rect) -> Option<EdgeClip> {
    let pa = a.position.map(|c| c as f64);
    let pb = b.position.map(|c| c as f64);
    // Signed distances to the six planes; inside where every one is >= 0.
    let planes = |p: [f64; 4]| {
        let [x, y, z, w] = p;
        [w + x, w - x, w + y, w - y, z, w - z]
    };
    let (da, db) = (planes(pa), planes(pb));
    let (mut enter, mut exit) = (0.0f64, 1.0f64);
    for k in 0..6 {
        match (da[k] < 0.0, db[k] < 0.0) {
            (true, true) => return None,
            (true, false) => enter = enter.max(da[k] / (da[k] - db[k])),
            (false, true) => exit = exit.min(da[k] / (da[k] - db[k])),
            (false, false) => {}
        }
    }
    if enter >= exit || (enter == 0.0 && exit == 1.0) {
        return None;
    }
    let half = [viewport.width as f64 / 2.0, viewport.height as f64 / 2.0];
    let centre = [viewport.x as f64 + half[0], viewport.y as f64 + half[1]];
    let window = |t: f64| {
        let p: [f64; 4] = [0, 1, 2, 3].map(|i| pa[i] + t * (pb[i] - pa[i]));
        [0, 1].map(|i| p[i] / p[3] * half[i] + centre[i])
    };
    let ends = [
        (enter > 0.0).then(|| window(enter)),
        (exit < 1.0).then(|| window(exit)),
    ];
    // The error of a computed end grows with the window coordinates it is computed from.
    let reach = [pa, pb]
        .iter()
        .flat_map(|p| [0, 1].map(|i| (p[i] / p[3] * half[i]).abs()))
        .fold(1.0f64, f64::max);
    Some(EdgeClip {
        ends,
        slack: crate::raster::MIN_SUBPIXEL_HALF_STEP
            + crate::interpolate::FLOAT_ACCURACY * CLIP_OPS * reach,
    })
}
