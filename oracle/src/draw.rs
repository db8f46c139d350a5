//! A draw call through the pipeline in the spec's order: primitive assembly, culling (GL 4.6
//! §14.6.1), rasterization, scissor (§14.9.2), fragment program (§15), stencil (§17.3.3), depth
//! (§17.3.4), blending (§17.3.6) and the masked write (§17.4.2).

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use smallvec::{smallvec, SmallVec};

use umbra_cases::ir::{CullFace, Draw, FrontFace, Program, Source, StencilFace};

use crate::clip;
use crate::convert;
use crate::depth::{self, Outcome};
use crate::execute::Executor;
use crate::fragment::{self, Outputs};
use crate::framebuffer;
use crate::interpolate::Interpolator;
use crate::lint::LintKind;
use crate::memory::ImageId;
use crate::model::Model;
use crate::range::{Range, Rgba};
use crate::raster::{self, Coverage, Facing};
use crate::rule::{Rule, Rules};
use crate::scissor;
use crate::stencil;
use crate::store::{Aspect, Origin, Sample, Texel};
use crate::transform::{self, Corner};

/// The images a draw writes.
struct Targets {
    /// By draw buffer index.
    color: Vec<Option<ImageId>>,
    depth: Option<ImageId>,
    stencil: Option<ImageId>,
    default_framebuffer: bool,
}

/// Fragments between two checks of the prediction's deadline.
const FRAGMENTS_PER_TIME_CHECK: usize = 4096;

/// Bytes of one rasterized fragment while a draw holds them all (footprint.rs).
pub(crate) const CANDIDATE_BYTES: usize = std::mem::size_of::<Candidate>();

/// A fragment found by rasterization, before the per-fragment operations.
struct Candidate {
    triangle: usize,
    /// The edges whose ties make coverage open, as keys shared by both triangles on them.
    tie_edges: Vec<EdgeKey>,
    /// Folded into the candidate of the other triangle on the same shared edge.
    merged: bool,
    /// Winding in window coordinates: two triangles on opposite sides of a shared edge have
    /// the same winding (a fold, where both lie on one side, has opposite windings).
    ccw: Option<bool>,
    fragment: Fragment,
}

type EdgeKey = [[u32; 4]; 2];

/// An edge by its endpoints' clip coordinates, in either direction.
fn edge_key(a: &umbra_cases::ir::Vertex, b: &umbra_cases::ir::Vertex) -> EdgeKey {
    let (a, b) = (a.position.map(f32::to_bits), b.position.map(f32::to_bits));
    if a <= b {
        [a, b]
    } else {
        [b, a]
    }
}

/// GL 4.6 §14.6.1: a pixel centre on an edge shared by two triangles of a draw is covered by
/// exactly one of them. Two tie candidates sharing a tied edge, with the same face, become one
/// fragment whose values are the hull of both (the spec does not say which it is): certain when
/// that edge was each one's only doubt, still open (but never twice) at a shared vertex.
fn pair_shared_edges(candidates: &mut [Candidate]) {
    use std::collections::HashMap;
    let mut by_key: HashMap<(i64, i64, EdgeKey), Vec<usize>> = HashMap::new();
    for (i, c) in candidates.iter().enumerate() {
        for k in &c.tie_edges {
            by_key
                .entry((c.fragment.x, c.fragment.y, *k))
                .or_default()
                .push(i);
        }
    }
    let mut keys: Vec<_> = by_key.into_iter().collect();
    keys.sort_by_key(|(k, _)| *k);
    for (_, ids) in keys {
        let &[a, b] = ids.as_slice() else { continue };
        if candidates[a].merged || candidates[b].merged {
            continue;
        }
        let (fa, fb) = (&candidates[a].fragment, &candidates[b].fragment);
        let tie_only = Rules::one(Rule::FillRuleTie);
        if candidates[a].triangle == candidates[b].triangle
            || candidates[a].ccw.is_none()
            || candidates[a].ccw != candidates[b].ccw
            || fa.face != fb.face
            || fa.outputs.len() != fb.outputs.len()
            || fa.maybe != tie_only
            || fb.maybe != tie_only
        {
            continue;
        }
        let exactly_once = candidates[a].tie_edges.len() == 1 && candidates[b].tie_edges.len() == 1;
        let depth = fa.depth.hull(fb.depth);
        let outputs: Outputs = fa
            .outputs
            .iter()
            .zip(&fb.outputs)
            .map(|(p, q)| [0, 1, 2, 3].map(|c| p[c].hull(q[c])))
            .collect();
        let rules = fa.output_rules.union(fb.output_rules);
        let depth_rules = fa.depth_rules.union(fb.depth_rules);
        let first = a.min(b);
        let f = &mut candidates[first].fragment;
        f.depth = depth;
        f.depth_rules = depth_rules;
        f.outputs = outputs;
        f.output_rules = rules;
        f.maybe = if exactly_once { Rules::NONE } else { tie_only };
        candidates[a.max(b)].merged = true;
    }
}

