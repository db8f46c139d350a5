//! `umbra bench --fuzz`: fuzz throughput per backend — generated cases judged per second (the
//! spec verdict and the bit-exact profile comparison, through the worker) on new state (a fresh
//! worker and an empty Mesa shader cache: every pipeline is new) and warm (the same cases again)
//! — and the time to minimize a failure (proptest shrinking, then the domain minimizer). On a
//! stack, failures are counted without its expectations file (known bugs and profile findings
//! are what there is to minimize); the fault backends are the oracle with one injected fault.

use std::path::Path;
use std::time::Instant;

use umbra_backends::worker::{Worker, WorkerOptions};
use umbra_backends::Stack;

use crate::fuzz::fault::Fault;
use crate::fuzz::{case_ids, minimize_generated, Backend};
use crate::harness::stack_defs;

/// Failures minimized per backend (minimizing costs seconds each).
pub const MINIMIZED: usize = 3;

/// The figures of one backend.
#[derive(Debug, Clone, Default)]
pub struct FuzzRow {
    pub backend: String,
    pub cases: usize,
    /// Seconds for all cases, first pass (new state) and second pass (warm).
    pub new_state_s: f64,
    pub warm_s: f64,
    /// Cases breaking a property (without expectations), and the seconds each of the first
    /// [`MINIMIZED`] took to minimize, with its commands before and after.
    pub failing: usize,
    pub minimized: Vec<(f64, usize, usize)>,
    pub missing: Option<String>,
}

fn open(exe: &Path, name: &str) -> Result<Backend, String> {
    if let Some(f) = Fault::from_name(name) {
        return Ok(Backend::Fault(f));
    }
    let stack = stack_defs::from_arg(name)?;
    let worker = Worker::spawn(exe, stack, WorkerOptions::default())?;
    Ok(Backend::from_worker(worker, exe)?.without_expectations())
}

/// Measures `cases` cases of `seed` on each stack of `stacks` and on every fault backend.
pub fn run(exe: &Path, stacks: &[Stack], cases: usize, seed: u64) -> Result<Vec<FuzzRow>, String> {
    // New state must be new on disk too: the workers get an empty shader cache.
    let cache = super::fresh_cache("fuzz")?;
    std::env::set_var("MESA_SHADER_CACHE_DIR", &cache);
    let ids = case_ids(&[], cases, seed);
    let names: Vec<&str> = stacks
        .iter()
        .map(|s| s.name())
        .chain(Fault::ALL.iter().map(|f| f.name()))
        .collect();
    let mut rows = Vec::new();
    for name in names {
        eprintln!("umbra bench --fuzz: {name}");
        let mut row = FuzzRow {
            backend: name.to_string(),
            cases,
            ..FuzzRow::default()
        };
        let mut backend = match open(exe, name) {
            Ok(b) => b,
            Err(e) => {
                row.missing = Some(e);
                rows.push(row);
                continue;
            }
        };
        let scenes: Vec<_> = ids
            .iter()
            .map(|id| {
                umbra_cases::strategy::named(
                    &umbra_cases::strategy::ValueTree::current(&*umbra_cases::strategy::plan_tree(
                        &id.key,
                    )),
                    &id.name,
                )
            })
            .collect();
        let mut failing = Vec::new();
        for pass in 0..2 {
            let started = Instant::now();
            for (id, scene) in ids.iter().zip(&scenes) {
                let r = backend.run(scene);
                if pass == 0 && backend.broken(&r).is_some() {
                    failing.push(id.clone());
                }
            }
            let s = started.elapsed().as_secs_f64();
            if pass == 0 {
                row.new_state_s = s;
            } else {
                row.warm_s = s;
            }
        }
        row.failing = failing.len();
        for id in failing.iter().take(MINIMIZED) {
            if let Some(f) = minimize_generated(&mut backend, id) {
                row.minimized.push((
                    f.minimize_time.as_secs_f64(),
                    f.original.commands.len(),
                    f.minimized.commands.len(),
                ));
            }
        }
        rows.push(row);
    }
    Ok(rows)
}

/// The rows as a Markdown table.
pub fn table(rows: &[FuzzRow]) -> String {
    let mut t = String::from(
        "| backend | cases | new-state c/s | warm c/s | failing (no expectations) | time to minimize (s, commands before -> after) |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        if let Some(m) = &r.missing {
            t.push_str(&format!(
                "| {} | – | – | – | – | not available: {m} |\n",
                r.backend
            ));
            continue;
        }
        let per_s = |s: f64| if s > 0.0 { r.cases as f64 / s } else { 0.0 };
        let minimized: Vec<String> = r
            .minimized
            .iter()
            .map(|(s, a, b)| format!("{s:.1} ({a} -> {b})"))
            .collect();
        t.push_str(&format!(
            "| {} | {} | {:.0} | {:.0} | {} | {} |\n",
            r.backend,
            r.cases,
            per_s(r.new_state_s),
            per_s(r.warm_s),
            r.failing,
            if minimized.is_empty() {
                "–".to_string()
            } else {
                minimized.join(", ")
            }
        ));
    }
    t
}
