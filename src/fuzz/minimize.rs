//! A domain minimizer for scenes: greedy reductions (drop commands, drop triangles, reset state
//! fields to GL's defaults, snap vertices to coarser grids, shrink framebuffers) applied until
//! no single reduction keeps the scene failing. Deterministic: candidates are tried in a fixed
//! order and each that still fails is kept; the caller's predicate holds a candidate to the
//! original failure ([`Same`]). A scene is tried at most once: two reductions that undo each
//! other (a stencil face reset, then copied back) would otherwise be kept in turn until the
//! tries run out.

use std::collections::hash_map::DefaultHasher;
use std::collections::HashSet;
use std::hash::{Hash, Hasher};

use umbra_cases::ir::{
    BlendComponent, BlendState, Clear, Command, DepthState, Draw, FramebufferRef, Program,
    RasterState, Rect, Scene, Source, StencilFace, StencilState, Vertex,
};
use umbra_cases::validate::validate;

use crate::harness::signature::{Part, Signature};

/// Most predicate calls one minimization makes (a bound on its cost, not a tolerance).
pub const MAX_TRIES: usize = 4000;

/// The failure a minimization keeps: a candidate that fails some other way (another bug the
/// reductions uncovered) is not kept. A conformance failure with a signature keeps to it: the
/// candidate's parts are parts of the original by their head (command, stage, rule, buffer,
/// format), at least one, and no other, each part's differing channels a non-empty subset of
/// the original's (which channels differ depends on the values a reduction leaves). Fewer
/// parts are the same bug seen in fewer places (one faulty op read back directly and through a
/// later draw): the minimized scene shows it once, and the finding keeps its group. A failure
/// without a signature (a crash, a timeout, a profile mismatch) keeps only its property.
#[derive(Debug, Clone, Default)]
pub struct Same {
    parts: Option<Vec<Part>>,
}

impl Same {
    /// Any failure of the property.
    pub fn any() -> Same {
        Same::default()
    }

    /// The failure with `signature` (none, or empty: any).
    pub fn of(signature: Option<&Signature>) -> Same {
        let parts = signature
            .filter(|s| !s.is_empty())
            .map(|s| s.parts.iter().map(|o| o.part.clone()).collect());
        Same { parts }
    }

    /// Whether a candidate failing with `signature` fails the same way.
    pub fn holds(&self, signature: Option<&Signature>) -> bool {
        let Some(original) = &self.parts else {
            return true;
        };
        let Some(candidate) = signature else {
            return false;
        };
        let within = |p: &Part| {
            original.iter().any(|o| {
                o.head() == p.head()
                    && (!p.channels.is_empty() || o.channels.is_empty())
                    && p.channels.chars().all(|c| o.channels.contains(c))
            })
        };
        !candidate.parts.is_empty() && candidate.parts.iter().all(|o| within(&o.part))
    }
}

/// Minimizes `scene` under `still_fails`, which must hold for `scene` itself. Every candidate
/// passes `validate` and keeps at least one `ReadBack`.
pub fn minimize(scene: &Scene, still_fails: &mut dyn FnMut(&Scene) -> bool) -> Scene {
    let mut current = scene.clone();
    let mut tries = 0;
    let mut seen = HashSet::from([digest(&current)]);
    // Passes over the reductions; after a kept one the pass goes on from the same position in
    // the new list (not from the start), and the passes end when one keeps nothing: then no
    // single reduction keeps the scene failing.
    'passes: loop {
        let mut changed = false;
        let mut i = 0;
        while let Some(candidate) = candidates(&current).into_iter().nth(i) {
            i += 1;
            if candidate == current || !acceptable(&candidate) || !seen.insert(digest(&candidate)) {
                continue;
            }
            if tries >= MAX_TRIES {
                break 'passes;
            }
            tries += 1;
            if still_fails(&candidate) {
                current = candidate;
                changed = true;
                i -= 1;
            }
        }
        if !changed {
            break;
        }
    }
    current
}

