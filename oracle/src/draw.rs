//! A draw call through the pipeline in the spec's order: primitive assembly, culling (GL 4.6
//! §14.6.1), rasterization, scissor (§14.9.2), fragment program (§15), stencil (§17.3.3), depth
//! (§17.3.4), blending (§17.3.6) and the masked write (§17.4.2).

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use smallvec::smallvec;

use umbra_cases::ir::{Command, CullFace, Draw, FrontFace, Program, Source, StencilFace, Vertex};
use umbra_cases::limits::MAX_VERTICES_PER_DRAW;

use crate::clip;
use crate::execute::Executor;
use crate::footprint;
use crate::fragment::{self, Outputs};
use crate::framebuffer;
use crate::interpolate::Interpolator;
use crate::lint::LintKind;
use crate::memory::ImageId;
use crate::model::Driver;
use crate::outcome::TargetSet;
use crate::range::{Range, Rgba};
use crate::raster::{self, Coverage, Facing};
use crate::rule::{Rule, Rules};
use crate::scissor;
use crate::shared_edge::{self, TieEdge, TieFragment};
use crate::stage::Lanes;
use crate::store::{Origin, Sample};
use crate::transform::{self, Corner};

/// The images a draw writes.
pub(crate) struct Targets {
    /// By draw buffer index.
    pub color: Vec<Option<ImageId>>,
    pub depth: Option<ImageId>,
    pub stencil: Option<ImageId>,
    pub default_framebuffer: bool,
    /// The same images, as a pixel's joint outcomes name them.
    pub set: TargetSet,
}

/// Fragments between two checks of the prediction's deadline.
const FRAGMENTS_PER_TIME_CHECK: usize = 4096;

/// Bytes of one rasterized fragment while a draw holds them all (footprint.rs).
pub(crate) const CANDIDATE_BYTES: usize = std::mem::size_of::<Candidate>();

/// A fragment found by rasterization, before the per-fragment operations.
struct Candidate {
    /// The Draw command, and the triangle within it.
    command: usize,
    triangle: usize,
    /// The edges whose ties make coverage open, keyed as both triangles on them key them.
    tie_edges: Vec<TieEdge>,
    fragment: Fragment,
}

/// One fragment that reached the per-fragment operations.
pub(crate) struct Fragment {
    pub x: i64,
    pub y: i64,
    pub face: StencilFace,
    /// The other face's state when the facing is undecidable: the fragment is of one face or
    /// the other, each applied to the same stored values.
    pub other_face: Option<StencilFace>,
    /// The fragment may not exist (a fill-rule tie, an unknown facing, a framebuffer that may be
    /// incomplete): the rules that say so.
    pub maybe: Rules,
    /// Window depth, the rules that leave it open, and the geometry it came from.
    pub depth: Range,
    pub depth_rules: Rules,
    pub origin: Origin,
    pub outputs: Outputs,
    pub output_rules: Rules,
}

/// The last command of the batch of draws that command `first` begins: the Draw commands
/// adjacent to it with an identical program (nothing but draws between them, so the state and
/// framebuffer are the same), whose shared edges pair (GL 4.6 §14.6.1); `None` when `first` is
/// no Draw. The draws after `first` that the batch holds run as part of it ([`Batches`]).
fn batch_from(commands: &[Command], first: usize) -> Option<usize> {
    let program = |i: usize| match commands.get(i) {
        Some(Command::Draw(d)) => Some(&d.program),
        _ => None,
    };
    let this = program(first)?;
    // A program that samples an image may sample one an earlier draw of the batch writes: its
    // draws run one by one.
    let samples = match this {
        Program::Outputs(sources) => sources.iter().any(|s| matches!(s, Source::Texture { .. })),
        Program::DepthOfField(_) | Program::MotionBlur(_) => true,
    };
    if samples {
        return Some(first);
    }
    let mut last = first;
    let mut vertices = match &commands[first] {
        Command::Draw(d) => d.vertices.len(),
        _ => 0,
    };
    while let Some(Command::Draw(d)) = commands.get(last + 1) {
        vertices += d.vertices.len();
        // A batch holds every fragment at once: at most one largest draw's worth of vertices.
        if d.program != *this || vertices > MAX_VERTICES_PER_DRAW {
            break;
        }
        last += 1;
    }
    Some(last)
}

/// Where the batches of a scene's draws begin and end, met in command order: every Draw runs in
/// exactly one batch.
#[derive(Debug, Default)]
pub(crate) struct Batches {
    /// The last Draw of the batch begun last.
    through: Option<usize>,
}

