//! umbra's oracle: a scalar model of the GL per-fragment pipeline that predicts, for any scene,
//! every value the spec allows (spec mode) or the value a named driver produces (profiles).
//!
//! Files follow the pipeline in the spec's order.

pub mod model;
pub mod range;
pub mod rule;
pub mod store;

pub mod convert;
pub mod sampling;
pub mod blend;
pub mod blit;
pub mod mipmap;
