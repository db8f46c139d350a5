//! Digests of the oracle's predictions, per model, to show that a change leaves every prediction
//! unchanged: the built-in scenes (effects at 64x64), the corpus and `--generated N` scenes of
//! seed 1, under GL and Vulkan spec mode and all four profiles, with explain traces at a few
//! pixels. Run it on two builds and compare the lines.
//!
//! `cargo run --release -p umbra-oracle --example digest -- [--generated N] [--corpus DIR]
//! [--per-scene MODEL] [--values-only]`; `--per-scene` prints one scene's prediction digest a
//! line under that model (a name below), to find the scenes a change moved; `--values-only`
//! leaves the texels' rules out, to show that a change moved rules and no value.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::PathBuf;

use umbra_cases::ir::Scene;
use umbra_oracle::{explain, predict, Api, Driver, Model, Prediction};

/// Pixels traced in every scene (clipped to nothing where the scene is smaller).
const TRACED: [(u32, u32); 3] = [(0, 0), (3, 2), (31, 17)];

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("spec-gl", Model::GL_SPEC),
        ("spec-vulkan", Model::spec(Api::Vulkan)),
        ("llvmpipe", Model::profile(Driver::Llvmpipe)),
        ("softpipe", Model::profile(Driver::Softpipe)),
        ("zink", Model::profile(Driver::Zink)),
        ("lavapipe", Model::profile(Driver::Lavapipe)),
    ]
}

/// Hashes what the prediction says: read-backs texel by texel (values, origins, and rules
/// unless `values_only`), diagnostics and lints. Not the trace (see [`hash_trace`]) nor the
/// peak texel count.
fn hash_prediction(p: &Prediction, values_only: bool, h: &mut DefaultHasher) {
    for r in &p.readbacks {
        (
            r.command,
            format!("{:?} {:?}", r.buffer, r.format),
            r.optional,
        )
            .hash(h);
        (r.plane.width, r.plane.height, r.plane.held()).hash(h);
        for t in r.plane.iter() {
            if !values_only {
                t.rules.0.hash(h);
            }
            t.alternatives.len().hash(h);
            for s in &t.alternatives {
                s.origin.0.hash(h);
                for c in s.value {
                    (c.lo.to_bits(), c.hi.to_bits()).hash(h);
                }
            }
        }
    }
    format!("{:?}", p.diagnostics).hash(h);
    format!("{:?}", p.lints).hash(h);
}

fn hash_trace(p: &Prediction, h: &mut DefaultHasher) {
    for e in &p.trace {
        (e.command, &e.text).hash(h);
    }
}

fn scenes(generated: usize, corpus: &PathBuf) -> Result<Vec<Scene>, String> {
    let mut out = umbra_cases::scenes::all();
    out.extend(umbra_cases::scenes::effects::all(64));
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus)
        .map_err(|e| format!("{}: {e}", corpus.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    for f in files {
        out.push(umbra_cases::load_file(&f).map_err(|e| format!("{}: {e}", f.display()))?);
    }
    out.extend(umbra_cases::strategy::generate(1, generated));
    Ok(out)
}

fn main() -> Result<(), String> {
    let mut generated = 1000;
    let mut corpus = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/corpus"));
    let mut per_scene = None;
    let mut values_only = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--generated" => {
                generated = args
                    .next()
                    .and_then(|n| n.parse().ok())
                    .ok_or("--generated needs a count")?
            }
            "--corpus" => corpus = args.next().ok_or("--corpus needs a directory")?.into(),
            "--per-scene" => {
                let name = args.next().ok_or("--per-scene needs a model")?;
                let model = models().into_iter().find(|(n, _)| *n == name);
                per_scene = Some(model.ok_or(format!("--per-scene: no model {name}"))?.1);
            }
            "--values-only" => values_only = true,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    let scenes = scenes(generated, &corpus)?;
    println!("scenes {}", scenes.len());
    if let Some(model) = per_scene {
        for s in &scenes {
            let mut h = DefaultHasher::new();
            hash_prediction(&predict(s, model), values_only, &mut h);
            println!("{} {:016x}", s.name, h.finish());
        }
        return Ok(());
    }
    for (name, model) in models() {
        let (mut pred, mut trace, mut peak) = (
            DefaultHasher::new(),
            DefaultHasher::new(),
            DefaultHasher::new(),
        );
        for s in &scenes {
            let p = predict(s, model);
            hash_prediction(&p, values_only, &mut pred);
            p.peak_texels.hash(&mut peak);
            for (x, y) in TRACED {
                let e = explain(s, model, x, y);
                hash_prediction(&e, values_only, &mut pred);
                hash_trace(&e, &mut trace);
            }
        }
        println!(
            "{name:12} prediction {:016x} trace {:016x} peak {:016x}",
            pred.finish(),
            trace.finish(),
            peak.finish()
        );
    }
    Ok(())
}
