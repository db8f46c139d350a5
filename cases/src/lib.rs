//! umbra's cases: the scene IR, scene files, and the scenes built from the lecture.

pub mod conformance;
pub mod gl_state;
pub mod ir;
pub mod limits;
pub mod load;
pub mod scenes;
pub mod strategy;
pub mod validate;

pub use load::{load_file, load_reader, parse, to_ron, LoadError};
