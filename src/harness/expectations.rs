//! Per-stack expectations: known driver bugs that turn a failure into ExpectedFail. Each entry
//! carries a short name, the signature of what the bug does, the minimized scene, the evidence
//! and the spec rule it breaks (expectations/<stack>.ron). A failure is excused when every part
//! of its signature is one a known entry of the stack has, in whatever scene it is met.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use umbra_backends::{BackendInfo, Stack};
use umbra_oracle::{Driver, DriverBug, Model};

use super::signature::{Observed, Part, Signature};

/// A known failure of one stack.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct KnownFailure {
    /// A short name reports use: `xfail (known: NAME)`; the scene's name when not given.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// The scene it was found in (a listed scene that passes is an unexpected pass).
    pub scene: String,
    /// The signature parts the bug produces (`signature::Part` as displayed). An entry without
    /// any excuses its own scene by name, whatever fails there (entries made before signatures).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub signature: Vec<String>,
    /// Where the driver profile models the bug, the modelled bug (`umbra_oracle::DriverBug` by
    /// name): a texel is then excused only when the profile also predicts it exactly, and a
    /// failure of any scene whose prediction conforms with the bug fixed is this bug
    /// ([`Expectations::modelled`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "bug_name",
        deserialize_with = "some_bug"
    )]
    pub model: Option<DriverBug>,
    /// The spec rule the driver breaks.
    pub rule: String,
    /// What was observed (pixel, expected, got).
    pub evidence: String,
    /// The minimized scene, relative to the workspace.
    pub minimized: String,
    /// The bug shows in `scene` only some of the time: after certain earlier cases in the same
    /// worker, or as the driver's threads happen to run (its minimized scene shows it alone,
    /// or in a fresh worker): there the scene passing, or failing as known, is a known flake,
    /// not an unexpected pass.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub intermittent: bool,
    /// The signature is what any fault of its stage would show (the texels simply keep an
    /// older value), too common to excuse elsewhere: the entry explains it only in `scene`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub scene_only: bool,
}

/// `model: "name"`, as the files write it (not `Some("name")`).
fn some_bug<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<DriverBug>, D::Error> {
    DriverBug::deserialize(d).map(Some)
}

/// Writes `model` as [`some_bug`] reads it (never called for `None`, which is skipped).
fn bug_name<S: serde::Serializer>(bug: &Option<DriverBug>, s: S) -> Result<S::Ok, S::Error> {
    match bug {
        Some(bug) => bug.serialize(s),
        None => s.serialize_none(),
    }
}

/// A scene where the stack's driver profile is known not to match the driver bit for bit yet:
/// an open profile finding, listed so that a new one (or one that went away) fails the tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KnownProfileFinding {
    pub scene: String,
    /// The first differing texel, as the run reported it.
    pub evidence: String,
}

/// The driver an expectations file was made on, as its backend reported it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MadeOn {
    /// GL_RENDERER / adapter name.
    pub renderer: String,
    /// GL_VERSION / the adapter's driver info.
    pub version: String,
    /// The API version it reports (Vulkan's `apiVersion`, GL_VERSION's number); files made
    /// before it was recorded have none, and then it is not compared.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub api_version: String,
}

impl MadeOn {
    /// The driver `info` reports.
    pub fn of(info: &BackendInfo) -> MadeOn {
        MadeOn {
            renderer: info.renderer.clone(),
            version: info.version.clone(),
            api_version: info.api_version.clone(),
        }
    }
}

/// The expectations of one stack.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Expectations {
    /// The driver the file was made on; a run on another one says so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub made_on: Option<MadeOn>,
    #[serde(default)]
    pub known_failures: Vec<KnownFailure>,
    #[serde(default)]
    pub known_profile_findings: Vec<KnownProfileFinding>,
}

impl KnownFailure {
    /// The name reports use.
    pub fn display_name(&self) -> &str {
        if self.name.is_empty() {
            &self.scene
        } else {
            &self.name
        }
    }
}

/// The channels of a listed part of the same head as `part` (`Some("")` for a part without
/// channels that is `part`), `None` for another part.
fn listed_channels<'a>(listed: &'a str, part: &Part) -> Option<&'a str> {
    match listed.rsplit_once(" [") {
        Some((head, channels)) if head == part.head() => channels.strip_suffix(']'),
        None if listed == part.to_string() => Some(""),
        _ => None,
    }
}

fn covers(listed: &str, channels: &str) -> bool {
    channels.chars().all(|c| listed.contains(c))
}

