//! `umbra explain`: every fragment that reaches one pixel of a scene, in words, and what each
//! read-back allows there and why.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use umbra_oracle::{DriverBug, DriverBugs, Model};

use crate::cli::Outcome;

/// The explain command's arguments.
#[derive(Debug, Args)]
pub struct ExplainArgs {
    pub file: PathBuf,
    /// The pixel, "x,y".
    #[arg(long)]
    pub pixel: String,
    /// spec, or a driver profile: llvmpipe, softpipe, zink, lavapipe.
    #[arg(long, default_value = "spec")]
    pub model: String,
    /// A driver bug the profile models, predicted as fixed: what the driver would give without
    /// it (names: docs/drivers.md, "Modelled driver bugs"); repeatable.
    #[arg(long = "fix", value_name = "BUG")]
    pub fix: Vec<String>,
    #[command(flatten)]
    pub oracle: crate::harness::judge::OracleArgs,
}

/// The bugs `--fix` names, each one the profile of `model` models.
fn fixed_bugs(model: Model, names: &[String]) -> Result<DriverBugs, String> {
    names
        .iter()
        .map(|name| {
            let bug = DriverBug::try_from(name.clone()).map_err(|e| format!("--fix: {e}"))?;
            match crate::harness::expectations::unmodelled(bug, Some(model)) {
                Some(why) => Err(format!("--fix {why}")),
                None => Ok(bug),
            }
        })
        .collect()
}

/// Prints the trace of the pixel under the model, the allowed values of every read-back there
/// and the scene's lints.
pub fn explain_command(args: ExplainArgs) -> Outcome {
    let scene = umbra_cases::load_file(&args.file).map_err(|e| e.to_string())?;
    let pixel = &args.pixel;
    let (x, y) = pixel
        .split_once(',')
        .and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)))
        .ok_or_else(|| format!("--pixel '{pixel}' is not 'x,y'"))?;
    let model = Model::from_name(&args.model).ok_or_else(|| {
        format!(
            "--model '{}' is not one of {}",
            args.model,
            Model::NAMES.join(", ")
        )
    })?;
    let model = model.fixing(fixed_bugs(model, &args.fix)?);
    let fb = scene.default_framebuffer;
    args.oracle.apply();
    let limits = crate::harness::judge::oracle_limits();
    let p = umbra_oracle::explain_within(&scene, model, x, y, limits)
        .map_err(|r| format!("{}: {r}", args.file.display()))?;
    let inside = |w: u32, h: u32| x < w && y < h;
    if !inside(fb.width, fb.height)
        && !p
            .readbacks
            .iter()
            .any(|r| inside(r.plane.width, r.plane.height))
    {
        return Err(format!(
            "{}: pixel {x},{y} is outside the {}x{} framebuffer and every read-back",
            args.file.display(),
            fb.width,
            fb.height
        ));
    }
    for e in &p.trace {
        println!("command {}: {}", e.command, e.text);
    }
    for r in &p.readbacks {
        if x < r.plane.width && y < r.plane.height {
            let t = r.plane.texel(x, y);
            let values: Vec<String> = t
                .alternatives
                .iter()
                .map(|s| umbra_oracle::draw::show4(s.value))
                .collect();
            println!(
                "read-back at command {} ({:?}): {}",
                r.command,
                r.buffer,
                values.join(" or ")
            );
            for rule in t.rules.iter() {
                println!("  open because {}", rule.describe());
            }
        }
    }
    for l in &p.lints {
        println!("lint: {l}");
    }
    Ok(ExitCode::SUCCESS)
}