/// A scene's identity for the tried set: a hash of its full debug form.
fn digest(scene: &Scene) -> u64 {
    let mut h = DefaultHasher::new();
    format!("{scene:?}").hash(&mut h);
    h.finish()
}

/// Valid IR with at least one read-back.
fn acceptable(scene: &Scene) -> bool {
    scene
        .commands
        .iter()
        .any(|c| matches!(c, Command::ReadBack(_)))
        && validate(scene).is_ok()
}

/// Every single reduction of `scene`, biggest first.
pub fn candidates(scene: &Scene) -> Vec<Scene> {
    let mut out = Vec::new();
    // Dropping commands, from the end: late commands depend on early ones more often.
    for i in (0..scene.commands.len()).rev() {
        let mut s = scene.clone();
        s.commands.remove(i);
        out.push(s);
    }
    out.extend(drop_objects(scene));
    out.extend((0..scene.framebuffers.len() as u32).filter_map(|k| inlined(scene, k)));
    out.extend(shrink(scene));
    for (i, c) in scene.commands.iter().enumerate() {
        let Command::Draw(d) = c else { continue };
        let triangles = d.vertices.len() / 3;
        // A draw keeps one triangle; dropping the whole draw is a command drop.
        let droppable = if triangles > 1 { triangles } else { 0 };
        for t in 0..droppable {
            let mut s = scene.clone();
            if let Command::Draw(d) = &mut s.commands[i] {
                d.vertices.drain(t * 3..t * 3 + 3);
            }
            out.push(s);
        }
    }
    // A draw's geometry replaced by one triangle covering the whole target (at its first
    // vertex's depth and varyings): what needed a clear around a small triangle may not.
    for (i, c) in scene.commands.iter().enumerate() {
        let Command::Draw(d) = c else { continue };
        let covering = covering(d);
        if covering != *d {
            let mut s = scene.clone();
            s.commands[i] = Command::Draw(covering);
            out.push(s);
        }
    }
    for (i, c) in scene.commands.iter().enumerate() {
        let Command::Draw(d) = c else { continue };
        for zeroed in zeroed_channels(d) {
            let mut s = scene.clone();
            s.commands[i] = Command::Draw(zeroed);
            out.push(s);
        }
    }
    out.extend(viewport_folded(scene));
    for (i, c) in scene.commands.iter().enumerate() {
        for reset in resets(c) {
            let mut s = scene.clone();
            s.commands[i] = reset;
            out.push(s);
        }
    }
    for (i, c) in scene.commands.iter().enumerate() {
        let Command::Draw(d) = c else { continue };
        for bits in 0..8 {
            let mut s = scene.clone();
            s.commands[i] = Command::Draw(snap(d, bits));
            out.push(s);
        }
    }
    out
}

/// A viewport command dropped, and the draws it governed moved to where it put them: each
/// vertex taken through that viewport into the one in effect without it (the default
/// framebuffer's, when it is the first viewport command). A small viewport that made a steep
/// gradient over a few texels then needs no command of its own.
fn viewport_folded(scene: &Scene) -> Option<Scene> {
    let i = scene
        .commands
        .iter()
        .position(|c| matches!(c, Command::Viewport(_)))?;
    let Command::Viewport(v) = scene.commands[i] else {
        return None;
    };
    let (w, h) = (
        scene.default_framebuffer.width as f32,
        scene.default_framebuffer.height as f32,
    );
    // x_ndc' = ((x_ndc + 1) v.width / 2 + v.x) 2 / w - 1, times w_c to stay in clip space.
    let sx = v.width as f32 / w;
    let tx = (v.width as f32 + 2.0 * v.x as f32) / w - 1.0;
    let sy = v.height as f32 / h;
    let ty = (v.height as f32 + 2.0 * v.y as f32) / h - 1.0;
    let mut s = scene.clone();
    s.commands.remove(i);
    for c in s.commands[i..].iter_mut() {
        match c {
            Command::Viewport(_) => break,
            Command::Draw(d) => {
                for vertex in &mut d.vertices {
                    let [x, y, z, wc] = vertex.position;
                    vertex.position = [x * sx + wc * tx, y * sy + wc * ty, z, wc];
                }
            }
            _ => {}
        }
    }
    Some(s)
}

