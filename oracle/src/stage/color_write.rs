//! Blending (GL 4.6 §17.3.6) and the masked write (§17.4.2) into every draw buffer, for the
//! outcomes that passed the tests; a profile's driver quirk hooks in at [`Executor::held_by_driver`].

use smallvec::SmallVec;
use umbra_cases::ir::{BlendState, Format};

use super::{FragmentRecord, Lanes};
use crate::blend::snorm;
use crate::draw::Targets;
use crate::driver_bug::DriverBug;
use crate::execute::Executor;
use crate::memory::ImageId;
use crate::range::{Range, Rgba};
use crate::rule::Rule;
use crate::store::{Aspect, Origin, Sample};

impl Executor<'_> {
    /// GL 4.6 §17.3.6, §17.4.2: each passing outcome's colour, blended with its own stored
    /// value, masked channels kept.
    pub(super) fn color_write(
        &mut self,
        targets: &Targets,
        rec: &mut FragmentRecord,
        lanes: &mut Lanes,
    ) {
        let f = rec.fragment;
        let (x, y) = (f.x as u32, f.y as u32);
        let single = lanes.len() == 1;
        // softpipe writes several colour buffers through its blend path even with blending
        // off, which clamps an SNORM buffer's source to [0, 1] (blend/snorm.rs).
        let softpipe_several = self.model.has(DriverBug::SoftpipeSnormBlend)
            && targets.color.iter().flatten().nth(1).is_some();
        for (i, id) in targets.color.iter().enumerate() {
            let Some(id) = *id else { continue };
            let Some(plane) = self.memory.image(id).plane(Aspect::Color) else {
                continue;
            };
            let format = plane.format;
            // GL 4.6 §17.4.1: a draw buffer with no shader output receives undefined values.
            let (src, mut rules) = match f.outputs.get(i) {
                Some(c) => (*c, f.output_rules),
                None => (
                    [Range::ANY; 4],
                    f.output_rules.with(Rule::UndefinedContents),
                ),
            };
            let mask = self.ctx.color_mask[i];
            let state = self.ctx.blend[i];
            // A channel the mask keeps (§17.4.2) or a blend reads (§17.3.6) brings the stored
            // value's openness, and the rules that name it, into the value written.
            if state.enabled || mask.contains(&false) {
                rules = rules.union(plane.texel(x, y).rules);
            }
            let src = if softpipe_several && !state.enabled {
                snorm::softpipe_unblended(format, src)
            } else {
                src
            };
            let mut written: SmallVec<[Rgba; 1]> = SmallVec::new();
            for lane in lanes.iter_mut().filter(|l| l.passes()) {
                let Some(old) = lane.outcome.colors[i] else {
                    continue;
                };
                let (blended, r) = self.blend_memo.output(
                    self.model,
                    format,
                    &state,
                    src,
                    old.value,
                    self.blend_constant(),
                );
                rules = rules.union(r);
                let mut value = masked(mask, blended, old.value);
                self.held_by_driver(id, i, (x, y), single, src, &mut value);
                if rec.notes.is_some() && !written.contains(&value) {
                    written.push(value);
                }
                lane.outcome.colors[i] = Some(Sample {
                    value,
                    origin: Origin::default(),
                });
            }
            rec.color_rules[i] = rules;
            if rec.notes.is_some() && !lanes.iter().any(|l| l.passes()) {
                rec.would_write[i] = self.would_write(&state, mask, src, format, lanes, i);
            }
            if let Some(notes) = rec.notes.as_mut() {
                if !written.is_empty() {
                    let stored = self
                        .memory
                        .image(id)
                        .plane(Aspect::Color)
                        .map(|p| p.texel(x, y).hull());
                    let line = self.color_line(
                        i,
                        id,
                        &state,
                        mask,
                        src,
                        stored.unwrap_or([Range::ANY; 4]),
                        &written,
                    );
                    notes.push(line);
                }
            }
        }
    }

    /// A traced fragment every outcome rejected: the hull of what it would have written into
    /// draw buffer `buffer` had it passed (§17.3.6 and §17.4.2 as for a passing one), so that a
    /// signature can tell a stack that wrongly passed it from one whose value came from before.
    fn would_write(
        &mut self,
        state: &BlendState,
        mask: [bool; 4],
        src: Rgba,
        format: Format,
        lanes: &Lanes,
        buffer: usize,
    ) -> Option<Rgba> {
        let mut hull: Option<Rgba> = None;
        for old in lanes.iter().filter_map(|l| l.outcome.colors[buffer]) {
            let (blended, _) = self.blend_memo.output(
                self.model,
                format,
                state,
                src,
                old.value,
                self.blend_constant(),
            );
            let value = masked(mask, blended, old.value);
            hull = Some(match hull {
                Some(h) => [0, 1, 2, 3].map(|c| h[c].hull(value[c])),
                None => value,
            });
        }
        hull
    }

    /// The profile's hook on a colour write: softpipe's tile cache (tile_cache.rs) holds what
    /// it writes and blends with what it holds. `single`: the pixel is in one state only.
    fn held_by_driver(
        &mut self,
        id: ImageId,
        buffer: usize,
        (x, y): (u32, u32),
        single: bool,
        src: Rgba,
        value: &mut Rgba,
    ) {
        if !self.tile_cached(id) {
            return;
        }
        if !single {
            self.tile_cache.forget(id, x, y);
            return;
        }
        let (state, mask) = (self.ctx.blend[buffer], self.ctx.color_mask[buffer]);
        if let Some(held) = self.hold_fragment(id, (x, y), &state, mask, src, *value) {
            *value = held;
        }
    }
}

/// GL 4.6 §17.4.2: the channels the write mask leaves off keep their value.
fn masked(mask: [bool; 4], written: Rgba, old: Rgba) -> Rgba {
    [0, 1, 2, 3].map(|c| if mask[c] { written[c] } else { old[c] })
}
