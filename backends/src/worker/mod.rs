//! Worker processes: one per driver stack (a driver is chosen by the environment when it is
//! loaded), serving scenes over stdin/stdout so that a crash or hang costs one case, not a run.

mod client;
mod interrupt;
mod protocol;
mod serve;

pub use client::{default_shader_cache_dir, CaseResult, Worker, WorkerOptions};
pub use interrupt::{signal_name, Interrupt, Interrupted};
pub use protocol::{read_frame, write_frame, Request, Response, MAX_FRAME_BYTES};
pub use serve::serve;
