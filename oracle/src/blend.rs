//! Blending (GL 4.6 §17.3.6) and the colour write that ends the per-fragment pipeline.
//! STUB: signatures fixed; bodies to be written.

use umbra_cases::ir::{BlendState, Format};

use crate::model::Model;
use crate::range::Rgba;
use crate::rule::Rules;

/// The raw value stored in a `format` texel holding `dst_raw` when a fragment of colour `src`
/// (shader output, unclamped reals) is written with `state` (blending disabled: converted as is)
/// and blend constant `constant` (as given to glBlendColor, unclamped). Colour masks are applied
/// by the caller.
pub fn output(
    model: Model,
    format: Format,
    state: &BlendState,
    src: Rgba,
    dst_raw: Rgba,
    constant: [f32; 4],
) -> (Rgba, Rules) {
    let _ = (model, format, state, src, dst_raw, constant);
    unimplemented!("blend::output")
}
