//! A standing robustness check of umbra itself: seeded malformed and extreme scene files
//! (truncations, byte flips, unknown fields, huge sizes, every format in every format slot)
//! go through loading, validation, prediction and the C emitter with no panic, within a
//! memory budget, and every refusal names the file and a position or field. The scene files
//! that found umbra's own input defects are kept in cases/robustness/ and checked one by one.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Duration;

use umbra_cases::ir::Format;
use umbra_cases::{parse, LoadError};
use umbra_oracle::Model;
use umbra_oracle::{predict_within, Limits, Refusal};

const FILE: &str = "mutant.ron";
/// Mutants per seed file, and the seed of their stream.
const MUTANTS_PER_FILE: usize = 40;
const SEED: u64 = 0x0b5e_55ed;
/// What one mutant may use: well under this machine's memory with the tests running beside
/// (mutants are small scenes; one made huge is refused by its footprint, not run).
const LIMITS: Limits = Limits {
    max_memory: 256 << 20,
    timeout: Some(Duration::from_secs(2)),
};
/// umbra's default budget for one prediction.
const DEFAULT_LIMITS: Limits = Limits {
    max_memory: umbra::harness::judge::DEFAULT_MAX_SCENE_MEMORY,
    timeout: Some(umbra::harness::judge::DEFAULT_ORACLE_TIMEOUT),
};

fn robustness_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/robustness")
}

/// The scene files mutated: the corpus and the kept robustness cases.
fn seed_files() -> Vec<(String, String)> {
    let mut files = Vec::new();
    for dir in [umbra::harness::suite::corpus_dir(), robustness_dir()] {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        entries.sort();
        for p in entries {
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            files.push((p.display().to_string(), text));
        }
    }
    assert!(files.len() > 10, "{files:?}");
    files
}

/// xorshift64*: a reproducible stream of choices.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One mutant of `text`, by the kind `kind % 5`.
fn mutate(text: &str, kind: usize, s: &mut Stream) -> String {
    let bytes = text.as_bytes();
    let at = s.below(bytes.len());
    let cut = |i: usize| {
        (0..=i)
            .rev()
            .find(|&i| text.is_char_boundary(i))
            .unwrap_or(0)
    };
    match kind % 5 {
        // Truncated anywhere.
        0 => text[..cut(at)].to_string(),
        // One byte replaced by any byte (the result may not be UTF-8).
        1 => {
            let mut b = bytes.to_vec();
            b[at] = s.next() as u8;
            String::from_utf8_lossy(&b).into_owned()
        }
        // An unknown field after an opening parenthesis.
        2 => match text[cut(at)..].find('(') {
            Some(i) => {
                let p = cut(at) + i + 1;
                format!("{}bogus_field: 1, {}", &text[..p], &text[p..])
            }
            None => format!("(bogus_field: 1, {text}"),
        },
        // A size or coordinate made huge, negative or extreme.
        3 => {
            let huge = [
                "4096",
                "65536",
                "-1",
                "2147483647",
                "-2147483648",
                "1e39",
                "NaN",
            ];
            let numbers: Vec<usize> = text
                .char_indices()
                .filter(|(i, c)| {
                    c.is_ascii_digit() && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_digit())
                })
                .map(|(i, _)| i)
                .collect();
            if numbers.is_empty() {
                return text.to_string();
            }
            let i = numbers[s.below(numbers.len())];
            let end = text[i..]
                .find(|c: char| !c.is_ascii_digit() && c != '.')
                .map_or(text.len(), |e| i + e);
            format!(
                "{}{}{}",
                &text[..i],
                huge[s.below(huge.len())],
                &text[end..]
            )
        }
        // Every format name replaced by another one.
        _ => {
            let names: Vec<String> = Format::ALL.iter().map(|f| format!("{f:?}")).collect();
            let mut out = text.to_string();
            for n in &names {
                if out.contains(&format!("format: {n}")) {
                    let other = &names[s.below(names.len())];
                    out = out.replace(&format!("format: {n}"), &format!("format: {other}"));
                }
            }
            out
        }
    }
}