impl Batches {
    /// For the Draw at `i`: the last command of the batch it begins, or `None` when it belongs
    /// to the batch begun before it.
    pub(crate) fn at(&mut self, commands: &[Command], i: usize) -> Option<usize> {
        if self.through.is_some_and(|last| i <= last) {
            return None;
        }
        let batch = batch_from(commands, i);
        self.through = batch.or(self.through);
        batch
    }
}

impl Executor<'_> {
    /// Runs the Draw commands `first..=last` (a batch, see [`batch_from`]) on the bound draw
    /// framebuffer: every triangle rasterized, shared edges paired, each fragment applied in
    /// command order.
    pub(crate) fn draw_batch(&mut self, first: usize, last: usize) {
        if self.model.driver() == Some(Driver::Zink) {
            let ctx = &self.ctx;
            let key = (ctx.blend, ctx.color_mask);
            self.constant_latch.draw(key, ctx.blend_color);
        }
        let fb = self.ctx.draw_framebuffer;
        let scene = self.scene;
        let (width, height) = framebuffer::size(scene, &self.memory, fb);
        let color: Vec<Option<ImageId>> = self
            .ctx
            .draw_buffers_of(fb)
            .iter()
            .map(|b| framebuffer::color_image(scene, fb, *b))
            .collect();
        let (depth, stencil) = (
            framebuffer::depth_image(scene, fb),
            framebuffer::stencil_image(scene, fb),
        );
        let targets = Targets {
            set: TargetSet {
                colors: color.iter().copied().collect(),
                depth,
                stencil,
            },
            color,
            depth,
            stencil,
            default_framebuffer: fb == umbra_cases::ir::FramebufferRef::Default,
        };
        // Room for a fragment per pixel of every triangle's bounding box at once: grown by
        // doubling, the batch's candidates were copied again and again.
        let bound: u64 = scene.commands[first..=last]
            .iter()
            .filter_map(|c| match c {
                Command::Draw(d) => Some(d),
                _ => None,
            })
            .flat_map(|d| d.vertices.chunks_exact(3))
            .map(|t| footprint::covered(t, self.ctx.viewport, (width, height)))
            .sum();
        let mut candidates: Vec<Candidate> = Vec::with_capacity(bound as usize);
        for index in first..=last {
            let Command::Draw(draw) = &scene.commands[index] else {
                continue;
            };
            self.rasterize_draw(index, draw, &targets, (width, height), &mut candidates);
        }
        let ties: Vec<TieFragment> = candidates
            .iter()
            .map(|c| TieFragment {
                triangle: (c.command << 32) | c.triangle,
                geometry: c.fragment.origin.0,
                x: c.fragment.x,
                y: c.fragment.y,
                edges: &c.tie_edges,
                only_tie: c.fragment.maybe == Rules::one(Rule::FillRuleTie),
            })
            .collect();
        let roles = shared_edge::pair(&ties);
        // By command: the pixels whose depth EQUAL/NOTEQUAL test met other geometry.
        let mut equal_not_invariant = vec![std::collections::HashSet::new(); last + 1 - first];
        let mut lanes = Lanes::new();
        for (k, (c, role)) in candidates.iter().zip(roles).enumerate() {
            if k % FRAGMENTS_PER_TIME_CHECK == 0 && crate::limits::out_of_time() {
                return;
            }
            let (command, tri) = (c.command, c.triangle);
            if self.fragment_ops(command, tri, &targets, &c.fragment, role, &mut lanes) {
                equal_not_invariant[c.command - first].insert((c.fragment.x, c.fragment.y));
            }
        }
        for (k, pixels) in equal_not_invariant.into_iter().enumerate() {
            if !pixels.is_empty() {
                let pixels = pixels.len();
                self.lint(first + k, LintKind::DepthEqualNotInvariant { pixels });
            }
        }
    }

    /// Rasterizes every triangle of `draw` (command `index`) into `candidates`.
    fn rasterize_draw(
        &mut self,
        index: usize,
        draw: &Draw,
        targets: &Targets,
        size: (u32, u32),
        candidates: &mut Vec<Candidate>,
    ) {
        let feedback = self.feedback_loop(index, &draw.program);
        self.lint_stencil_reference(index);
        let origin = self.origin(&draw.vertices);
        let rows = transform::driver_rows(self.model, targets.default_framebuffer, size.1);
        let (viewport, range) = (self.ctx.viewport, self.ctx.depth.range);
        let model = self.model;
        let window = |v: &Vertex| {
            let c = transform::Corner::of(model, v, viewport, range, rows);
            (c.window.x as f32, c.driver_y)
        };
        if clip::gallivm_drops_draw(model, &draw.vertices, window) {
            return;
        }
        for (t, tri) in draw.vertices.chunks_exact(3).enumerate() {
            let tri = [&tri[0], &tri[1], &tri[2]];
            // A denormal w may be flushed to 0 (GLSL 4.60 §4.7.1; every Mesa driver does).
            if tri
                .iter()
                .any(|v| transform::flush_denormal(v.position[3]) <= 0.0)
            {
                self.lint(
                    index,
                    LintKind::Unmodelled {
                        what: format!(
                            "triangle {t} has a vertex with w <= 0 or a denormal w (homogeneous clipping)"
                        ),
                    },
                );
                self.unmodelled_draw(targets);
                continue;
            }
            let before = candidates.len();
            // GL 4.6 §13.7: the profiles draw a clipped triangle as the driver's fan.
            for corners in clip::triangles(self.model, tri, viewport, range, rows) {
                self.rasterize(
                    t,
                    &corners,
                    targets,
                    size,
                    &draw.program,
                    feedback,
                    origin,
                    candidates,
                );
            }
            for c in &mut candidates[before..] {
                c.command = index;
            }
        }
    }

    /// Rasterizes one triangle and shades its fragments (GL 4.6 §14.6.1, §14.9.2, §15).
    #[allow(clippy::too_many_arguments)]
    fn rasterize(
        &mut self,
        t: usize,
        corners: &[Corner; 3],
        targets: &Targets,
        (width, height): (u32, u32),
        program: &Program,
        feedback: bool,
        origin: Origin,
        out: &mut Vec<Candidate>,
    ) {
        let tri = [0, 1, 2].map(|k| &*corners[k].vertex);
        let window = [0, 1, 2].map(|k| corners[k].window);
        // GL 4.6 §13.7: where clipping cuts an edge it makes a new vertex (spec mode).
        let clips = [0, 1, 2].map(|k| {
            self.model
                .is_spec()
                .then(|| transform::clip_edge(tri[k], tri[(k + 1) % 3], self.ctx.viewport))
                .flatten()
        });
        let clip_slack = clips.iter().flatten().map(|c| c.slack).fold(0.0, f64::max);
        let rows = transform::driver_rows(self.model, targets.default_framebuffer, height);
        let view = raster::DriverView {
            default_framebuffer: targets.default_framebuffer,
            rows,
            y: [0, 1, 2].map(|k| corners[k].driver_y),
        };
        let Some(setup) = raster::setup(self.model, &window, view, &clips) else {
            return;
        };
        let facing = setup.facing(self.ctx.raster.front_face == FrontFace::Ccw);
        // GL 4.6 §14.6.1: culling discards front, back or both faces.
        let culled = |f: Facing| {
            matches!(
                (self.ctx.raster.cull, f),
                (Some(CullFace::FrontAndBack), _)
                    | (Some(CullFace::Front), Facing::Front)
                    | (Some(CullFace::Back), Facing::Back)
            )
        };
        let faces: Vec<(StencilFace, Rules)> = match facing {
            Facing::Either => [Facing::Front, Facing::Back]
                .into_iter()
                .filter(|f| !culled(*f))
                .map(|f| (self.face_state(f), Rules::one(Rule::FillRuleTie)))
                .collect(),
            f if culled(f) => vec![],
            f => vec![(self.face_state(f), Rules::NONE)],
        };
        if faces.is_empty() {
            return;
        }
        let slack = if self.model.is_spec() {
            window
                .iter()
                .flat_map(|w| [raster::snap_slack(w.x), raster::snap_slack(w.y)])
                .fold(0.0, f64::max)
        } else {
            0.0
        };
        // GL 4.6 §2.3.4.1: interpolation is as accurate as floating point, no more.
        let interpolation_rules = if self.model.is_spec() {
            Rules::one(Rule::FloatPrecision)
        } else {
            Rules::NONE
        };
        let interp = Interpolator::new(
            self.model,
            &window,
            tri,
            (slack, clip_slack),
            rows,
            [0, 1, 2].map(|k| corners[k].driver_y),
        );
        // The profiles clipped the geometry itself (clip.rs); spec mode clips per fragment.
        let z_clip = if self.model.is_spec() {
            z_clipping(tri, clip_slack > 0.0)
        } else {
            None
        };
        let clip_rules = if clip_slack > 0.0 {
            Rules::one(Rule::ClippedVertex)
        } else {
            Rules::NONE
        };
        let vp = self.ctx.viewport;
        let [bx0, by0, bx1, by1] = setup.bounds;
        let x0 = bx0.max(vp.x as i64).max(0);
        let y0 = by0.max(vp.y as i64).max(0);
        let x1 = bx1.min(vp.x as i64 + vp.width as i64).min(width as i64);
        let y1 = by1.min(vp.y as i64 + vp.height as i64).min(height as i64);
        let mut runs = Vec::new();
        for y in y0..y1 {
            if crate::limits::out_of_time() {
                return;
            }
            // Only the runs of the row that the edges leave open are queried.
            setup.row_runs(y, x0, x1, &mut runs);
            for x in runs.iter().flat_map(|&(a, b)| a..b) {
                let Some(coverage) = setup.coverage(x, y) else {
                    continue;
                };
                // GL 4.6 §14.9.2.
                if !scissor::passes(self.ctx.scissor, x, y) {
                    continue;
                }
                let mut maybe = Rules::NONE;
                let mut tie_edges = Vec::new();
                if let Coverage::Tie { edges } = &coverage {
                    let cut = |&(a, b): &(usize, usize)| {
                        setup.clipped[if (a + 1) % 3 == b { a } else { b }]
                    };
                    if edges.iter().any(cut) {
                        maybe = maybe.with(Rule::ClippedVertex);
                    }
                    if edges.is_empty() || !edges.iter().all(cut) {
                        maybe = maybe.with(Rule::FillRuleTie);
                    }
                    // A clipped edge is no shared edge: its key is the triangle's own.
                    tie_edges = edges
                        .iter()
                        .map(|e| {
                            if cut(e) {
                                shared_edge::unshared_edge(t, *e)
                            } else {
                                shared_edge::tie_edge(tri, *e, setup.ccw)
                            }
                        })
                        .collect();
                }
                let z = interp.depth(x, y);
                // GL 4.6 §13.7: primitives are clipped to 0 <= z_c <= w_c.
                if let Some(clip) = z_clip {
                    match clip.test(z, self.ctx.depth.range) {
                        Ok(false) => continue,
                        Ok(true) => {}
                        Err(rule) => maybe = maybe.with(rule),
                    }
                }
                let (mut outputs, mut output_rules) =
                    fragment::shade(self.model, self.scene, program, &self.memory, &interp, x, y);
                if outputs.iter().flatten().any(|r| !r.is_exact()) {
                    output_rules = output_rules.union(interpolation_rules).union(clip_rules);
                }
                // Drivers read what the image held before the draw; the spec leaves it undefined.
                if feedback && self.model.is_spec() {
                    outputs = smallvec![[Range::ANY; 4]; outputs.len().max(1)];
                    output_rules = output_rules.with(Rule::FeedbackLoop);
                }
                // GL 4.6 §14.6.1: a fragment has one facing; undecided, it is either face's (one
                // fragment, not one per face).
                if let Some(&(face, face_rules)) = faces.first() {
                    out.push(Candidate {
                        command: 0,
                        triangle: t,
                        tie_edges: if faces.len() == 1 { tie_edges } else { vec![] },
                        fragment: Fragment {
                            x,
                            y,
                            face,
                            other_face: faces.get(1).map(|f| f.0),
                            maybe: maybe.union(face_rules),
                            depth: z,
                            depth_rules: if z.is_exact() {
                                Rules::NONE
                            } else {
                                interpolation_rules.union(clip_rules)
                            },
                            // Each triangle of a draw is its own geometry: only the same
                            // triangle of the same draw is invariant with itself.
                            origin: Origin(
                                origin.0 ^ (t as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
                            ),
                            outputs,
                            output_rules,
                        },
                    });
                }
            }
        }
    }

    fn face_state(&self, f: Facing) -> StencilFace {
        match f {
            Facing::Back => self.ctx.stencil.back,
            _ => self.ctx.stencil.front,
        }
    }

    /// Identity of a draw's depth under the current state, for the invariance rule: the same
    /// vertices under the same viewport and depth range rasterize the same (GL 4.6 Appendix A,
    /// Rule 1). The program is not part of it: the IR's vertex stage is `gl_Position =
    /// position` in every program, declared `invariant` by every backend (`@invariant` in WGSL),
    /// so GLSL 4.60 §4.8.1 makes gl_Position the same across programs (same expression, same
    /// inputs), and no IR program writes depth, so every program gets the same window depth.
    fn origin(&self, vertices: &[umbra_cases::ir::Vertex]) -> Origin {
        let mut h = DefaultHasher::new();
        for v in vertices {
            for c in v.position {
                c.to_bits().hash(&mut h);
            }
        }
        self.ctx.viewport.hash(&mut h);
        self.ctx.depth.range.map(f32::to_bits).hash(&mut h);
        Origin(h.finish() | 1)
    }

    /// A triangle the oracle cannot rasterize: every pixel of every target may be anything.
    fn unmodelled_draw(&mut self, targets: &Targets) {
        let ids = targets
            .color
            .iter()
            .flatten()
            .chain(targets.depth.iter())
            .chain(targets.stencil.iter())
            .copied()
            .collect::<Vec<_>>();
        for id in ids {
            let image = self.memory.image_mut(id);
            for plane in [&mut image.color, &mut image.depth, &mut image.stencil]
                .into_iter()
                .flatten()
            {
                plane.for_each_mut(|texel| {
                    texel.push(Sample {
                        value: [Range::ANY; 4],
                        origin: Origin::default(),
                    });
                    texel.rules = texel.rules.with(Rule::Unmodelled);
                });
            }
        }
    }

    /// GL 4.6 §9.3.1: does the program sample an image attached to the draw framebuffer?
    fn feedback_loop(&mut self, index: usize, program: &Program) -> bool {
        let attached = framebuffer::all_images(self.scene, self.ctx.draw_framebuffer);
        let mut found = false;
        for (texture, level) in program.sampled() {
            if attached.contains(&ImageId::Texture { texture, level }) {
                self.lint(index, LintKind::FeedbackLoop { texture, level });
                found = true;
            }
        }
        found
    }

    fn lint_stencil_reference(&mut self, index: usize) {
        if !self.ctx.stencil.enabled {
            return;
        }
        let bits = framebuffer::stencil_image(self.scene, self.ctx.draw_framebuffer)
            .map(|id| self.memory.image(id).format.stencil_bits())
            .unwrap_or(0);
        if bits == 0 {
            return;
        }
        for face in [self.ctx.stencil.front, self.ctx.stencil.back] {
            if face.reference < 0 || face.reference > (1 << bits) - 1 {
                self.lint(
                    index,
                    LintKind::StencilReferenceOutOfRange {
                        reference: face.reference,
                        bits,
                    },
                );
                return;
            }
        }
    }
}

