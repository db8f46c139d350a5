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
