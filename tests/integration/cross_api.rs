//! The same scenes on GL (llvmpipe) and on wgpu's Vulkan backend (lavapipe): they must agree
//! wherever the oracle says the result is determined under both APIs; where they differ within
//! the spec's freedom, the test reports which rules allow it.

use crate::common;

use std::collections::BTreeMap;

use umbra::harness::{expectations, stacks, suite};
use umbra_backends::worker::{CaseResult, Worker};
use umbra_backends::{Outcome, Stack};
use umbra_cases::ir::{ChannelType, Observation, RunOutput};
use umbra_oracle::convert::sample_unorm_depth;
use umbra_oracle::predict;
use umbra_oracle::range::Range;
use umbra_oracle::verdict::texel_values;

fn spawn(stack: Stack) -> Option<Worker> {
    common::spawn_or_skip(stack, "the cross-API test")
}

fn ran(r: CaseResult) -> Option<RunOutput> {
    match r {
        CaseResult::Outcome(Outcome::Ran(out)) => Some(out),
        _ => None,
    }
}

#[test]
fn gl_and_vulkan_agree_where_the_spec_decides() {
    let (Some(mut gl), Some(mut vk)) = (spawn(Stack::gl_llvmpipe()), spawn(Stack::wgpu_vulkan()))
    else {
        return;
    };
    let mut disagreements = Vec::new();
    let mut freedom: BTreeMap<String, usize> = BTreeMap::new();
    let mut compared = 0usize;
    let known = [Stack::gl_llvmpipe(), Stack::wgpu_vulkan()]
        .map(|s| expectations::load(&s).expect("the expectations file parses"));
    for case in suite::all(suite::TEST_SIZE).expect("the suite loads") {
        let scene = &case.scene;
        // A known driver bug on either side is a known disagreement (with its own evidence).
        if known.iter().any(|k| k.is_known(&scene.name).is_some()) {
            continue;
        }
        let (Some(a), Some(b)) = (ran(gl.run(scene)), ran(vk.run(scene))) else {
            continue;
        };
        let gl_spec = predict(scene, stacks::spec_model(&Stack::gl_llvmpipe()));
        let vk_spec = predict(scene, stacks::spec_model(&Stack::wgpu_vulkan()));
        for (e_gl, e_vk) in gl_spec.readbacks.iter().zip(&vk_spec.readbacks) {
            let (Some(ra), Some(rb)) = (
                a.readbacks.iter().find(|r| r.command == e_gl.command),
                b.readbacks.iter().find(|r| r.command == e_gl.command),
            ) else {
                continue;
            };
            let (va, vb) = (
                texel_values(&ra.image.texels),
                texel_values(&rb.image.texels),
            );
            let channels = e_gl.plane.channels();
            // wgpu reads D24 through a shader: GL's stored value is compared with the binary32
            // value Vulkan sampled, through the conversion the spec allows.
            let sampled = match (ra.observed, rb.observed, e_gl.plane.format.depth_type()) {
                (Observation::Stored, Observation::Sampled, Some(ChannelType::Unorm(b))) => Some(b),
                _ => None,
            };
            if va.len() != vb.len() {
                disagreements.push(format!(
                    "{} command {}: different sizes",
                    scene.name, e_gl.command
                ));
                continue;
            }
            for (i, (ta, tb)) in e_gl.plane.texels.iter().zip(&e_vk.plane.texels).enumerate() {
                let (pa, pb) = (
                    &va[i * channels..(i + 1) * channels],
                    &vb[i * channels..(i + 1) * channels],
                );
                compared += 1;
                let determined = ta.is_exact() && tb.is_exact() && ta == tb;
                if pa == pb {
                    continue;
                }
                if let Some(bits) = sampled {
                    let (allowed, rules) =
                        sample_unorm_depth(vk_spec.model, bits, Range::exact(pa[0]));
                    if allowed.contains(pb[0]) {
                        for rule in rules.iter() {
                            *freedom.entry(rule.describe().to_string()).or_default() += 1;
                        }
                        continue;
                    }
                }
                if determined {
                    let (x, y) = (i as u32 % e_gl.plane.width, i as u32 / e_gl.plane.width);
                    disagreements.push(format!(
                        "{} command {} pixel ({x},{y}): GL {pa:?}, Vulkan {pb:?}, but the spec fixes it",
                        scene.name, e_gl.command
                    ));
                } else {
                    for rule in ta.rules.union(tb.rules).iter() {
                        *freedom.entry(rule.describe().to_string()).or_default() += 1;
                    }
                }
            }
        }
    }
    for (rule, n) in &freedom {
        eprintln!("GL and Vulkan differ at {n} texels, allowed by {rule}");
    }
    assert!(compared > 0, "nothing was compared");
    assert!(disagreements.is_empty(), "{}", disagreements.join("\n"));
}