impl Expectations {
    /// The entry listed for this scene name (the first), whatever its signature.
    pub fn is_known(&self, scene: &str) -> Option<&KnownFailure> {
        self.known_failures.iter().find(|k| k.scene == scene)
    }

    /// The known entries that together explain every part of `signature`, a failure of
    /// `scene`: the whole failure by an entry of this scene without a signature (it names the
    /// scene, so it is the scene's own bug, even where another bug's signature would cover the
    /// parts), else each part by an entry that has it (any scene). Empty when some part is
    /// explained by none: a failure that is not (only) a known bug.
    pub fn excusing(&self, scene: &str, signature: &Signature) -> Vec<&KnownFailure> {
        let own = self
            .known_failures
            .iter()
            .find(|k| k.scene == scene && k.signature.is_empty());
        if let Some(k) = own {
            return vec![k];
        }
        let mut by: Vec<&KnownFailure> = Vec::new();
        for observed in &signature.parts {
            match self.bug_explaining(scene, observed) {
                Some(k) if by.iter().any(|b| std::ptr::eq(*b, k)) => {}
                Some(k) => by.push(k),
                None => {
                    by.clear();
                    break;
                }
            }
        }
        by
    }

    /// The first entry of the known bug that explains `observed`, a part of a failure of
    /// `scene`: one bug is every entry of its name that applies to the scene (a `scene_only`
    /// entry applies to its own), and the channels of its parts of one head are those of all
    /// its entries; where an entry says the bug is modelled, the profile must predict the
    /// part's texels.
    fn bug_explaining(&self, scene: &str, observed: &Observed) -> Option<&KnownFailure> {
        let part = &observed.part;
        let applies = |k: &&KnownFailure| !k.scene_only || k.scene == scene;
        self.known_failures.iter().filter(applies).find(|k| {
            let bug = || {
                self.known_failures
                    .iter()
                    .filter(applies)
                    .filter(|o| o.display_name() == k.display_name())
            };
            let listed: Vec<&str> = bug()
                .flat_map(|o| o.signature.iter().filter_map(|s| listed_channels(s, part)))
                .collect();
            let listed = !listed.is_empty() && covers(&listed.concat(), &part.channels);
            let modelled = bug().any(|o| o.model.is_some());
            listed && (!modelled || observed.profile_predicts)
        })
    }

    /// The modelled bugs the entries name, each once.
    pub fn modelled_bugs(&self) -> Vec<DriverBug> {
        modelled_bugs_of(std::slice::from_ref(self))
    }

    /// The known bugs that are `bugs` (a failure traced to them, attribution.rs): for each,
    /// the first entry of every name that gives it as its model. Empty when some bug has no
    /// entry.
    pub fn modelled(&self, bugs: &[DriverBug]) -> Vec<&KnownFailure> {
        let mut by: Vec<&KnownFailure> = Vec::new();
        for bug in bugs {
            let mut entries = self
                .known_failures
                .iter()
                .filter(|k| k.model == Some(*bug))
                .peekable();
            if entries.peek().is_none() {
                return vec![];
            }
            for k in entries {
                if !by.iter().any(|b| b.display_name() == k.display_name()) {
                    by.push(k);
                }
            }
        }
        by
    }

    pub fn is_known_profile_finding(&self, scene: &str) -> bool {
        self.known_profile_findings.iter().any(|k| k.scene == scene)
    }

    /// A note when the file was made on another driver than the one `info` reports.
    pub fn other_driver(&self, stack: &Stack, info: &BackendInfo) -> Option<String> {
        let made = self.made_on.as_ref()?;
        let other_api = !made.api_version.is_empty() && made.api_version != info.api_version;
        (made.renderer != info.renderer || made.version != info.version || other_api).then(|| {
            format!(
                "{}: expectations {} were made on {}, this run is on {}",
                stack.name(),
                path(stack).display(),
                driver_text(&made.renderer, &made.version, &made.api_version),
                driver_text(&info.renderer, &info.version, &info.api_version)
            )
        })
    }
}

/// `RENDERER (VERSION, API version V)`, without the parts a driver did not report.
fn driver_text(renderer: &str, version: &str, api_version: &str) -> String {
    let api = (!api_version.is_empty()).then(|| format!("API version {api_version}"));
    let parts: Vec<String> = [(!version.is_empty()).then(|| version.to_string()), api]
        .into_iter()
        .flatten()
        .collect();
    if parts.is_empty() {
        renderer.to_string()
    } else {
        format!("{renderer} ({})", parts.join(", "))
    }
}