/// `d` as one counter-clockwise triangle over all of clip space, each vertex with the first
/// vertex's window depth (z / w) and varyings, w = 1.
fn covering(d: &Draw) -> Draw {
    let Some(first) = d.vertices.first() else {
        return d.clone();
    };
    let z = if first.position[3] != 0.0 {
        first.position[2] / first.position[3]
    } else {
        first.position[2]
    };
    let corner = |x: f32, y: f32| Vertex {
        position: [x, y, z, 1.0],
        varyings: first.varyings.clone(),
    };
    Draw {
        vertices: vec![corner(-1.0, -1.0), corner(3.0, -1.0), corner(-1.0, 3.0)],
        program: d.program.clone(),
    }
}

/// `d` with one channel of one of its colours set to 0, for each that is not: a channel of a
/// constant output, or of a varying at every vertex. A channel the failing target does not
/// store differs once the target is one that does (an inlined framebuffer object); zeroed, it
/// does not.
fn zeroed_channels(d: &Draw) -> Vec<Draw> {
    let mut out = Vec::new();
    if let Program::Outputs(sources) = &d.program {
        for (k, source) in sources.iter().enumerate() {
            let Source::Constant(color) = source else {
                continue;
            };
            for c in (0..4).filter(|&c| color[c] != 0.0) {
                let mut zeroed = d.clone();
                if let Program::Outputs(sources) = &mut zeroed.program {
                    let mut color = *color;
                    color[c] = 0.0;
                    sources[k] = Source::Constant(color);
                }
                out.push(zeroed);
            }
        }
    }
    let varyings = d
        .vertices
        .iter()
        .map(|v| v.varyings.len())
        .max()
        .unwrap_or(0);
    for k in 0..varyings {
        for c in 0..4 {
            let set = |v: &Vertex| v.varyings.get(k).is_some_and(|x| x[c] != 0.0);
            if !d.vertices.iter().any(set) {
                continue;
            }
            let mut zeroed = d.clone();
            for v in &mut zeroed.vertices {
                if let Some(x) = v.varyings.get_mut(k) {
                    x[c] = 0.0;
                }
            }
            out.push(zeroed);
        }
    }
    out
}

/// The vertices of `d` with x, y and z rounded to multiples of `2^-bits` (of w, as w is kept).
fn snap(d: &Draw, bits: u32) -> Draw {
    let grid = (1u32 << bits) as f32;
    let mut d = d.clone();
    for v in &mut d.vertices {
        for c in &mut v.position[..3] {
            *c = (*c * grid).round() / grid;
        }
    }
    d
}

/// Framebuffer object `k` replaced by the default framebuffer in every binding (none when the
/// scene binds it nowhere): what was drawn into it and blitted out of it is drawn into the
/// default framebuffer and blitted within it, so that the bindings to it and back can go.
fn inlined(scene: &Scene, k: u32) -> Option<Scene> {
    let mut s = scene.clone();
    let mut bound = false;
    for c in &mut s.commands {
        if let Command::BindFramebuffer(f)
        | Command::BindDrawFramebuffer(f)
        | Command::BindReadFramebuffer(f) = c
        {
            if *f == FramebufferRef::Fbo(k) {
                *f = FramebufferRef::Default;
                bound = true;
            }
        }
    }
    bound.then_some(s)
}

/// The scene without its last framebuffer, renderbuffer or texture (`validate` rejects the
/// candidate when the object is still referenced).
fn drop_objects(scene: &Scene) -> Vec<Scene> {
    let mut out = Vec::new();
    if !scene.framebuffers.is_empty() {
        let mut s = scene.clone();
        s.framebuffers.pop();
        out.push(s);
    }
    if !scene.renderbuffers.is_empty() {
        let mut s = scene.clone();
        s.renderbuffers.pop();
        out.push(s);
    }
    if !scene.textures.is_empty() {
        let mut s = scene.clone();
        s.textures.pop();
        out.push(s);
    }
    out
}