/// A range in words: "0.5" or "[0.49, 0.51]".
pub fn show(r: Range) -> String {
    if r.is_exact() {
        format!("{}", r.lo)
    } else {
        format!("[{}, {}]", r.lo, r.hi)
    }
}

pub fn show4(c: Rgba) -> String {
    format!("({})", c.map(show).join(", "))
}

/// Clip-space z clipping (GL 4.6 §13.7) when a vertex lies outside 0 <= z_c <= w_c.
#[derive(Debug, Clone, Copy)]
struct ZClip {
    /// How far flushing a denormal z_c to zero may move a window depth (spec mode; GLSL 4.60
    /// §4.7.1 lets the vertex shader flush a denormal input): `max |z_c / w_c| (f - n)` over
    /// the vertices whose z_c is denormal. Window depth is affine in z_ndc, so an interpolated
    /// depth moves by at most that.
    flush: f64,
    /// Clipping cut an edge (spec mode): an open test is open because of where the new
    /// vertices land (their slack is part of the interpolated depth).
    cut: bool,
}

/// Spec mode's per-fragment z clipping of `tri` (the profiles clip the geometry, clip.rs).
fn z_clipping(tri: [&umbra_cases::ir::Vertex; 3], cut: bool) -> Option<ZClip> {
    let flush = tri
        .iter()
        .filter(|v| v.position[2].is_subnormal())
        .map(|v| (v.position[2] as f64 / v.position[3] as f64).abs())
        .fold(0.0, f64::max);
    tri.iter()
        .any(|v| v.position[2] < 0.0 || v.position[2] > v.position[3])
        .then_some(ZClip { flush, cut })
}

