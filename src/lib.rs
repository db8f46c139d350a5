//! umbra's harness: runs the suite's scenes on the oracle and on every driver stack, judges
//! each result against the spec and the stack's driver profile, and reports.

pub mod bench;
pub mod cli;
pub mod compare;
pub mod explain;
pub mod fuzz;
pub mod harness;
pub mod refresh;
pub mod report;
pub mod repro;
pub mod run;
pub mod worker;
