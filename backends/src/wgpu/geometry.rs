//! GL's lower-left window coordinates against wgpu's top-left framebuffer coordinates, and the
//! facing of a draw's triangles.
//!
//! Clip coordinates are passed through unchanged: WebGPU's NDC has y up like GL and maps y = +1
//! to framebuffer row 0, which is GL's top row. Reading back with rows reversed therefore gives
//! GL's image, and a rectangle at GL row y of height h lies at wgpu row `H - y - h`.

use umbra_cases::ir::{Draw, Rect};

/// A GL rectangle in a framebuffer `height` rows high, as wgpu's (x, y, w, h) with top-left y.
pub fn gl_rect_to_wgpu(r: Rect, height: u32) -> [i64; 4] {
    [
        r.x as i64,
        height as i64 - r.y as i64 - r.height as i64,
        r.width as i64,
        r.height as i64,
    ]
}

/// wgpu viewport arguments for a converted rectangle and depth range.
pub fn viewport(r: [i64; 4], near: f32, far: f32) -> [f32; 6] {
    [
        r[0] as f32,
        r[1] as f32,
        r[2] as f32,
        r[3] as f32,
        near,
        far,
    ]
}

/// The scissor rectangle in wgpu coordinates clipped to the `w` x `h` attachments, or `None`
/// when nothing of the attachments survives.
pub fn scissor_rect(scissor: Option<Rect>, w: u32, h: u32) -> Option<[u32; 4]> {
    let r = match scissor {
        None => [0, 0, w as i64, h as i64],
        Some(s) => gl_rect_to_wgpu(s, h),
    };
    intersect(r, [0, 0, w as i64, h as i64])
}

/// Intersection of two (x, y, w, h) rectangles, `None` when empty.
pub fn intersect(a: [i64; 4], b: [i64; 4]) -> Option<[u32; 4]> {
    let x0 = a[0].max(b[0]);
    let y0 = a[1].max(b[1]);
    let x1 = (a[0] + a[2]).min(b[0] + b[2]);
    let y1 = (a[1] + a[3]).min(b[1] + b[3]);
    (x1 > x0 && y1 > y0).then(|| [x0 as u32, y0 as u32, (x1 - x0) as u32, (y1 - y0) as u32])
}

/// Whether the draw has front-facing and back-facing triangles (GL 4.6 §14.6.1: the sign of
/// the area in window coordinates, which with a positive viewport scale is the sign in NDC).
/// A triangle with a vertex at w <= 0 may be clipped into either, so it counts as both.
pub fn faces(d: &Draw, ccw_is_front: bool) -> (bool, bool) {
    let (mut front, mut back) = (false, false);
    for t in d.vertices.chunks_exact(3) {
        if t.iter().any(|v| v.position[3] <= 0.0) {
            return (true, true);
        }
        let p: Vec<[f64; 2]> = t
            .iter()
            .map(|v| {
                let w = v.position[3] as f64;
                [v.position[0] as f64 / w, v.position[1] as f64 / w]
            })
            .collect();
        let area =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        if area == 0.0 {
            continue;
        }
        if (area > 0.0) == ccw_is_front {
            front = true;
        } else {
            back = true;
        }
    }
    (front, back)
}
