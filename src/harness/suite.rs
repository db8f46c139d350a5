//! The cases a conformance run executes: the built-in scenes and the corpus of minimized
//! failures (cases/corpus/*.ron), replayed forever.

use std::path::{Path, PathBuf};

use umbra_cases::ir::Scene;

/// One case of the suite.
#[derive(Debug, Clone)]
pub struct Case {
    pub scene: Scene,
    /// Where it came from: "built-in" or the corpus file.
    pub source: String,
}

/// The corpus directory of the workspace.
pub fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join("corpus")
}

/// Framebuffer size of the effect scenes in `cargo test` (small, fast on every stack).
pub const TEST_SIZE: u32 = 32;
/// Framebuffer size of the effect scenes in `cargo run` (for people to look at).
pub const PRESENTABLE_SIZE: u32 = 256;

/// Every built-in scene (the effect scenes at `effect_size`), then every corpus file (sorted by
/// name). A corpus file that does not load is an error naming it.
pub fn all(effect_size: u32) -> Result<Vec<Case>, String> {
    let mut cases: Vec<Case> = umbra_cases::scenes::all()
        .into_iter()
        .chain(umbra_cases::scenes::effects::all(effect_size))
        .map(|scene| Case {
            scene,
            source: "built-in".into(),
        })
        .collect();
    cases.extend(corpus(&corpus_dir())?);
    Ok(cases)
}

/// The scenes of a corpus directory (missing directory: none).
pub fn corpus(dir: &Path) -> Result<Vec<Case>, String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(vec![]);
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|f| {
            umbra_cases::load_file(&f)
                .map(|scene| Case {
                    scene,
                    source: f.display().to_string(),
                })
                .map_err(|e| e.to_string())
        })
        .collect()
}
