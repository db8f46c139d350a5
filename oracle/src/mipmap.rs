//! glGenerateMipmap (GL 4.6 §8.14.4).
//!
//! Spec mode: level `l` is derived from level `l - 1` (dimensions halved, floored, at least
//! one) by a filter the spec leaves open ("no particular filter algorithm is required, though a
//! box filter is recommended"), so each texel may hold any value in the hull of its parent
//! footprint (Rule::MipmapFilter); parent and child share the format, so the hull is taken on
//! raw values. The footprint of texel `x` of a level `w` wide under a parent `pw` wide is
//! parent texels `floor(x * pw / w) ..= ceil((x + 1) * pw / w) - 1` (the box it covers; 2
//! texels, or 3 for an odd parent).
//!
//! Profiles: Mesa's st_generate_mipmap uses util_gen_mipmap, a LINEAR blit of the whole parent
//! level onto the whole child level, so the profile is blit.rs's LINEAR profile level by level
//! (measured on llvmpipe and softpipe for 4x4, 5x3, 7x5, 3x1 and 6x6 RGBA8: see
//! oracle/tests/mipmap.rs). Lavapipe (wgpu has no mipmap generation): the backend must use the
//! blit emulation of blit.rs, level by level, and the profile assumes it.

use crate::blit::blit;
use crate::model::Model;
use crate::range::Rgba;
use crate::rule::{Rule, Rules};
use crate::sampling::hull4;
use crate::store::{Plane, Texel};
use umbra_cases::ir::Filter;

/// Recomputes levels `1..` of `levels` from level 0.
pub fn generate(model: Model, levels: &mut [Plane]) -> Rules {
    let mut rules = Rules::NONE;
    for l in 1..levels.len() {
        let (head, tail) = levels.split_at_mut(l);
        let parent = &head[l - 1];
        let child = &mut tail[0];
        rules = rules.union(if model.is_spec() {
            spec_level(parent, child)
        } else {
            let src = [0, 0, parent.width as i32, parent.height as i32];
            let dst = [0, 0, child.width as i32, child.height as i32];
            blit(model, parent, src, child, dst, Filter::Linear, None)
        });
    }
    rules
}

/// Parent texels `[lo, hi]` under child texel `i < child` on an axis (module docs); `hi` is at
/// most `parent - 1` as `(i + 1) * parent / child <= parent`.
pub fn footprint(i: u32, parent: u32, child: u32) -> (u32, u32) {
    let (i, p, c) = (i as u64, parent as u64, child as u64);
    let lo = i * p / c;
    let hi = ((i + 1) * p).div_ceil(c) - 1;
    (lo as u32, hi as u32)
}

/// One level in spec mode: the hull of each footprint. Parent and child share a format and
/// decoding is monotone, so the hull of the raw values is the raw hull of the values: no
/// conversion is needed (or allowed to widen it further).
fn spec_level(parent: &Plane, child: &mut Plane) -> Rules {
    let mut rules = Rules::NONE;
    for y in 0..child.height {
        if crate::limits::out_of_time() {
            break;
        }
        for x in 0..child.width {
            let fx = footprint(x, parent.width, child.width);
            let fy = footprint(y, parent.height, child.height);
            let mut hull: Option<Rgba> = None;
            let mut r = Rules::NONE;
            for py in fy.0..=fy.1 {
                for px in fx.0..=fx.1 {
                    let t = parent.texel(px, py);
                    r = r.union(t.rules);
                    let v = t.hull();
                    hull = Some(hull.map_or(v, |h| hull4(h, v)));
                }
            }
            let Some(raw) = hull else { continue };
            if !raw.iter().all(|c| c.is_exact()) {
                r = r.with(Rule::MipmapFilter);
            }
            let mut t = Texel::exact(raw);
            t.rules = r;
            rules = rules.union(r);
            *child.texel_mut(x, y) = t;
        }
    }
    rules
}
