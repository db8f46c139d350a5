//! umbra's oracle: a scalar model of the GL per-fragment pipeline that predicts, for any scene,
//! every value the spec allows (spec mode) or the value a named driver produces (profiles).
//!
//! Files follow the pipeline in the spec's order.

pub mod model;
pub mod range;
pub mod rule;
pub mod store;

pub mod blend;
pub mod blend_memo;
pub mod blit;
pub mod clip;
pub mod convert;
pub mod mipmap;
pub mod sampling;

pub mod completeness;
pub mod constant_latch;
pub mod context;
pub mod depth;
pub mod draw;
pub mod driver_bug;
pub mod errors;
pub mod execute;
pub mod footprint;
pub mod fragment;
pub mod framebuffer;
pub mod interpolate;
pub mod limits;
pub mod lint;
pub mod memory;
pub mod outcome;
pub mod prediction;
pub mod raster;
pub mod scissor;
pub mod shared_edge;
mod span;
mod stage;
pub mod stencil;
pub mod tile_cache;
pub mod trace;
pub mod transform;
pub mod worlds;

pub use driver_bug::{DriverBug, DriverBugs};
pub use execute::{
    explain, explain_pixels, explain_pixels_within, explain_within, predict, predict_within,
};
pub use limits::{Limits, Refusal};
pub use model::{Api, Driver, Mode, Model};
pub use prediction::Prediction;
pub mod verdict;
