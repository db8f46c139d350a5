//! Format conversion between shader values and stored values (GL 4.6 §2.3.5, §8.24, §17.3.8).
//! STUB: signatures fixed; bodies to be written.

use umbra_cases::ir::Format;

use crate::model::Model;
use crate::range::{Range, Rgba};
use crate::rule::Rules;

/// Converts a fragment colour (reals, unclamped) to the raw stored values of `format`, as a
/// write with blending disabled does (GL 4.6 §17.3.8); channels the format lacks are 0.
pub fn encode_color(model: Model, format: Format, value: Rgba) -> (Rgba, Rules) {
    let _ = (model, format, value);
    unimplemented!("convert::encode_color")
}

/// Converts raw stored colour values to the reals that blending and sampling see; missing
/// channels read as g = b = 0, a = 1 (GL 4.6 §15.2.1 / Table 15.1).
pub fn decode_color(format: Format, raw: Rgba) -> Rgba {
    let _ = (format, raw);
    unimplemented!("convert::decode_color")
}

/// Converts window depth (already clamped to [0, 1]) to the raw stored depth of `format`.
pub fn encode_depth(model: Model, format: Format, z: Range) -> (Range, Rules) {
    let _ = (model, format, z);
    unimplemented!("convert::encode_depth")
}

/// Converts raw stored depth to its value in [0, 1].
pub fn decode_depth(format: Format, raw: Range) -> Range {
    let _ = (format, raw);
    unimplemented!("convert::decode_depth")
}
