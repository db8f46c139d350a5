//! The oracle's time per case over the benchmark's scenes (1000 generated 64x64 scenes of seed
//! 1), per model, best of a few rounds: a quick look at what `umbra bench` reports as "oracle
//! ms", without building the GPU backends. `--effects`: the lecture's effect scenes at 64x64
//! instead, with each scene's time; `--each`: each scene's time whatever the scenes (the slow
//! ones are where the time goes); `--scene NAME` (repeatable): only those scenes (to profile one).
//!
//! `cargo run --release -p umbra-oracle --example timing -- [--cases N] [--rounds R] [--effects]
//! [--each] [--scene NAME]... [MODEL...]`

use std::time::Instant;

use umbra_oracle::{predict, Api, Model};

fn model(name: &str) -> Option<Model> {
    match name {
        "spec-vulkan" => Some(Model::spec(Api::Vulkan)),
        other => Model::from_name(other),
    }
}

fn main() -> Result<(), String> {
    let (mut cases, mut rounds, mut names) = (1000, 3, Vec::new());
    let (mut effects, mut each) = (false, false);
    let mut only = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut number = |what: &str| -> Result<usize, String> {
            args.next()
                .and_then(|n| n.parse().ok())
                .ok_or(format!("{what} needs a count"))
        };
        match a.as_str() {
            "--cases" => cases = number("--cases")?,
            "--rounds" => rounds = number("--rounds")?,
            "--effects" => effects = true,
            "--each" => each = true,
            "--scene" => only.push(args.next().ok_or("--scene needs a name")?),
            _ => names.push(a),
        }
    }
    if names.is_empty() {
        names = vec!["spec".into(), "llvmpipe".into()];
    }
    let mut scenes = if effects {
        umbra_cases::scenes::effects::all(64)
    } else {
        umbra_cases::strategy::generate(1, cases)
    };
    if !only.is_empty() {
        scenes.retain(|s| only.contains(&s.name));
    }
    let mut total = 0.0;
    for name in &names {
        let m = model(name).ok_or(format!("unknown model {name}"))?;
        let mut best = f64::INFINITY;
        for _ in 0..rounds.max(1) {
            let start = Instant::now();
            for s in &scenes {
                std::hint::black_box(predict(s, m));
            }
            best = best.min(start.elapsed().as_secs_f64());
        }
        let ms = best * 1e3 / scenes.len() as f64;
        total += ms;
        println!("{name:12} {ms:.4} ms per case");
        if effects || each {
            for s in &scenes {
                let start = Instant::now();
                std::hint::black_box(predict(s, m));
                let ms = start.elapsed().as_secs_f64() * 1e3;
                println!("  {:48} {ms:.2} ms", s.name);
            }
        }
    }
    println!("{:12} {total:.4} ms per case", "total");
    Ok(())
}
