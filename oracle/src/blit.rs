//! glBlitFramebuffer (GL 4.6 §18.3.1). STUB: signatures fixed; bodies to be written.

use umbra_cases::ir::{Filter, Rect};

use crate::model::Model;
use crate::rule::Rules;
use crate::store::Plane;

/// Copies `src_rect` of `src` to `dst_rect` of `dst` (rectangles `[x0, y0, x1, y1]`, reversed
/// allowed) with `filter`, converting formats (colour) and honouring `scissor`. Planes are of the
/// same aspect; the caller has already checked the blit is valid (GL errors are predicted
/// elsewhere).
pub fn blit(
    model: Model,
    src: &Plane,
    src_rect: [i32; 4],
    dst: &mut Plane,
    dst_rect: [i32; 4],
    filter: Filter,
    scissor: Option<Rect>,
) -> Rules {
    let _ = (model, src, src_rect, dst, dst_rect, filter, scissor);
    unimplemented!("blit::blit")
}
