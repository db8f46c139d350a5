//! Framebuffers whose completeness is implementation-dependent (GL 4.6 §9.4.2: separate depth
//! and stencil images, optional colour formats). A framebuffer's status is fixed for the scene
//! (its attachments never change), so every command on it happens or none does: the oracle
//! predicts the scene once per combination of such statuses (a "world"), and an implementation
//! must match one world, the statuses it reports at each bind included. Images reached
//! otherwise — attached elsewhere, sampled, written by a blit from it — stay correlated with
//! the reads through the framebuffer itself.

use umbra_cases::ir::{Command, FramebufferRef, FramebufferStatus, Scene};

use crate::completeness;
use crate::model::Model;
use crate::prediction::{ExpectedDiagnostics, Prediction};
use crate::rule::Rule;

/// Most framebuffers decided by worlds (2^n runs); any further one is widened per command
/// instead (execute.rs `when_ready`).
pub const MAX_DECIDED: usize = 3;

/// Which framebuffers a run assumes complete (`true`) or incomplete (`false`).
pub type World = Vec<(FramebufferRef, bool)>;

/// The framebuffers some command binds whose status `model` leaves open, at most
/// [`MAX_DECIDED`], in order.
pub fn undecided(scene: &Scene, model: Model) -> Vec<FramebufferRef> {
    let mut open = Vec::new();
    for c in &scene.commands {
        let fb = match c {
            Command::BindFramebuffer(fb)
            | Command::BindDrawFramebuffer(fb)
            | Command::BindReadFramebuffer(fb) => *fb,
            _ => continue,
        };
        if open.contains(&fb) || open.len() == MAX_DECIDED {
            continue;
        }
        let statuses = completeness::status(model, scene, fb);
        let complete = statuses.contains(&FramebufferStatus::Complete);
        if complete && statuses.iter().any(|s| *s != FramebufferStatus::Complete) {
            open.push(fb);
        }
    }
    open
}

/// Every combination of statuses of `open`, all complete first.
pub fn all(open: &[FramebufferRef]) -> Vec<World> {
    (0..1u32 << open.len())
        .map(|bits| {
            let complete = |k: usize| bits >> k & 1 == 0;
            open.iter()
                .enumerate()
                .map(|(k, fb)| (*fb, complete(k)))
                .collect()
        })
        .collect()
}

/// What any of the worlds' predictions allows, keeping each world's (`Prediction::worlds`): a
/// read-back any world lacks is optional, and where worlds' read-backs differ a texel admits
/// each (Rule::IncompleteFramebuffer); a command's diagnostics are any world's; trace events
/// say which world they are in.
pub fn merge(worlds: Vec<(World, Prediction)>) -> Prediction {
    let mut merged: Option<Prediction> = None;
    let mut each = Vec::new();
    for (world, mut p) in worlds {
        // A world's own trace reads as a prediction of the scene; the merged one says which
        // world each event is in.
        each.push(p.clone());
        for e in &mut p.trace {
            e.text = format!("[{}] {}", describe(&world), e.text);
        }
        let Some(m) = merged.as_mut() else {
            merged = Some(p);
            continue;
        };
        for r in &mut m.readbacks {
            if !p.readbacks.iter().any(|o| o.command == r.command) {
                r.optional = true;
            }
        }
        for mut r in std::mem::take(&mut p.readbacks) {
            match m.readbacks.iter_mut().find(|o| o.command == r.command) {
                Some(o) => {
                    o.plane.admit(&r.plane, Rule::IncompleteFramebuffer);
                    o.optional |= r.optional;
                }
                None => {
                    r.optional = true;
                    m.readbacks.push(r);
                }
            }
        }
        let commands: Vec<usize> = p.diagnostics.iter().map(|d| d.command).collect();
        for command in commands {
            if m.diagnostics.iter().all(|d| d.command != command) {
                m.diagnostics.push(ExpectedDiagnostics {
                    command,
                    alternatives: vec![vec![]],
                });
            }
        }
        for d in &mut m.diagnostics {
            for a in p.diagnostics_of(d.command) {
                if !d.alternatives.contains(&a) {
                    d.alternatives.push(a);
                }
            }
        }
        for l in p.lints {
            if !m.lints.contains(&l) {
                m.lints.push(l);
            }
        }
        m.trace.extend(p.trace);
        m.peak_texels = m.peak_texels.max(p.peak_texels);
    }
    let mut merged = merged.unwrap_or_default();
    merged.worlds = each;
    merged.readbacks.sort_by_key(|r| r.command);
    merged.diagnostics.sort_by_key(|d| d.command);
    merged
}

/// "Fbo(0) complete, Fbo(1) incomplete".
fn describe(world: &World) -> String {
    let each = world.iter().map(|(fb, complete)| {
        let status = if *complete { "complete" } else { "incomplete" };
        format!("{fb:?} {status}")
    });
    each.collect::<Vec<_>>().join(", ")
}