/// `c` with one state field reset to its default, for each field that differs.
fn resets(c: &Command) -> Vec<Command> {
    let mut out = Vec::new();
    match c {
        Command::Stencil(s) => {
            let d = StencilState::default();
            if s.enabled != d.enabled {
                out.push(Command::Stencil(StencilState {
                    enabled: d.enabled,
                    ..*s
                }));
            }
            for front in [true, false] {
                let face = if front { s.front } else { s.back };
                for f in face_resets(face) {
                    let mut n = *s;
                    if front {
                        n.front = f;
                    } else {
                        n.back = f;
                    }
                    out.push(Command::Stencil(n));
                }
            }
            if s.front != s.back {
                out.push(Command::Stencil(StencilState {
                    back: s.front,
                    ..*s
                }));
                out.push(Command::Stencil(StencilState {
                    front: s.back,
                    ..*s
                }));
            }
        }
        Command::Depth(s) => {
            let d = DepthState::default();
            let mut push = |n: DepthState| {
                if n != *s {
                    out.push(Command::Depth(n));
                }
            };
            push(DepthState {
                enabled: d.enabled,
                ..*s
            });
            push(DepthState { func: d.func, ..*s });
            push(DepthState {
                write: d.write,
                ..*s
            });
            push(DepthState {
                range: d.range,
                ..*s
            });
        }
        Command::Blend { draw_buffer, state } => {
            let d = BlendState::default();
            let mut variants = vec![BlendState {
                enabled: d.enabled,
                ..*state
            }];
            for alpha in [false, true] {
                let part = if alpha { state.alpha } else { state.color };
                for p in component_resets(part) {
                    let mut n = *state;
                    if alpha {
                        n.alpha = p;
                    } else {
                        n.color = p;
                    }
                    variants.push(n);
                }
            }
            for n in variants {
                if n != *state {
                    out.push(Command::Blend {
                        draw_buffer: *draw_buffer,
                        state: n,
                    });
                }
            }
        }
        Command::BlendColor(k) => {
            for i in 0..4 {
                if k[i] != 0.0 {
                    let mut n = *k;
                    n[i] = 0.0;
                    out.push(Command::BlendColor(n));
                }
            }
        }
        Command::ColorMask { draw_buffer, mask } => {
            for i in 0..4 {
                if !mask[i] {
                    let mut n = *mask;
                    n[i] = true;
                    out.push(Command::ColorMask {
                        draw_buffer: *draw_buffer,
                        mask: n,
                    });
                }
            }
        }
        Command::Raster(r) => {
            let d = RasterState::default();
            for n in [
                RasterState { cull: d.cull, ..*r },
                RasterState {
                    front_face: d.front_face,
                    ..*r
                },
            ] {
                if n != *r {
                    out.push(Command::Raster(n));
                }
            }
        }
        Command::Clear(c) => {
            for n in [
                Clear { color: None, ..*c },
                Clear { depth: None, ..*c },
                Clear {
                    stencil: None,
                    ..*c
                },
            ] {
                if n != *c {
                    out.push(Command::Clear(n));
                }
            }
        }
        Command::Scissor(Some(_)) => out.push(Command::Scissor(None)),
        _ => {}
    }
    out
}

fn face_resets(f: StencilFace) -> Vec<StencilFace> {
    let d = StencilFace::default();
    [
        StencilFace { func: d.func, ..f },
        StencilFace {
            reference: d.reference,
            ..f
        },
        StencilFace {
            value_mask: d.value_mask,
            ..f
        },
        StencilFace {
            write_mask: d.write_mask,
            ..f
        },
        StencilFace {
            sfail: d.sfail,
            ..f
        },
        StencilFace {
            dpfail: d.dpfail,
            ..f
        },
        StencilFace {
            dppass: d.dppass,
            ..f
        },
    ]
    .into_iter()
    .filter(|n| *n != f)
    .collect()
}

