//! The scissor test (GL 4.6 §14.9.2).

use umbra_cases::ir::Rect;

/// GL 4.6 §14.9.2: passes when left <= x < left + width and bottom <= y < bottom + height.
pub fn passes(scissor: Option<Rect>, x: i64, y: i64) -> bool {
    match scissor {
        None => true,
        Some(r) => {
            let (l, b) = (r.x as i64, r.y as i64);
            l <= x && x < l + r.width as i64 && b <= y && y < b + r.height as i64
        }
    }
}

/// The pixels of a `width` x `height` framebuffer that pass the scissor test, as the half-open
/// rectangle `[x0, x1) x [y0, y1)` (GL 4.6 §14.9.2, §17.4.3: clears are scissored too).
pub fn window(scissor: Option<Rect>, width: u32, height: u32) -> [u32; 4] {
    match scissor {
        None => [0, 0, width, height],
        Some(r) => {
            let clip = |start: i32, size: u32, limit: u32| {
                let lo = (start as i64).clamp(0, limit as i64);
                let hi = (start as i64 + size as i64).clamp(lo, limit as i64);
                (lo as u32, hi as u32)
            };
            let (x0, x1) = clip(r.x, r.width, width);
            let (y0, y1) = clip(r.y, r.height, height);
            [x0, y0, x1, y1]
        }
    }
}