/// A refusal names the file, and a line and column or a field path.
fn names_file_and_place(e: &LoadError) -> bool {
    match e {
        LoadError::Syntax { file, line, .. } => file == FILE && *line > 0,
        LoadError::Invalid { file, path, .. } => file == FILE && !path.is_empty(),
        LoadError::Io { .. } => false,
    }
}

#[test]
fn malformed_and_extreme_scenes_are_refused_or_predicted_without_a_panic() {
    let mut s = Stream(SEED);
    let (mut refused, mut predicted, mut too_big) = (0, 0, 0);
    let mut problems = Vec::new();
    for (origin, text) in seed_files() {
        for k in 0..MUTANTS_PER_FILE {
            let mutant = mutate(&text, k, &mut s);
            let case = format!("{origin} mutant {k}");
            let scene = match catch_unwind(|| parse(&mutant, FILE)) {
                Err(_) => {
                    problems.push(format!("{case}: parse panicked"));
                    continue;
                }
                Ok(Err(e)) => {
                    refused += 1;
                    if !names_file_and_place(&e) {
                        problems.push(format!("{case}: refusal without file and place: {e}"));
                    }
                    continue;
                }
                Ok(Ok(scene)) => scene,
            };
            match catch_unwind(AssertUnwindSafe(|| {
                predict_within(&scene, Model::GL_SPEC, LIMITS)
            })) {
                Err(_) => problems.push(format!("{case}: the oracle panicked")),
                Ok(Err(Refusal::TooBig { .. })) => too_big += 1,
                Ok(Err(Refusal::TimedOut { .. })) => {}
                Ok(Ok(_)) => {
                    predicted += 1;
                    // The emitter predicts it again, under umbra's own (larger) budget.
                    if catch_unwind(AssertUnwindSafe(|| umbra::repro::emit(&scene))).is_err() {
                        problems.push(format!("{case}: the C emitter panicked"));
                    }
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The stream reaches every outcome.
    assert!(
        refused > 100 && predicted > 50,
        "refused {refused}, predicted {predicted}, too big {too_big}"
    );
}

fn load(name: &str) -> Result<umbra_cases::ir::Scene, LoadError> {
    umbra_cases::load_file(&robustness_dir().join(name))
}

fn refusal(name: &str) -> String {
    match load(name) {
        Ok(_) => panic!("{name} was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_scenes_that_found_input_defects_are_refused_naming_the_field() {
    let cases = [
        (
            "dof-reads-stencil8.ron",
            "commands[0].Draw.program.color: texture 0 is Stencil8",
        ),
        (
            "misspelt-stencil-op.ron",
            ":5:48: Unexpected field named `dppas`",
        ),
        (
            "misspelt-top-level-field.ron",
            ":5:5: Unexpected field named `texturez`",
        ),
        (
            "blit-most-negative-coordinate.ron",
            "commands[0].Blit.src: [-2147483648",
        ),
    ];
    for (name, want) in cases {
        let e = refusal(name);
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
}

#[test]
fn the_scenes_that_found_unbounded_work_stay_within_the_limits() {
    assert!(load("byte-order-mark.ron").is_ok(), "a BOM is accepted");
    let big = load("big-default-framebuffer.ron").expect("loads");
    let p =
        predict_within(&big, Model::GL_SPEC, DEFAULT_LIMITS).expect("within the default budget");
    assert!(p.peak_texels <= 2 * 4096 * 4096, "{}", p.peak_texels);
    for name in ["many-renderbuffers.ron", "blit-4x4-to-4096-rgba32f.ron"] {
        let scene = load(name).expect("loads");
        match predict_within(&scene, Model::GL_SPEC, DEFAULT_LIMITS) {
            Err(e @ Refusal::TooBig { .. }) => assert!(e.to_string().contains("may need"), "{e}"),
            other => panic!("{name}: {:?}", other.map(|_| "predicted")),
        }
    }
    // With memory to spare, the blit is bounded by time instead.
    let blit = load("blit-4x4-to-4096-rgba32f.ron").expect("loads");
    let quick = Limits {
        max_memory: u64::MAX,
        timeout: Some(Duration::from_millis(1)),
    };
    assert!(matches!(
        predict_within(&blit, Model::GL_SPEC, quick),
        Err(Refusal::TimedOut { .. })
    ));
}