/// One fragment that reached the per-fragment operations.
struct Fragment {
    x: i64,
    y: i64,
    face: StencilFace,
    /// The other face's state when the facing is undecidable: the fragment is of one face or
    /// the other, each applied to the same stored values.
    other_face: Option<StencilFace>,
    /// The fragment may not exist (a fill-rule tie, an unknown facing, a framebuffer that may be
    /// incomplete): the rules that say so.
    maybe: Rules,
    /// Window depth, the rules that leave it open, and the geometry it came from.
    depth: Range,
    depth_rules: Rules,
    origin: Origin,
    outputs: Outputs,
    output_rules: Rules,
}

impl Executor<'_> {
    /// Runs `draw` (command `index`) on the bound draw framebuffer.
    pub(crate) fn draw(&mut self, index: usize, draw: &Draw) {
        let fb = self.ctx.draw_framebuffer;
        let scene = self.scene;
        let (width, height) = framebuffer::size(scene, &self.memory, fb);
        let targets = Targets {
            color: self
                .ctx
                .draw_buffers_of(fb)
                .iter()
                .map(|b| framebuffer::color_image(scene, fb, *b))
                .collect(),
            depth: framebuffer::depth_image(scene, fb),
            stencil: framebuffer::stencil_image(scene, fb),
            default_framebuffer: fb == umbra_cases::ir::FramebufferRef::Default,
        };
        let feedback = self.feedback_loop(index, &draw.program);
        self.lint_stencil_reference(index);
        let origin = self.origin(&draw.vertices);
        let mut candidates: Vec<Candidate> = Vec::new();
        let (viewport, depth_range) = (self.ctx.viewport, self.ctx.depth.range);
        let rows = transform::driver_rows(self.model, targets.default_framebuffer, height);
        for (t, tri) in draw.vertices.chunks_exact(3).enumerate() {
            let tri = [&tri[0], &tri[1], &tri[2]];
            // A denormal w may be flushed to 0 (GLSL 4.60 §4.7.1; every Mesa driver does).
            if tri.iter().any(|v| flush_denormal(v.position[3]) <= 0.0) {
                self.lint(
                    index,
                    LintKind::Unmodelled {
                        what: format!(
                            "triangle {t} has a vertex with w <= 0 or a denormal w (homogeneous clipping)"
                        ),
                    },
                );
                self.unmodelled_draw(&targets);
                continue;
            }
            // GL 4.6 §13.7: the profiles draw a clipped triangle as the driver's fan.
            for corners in clip::triangles(self.model, tri, viewport, depth_range, rows) {
                self.rasterize(
                    t,
                    &corners,
                    &targets,
                    (width, height),
                    &draw.program,
                    feedback,
                    origin,
                    &mut candidates,
                );
            }
        }
        pair_shared_edges(&mut candidates);
        let mut equal_not_invariant = 0;
        for (k, c) in candidates.iter().filter(|c| !c.merged).enumerate() {
            if k % FRAGMENTS_PER_TIME_CHECK == 0 && crate::limits::out_of_time() {
                return;
            }
            if self.fragment_ops(index, c.triangle, &targets, &c.fragment) {
                equal_not_invariant += 1;
            }
        }
        if equal_not_invariant > 0 {
            self.lint(
                index,
                LintKind::DepthEqualNotInvariant {
                    pixels: equal_not_invariant,
                },
            );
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
        let Some(setup) = raster::setup(self.model, &window, targets.default_framebuffer, &clips)
        else {
            return;
        };
        let facing = setup.facing(self.ctx.raster.front_face == FrontFace::Ccw);
        // GL 4.6 §14.6.1: culling discards front, back or both faces.
        let culled = |f: Facing| match (self.ctx.raster.cull, f) {
            (None, _) => false,
            (Some(CullFace::FrontAndBack), _) => true,
            (Some(CullFace::Front), Facing::Front) | (Some(CullFace::Back), Facing::Back) => true,
            _ => false,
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
        let rows = transform::driver_rows(self.model, targets.default_framebuffer, height);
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
            z_clipping(self.model, tri, clip_slack > 0.0)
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
        // About half the bounding box is covered; growing by doubling copies every candidate.
        let area = ((x1 - x0).max(0) * (y1 - y0).max(0)) as usize;
        out.reserve(area * faces.len() / 2);
        for y in y0..y1 {
            if crate::limits::out_of_time() {
                return;
            }
            for x in x0..x1 {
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
                                [[u32::MAX; 4], [t as u32, e.0 as u32, e.1 as u32, 0]]
                            } else {
                                edge_key(tri[e.0], tri[e.1])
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
                        triangle: t,
                        tie_edges: if faces.len() == 1 { tie_edges } else { vec![] },
                        merged: false,
                        ccw: setup.ccw,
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
        let sampled: Vec<(u32, u32)> = match program {
            Program::Outputs(s) => s
                .iter()
                .filter_map(|s| match s {
                    Source::Texture { texture, level, .. } => Some((*texture, *level)),
                    _ => None,
                })
                .collect(),
            Program::DepthOfField(d) => vec![(d.color, 0), (d.depth, 0)],
            Program::MotionBlur(m) => vec![(m.color, 0), (m.velocity, 0)],
        };
        let mut found = false;
        for (texture, level) in sampled {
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

    /// Stencil test, depth test, stencil and depth writes and colour writes for one fragment.
    /// Returns true when a depth EQUAL/NOTEQUAL test compared against other geometry.
    fn fragment_ops(&mut self, index: usize, tri: usize, targets: &Targets, f: &Fragment) -> bool {
        let model = self.model;
        let (x, y) = (f.x as u32, f.y as u32);
        let stencil_state = self.ctx.stencil;
        let depth_state = self.ctx.depth;
        let traced = self.traced(x, y);
        let mut notes: Vec<String> = Vec::new();

        // Stencil: the stored values it may hold, or None (test disabled or no buffer: GL 4.6
        // §17.3.3 "the test always passes" and nothing is written).
        let stencil_target = targets
            .stencil
            .filter(|_| stencil_state.enabled)
            .map(|id| (id, self.memory.image(id).format.stencil_bits()));
        let stencil_values: SmallVec<[Option<u32>; 2]> = match stencil_target {
            Some((id, bits)) => {
                stencil_alternatives(plane_texel(self, id, Aspect::Stencil, x, y), bits)
            }
            None => smallvec![None],
        };
        let bits = stencil_target.map_or(8, |(_, b)| b);
        let faces: SmallVec<[&StencilFace; 2]> = std::iter::once(&f.face)
            .chain(f.other_face.as_ref())
            .collect();

        // Depth: the incoming value in the buffer's format.
        let depth_target = targets.depth.filter(|_| depth_state.enabled);
        let (incoming, incoming_rules) = match depth_target {
            Some(id) => {
                let format = self.memory.image(id).format;
                // GL 4.6 §17.3.4: fixed-point depth buffers see z_w clamped to [0, 1].
                let (raw, rules) = convert::encode_depth(model, format, f.depth.clamp(0.0, 1.0));
                (raw, rules.union(f.depth_rules))
            }
            None => (Range::exact(0.0), Rules::NONE),
        };
        let depth_values: SmallVec<[Option<Sample>; 2]> = match depth_target {
            Some(id) => plane_texel(self, id, Aspect::Depth, x, y)
                .alternatives
                .iter()
                .map(|s| Some(*s))
                .collect(),
            None => smallvec![None],
        };

        let mut new_stencil: SmallVec<[u32; 2]> = SmallVec::new();
        let mut new_depth: SmallVec<[Sample; 2]> = SmallVec::new();
        let mut writes_color = false;
        let mut skips_color = false;
        let mut either_rules = Rules::NONE;
        let mut equal_other_geometry = false;
        let (mut stencil_fails, mut depth_fails) = (false, false);
        for (s, face) in stencil_values
            .iter()
            .flat_map(|s| faces.iter().map(move |face| (s, *face)))
        {
            let reference = stencil::effective_reference(model.api, face.reference, bits);
            // GL 4.6 §17.3.3.
            let stencil_pass = match s {
                Some(stored) => stencil::compare(face.func, reference, *stored, face.value_mask),
                None => true,
            };
            for d in &depth_values {
                let outcome = match (stencil_pass, d) {
                    (false, _) => Outcome::Fail,
                    (true, None) => Outcome::Pass,
                    (true, Some(stored)) => {
                        let same = stored.origin == f.origin;
                        let o = depth::test(depth_state.func, incoming, stored.value[0], same);
                        if o == Outcome::Either {
                            either_rules =
                                either_rules.with(if stored.origin != Origin::default() {
                                    Rule::DepthNotInvariant
                                } else {
                                    Rule::DepthConversion
                                });
                        }
                        if !same
                            && stored.origin != Origin::default()
                            && matches!(
                                depth_state.func,
                                umbra_cases::ir::CompareFunc::Equal
                                    | umbra_cases::ir::CompareFunc::NotEqual
                            )
                        {
                            equal_other_geometry = true;
                        }
                        o
                    }
                };
                let depth_passes: &[bool] = match outcome {
                    Outcome::Pass => &[true],
                    Outcome::Fail => &[false],
                    Outcome::Either => &[true, false],
                };
                for &depth_pass in depth_passes {
                    if let Some(stored) = s {
                        let op = stencil::op_for(face, stencil_pass, depth_pass);
                        let new = stencil::apply_op(op, *stored, reference, bits);
                        let written = stencil::write(*stored, new, face.write_mask, bits);
                        if traced {
                            let which = crate::trace::face_name(
                                &stencil_state.front,
                                &stencil_state.back,
                                face,
                            );
                            notes.push(crate::trace::stencil_line(
                                face,
                                which,
                                reference,
                                *stored,
                                stencil_pass,
                                depth_pass,
                                written,
                            ));
                        }
                        push_unique(&mut new_stencil, written);
                    }
                    if let Some(stored) = d {
                        let write = stencil_pass && depth_pass && depth_state.write;
                        if traced && stencil_pass {
                            notes.push(crate::trace::depth_line(
                                &depth_state,
                                incoming,
                                stored.value[0],
                                depth_pass,
                            ));
                        }
                        let value = if write {
                            Sample {
                                value: [
                                    incoming,
                                    Range::exact(0.0),
                                    Range::exact(0.0),
                                    Range::exact(1.0),
                                ],
                                origin: f.origin,
                            }
                        } else {
                            *stored
                        };
                        if !new_depth.contains(&value) {
                            new_depth.push(value);
                        }
                    }
                    if stencil_pass && depth_pass {
                        writes_color = true;
                    } else {
                        skips_color = true;
                        stencil_fails |= !stencil_pass;
                        depth_fails |= stencil_pass;
                    }
                }
            }
        }
        let maybe = f.maybe;
        if let Some((id, _)) = stencil_target {
            let values: SmallVec<[Sample; 2]> = new_stencil
                .iter()
                .map(|v| Sample {
                    value: [
                        Range::exact(*v as f64),
                        Range::exact(0.0),
                        Range::exact(0.0),
                        Range::exact(0.0),
                    ],
                    origin: Origin::default(),
                })
                .collect();
            self.update(
                id,
                Aspect::Stencil,
                x,
                y,
                &values,
                maybe.union(either_rules),
                !maybe.is_empty(),
            );
        }
        if let Some(id) = depth_target {
            let keep_old = !maybe.is_empty();
            self.update(
                id,
                Aspect::Depth,
                x,
                y,
                &new_depth,
                maybe.union(either_rules).union(incoming_rules),
                keep_old,
            );
        }
        if writes_color {
            // Some alternatives of the stored depth or stencil may reject the fragment: then the
            // old colour stays possible too.
            let color_maybe = if skips_color {
                maybe.union(either_rules)
            } else {
                maybe
            };
            let keep_old = skips_color || !maybe.is_empty();
            self.write_color(
                targets,
                f,
                color_maybe,
                keep_old,
                traced.then_some(&mut notes),
            );
        }
        if traced {
            self.trace_fragment(
                index,
                tri,
                (x, y),
                maybe,
                &f.face,
                &targets.color,
                (targets.depth, targets.stencil),
                notes,
                (stencil_fails, depth_fails, writes_color),
            );
        }
        equal_other_geometry
    }

    /// Blends and writes the fragment's outputs into every draw buffer.
    fn write_color(
        &mut self,
        targets: &Targets,
        f: &Fragment,
        maybe: Rules,
        keep_old: bool,
        mut notes: Option<&mut Vec<String>>,
    ) {
        let (x, y) = (f.x as u32, f.y as u32);
        for (i, id) in targets.color.iter().enumerate() {
            let Some(id) = *id else { continue };
            let image = self.memory.image(id);
            let Some(plane) = image.plane(Aspect::Color) else {
                continue;
            };
            let format = plane.format;
            // GL 4.6 §17.4.1: a draw buffer with no shader output receives undefined values.
            let (src, src_rules) = match f.outputs.get(i) {
                Some(c) => (*c, f.output_rules),
                None => (
                    [Range::ANY; 4],
                    f.output_rules.with(Rule::UndefinedContents),
                ),
            };
            let mask = self.ctx.color_mask[i];
            let state = self.ctx.blend[i];
            let old = plane.texel(x, y).clone();
            let mut values: SmallVec<[Sample; 2]> = SmallVec::new();
            let mut rules = src_rules.union(maybe);
            for alt in &old.alternatives {
                let (blended, r) = self.blend_memo.output(
                    self.model,
                    format,
                    &state,
                    src,
                    alt.value,
                    self.ctx.blend_color,
                );
                rules = rules.union(r);
                // GL 4.6 §17.4.2: masked channels keep their value.
                let value = [0, 1, 2, 3].map(|c| if mask[c] { blended[c] } else { alt.value[c] });
                values.push(Sample {
                    value,
                    origin: Origin::default(),
                });
            }
            if self.tile_cached(id) && values.len() == 1 {
                let held = self.hold_fragment(id, (x, y), &state, mask, src, values[0].value);
                if let Some(value) = held {
                    values[0].value = value;
                }
            }
            if let Some(notes) = notes.as_deref_mut() {
                let written: Vec<Rgba> = values.iter().map(|v| v.value).collect();
                notes.push(self.color_line(i, id, &state, mask, src, old.hull(), &written));
            }
            self.update(id, Aspect::Color, x, y, &values, rules, keep_old);
        }
    }

    /// Replaces (or, when `keep_old`, extends) the alternatives of a texel.
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        id: ImageId,
        aspect: Aspect,
        x: u32,
        y: u32,
        values: &[Sample],
        rules: Rules,
        keep_old: bool,
    ) {
        let Some(plane) = self.memory.image_mut(id).plane_mut(aspect) else {
            return;
        };
        let texel = plane.texel_mut(x, y);
        if keep_old {
            for v in values {
                texel.push(*v);
            }
            // What was open before may still be why the new values are several.
            texel.rules = texel.rules.union(rules);
            return;
        }
        let widened =
            values.len() > 1 || values.iter().any(|s| !s.value.iter().all(|r| r.is_exact()));
        let mut next = Texel {
            alternatives: Default::default(),
            rules: Rules::NONE,
        };
        for v in values {
            next.push(*v);
        }
        if widened {
            next.rules = next.rules.union(rules).union(texel.rules);
        }
        *texel = next;
    }
}

fn plane_texel<'a>(e: &'a Executor<'_>, id: ImageId, aspect: Aspect, x: u32, y: u32) -> &'a Texel {
    e.memory
        .image(id)
        .plane(aspect)
        .expect("the target has this aspect")
        .texel(x, y)
}

/// The stencil indices a texel may hold (every index of an open range).
fn stencil_alternatives(t: &Texel, bits: u8) -> SmallVec<[Option<u32>; 2]> {
    let max = ((1u32 << bits) - 1) as f64;
    let mut out = SmallVec::new();
    for s in &t.alternatives {
        let lo = s.value[0].lo.max(0.0) as u32;
        let hi = s.value[0].hi.min(max) as u32;
        for v in lo..=hi {
            if !out.contains(&Some(v)) {
                out.push(Some(v));
            }
        }
    }
    out
}

fn push_unique(v: &mut SmallVec<[u32; 2]>, x: u32) {
    if !v.contains(&x) {
        v.push(x);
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

/// `x` with a denormal flushed to zero, as every Mesa driver's vertex stage does (measured:
/// a triangle at z_c = -1e-45 is drawn on all five stacks, not clipped).
fn flush_denormal(x: f32) -> f32 {
    if x.is_subnormal() {
        0.0
    } else {
        x
    }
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

fn z_clipping(model: Model, tri: [&umbra_cases::ir::Vertex; 3], cut: bool) -> Option<ZClip> {
    let z = |v: &umbra_cases::ir::Vertex| {
        if model.is_spec() {
            v.position[2]
        } else {
            flush_denormal(v.position[2])
        }
    };
    let flush = if model.is_spec() {
        tri.iter()
            .filter(|v| v.position[2].is_subnormal())
            .map(|v| (v.position[2] as f64 / v.position[3] as f64).abs())
            .fold(0.0, f64::max)
    } else {
        0.0
    };
    tri.iter()
        .any(|v| z(v) < 0.0 || z(v) > v.position[3])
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
        let flushed = z.widen(self.flush * (hi - lo));
        match decide(flushed) {
            Some(d) if d == inside => Ok(inside),
            _ => Err(Rule::FloatConversion),
        }
    }
}
