//! The backends crate's integration tests, one binary: a module per subject. The GL tests run
//! each driver stack in a child process of this binary (see `gl_support`).

mod gl_smoke;
mod gl_support;
mod gl_tape;
mod wgpu_blit;
mod wgpu_programs;
mod wgpu_render;
mod wgpu_support;
mod worker;
