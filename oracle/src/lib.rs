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

pub mod context;
pub mod memory;
pub mod framebuffer;
pub mod completeness;
pub mod transform;
pub mod raster;
pub mod interpolate;
pub mod scissor;
pub mod fragment;
pub mod stencil;
pub mod depth;
pub mod draw;
pub mod execute;
pub mod lint;
pub mod prediction;

pub use execute::{explain, predict};
pub use model::{Api, Driver, Mode, Model};
pub use prediction::Prediction;
pub mod verdict;