fn component_resets(c: BlendComponent) -> Vec<BlendComponent> {
    let d = BlendComponent::default();
    [
        BlendComponent {
            equation: d.equation,
            ..c
        },
        BlendComponent { src: d.src, ..c },
        BlendComponent { dst: d.dst, ..c },
    ]
    .into_iter()
    .filter(|n| *n != c)
    .collect()
}

/// The scene at half size: the default framebuffer alone, then everything (framebuffer,
/// images and every rectangle) together, so that clip-space geometry keeps its place.
fn shrink(scene: &Scene) -> Vec<Scene> {
    let mut out = Vec::new();
    let dfb = scene.default_framebuffer;
    if dfb.width > 1 || dfb.height > 1 {
        let mut s = scene.clone();
        s.default_framebuffer.width = half(dfb.width);
        s.default_framebuffer.height = half(dfb.height);
        out.push(s.clone());
        for t in &mut s.textures {
            t.width = half(t.width);
            t.height = half(t.height);
            t.levels = t
                .levels
                .min(umbra_cases::validate::max_levels(t.width, t.height));
        }
        for r in &mut s.renderbuffers {
            r.width = half(r.width);
            r.height = half(r.height);
        }
        for c in &mut s.commands {
            match c {
                Command::Viewport(r) | Command::Scissor(Some(r)) => *r = half_rect(*r),
                Command::Blit(b) => {
                    b.src = b.src.map(|v| v / 2);
                    b.dst = b.dst.map(|v| v / 2);
                }
                _ => {}
            }
        }
        out.push(s);
    }
    out
}

fn half(v: u32) -> u32 {
    (v / 2).max(1)
}

fn half_rect(r: Rect) -> Rect {
    Rect {
        x: r.x / 2,
        y: r.y / 2,
        width: r.width / 2,
        height: r.height / 2,
    }
}

#[cfg(test)]
mod viewport_tests {
    use super::*;
    use umbra_cases::conformance::kit;

    #[test]
    fn a_folded_viewport_puts_the_draw_where_the_viewport_did() {
        // A 2x2 viewport at (2, 4) of an 8x8 framebuffer: clip (1, 1) is its top-right corner,
        // window (4, 6), which is NDC (0, 0.5) of the whole framebuffer.
        let scene = kit::scene_with(
            "v",
            "t",
            8,
            8,
            vec![
                Command::Viewport(Rect {
                    x: 2,
                    y: 4,
                    width: 2,
                    height: 2,
                }),
                kit::flat(vec![kit::vertex(1, 1, 1.0, 1.0, 0.5, vec![]); 3], [1.0; 4]),
                Command::ReadBack(umbra_cases::ir::ReadBuffer::Color),
            ],
        );
        let folded = viewport_folded(&scene).expect("a viewport to fold");
        assert_eq!(folded.commands.len(), 2);
        let Command::Draw(d) = &folded.commands[0] else {
            panic!("{folded:?}")
        };
        let p = d.vertices[0].position;
        assert!(
            (p[0] - 0.0).abs() < 1e-6 && (p[1] - 0.5).abs() < 1e-6,
            "{p:?}"
        );
    }
}

#[cfg(test)]
mod tried_once_tests {
    use super::*;
    use umbra_cases::conformance::kit;

    #[test]
    fn no_scene_is_tried_twice() {
        // A failure that needs a stencil state and a draw: every pass after the first would
        // offer again the reductions the earlier passes tried and refused.
        let face = StencilFace {
            dppass: umbra_cases::ir::StencilOp::Invert,
            write_mask: 16,
            ..StencilFace::default()
        };
        let scene = kit::scene_with(
            "t",
            "t",
            8,
            8,
            vec![
                kit::clear(Some([0.5; 4]), Some(1.0), Some(0)),
                kit::stencil_both(face),
                kit::flat(kit::full_viewport(0.5), [1.0; 4]),
                kit::flat(kit::full_viewport(0.25), [0.5; 4]),
                Command::ReadBack(umbra_cases::ir::ReadBuffer::Stencil),
            ],
        );
        let mut tried = HashSet::new();
        let mut twice = 0;
        let minimized = minimize(&scene, &mut |s: &Scene| {
            twice += !tried.insert(format!("{s:?}")) as usize;
            s.commands
                .iter()
                .any(|c| matches!(c, Command::Stencil(st) if st.front.write_mask == 16))
                && s.commands.iter().any(|c| matches!(c, Command::Draw(_)))
        });
        assert_eq!(twice, 0, "scenes tried more than once");
        assert_eq!(minimized.commands.len(), 3, "{minimized:?}");
    }
}