impl ZClip {
    /// Whether the fragment survives clipping, or the rule that leaves it open. The window
    /// depth is affine in z_ndc, so the test is on z_w against the depth range.
    fn test(&self, z: Range, range: [f32; 2]) -> Result<bool, Rule> {
        let n = range[0].clamp(0.0, 1.0) as f64;
        let f = range[1].clamp(0.0, 1.0) as f64;
        let (lo, hi) = (n.min(f), n.max(f));
        let decide = |z: Range| {
            if z.lo >= lo && z.hi <= hi {
                Some(true)
            } else if z.hi < lo || z.lo > hi {
                Some(false)
            } else {
                None
            }
        };
        let Some(inside) = decide(z) else {
            return Err(if self.cut {
                Rule::ClippedVertex
            } else {
                Rule::FloatPrecision
            });
        };
        // The flushed depths hold z, so where they decide, they decide as z does.
        let flushed = z.widen(self.flush * (hi - lo));
        match decide(flushed) {
            Some(_) => Ok(inside),
            None => Err(Rule::FloatConversion),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(z: f32, w: f32) -> Vertex {
        Vertex {
            position: [0.0, 0.0, z, w],
            varyings: vec![],
        }
    }

    fn clip_of(z: [f32; 3], w: f32) -> Option<ZClip> {
        let v = z.map(|z| at(z, w));
        z_clipping([&v[0], &v[1], &v[2]], false)
    }

    #[test]
    fn only_a_vertex_outside_0_to_w_asks_for_z_clipping() {
        // On the near or far plane is inside (GL 4.6 §13.7: 0 <= z_c <= w_c).
        assert!(clip_of([0.0, 0.5, 2.0], 2.0).is_none());
        assert!(clip_of([-0.0, 1.0, 1.0], 1.0).is_none());
        assert!(clip_of([-1e-30, 0.5, 0.5], 1.0).is_some());
        assert!(clip_of([0.5, 2.0 + 2.0 * f32::EPSILON, 0.5], 2.0).is_some());
    }

    #[test]
    fn a_denormal_z_may_move_the_depth_by_its_ndc_value() {
        // Flushing z_c = -1e-45 at w_c = 0.25 to zero moves z_ndc by |z_c / w_c| (4x |z_c|).
        let denormal = -1e-45f32;
        let clip = clip_of([denormal, 0.1, 0.1], 0.25).expect("outside");
        assert_eq!(clip.flush, (denormal as f64 / 0.25).abs());
        // Normal values flush nothing.
        assert_eq!(
            clip_of([-1e-30, 0.1, 0.1], 0.25).expect("outside").flush,
            0.0
        );
    }

    fn test(flush: f64, cut: bool, z: [f64; 2], range: [f32; 2]) -> Result<bool, Rule> {
        ZClip { flush, cut }.test(Range::new(z[0], z[1]), range)
    }

    #[test]
    fn depths_inside_or_outside_the_depth_range_are_decided_and_touching_it_open() {
        let full = [0.0, 1.0];
        assert_eq!(test(0.0, false, [0.0, 1.0], full), Ok(true));
        assert_eq!(test(0.0, false, [-0.5, -0.1], full), Ok(false));
        assert_eq!(test(0.0, false, [1.1, 1.5], full), Ok(false));
        // A range that reaches an end of the depth range may be inside: open, by the rule of
        // what made it open (interpolation, or clipping's new vertices).
        assert_eq!(
            test(0.0, false, [-0.5, 0.0], full),
            Err(Rule::FloatPrecision)
        );
        assert_eq!(
            test(0.0, false, [1.0, 1.5], full),
            Err(Rule::FloatPrecision)
        );
        assert_eq!(test(0.0, true, [-0.5, 0.0], full), Err(Rule::ClippedVertex));
        // A reversed depth range clips the same.
        assert_eq!(test(0.0, false, [0.2, 0.3], [1.0, 0.0]), Ok(true));
    }

    #[test]
    fn a_flushed_denormal_opens_only_depths_within_its_move_scaled_by_the_depth_range() {
        // Depth range [0.25, 0.5]; a flush of 0.2 in z_ndc moves the window depth by 0.05.
        let range = [0.25, 0.5];
        assert_eq!(test(0.2, false, [0.6, 0.7], range), Ok(false));
        assert_eq!(
            test(0.2, false, [0.54, 0.7], range),
            Err(Rule::FloatConversion)
        );
        assert_eq!(test(0.2, false, [0.31, 0.44], range), Ok(true));
        assert_eq!(
            test(0.2, false, [0.31, 0.45001], range),
            Err(Rule::FloatConversion)
        );
    }
}
