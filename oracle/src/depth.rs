//! The depth buffer test (GL 4.6 §17.3.4) on values the spec may leave open.

use umbra_cases::ir::CompareFunc;

use crate::range::Range;
use crate::stencil::compare_values;

/// What a depth test can do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Pass,
    Fail,
    /// The spec allows either.
    Either,
}

/// GL 4.6 §17.3.4: `incoming func stored`, on raw stored-format values. `same_origin` is the
/// invariance rule (GL 4.6 Appendix A): the same geometry under the same state produced both
/// values, so they are equal whatever they are.
pub fn test(func: CompareFunc, incoming: Range, stored: Range, same_origin: bool) -> Outcome {
    if same_origin {
        return from_bool(compare_values(func, 0, 0));
    }
    let outcomes = [
        (incoming.lo, stored.hi),
        (incoming.hi, stored.lo),
        (incoming.lo, stored.lo),
        (incoming.hi, stored.hi),
    ];
    let mut pass = false;
    let mut fail = false;
    for (a, b) in outcomes {
        if compare_values(func, a, b) {
            pass = true;
        } else {
            fail = true;
        }
    }
    // Equality is possible whenever the ranges overlap.
    let overlap = incoming.lo <= stored.hi && stored.lo <= incoming.hi;
    if overlap {
        if compare_values(func, 0, 0) {
            pass = true;
        } else {
            fail = true;
        }
    }
    match (pass, fail) {
        (true, false) => Outcome::Pass,
        (false, true) => Outcome::Fail,
        _ => Outcome::Either,
    }
}

fn from_bool(b: bool) -> Outcome {
    if b {
        Outcome::Pass
    } else {
        Outcome::Fail
    }
}
