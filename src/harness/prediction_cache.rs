//! Predictions shared within a run, so that a scene is predicted once per model: every GL stack
//! is judged against the same GL spec prediction of a scene, every Vulkan stack against the
//! same Vulkan one, and a stack with a driver profile against the profile prediction its
//! self-check column made. Keyed by the scene's serialized form (its hash, then the text
//! itself, so two scenes never share an entry), the model and the limits; memory-bounded, the
//! oldest entries dropped first.

use std::collections::hash_map::DefaultHasher;
use std::collections::{HashMap, VecDeque};
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex};

use umbra_cases::ir::Scene;
use umbra_oracle::store::Texel;
use umbra_oracle::{predict_within, Limits, Model, Prediction, Refusal};

/// Bytes of predictions the cache holds at most (about 1000 predictions of the benchmark's
/// 64x64 scenes); an entry over a quarter of it is not kept.
pub const DEFAULT_CAP_BYTES: usize = 1 << 30;

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Key {
    scene: u64,
    model: Model,
    max_memory: u64,
    timeout: Option<std::time::Duration>,
}

struct Entry {
    /// The serialized scene, compared on every hit.
    text: String,
    prediction: Arc<Prediction>,
    bytes: usize,
}

/// The cache: entries, their age order and their bytes.
pub struct PredictionCache {
    cap: usize,
    bytes: usize,
    entries: HashMap<Key, Entry>,
    order: VecDeque<Key>,
}

static CACHE: Mutex<Option<PredictionCache>> = Mutex::new(None);

/// What a prediction holds, roughly: its read-back texels and its scene text.
fn size_of(p: &Prediction, text: &str) -> usize {
    let texels: usize = p.readbacks.iter().map(|r| r.plane.held()).sum();
    texels * std::mem::size_of::<Texel>() + text.len() + std::mem::size_of::<Prediction>()
}

impl PredictionCache {
    pub fn new(cap: usize) -> PredictionCache {
        PredictionCache {
            cap,
            bytes: 0,
            entries: HashMap::new(),
            order: VecDeque::new(),
        }
    }

    fn get(&self, key: &Key, text: &str) -> Option<Arc<Prediction>> {
        self.entries
            .get(key)
            .filter(|e| e.text == text)
            .map(|e| e.prediction.clone())
    }

