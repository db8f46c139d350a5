//! Every widening names its rule: over the suite, the lecture's effects, the corpus and
//! generated scenes, under spec mode (GL and Vulkan) and every profile, a read-back texel that
//! holds more than one value names at least one rule that allows it (rule.rs). A stage that
//! widens a value and drops the reason fails here.

use std::path::PathBuf;

use umbra_cases::ir::Scene;
use umbra_oracle::{predict, Api, Model};

use crate::sweep::DRIVERS;

/// Generated scenes of seed 1 swept, after the fixed ones.
const GENERATED: usize = 200;

fn scenes() -> Vec<Scene> {
    let corpus = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/corpus"));
    let mut out = umbra_cases::scenes::all();
    out.extend(umbra_cases::scenes::effects::all(64));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&corpus)
        .expect("the corpus directory")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    for f in files {
        out.push(umbra_cases::load_file(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display())));
    }
    out.extend(umbra_cases::strategy::generate(1, GENERATED));
    out
}

#[test]
fn every_open_read_back_texel_names_a_rule() {
    let vulkan = Model::spec(Api::Vulkan);
    let models: Vec<Model> = [Model::GL_SPEC, vulkan]
        .into_iter()
        .chain(DRIVERS.map(Model::profile))
        .collect();
    let scenes = scenes();
    let mut open = 0;
    let mut unnamed = Vec::new();
    for model in models {
        for s in &scenes {
            let p = predict(s, model);
            for r in &p.readbacks {
                for (i, t) in r.plane.iter().enumerate() {
                    if t.is_exact() {
                        continue;
                    }
                    open += 1;
                    if t.rules.is_empty() {
                        let (x, y) = (i as u32 % r.plane.width, i as u32 / r.plane.width);
                        unnamed.push(format!(
                            "{} under {model:?}: read-back of command {} at ({x}, {y}): {t:?}",
                            s.name, r.command
                        ));
                        break;
                    }
                }
            }
        }
    }
    assert!(open > 0, "no open texel anywhere: the sweep checks nothing");
    assert!(unnamed.is_empty(), "{}", unnamed.join("\n"));
}