/// The modelled bugs any of `files` names, each once.
pub fn modelled_bugs_of(files: &[Expectations]) -> Vec<DriverBug> {
    let mut bugs: Vec<DriverBug> = Vec::new();
    let named = files.iter().flat_map(|f| &f.known_failures);
    for bug in named.filter_map(|k| k.model) {
        if !bugs.contains(&bug) {
            bugs.push(bug);
        }
    }
    bugs
}

/// The stack's expectations file: its own, or `expectations/<stack>.ron`.
pub fn path(stack: &Stack) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    match &stack.expectations {
        Some(p) => root.join(p),
        None => root
            .join("expectations")
            .join(format!("{}.ron", stack.name())),
    }
}

/// Loads the stack's expectations; a missing file means no known failures, unless the stack
/// names its file.
pub fn load(stack: &Stack) -> Result<Expectations, String> {
    let p = path(stack);
    match std::fs::read_to_string(&p) {
        Err(e) if stack.expectations.is_some() => Err(format!(
            "{}: its expectations file {}: {e}",
            stack.name(),
            p.display()
        )),
        Err(_) => Ok(Expectations::default()),
        Ok(text) => {
            let known: Expectations = ron::from_str(&text).map_err(|e| {
                format!(
                    "{}:{}:{}: {}",
                    p.display(),
                    e.span.start.line,
                    e.span.start.col,
                    e.code
                )
            })?;
            modelled_by_the_profile(&known, stack).map_err(|e| format!("{}: {e}", p.display()))?;
            Ok(known)
        }
    }
}

/// Every modelled bug the entries name is one the stack's profile models.
fn modelled_by_the_profile(known: &Expectations, stack: &Stack) -> Result<(), String> {
    let profile = super::stacks::profile_model(stack);
    for k in &known.known_failures {
        let Some(bug) = k.model else { continue };
        unmodelled(bug, profile).map_or(Ok(()), |why| {
            Err(format!("known failure {}: model: {why}", k.display_name()))
        })?;
    }
    Ok(())
}

/// Why `bug` cannot be named for a stack judged by `profile` (`None` when it can): the models
/// it has, or that there is none.
pub fn unmodelled(bug: DriverBug, profile: Option<Model>) -> Option<String> {
    let Some(model) = profile else {
        return Some(format!("{bug}: the stack has no driver profile"));
    };
    if model.is_spec() {
        return Some(format!("{bug}: spec mode models no driver bug"));
    }
    if bug.modelled_by(model) {
        return None;
    }
    let modelled: Vec<&str> = DriverBug::of(model).map(|b| b.name()).collect();
    Some(format!(
        "{bug}: not a bug the {} profile models (it models {})",
        super::stacks::profile_name(profile),
        modelled.join(", ")
    ))
}

/// The expectations of every built-in stack judged by `driver`'s profile: a profile models
/// its driver's bugs, so their known failures are its own too.
pub fn of_profile(driver: Driver) -> Result<Vec<Expectations>, String> {
    Stack::builtins()
        .into_iter()
        .filter(|s| super::stacks::profile_model(s).and_then(|m| m.driver()) == Some(driver))
        .map(|s| load(&s))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file naming a modelled bug its stack's profile does not model is refused, with the
    /// file and the entry; one it does model loads.
    #[test]
    fn an_entry_names_a_bug_its_stacks_profile_models() {
        let dir = std::env::temp_dir().join(format!("umbra-expect-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let file = dir.join("stack.ron");
        let entry = |bug: &str| {
            format!(
                "(known_failures: [(name: \"n\", scene: \"s\", model: \"{bug}\", rule: \"r\", \
                 evidence: \"e\", minimized: \"m\")])"
            )
        };
        let stack = Stack {
            expectations: Some(file.display().to_string()),
            ..Stack::gl_softpipe()
        };
        std::fs::write(&file, entry("softpipe-tile-cache")).unwrap_or_else(|e| panic!("{e}"));
        let known = load(&stack).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(known.modelled_bugs(), vec![DriverBug::SoftpipeTileCache]);
        std::fs::write(&file, entry("gallivm-draw-shortcut")).unwrap_or_else(|e| panic!("{e}"));
        let e = load(&stack).expect_err("softpipe does not model the draw shortcut");
        assert!(
            e.contains("stack.ron")
                && e.contains("known failure n: model: gallivm-draw-shortcut: not a bug the softpipe profile models"),
            "{e}"
        );
        std::fs::write(&file, entry("no-such-bug")).unwrap_or_else(|e| panic!("{e}"));
        let e = load(&stack).expect_err("an unknown name");
        assert!(
            e.contains("stack.ron:1:") && e.contains("gallivm-draw-shortcut"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
