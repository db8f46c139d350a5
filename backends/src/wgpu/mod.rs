//! wgpu 30 on Vulkan (lavapipe) and on wgpu's GL backend: each IR command becomes wgpu work
//! that presents its result as GL would (rows bottom-up, GL facing, GL rectangles).
//!
//! Files (named as in the GL backend where they do the same job): `device` (adapter,
//! capabilities), `formats` (IR formats), `resources` (images), `target` (framebuffers and
//! completeness), `conv` (IR state to wgpu pipeline state), `geometry` (y
//! flip, facing), `shader`/`programs` (WGSL), `pipeline` (cache), `pass` (encoding), `run` (one
//! scene's run, shared by the command modules), `commands` (the command loop), `draw`, `clear`,
//! `blit`, `mipmap`, `readback`.

mod blit;
mod blit_stencil;
mod clear;
mod commands;
mod conv;
mod device;
mod draw;
mod formats;
mod geometry;
mod mipmap;
mod pass;
mod pipeline;
mod programs;
mod readback;
mod resources;
mod run;
mod shader;
mod target;

use std::time::Duration;

use umbra_cases::gl_state::GlState;
use umbra_cases::ir::Scene;

use crate::{Backend, BackendInfo, Outcome, Stack};

pub use pipeline::CacheStats;

/// A wgpu device and the pipelines it has built so far.
pub struct WgpuBackend {
    gpu: device::Gpu,
    cache: pipeline::Cache,
    samplers: run::Samplers,
}

/// Opens a wgpu device on `stack`.
pub fn open(stack: &Stack) -> Result<Box<dyn Backend>, String> {
    Ok(Box::new(WgpuBackend::open(stack)?))
}

impl WgpuBackend {
    /// Opens a wgpu device on `stack` (of kind Vulkan or WgpuGl).
    pub fn open(stack: &Stack) -> Result<WgpuBackend, String> {
        let gpu = device::open(stack)?;
        let samplers = run::Samplers::new(&gpu.device);
        gpu.device.on_uncaptured_error(std::sync::Arc::new(|e| {
            eprintln!("umbra wgpu: uncaptured error: {e}");
        }));
        Ok(WgpuBackend {
            gpu,
            cache: pipeline::Cache::default(),
            samplers,
        })
    }

    /// Pipeline cache counters: pipelines created and reused, and the time each took.
    pub fn cache_stats(&self) -> CacheStats {
        self.cache.stats
    }

    /// Mean time to create a pipeline and to find a cached one.
    pub fn pipeline_costs(&self) -> (Duration, Duration) {
        let s = self.cache.stats;
        (s.create_time / s.created.max(1), s.hit_time / s.hits.max(1))
    }
}

impl Backend for WgpuBackend {
    fn info(&self) -> &BackendInfo {
        &self.gpu.info
    }

    fn run(&mut self, scene: &Scene) -> Outcome {
        let res = match resources::Resources::new(&self.gpu, scene) {
            Ok(r) => r,
            Err(e) => return Outcome::Unsupported(e),
        };
        let r = run::Run {
            gpu: &self.gpu,
            cache: &mut self.cache,
            samplers: &self.samplers,
            scene,
            res,
            st: GlState::new(scene),
            out: Default::default(),
            index: 0,
            pending: Default::default(),
        };
        match r.all() {
            Ok(out) => Outcome::Ran(out),
            Err(e) => Outcome::Unsupported(e),
        }
    }
}
