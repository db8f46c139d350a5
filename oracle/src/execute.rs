//! The command interpreter: runs a scene's commands in order against the oracle's context and
//! memory, predicting GL errors (GL 4.6 §2.3.1) and framebuffer statuses (§9.4) on the way.

use umbra_cases::ir::{
    Blit, Clear, ColorBuffer, Command, Diagnostic, Filter, FramebufferRef, FramebufferStatus,
    GlError, ReadBuffer, Scene,
};

use crate::blend_memo::BlendMemo;
use crate::blit;
use crate::completeness;
use crate::constant_latch::ConstantLatch;
use crate::context::Context;
use crate::convert;
use crate::draw::Batches;
use crate::driver_bug::DriverBug;
use crate::framebuffer;
use crate::limits::{self, DeadlineScope, Limits, Refusal};
use crate::lint::{Lint, LintKind};
use crate::memory::{Image, ImageId, Memory};
use crate::mipmap;
use crate::model::Model;
use crate::outcome::stencil_sample;
use crate::prediction::{ExpectedDiagnostics, ExpectedReadback, Prediction};
use crate::range::Range;
use crate::rule::{Rule, Rules};
use crate::scissor;
use crate::stencil;
use crate::store::{Aspect, Origin, Plane, Sample, Texel};
use crate::tile_cache::{self, TileCache};
use crate::worlds::{self, World};

/// The oracle's running state for one scene.
pub(crate) struct Executor<'a> {
    pub scene: &'a Scene,
    pub model: Model,
    pub ctx: Context,
    pub memory: Memory,
    pub prediction: Prediction,
    /// The pixels whose events are traced, sorted (empty: no trace).
    pub trace_pixels: Vec<(u32, u32)>,
    /// softpipe's colour tile cache (profile only).
    pub tile_cache: TileCache,
    /// The blend constant zink last passed to Vulkan (profile only).
    pub constant_latch: ConstantLatch,
    pub blend_memo: BlendMemo,
    /// Where the batches of draws begin and end.
    pub batches: Batches,
    /// The statuses this run assumes for framebuffers the implementation may call either
    /// (worlds.rs).
    pub assumed: World,
}

/// Predicts every read-back, diagnostic and lint of `scene` under `model`, unbounded.
pub fn predict(scene: &Scene, model: Model) -> Prediction {
    run(scene, model, Vec::new()).0
}

/// Like [`predict`], and also traces every event at pixel `(x, y)` of any image.
pub fn explain(scene: &Scene, model: Model, x: u32, y: u32) -> Prediction {
    explain_pixels(scene, model, &[(x, y)])
}

/// Like [`explain`] for every pixel of `pixels` in one prediction: each event carries its
/// pixel, and the events of one pixel, in order, are those [`explain`] gives for it alone.
pub fn explain_pixels(scene: &Scene, model: Model, pixels: &[(u32, u32)]) -> Prediction {
    run(scene, model, traced_set(pixels)).0
}

/// [`predict`] within `limits`: a scene over the memory limit is refused before it runs, and a
/// prediction that runs out of time stops.
pub fn predict_within(scene: &Scene, model: Model, limits: Limits) -> Result<Prediction, Refusal> {
    run_within(scene, model, Vec::new(), limits)
}

/// [`explain`] within `limits` (see [`predict_within`]).
pub fn explain_within(
    scene: &Scene,
    model: Model,
    x: u32,
    y: u32,
    limits: Limits,
) -> Result<Prediction, Refusal> {
    explain_pixels_within(scene, model, &[(x, y)], limits)
}

/// [`explain_pixels`] within `limits` (see [`predict_within`]).
pub fn explain_pixels_within(
    scene: &Scene,
    model: Model,
    pixels: &[(u32, u32)],
    limits: Limits,
) -> Result<Prediction, Refusal> {
    run_within(scene, model, traced_set(pixels), limits)
}

/// The traced pixels as the executor looks them up: sorted, each once.
fn traced_set(pixels: &[(u32, u32)]) -> Vec<(u32, u32)> {
    let mut set = pixels.to_vec();
    set.sort_unstable();
    set.dedup();
    set
}

