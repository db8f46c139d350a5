//! The root crate's integration tests, one binary (every test links wgpu and the harness; one
//! link instead of seven). Each module is one concern.

mod bench_blend;
mod cli;
mod common;
mod compare;
mod conformance;
mod cross_api;
mod fuzz;
mod known_flake;
mod known_signatures;
mod limits;
mod modelled_bugs;
mod progress;
mod properties;
mod provenance;
mod report_baseline;
mod report_durations;
mod report_html;
mod report_integrity;
mod report_repro;
mod report_results;
mod repro_c;
mod robustness;
mod run_parallel;
mod signature_batch;
mod stacks;
mod worker;
