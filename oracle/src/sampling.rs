//! Texture sampling (GL 4.6 §8.14-§8.15): textureLod with NEAREST or LINEAR, CLAMP_TO_EDGE, and
//! texelFetch. STUB: signatures fixed; bodies to be written.

use umbra_cases::ir::Filter;

use crate::model::Model;
use crate::range::{Range, Rgba};
use crate::rule::Rules;
use crate::store::Plane;

/// `textureLod(level, coord, _)` on the colour or depth plane `level`: the value as reals
/// (colour decoded; depth as (d, 0, 0, 1)).
pub fn sample(model: Model, level: &Plane, coord: [Range; 2], filter: Filter) -> (Rgba, Rules) {
    let _ = (model, level, coord, filter);
    unimplemented!("sampling::sample")
}

/// `texelFetch(level, (x, y))` with the coordinates clamped to the plane, as reals.
pub fn fetch(level: &Plane, x: i64, y: i64) -> Rgba {
    let _ = (level, x, y);
    unimplemented!("sampling::fetch")
}