#[cfg(test)]
mod structure_tests {
    use super::*;
    use umbra_cases::conformance::kit;
    use umbra_cases::ir::{Filter, ReadBuffer};

    /// A draw into framebuffer object 0, blitted out of it into the default framebuffer.
    fn through_an_fbo() -> Scene {
        let mut scene = kit::scene_with(
            "f",
            "t",
            8,
            8,
            vec![
                Command::BindFramebuffer(FramebufferRef::Fbo(0)),
                kit::flat(kit::full_viewport(0.5), [0.5, 0.25, 0.0, 1.0]),
                Command::BindDrawFramebuffer(FramebufferRef::Default),
                kit::color_blit([0, 0, 2, 2], [4, 4, 8, 8], Filter::Linear),
                Command::BindReadFramebuffer(FramebufferRef::Default),
                Command::ReadBack(ReadBuffer::Color),
            ],
        );
        scene.textures = vec![kit::texture(umbra_cases::ir::Format::Rgba8, 2, 2, 1)];
        scene.framebuffers = vec![kit::texture_fbo(0, 0)];
        scene
    }

    #[test]
    fn an_inlined_framebuffer_object_is_bound_nowhere() {
        let scene = through_an_fbo();
        let inlined = inlined(&scene, 0).expect("framebuffer 0 is bound");
        let binds = |s: &Scene, f: FramebufferRef| {
            s.commands
                .iter()
                .filter(|c| {
                    matches!(c, Command::BindFramebuffer(g) | Command::BindDrawFramebuffer(g)
                        | Command::BindReadFramebuffer(g) if *g == f)
                })
                .count()
        };
        assert_eq!(binds(&inlined, FramebufferRef::Fbo(0)), 0);
        assert_eq!(binds(&inlined, FramebufferRef::Default), 3);
        assert_eq!(inlined.commands.len(), scene.commands.len());
        // One it binds nowhere gives no candidate.
        assert!(super::inlined(&scene, 1).is_none());
        assert!(candidates(&scene).contains(&inlined));
    }

    #[test]
    fn each_set_channel_of_a_colour_is_zeroed_alone() {
        let Command::Draw(flat) = &through_an_fbo().commands[1] else {
            panic!("a draw")
        };
        // The constant (0.5, 0.25, 0, 1): three channels set.
        let zeroed: Vec<[f32; 4]> = zeroed_channels(flat)
            .iter()
            .map(|d| match &d.program {
                Program::Outputs(s) => match s[0] {
                    Source::Constant(c) => c,
                    _ => panic!("{s:?}"),
                },
                p => panic!("{p:?}"),
            })
            .collect();
        assert_eq!(
            zeroed,
            [
                [0.0, 0.25, 0.0, 1.0],
                [0.5, 0.0, 0.0, 1.0],
                [0.5, 0.25, 0.0, 0.0]
            ]
        );
        // A varying: its channel at every vertex.
        let mut d = flat.clone();
        d.program = Program::Outputs(vec![Source::Varying(0)]);
        for (n, v) in d.vertices.iter_mut().enumerate() {
            v.varyings = vec![[0.0, n as f32, 0.0, 0.0]];
        }
        let zeroed = zeroed_channels(&d);
        assert_eq!(zeroed.len(), 1);
        assert!(zeroed[0].vertices.iter().all(|v| v.varyings[0] == [0.0; 4]));
    }
}
