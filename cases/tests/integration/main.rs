//! The cases crate's tests, one module per concern, in one binary.

mod classes;
mod conformance;
mod input_refusal;
mod load;
mod strategy;