fn run_within(
    scene: &Scene,
    model: Model,
    trace_pixels: Vec<(u32, u32)>,
    limits: Limits,
) -> Result<Prediction, Refusal> {
    limits::check_memory(scene, limits)?;
    let _deadline = DeadlineScope::enter(limits.timeout);
    match run(scene, model, trace_pixels) {
        (_, Some(command)) => Err(Refusal::TimedOut {
            limit: limits.timeout.unwrap_or_default(),
            command,
        }),
        (p, None) => Ok(p),
    }
}

/// Runs the scene once per world (worlds.rs) and merges the predictions: the prediction, and
/// the command at which this thread's deadline passed (the prediction is then incomplete).
fn run(scene: &Scene, model: Model, trace_pixels: Vec<(u32, u32)>) -> (Prediction, Option<usize>) {
    let open = worlds::undecided(scene, model);
    if open.is_empty() {
        return run_in(scene, model, trace_pixels, World::new());
    }
    let mut predictions = Vec::new();
    for world in worlds::all(&open) {
        let (p, stopped) = run_in(scene, model, trace_pixels.clone(), world.clone());
        if stopped.is_some() {
            return (p, stopped);
        }
        predictions.push((world, p));
    }
    (worlds::merge(predictions), None)
}

/// Runs the commands in order in one world (see [`run`]).
fn run_in(
    scene: &Scene,
    model: Model,
    trace_pixels: Vec<(u32, u32)>,
    assumed: World,
) -> (Prediction, Option<usize>) {
    let mut e = Executor {
        scene,
        model,
        ctx: Context::new(scene),
        memory: Memory::new(scene),
        prediction: Prediction {
            model,
            ..Prediction::default()
        },
        trace_pixels,
        tile_cache: TileCache::default(),
        constant_latch: ConstantLatch::default(),
        blend_memo: BlendMemo::default(),
        batches: Batches::default(),
        assumed,
    };
    e.prediction.peak_texels = e.memory.texels_held();
    for (i, c) in scene.commands.iter().enumerate() {
        e.command(i, c);
        let held = e.memory.texels_held()
            + e.prediction
                .readbacks
                .iter()
                .map(|r| r.plane.held())
                .sum::<usize>();
        e.prediction.peak_texels = e.prediction.peak_texels.max(held);
        if limits::out_of_time() {
            return (e.prediction, Some(i));
        }
    }
    (e.prediction, None)
}

/// Whether image `id`, attached to `fb`, is attached to another framebuffer or sampled by a
/// draw of `scene`: a read of it need not go through `fb`.
fn reached_otherwise(scene: &Scene, fb: FramebufferRef, id: ImageId) -> bool {
    let attached_elsewhere = (0..scene.framebuffers.len() as u32)
        .map(FramebufferRef::Fbo)
        .filter(|other| *other != fb)
        .any(|other| framebuffer::all_images(scene, other).contains(&id));
    let ImageId::Texture { texture, level } = id else {
        return attached_elsewhere;
    };
    attached_elsewhere
        || scene.commands.iter().any(|c| match c {
            Command::Draw(d) => d.program.sampled().contains(&(texture, level)),
            _ => false,
        })
}

/// How a framebuffer's possible statuses bear on a command that needs it complete.
enum Readiness {
    Complete,
    Incomplete,
    /// The implementation may report either (implementation-dependent support).
    Either,
}

