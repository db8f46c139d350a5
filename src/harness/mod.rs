//! The conformance run: suite -> (oracle | workers) -> verdicts -> matrix and report.

pub mod expectations;
pub mod html;
pub mod images;
pub mod judge;
pub mod junit;
pub mod matrix;
pub mod refresh;
pub mod report;
pub mod run;
pub mod stacks;
pub mod suite;
