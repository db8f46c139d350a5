//! glGenerateMipmap (GL 4.6 §8.14.4). STUB: signatures fixed; bodies to be written.

use crate::model::Model;
use crate::rule::Rules;
use crate::store::Plane;

/// Recomputes levels `1..` of `levels` from level 0.
pub fn generate(model: Model, levels: &mut [Plane]) -> Rules {
    let _ = (model, levels);
    unimplemented!("mipmap::generate")
}
