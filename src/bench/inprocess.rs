//! The in-process half of the benchmark, run in a child process per stack (a process holds one
//! driver): the backend called directly, cold then warm, and for GL the bare replay of the
//! same recorded calls on the same context.

use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use umbra_backends::gl::{digest, GlBackend, Tape};
use umbra_backends::{Backend, Kind, Outcome, Stack};
use umbra_cases::ir::Scene;

use super::progress;

/// What the child measured, in seconds (totals over the scenes of a pass).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct InProcess {
    pub renderer: String,
    /// Context (or device) creation.
    pub open_s: f64,
    pub ran: usize,
    pub unsupported: usize,
    /// One reason a scene was unsupported, for the report.
    pub unsupported_example: Option<String>,
    /// First pass over every scene (new state combinations, programs, pipelines).
    pub cold_s: f64,
    /// Best of the warm rounds over the scenes that ran.
    pub warm_s: f64,
    pub bare: Option<Bare>,
}

/// The bare replay of the GL calls of the scenes that ran.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Bare {
    /// Best round, queries not issued.
    pub bare_s: f64,
    /// Best round, queries (glGetError, framebuffer status, read-back bindings) issued too.
    pub bare_queries_s: f64,
    /// GL calls in all tapes, and how many of them are queries.
    pub calls: usize,
    pub queries: usize,
    /// glReadPixels replayed, and how many read other bytes than the recorded run.
    pub reads: usize,
    pub read_mismatches: usize,
}

/// Runs the in-process measurement of `stack` over `scenes` and writes it as RON to `out`.
pub fn child(stack: &Stack, scenes: &[Scene], rounds: usize, out: &Path) -> Result<(), String> {
    let result = if stack.kind == Kind::Gl {
        gl(stack, scenes, rounds)?
    } else {
        any(stack, scenes, rounds)?
    };
    let text = ron::to_string(&result).map_err(|e| format!("encoding the result: {e}"))?;
    std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))
}

fn time<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = Instant::now();
    let v = f();
    (v, start.elapsed().as_secs_f64())
}

/// Runs every scene once; returns the indices of those that ran.
fn cold(
    backend: &mut dyn Backend,
    scenes: &[Scene],
    result: &mut InProcess,
    label: &str,
) -> Vec<usize> {
    let bar = progress::bar(scenes.len(), label);
    let mut ran = Vec::new();
    let start = Instant::now();
    for (i, s) in scenes.iter().enumerate() {
        match backend.run(s) {
            Outcome::Ran(_) => ran.push(i),
            Outcome::Unsupported(why) => {
                result.unsupported += 1;
                result.unsupported_example.get_or_insert(why);
            }
        }
        bar.inc(1);
    }
    result.cold_s = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    result.ran = ran.len();
    ran
}

fn warm_round(backend: &mut dyn Backend, scenes: &[Scene], ran: &[usize]) -> f64 {
    time(|| {
        for &i in ran {
            std::hint::black_box(backend.run(&scenes[i]));
        }
    })
    .1
}

fn gl(stack: &Stack, scenes: &[Scene], rounds: usize) -> Result<InProcess, String> {
    let (backend, open_s) = time(|| GlBackend::open(stack));
    let mut backend = backend?;
    let mut result = InProcess {
        renderer: backend.info().renderer.clone(),
        open_s,
        ..InProcess::default()
    };
    let ran = cold(&mut backend, scenes, &mut result, "cold pass");
    let tapes: Vec<Tape> = ran
        .iter()
        .map(|&i| backend.run_recorded(&scenes[i]).1)
        .collect();
    let mut bare = Bare {
        calls: tapes.iter().map(|t| t.calls.len()).sum(),
        queries: tapes.iter().map(|t| t.queries()).sum(),
        ..Bare::default()
    };
    let uniform = tapes
        .windows(2)
        .all(|w| (w[0].width, w[0].height) == (w[1].width, w[1].height));
    // A bare program keeps its surface current: when every scene has one size, it is made
    // current once; the backend's own make_current per case stays in its time.
    if let (true, Some(t)) = (uniform, tapes.first()) {
        backend.make_current(t.width, t.height)?;
    }
    // The three paths run case by case, interleaved, in an order rotated per case and round, so
    // that the machine's drift (a shared VM) falls on all three alike. What a replay reads is
    // dropped at once, as the backend drops its decoded images.
    let mut best = [f64::INFINITY; 3];
    let bar = progress::bar(
        rounds * tapes.len(),
        "warm rounds (backend, bare, bare+queries)",
    );
    for round in 0..rounds {
        let mut total = [0.0f64; 3];
        for (k, (t, &i)) in tapes.iter().zip(&ran).enumerate() {
            for j in 0..3 {
                let path = (j + k + round) % 3;
                let start = Instant::now();
                match path {
                    0 => {
                        std::hint::black_box(backend.run(&scenes[i]));
                    }
                    _ => {
                        if !uniform {
                            backend.make_current(t.width, t.height)?;
                        }
                        std::hint::black_box(backend.replay(t, path == 2)?);
                    }
                }
                total[path] += start.elapsed().as_secs_f64();
            }
            bar.inc(1);
        }
        for (b, t) in best.iter_mut().zip(total) {
            *b = b.min(t);
        }
    }
    result.warm_s = best[0];
    bare.bare_s = best[1];
    bare.bare_queries_s = best[2];
    bar.finish_and_clear();
    // Untimed: the bare replay reads what the recorded run read.
    for t in &tapes {
        backend.make_current(t.width, t.height)?;
        let got: Vec<u64> = backend
            .replay(t, false)?
            .iter()
            .map(|b| digest(b))
            .collect();
        let want = t.read_digests();
        bare.reads += want.len();
        bare.read_mismatches +=
            want.iter().zip(&got).filter(|(a, b)| a != b).count() + want.len().abs_diff(got.len());
    }
    result.bare = Some(bare);
    Ok(result)
}

fn any(stack: &Stack, scenes: &[Scene], rounds: usize) -> Result<InProcess, String> {
    let (backend, open_s) = time(|| umbra_backends::open(stack));
    let mut backend = backend?;
    let mut result = InProcess {
        renderer: backend.info().renderer.clone(),
        open_s,
        ..InProcess::default()
    };
    let ran = cold(backend.as_mut(), scenes, &mut result, "cold pass");
    result.warm_s = f64::INFINITY;
    let bar = progress::bar(rounds, "warm rounds");
    for _ in 0..rounds {
        result.warm_s = result
            .warm_s
            .min(warm_round(backend.as_mut(), scenes, &ran));
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(result)
}