impl Executor<'_> {
    pub(crate) fn lint(&mut self, command: usize, kind: LintKind) {
        let lint = Lint { command, kind };
        if !self.prediction.lints.contains(&lint) {
            self.prediction.lints.push(lint);
        }
    }

    /// The blend constant a draw blends with: the GL blend colour (GL 4.6 §17.3.6.2), or under
    /// the zink profile the one zink last passed (constant_latch.rs).
    pub(crate) fn blend_constant(&self) -> [f32; 4] {
        if self.model.has(DriverBug::ZinkConstantLatch) {
            self.constant_latch.constant(self.ctx.blend_color)
        } else {
            self.ctx.blend_color
        }
    }

    pub(crate) fn traced(&self, x: u32, y: u32) -> bool {
        !self.trace_pixels.is_empty() && self.trace_pixels.binary_search(&(x, y)).is_ok()
    }

    pub(crate) fn expect(&mut self, command: usize, alternatives: Vec<Vec<Diagnostic>>) {
        if alternatives == vec![Vec::<Diagnostic>::new()] {
            return;
        }
        match self
            .prediction
            .diagnostics
            .iter_mut()
            .find(|d| d.command == command)
        {
            Some(d) => {
                // Two sources of diagnostics on one command: every combination, in order.
                let mut combined = Vec::new();
                for a in &d.alternatives {
                    for b in &alternatives {
                        let mut c = a.clone();
                        c.extend(b.iter().cloned());
                        if !combined.contains(&c) {
                            combined.push(c);
                        }
                    }
                }
                d.alternatives = combined;
            }
            None => self.prediction.diagnostics.push(ExpectedDiagnostics {
                command,
                alternatives,
            }),
        }
    }

    fn error(&mut self, command: usize, e: GlError) {
        self.expect(command, vec![vec![Diagnostic::Error(e)]]);
    }

    /// Checks a framebuffer that a command needs complete (GL 4.6 §9.4.4).
    fn readiness(&mut self, command: usize, fb: FramebufferRef) -> Readiness {
        let statuses = completeness::status(self.model, self.scene, fb);
        let complete = statuses.contains(&FramebufferStatus::Complete);
        if statuses.iter().all(|s| *s == FramebufferStatus::Complete) {
            return Readiness::Complete;
        }
        let detail = if complete {
            format!("{fb:?} may be {statuses:?} (implementation-dependent)")
        } else {
            format!("{fb:?} is {statuses:?}")
        };
        self.lint(command, LintKind::IncompleteFramebuffer { detail });
        let error = Diagnostic::Error(GlError::InvalidFramebufferOperation);
        match (complete, self.assumed_complete(fb)) {
            (true, Some(true)) => Readiness::Complete,
            (false, _) | (true, Some(false)) => {
                self.expect(command, vec![vec![error]]);
                Readiness::Incomplete
            }
            (true, None) => {
                self.expect(command, vec![vec![], vec![error]]);
                Readiness::Either
            }
        }
    }

    /// Whether this run assumes `fb` complete, where its status is implementation-dependent
    /// (worlds.rs); `None` where the run decides nothing about it.
    pub(crate) fn assumed_complete(&self, fb: FramebufferRef) -> Option<bool> {
        self.assumed
            .iter()
            .find(|(f, _)| *f == fb)
            .map(|(_, complete)| *complete)
    }

    /// Runs `f` if the framebuffers are (or may be) complete. A framebuffer whose status is
    /// implementation-dependent is decided by the run's world (worlds.rs); one beyond
    /// `worlds::MAX_DECIDED` is widened here, command by command: a read-back from it is
    /// optional (`read_back`), and an image the command writes that is reached otherwise
    /// (attached elsewhere or sampled, or written by a blit from it) may also hold what it
    /// held before (Rule::IncompleteFramebuffer).
    fn when_ready(&mut self, command: usize, fbs: &[FramebufferRef], f: impl FnOnce(&mut Self)) {
        let mut maybe = Vec::new();
        for fb in fbs {
            match self.readiness(command, *fb) {
                Readiness::Incomplete => return,
                Readiness::Either => maybe.push(*fb),
                Readiness::Complete => {}
            }
        }
        let draw = self.ctx.draw_framebuffer;
        let before: Vec<(ImageId, Image)> = if maybe.is_empty() {
            Vec::new()
        } else {
            framebuffer::all_images(self.scene, draw)
                .into_iter()
                .filter(|id| !maybe.contains(&draw) || reached_otherwise(self.scene, draw, *id))
                .map(|id| (id, self.memory.image(id).clone()))
                .collect()
        };
        f(self);
        for (id, before) in before {
            self.memory
                .image_mut(id)
                .admit(&before, Rule::IncompleteFramebuffer);
        }
    }

    /// GL 4.6 §9.4.2: with attachments of different sizes, rendering is limited to their
    /// intersection and pixels outside it are undefined afterwards.
    fn undefined_outside_intersection(&mut self) {
        // Drivers leave those pixels as they were (the profiles); softpipe writes some of them.
        if !self.model.is_spec() {
            return;
        }
        let fb = self.ctx.draw_framebuffer;
        let (w, h) = framebuffer::size(self.scene, &self.memory, fb);
        for id in framebuffer::all_images(self.scene, fb) {
            let image = self.memory.image(id);
            if image.width == w && image.height == h {
                continue;
            }
            let image = self.memory.image_mut(id);
            for plane in [&mut image.color, &mut image.depth, &mut image.stencil]
                .into_iter()
                .flatten()
            {
                let (pw, ph) = (plane.width, plane.height);
                // Right of the intersection, then above it.
                for rect in [[w, 0, pw, ph], [0, h, w.min(pw), ph]] {
                    plane.for_each_in(rect, |t| {
                        t.push(Sample {
                            value: [Range::ANY; 4],
                            origin: Origin::default(),
                        });
                        t.rules = t.rules.with(Rule::UndefinedContents);
                    });
                }
            }
        }
    }

    fn bind_status(&mut self, command: usize, fb: FramebufferRef, draw: bool) {
        let mut statuses = completeness::status(self.model, self.scene, fb);
        // The world's status, where the implementation may report either (worlds.rs).
        if let Some(complete) = self.assumed_complete(fb) {
            statuses.retain(|s| (*s == FramebufferStatus::Complete) == complete);
        }
        let alternatives = statuses
            .into_iter()
            .map(|s| match (s, draw) {
                (FramebufferStatus::Complete, _) => vec![],
                (s, true) => vec![Diagnostic::DrawFramebufferStatus(s)],
                (s, false) => vec![Diagnostic::ReadFramebufferStatus(s)],
            })
            .collect();
        self.expect(command, alternatives);
    }

    fn command(&mut self, i: usize, c: &Command) {
        let stencil_mask = self.ctx.stencil.front.write_mask;
        let flush_after =
            tile_cache::writes_back_after(c, stencil_mask) && self.tile_cache.is_dirty();
        let clipped_away = matches!(c, Command::Blit(b) if self.blit_clipped_away(b));
        if tile_cache::writes_back(c, stencil_mask) && !clipped_away {
            self.tile_cache.flush();
        }
        self.set_tile_slots(c);
        match c {
            Command::BindDrawFramebuffer(fb) => {
                self.ctx.draw_framebuffer = *fb;
                self.bind_status(i, *fb, true);
            }
            Command::BindReadFramebuffer(fb) => {
                self.ctx.read_framebuffer = *fb;
                self.bind_status(i, *fb, false);
            }
            Command::BindFramebuffer(fb) => {
                self.ctx.draw_framebuffer = *fb;
                self.ctx.read_framebuffer = *fb;
                self.bind_status(i, *fb, true);
                self.bind_status(i, *fb, false);
            }
            Command::DrawBuffers(bufs) => self.draw_buffers(i, bufs),
            Command::ReadBuffer(b) => {
                let fb = self.ctx.read_framebuffer;
                // GL 4.6 §18.2.1: BACK names the default framebuffer's buffer, COLOR_ATTACHMENTi
                // a framebuffer object's.
                let valid = matches!(
                    (fb, b),
                    (_, ColorBuffer::None)
                        | (FramebufferRef::Default, ColorBuffer::Back)
                        | (FramebufferRef::Fbo(_), ColorBuffer::Attachment(_))
                );
                if valid {
                    self.ctx.read_buffers.insert(fb, *b);
                } else {
                    self.error(i, GlError::InvalidOperation);
                }
            }
            Command::Viewport(r) => self.ctx.viewport = *r,
            Command::Scissor(s) => self.ctx.scissor = *s,
            Command::Clear(clear) => {
                let fb = self.ctx.draw_framebuffer;
                self.when_ready(i, &[fb], |e| {
                    e.clear(i, clear, None);
                    e.undefined_outside_intersection();
                });
            }
            Command::ClearColorBuffer { draw_buffer, color } => {
                let fb = self.ctx.draw_framebuffer;
                let clear = Clear {
                    color: Some(*color),
                    depth: None,
                    stencil: None,
                };
                let only = Some(*draw_buffer as usize);
                self.when_ready(i, &[fb], |e| {
                    e.clear(i, &clear, only);
                    e.undefined_outside_intersection();
                });
            }
            Command::Stencil(s) => self.ctx.stencil = *s,
            Command::Depth(d) => self.ctx.depth = *d,
            Command::Blend { draw_buffer, state } => match draw_buffer {
                Some(b) => self.ctx.blend[*b as usize] = *state,
                None => self.ctx.blend = [*state; 8],
            },
            Command::BlendColor(c) => self.ctx.blend_color = *c,
            Command::ColorMask { draw_buffer, mask } => match draw_buffer {
                Some(b) => self.ctx.color_mask[*b as usize] = *mask,
                None => self.ctx.color_mask = [*mask; 8],
            },
            Command::Raster(r) => self.ctx.raster = *r,
            Command::Draw(_) => {
                let fb = self.ctx.draw_framebuffer;
                // A batch of adjacent draws runs at its first; the others only check readiness.
                let batch = self.batches.at(&self.scene.commands, i);
                self.when_ready(i, &[fb], |e| {
                    if let Some(last) = batch {
                        e.draw_batch(i, last);
                        e.undefined_outside_intersection();
                    }
                });
            }
            Command::Blit(b) => self.blit(i, b),
            Command::GenerateMipmap(t) => self.generate_mipmap(i, *t),
            Command::ReadBack(buffer) => self.read_back(i, *buffer),
        }
        let rendered = matches!(
            c,
            Command::Draw(_) | Command::Clear(_) | Command::Blit(_) | Command::GenerateMipmap(_)
        );
        if rendered && !clipped_away {
            self.tile_cache.rendered();
        }
        if flush_after {
            self.tile_cache.flush();
        }
    }

    /// glDrawBuffers / glDrawBuffer (GL 4.6 §17.4.1). A one-element list is glDrawBuffer.
    fn draw_buffers(&mut self, i: usize, bufs: &[ColorBuffer]) {
        let fb = self.ctx.draw_framebuffer;
        let valid = match fb {
            FramebufferRef::Default => {
                bufs.len() == 1 && matches!(bufs[0], ColorBuffer::Back | ColorBuffer::None)
                    || bufs.iter().all(|b| *b == ColorBuffer::None)
            }
            FramebufferRef::Fbo(_) => {
                let attachments: Vec<_> =
                    bufs.iter().filter(|b| **b != ColorBuffer::None).collect();
                bufs.iter().all(|b| *b != ColorBuffer::Back)
                    && attachments
                        .iter()
                        .enumerate()
                        .all(|(k, b)| !attachments[..k].contains(b))
            }
        };
        if valid {
            self.ctx.draw_buffers.insert(fb, bufs.to_vec());
        } else {
            // GL 4.6 §17.4.1: BACK in a list, or a name that does not belong to the bound
            // framebuffer, is INVALID_ENUM for glDrawBuffers and INVALID_OPERATION otherwise.
            self.expect(
                i,
                vec![
                    vec![Diagnostic::Error(GlError::InvalidOperation)],
                    vec![Diagnostic::Error(GlError::InvalidEnum)],
                ],
            );
        }
    }

    /// glClear / glClearBufferfv (GL 4.6 §17.4.3): honours the scissor and the write masks.
    fn clear(&mut self, i: usize, clear: &Clear, only: Option<usize>) {
        let fb = self.ctx.draw_framebuffer;
        let scene = self.scene;
        let (w, h) = framebuffer::size(scene, &self.memory, fb);
        let pixels = scissor::window(self.ctx.scissor, w, h);
        if let Some(color) = clear.color {
            for (k, b) in self.ctx.draw_buffers_of(fb).iter().enumerate() {
                if only.is_some_and(|o| o != k) {
                    continue;
                }
                let Some(id) = framebuffer::color_image(scene, fb, *b) else {
                    continue;
                };
                let mask = self.ctx.color_mask[k];
                let format = self.memory.image(id).format;
                let (value, rules) = convert::encode_color(
                    self.model,
                    format,
                    color.map(|c| Range::exact(c as f64)),
                );
                self.fill(
                    id,
                    Aspect::Color,
                    pixels,
                    |old| [0, 1, 2, 3].map(|c| if mask[c] { value[c] } else { old[c] }),
                    rules,
                );
                if self.tile_cached(id) {
                    self.hold_clear(id, pixels, color, mask);
                }
            }
        }
        if let (Some(depth), Some(id)) = (clear.depth, framebuffer::depth_image(scene, fb)) {
            if self.ctx.depth.write {
                let format = self.memory.image(id).format;
                // GL 4.6 §17.4.3: the depth clear value is clamped to [0, 1].
                let (value, rules) = convert::encode_clear_depth(
                    self.model,
                    format,
                    Range::exact(depth.clamp(0.0, 1.0) as f64),
                );
                self.fill(
                    id,
                    Aspect::Depth,
                    pixels,
                    |_| {
                        [
                            value,
                            Range::exact(0.0),
                            Range::exact(0.0),
                            Range::exact(1.0),
                        ]
                    },
                    rules,
                );
            }
        }
        if let (Some(s), Some(id)) = (clear.stencil, framebuffer::stencil_image(scene, fb)) {
            let bits = self.memory.image(id).format.stencil_bits();
            // GL 4.6 §17.4.3: the clear value is masked to s bits; the front write mask applies.
            let value = s as u32 & ((1u32 << bits) - 1);
            let mask = self.ctx.stencil.front.write_mask;
            self.fill_stencil(id, pixels, value, mask, bits);
        }
        self.trace_clear(i, clear, only, pixels);
    }

    /// Sets every texel of `aspect` in the rectangle `pixels` to `value` of what it held.
    fn fill(
        &mut self,
        id: ImageId,
        aspect: Aspect,
        pixels: [u32; 4],
        value: impl Fn(crate::range::Rgba) -> crate::range::Rgba,
        rules: Rules,
    ) {
        let Some(plane) = self.memory.image_mut(id).plane_mut(aspect) else {
            return;
        };
        plane.for_each_in(pixels, |t| match t.alternatives.as_mut_slice() {
            [one] => {
                *one = Sample {
                    value: value(one.value),
                    origin: Origin::default(),
                };
                t.rules = rules;
            }
            several => {
                let mut next = Texel {
                    alternatives: Default::default(),
                    rules,
                };
                for s in several.iter() {
                    next.push(Sample {
                        value: value(s.value),
                        origin: Origin::default(),
                    });
                }
                if next.alternatives.len() > 1 {
                    next.rules = next.rules.union(t.rules);
                }
                *t = next;
            }
        });
    }

    /// Writes stencil index `value` through `mask` into every texel in the rectangle `pixels`.
    fn fill_stencil(&mut self, id: ImageId, pixels: [u32; 4], value: u32, mask: u32, bits: u8) {
        let Some(plane) = self.memory.image_mut(id).plane_mut(Aspect::Stencil) else {
            return;
        };
        let full = (1u32 << bits) - 1;
        plane.for_each_in(pixels, |t| {
            if mask & full == full {
                *t = Texel::exact(stencil_sample(value).value);
                return;
            }
            let mut next = Texel {
                alternatives: Default::default(),
                rules: Rules::NONE,
            };
            for s in &t.alternatives {
                let r = s.value[0];
                for old in r.lo.max(0.0) as u32..=r.hi.min(full as f64) as u32 {
                    next.push(stencil_sample(stencil::write(old, value, mask, bits)));
                }
            }
            if next.alternatives.len() > 1 {
                next.rules = t.rules;
            }
            *t = next;
        });
    }

    /// glBlitFramebuffer (GL 4.6 §18.3.1): errors first, then each buffer.
    fn blit(&mut self, i: usize, b: &Blit) {
        let (read, draw) = (self.ctx.read_framebuffer, self.ctx.draw_framebuffer);
        if self.blit_invalid_operation(b) {
            // An incomplete framebuffer's INVALID_FRAMEBUFFER_OPERATION applies as well.
            self.fail(i, &[GlError::InvalidOperation], &[read, draw]);
            return;
        }
        let blit = *b;
        self.when_ready(i, &[read, draw], move |e| e.blit_pixels(i, &blit));
    }

    /// GL 4.6 §18.3.1: LINEAR is INVALID_OPERATION with depth or stencil, and so are depth or
    /// stencil formats that differ when both buffers exist.
    pub(crate) fn blit_invalid_operation(&self, b: &Blit) -> bool {
        let scene = self.scene;
        let (read, draw) = (self.ctx.read_framebuffer, self.ctx.draw_framebuffer);
        let mismatch = |src: Option<ImageId>, dst: Option<ImageId>| match (src, dst) {
            (Some(s), Some(d)) => self.memory.image(s).format != self.memory.image(d).format,
            _ => false,
        };
        (b.filter == Filter::Linear && (b.mask.depth || b.mask.stencil))
            || (b.mask.depth
                && mismatch(
                    framebuffer::depth_image(scene, read),
                    framebuffer::depth_image(scene, draw),
                ))
            || (b.mask.stencil
                && mismatch(
                    framebuffer::stencil_image(scene, read),
                    framebuffer::stencil_image(scene, draw),
                ))
    }

    fn blit_pixels(&mut self, i: usize, b: &Blit) {
        let scene = self.scene;
        let (read, draw) = (self.ctx.read_framebuffer, self.ctx.draw_framebuffer);
        let mut jobs: Vec<(ImageId, ImageId, Aspect)> = Vec::new();
        if b.mask.color {
            if let Some(src) = framebuffer::color_image(scene, read, self.ctx.read_buffer_of(read))
            {
                for buf in self.ctx.draw_buffers_of(draw) {
                    if let Some(dst) = framebuffer::color_image(scene, draw, buf) {
                        jobs.push((src, dst, Aspect::Color));
                    }
                }
            }
        }
        if b.mask.depth {
            if let (Some(s), Some(d)) = (
                framebuffer::depth_image(scene, read),
                framebuffer::depth_image(scene, draw),
            ) {
                jobs.push((s, d, Aspect::Depth));
            }
        }
        if b.mask.stencil {
            if let (Some(s), Some(d)) = (
                framebuffer::stencil_image(scene, read),
                framebuffer::stencil_image(scene, draw),
            ) {
                jobs.push((s, d, Aspect::Stencil));
            }
        }
        // GL 4.6 §18.3.1: the region taken is the intersection of the source buffers transferred.
        let source = jobs.iter().fold((u32::MAX, u32::MAX), |(w, h), (s, _, _)| {
            let image = self.memory.image(*s);
            (w.min(image.width), h.min(image.height))
        });
        let top_down = |fb: FramebufferRef| {
            crate::transform::runs_top_down(self.model, fb == FramebufferRef::Default)
        };
        let mut frame = blit::Frame {
            read: framebuffer::size(scene, &self.memory, read),
            source,
            draw: framebuffer::size(scene, &self.memory, draw),
            overlap: None,
            top_down: (top_down(read), top_down(draw)),
        };
        // GL 4.6 §18.3.1: where source and destination are one buffer and the rectangles
        // overlap, "the result of the blit operation" is undefined: in spec mode every buffer
        // the blit writes, not only the overlapping one (profiles model each driver's copy).
        let overlaps = blit::rects_overlap(b.src, b.dst);
        let undefined = overlaps && self.model.is_spec() && jobs.iter().any(|(s, d, _)| s == d);
        for (src, dst, aspect) in jobs {
            let Some(source) = self.memory.image(src).plane(aspect).cloned() else {
                continue;
            };
            let itself = src == dst && overlaps;
            frame.overlap = (itself || undefined).then(|| self.overlap(dst, b));
            if itself {
                let (src, dst) = (b.src, b.dst);
                self.lint(i, LintKind::BlitOverlap { src, dst });
            }
            let scissor = self.ctx.scissor;
            let model = self.model;
            if let Some(target) = self.memory.image_mut(dst).plane_mut(aspect) {
                blit::blit_framed(
                    model, &source, b.src, target, b.dst, b.filter, scissor, frame,
                );
            }
            self.trace_blit(i, b, (src, dst), aspect, frame.overlap);
        }
        // GL 4.6 §2.4: a blit is a rendering command (§9.4.2 applies to it).
        self.undefined_outside_intersection();
    }

    /// Image `id` of the draw framebuffer as a blit `b` within it sees it (blit.rs, layout.rs).
    pub(crate) fn overlap(&self, id: ImageId, b: &Blit) -> blit::Overlap {
        let fb = self.ctx.draw_framebuffer;
        let default_framebuffer = fb == FramebufferRef::Default;
        let image = self.memory.image(id);
        let format = image.format;
        // A combined depth/stencil buffer is copied whole or drawn.
        let every_aspect = format.is_color()
            || ((!format.has_depth() || b.mask.depth) && (!format.has_stencil() || b.mask.stencil));
        // Mesa clips a blit to the buffer and the scissor box, and draws one it had to clip.
        let (w, h) = framebuffer::size(self.scene, &self.memory, fb);
        let unclipped =
            blit::inside(b.src, (w, h), None) && blit::inside(b.dst, (w, h), self.ctx.scissor);
        blit::Overlap {
            rows: crate::transform::driver_rows(self.model, default_framebuffer, image.height),
            rows_contiguous: self.model.driver().and_then(|d| {
                blit::layout::rows_contiguous(d, format, image.width, default_framebuffer)
            }),
            copyable: every_aspect && unclipped,
        }
    }

    /// glGenerateMipmap (GL 4.6 §8.14.4).
    fn generate_mipmap(&mut self, i: usize, t: u32) {
        let format = self.scene.textures[t as usize].format;
        // GL 4.6 §8.14.4: the base level must be colour-renderable and filterable.
        if !format.is_color() {
            self.error(i, GlError::InvalidOperation);
            return;
        }
        let model = self.model;
        let levels = &mut self.memory.textures[t as usize];
        let mut planes: Vec<_> = levels.iter_mut().filter_map(|l| l.color.take()).collect();
        mipmap::generate(model, &mut planes);
        for (l, p) in levels.iter_mut().zip(planes) {
            l.color = Some(p);
            // Written other than by a draw: its joint records are stale (outcome.rs).
            l.writes += 1;
        }
        self.trace_mipmap(i, t);
    }

    /// glReadPixels of a whole buffer (GL 4.6 §18.2).
    fn read_back(&mut self, i: usize, buffer: ReadBuffer) {
        // A read-back flushes zink's batch: the next draw passes the blend constant.
        self.constant_latch.flush();
        let fb = self.ctx.read_framebuffer;
        let scene = self.scene;
        if !self.read_buffer_exists(fb, buffer) {
            // GL 4.6 §18.2.3 below; an incomplete framebuffer's error applies as well.
            self.fail(i, &[GlError::InvalidOperation], &[fb]);
            return;
        }
        let optional = match self.readiness(i, fb) {
            Readiness::Complete => false,
            Readiness::Incomplete => return,
            // GL 4.6 §9.4.4: the read happens if the framebuffer is complete, and the
            // implementation may report it incomplete (implementation-dependent support).
            Readiness::Either => true,
        };
        let (id, aspect) = match buffer {
            ReadBuffer::Color => (
                framebuffer::color_image(scene, fb, self.ctx.read_buffer_of(fb)),
                Aspect::Color,
            ),
            ReadBuffer::Depth => (framebuffer::depth_image(scene, fb), Aspect::Depth),
            ReadBuffer::Stencil => (framebuffer::stencil_image(scene, fb), Aspect::Stencil),
        };
        // GL 4.6 §18.2.3 (Obtaining Pixels from the Framebuffer): reading a depth or stencil
        // buffer that does not exist, or a colour buffer while the read buffer is NONE or names
        // an attachment with no image, is INVALID_OPERATION.
        if let Some(id) = id {
            self.trace_read(i, buffer, id);
        }
        let Some(plane) = id
            .and_then(|id| self.memory.image(id).plane(aspect))
            .cloned()
            .map(Plane::into_dense)
        else {
            self.error(i, GlError::InvalidOperation);
            return;
        };
        if plane
            .texels
            .iter()
            .any(|t| t.rules.contains(Rule::UndefinedContents))
        {
            self.lint(
                i,
                LintKind::ReadsUndefined {
                    what: format!("{buffer:?} texels of {fb:?}"),
                },
            );
        }
        self.prediction.readbacks.push(ExpectedReadback {
            command: i,
            buffer,
            format: plane.format,
            plane,
            optional,
        });
    }
}
