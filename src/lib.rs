//! umbra's harness: runs the suite's scenes on the oracle and on every driver stack, judges
//! each result against the spec and the stack's driver profile, and reports.

pub mod bench;
pub mod fuzz;
pub mod harness;
pub mod repro;