    fn insert(&mut self, key: Key, text: String, prediction: Arc<Prediction>) {
        let bytes = size_of(&prediction, &text);
        if bytes > self.cap / 4 {
            return;
        }
        if let Some(old) = self.entries.remove(&key) {
            self.bytes -= old.bytes;
            self.order.retain(|k| *k != key);
        }
        while self.bytes + bytes > self.cap {
            let Some(oldest) = self.order.pop_front() else {
                break;
            };
            if let Some(e) = self.entries.remove(&oldest) {
                self.bytes -= e.bytes;
            }
        }
        self.bytes += bytes;
        self.order.push_back(key);
        self.entries.insert(
            key,
            Entry {
                text,
                prediction,
                bytes,
            },
        );
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// Entries held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// Sets the process's cache to hold at most `cap` bytes, emptying it (0: no caching).
pub fn reset(cap: usize) {
    if let Ok(mut c) = CACHE.lock() {
        *c = Some(PredictionCache::new(cap));
    }
}

/// A scene as the cache knows it: its serialized form and that text's hash, made once for
/// each lookup of the scene's predictions.
pub struct SceneText {
    text: String,
    hash: u64,
}

impl SceneText {
    pub fn of(scene: &Scene) -> SceneText {
        let text = umbra_cases::to_ron(scene);
        let mut h = DefaultHasher::new();
        text.hash(&mut h);
        SceneText {
            hash: h.finish(),
            text,
        }
    }
}

/// The prediction of `scene` under `model` within `limits`: the one made before for the same
/// scene text, model and limits, or a new one (kept unless it was refused). The lock is not
/// held while predicting.
pub fn prediction(scene: &Scene, model: Model, limits: Limits) -> Result<Arc<Prediction>, Refusal> {
    prediction_of(scene, &SceneText::of(scene), model, limits)
}

fn key(text: &SceneText, model: Model, limits: Limits) -> Key {
    Key {
        scene: text.hash,
        model,
        max_memory: limits.max_memory,
        timeout: limits.timeout,
    }
}

/// The prediction of the scene of `text` under `model` within `limits`, if one was made before
/// and is held.
pub fn cached(text: &SceneText, model: Model, limits: Limits) -> Option<Arc<Prediction>> {
    let key = key(text, model, limits);
    CACHE.lock().ok().and_then(|mut c| {
        c.get_or_insert_with(|| PredictionCache::new(DEFAULT_CAP_BYTES))
            .get(&key, &text.text)
    })
}

/// [`prediction`] with the scene's text made by the caller (`text` must be `scene`'s).
pub fn prediction_of(
    scene: &Scene,
    text: &SceneText,
    model: Model,
    limits: Limits,
) -> Result<Arc<Prediction>, Refusal> {
    if let Some(p) = cached(text, model, limits) {
        return Ok(p);
    }
    let key = key(text, model, limits);
    let p = Arc::new(predict_within(scene, model, limits)?);
    if let Ok(mut c) = CACHE.lock() {
        c.get_or_insert_with(|| PredictionCache::new(DEFAULT_CAP_BYTES))
            .insert(key, text.text.clone(), p.clone());
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(scene: u64) -> Key {
        Key {
            scene,
            model: Model::GL_SPEC,
            max_memory: 1,
            timeout: None,
        }
    }

    fn empty() -> Arc<Prediction> {
        Arc::new(Prediction::default())
    }

    #[test]
    fn an_entry_is_found_only_with_its_own_text() {
        let mut c = PredictionCache::new(1 << 20);
        c.insert(key(1), "a".into(), empty());
        assert!(c.get(&key(1), "a").is_some());
        assert!(c.get(&key(1), "b").is_none(), "same hash, other scene");
        assert!(c.get(&key(2), "a").is_none());
    }

    #[test]
    fn a_scene_is_predicted_once_per_model_and_limits() {
        let scene = umbra_cases::strategy::generate(17, 1).remove(0);
        let vulkan = Model::spec(umbra_oracle::Api::Vulkan);
        let get = |m, l| prediction(&scene, m, l).unwrap_or_else(|r| panic!("{r}"));
        let first = get(Model::GL_SPEC, Limits::NONE);
        assert!(Arc::ptr_eq(&first, &get(Model::GL_SPEC, Limits::NONE)));
        let other_limits = Limits {
            max_memory: 1 << 40,
            ..Limits::NONE
        };
        assert!(!Arc::ptr_eq(&first, &get(Model::GL_SPEC, other_limits)));
        assert!(!Arc::ptr_eq(&first, &get(vulkan, Limits::NONE)));
        let fresh = umbra_oracle::predict(&scene, Model::GL_SPEC);
        assert_eq!(first.readbacks.len(), fresh.readbacks.len());
        for (a, b) in first.readbacks.iter().zip(&fresh.readbacks) {
            assert_eq!(a.plane, b.plane, "command {}", a.command);
        }
    }

    #[test]
    fn the_oldest_entries_go_first_when_over_the_cap() {
        let one = size_of(&Prediction::default(), "a");
        let mut c = PredictionCache::new(4 * one);
        for k in 0..6 {
            c.insert(key(k), "a".into(), empty());
        }
        assert_eq!(c.len(), 4);
        assert!(c.bytes() <= 4 * one);
        assert!(c.get(&key(0), "a").is_none() && c.get(&key(1), "a").is_none());
        assert!((2..6).all(|k| c.get(&key(k), "a").is_some()));
    }
}
