//! The scene generators: every scene validates, generation is a function of the seed, the
//! shape of a scene is what the generators promise, and the edge values they are biased towards
//! do occur.

use proptest::prelude::*;
use umbra_cases::ir::*;
use umbra_cases::strategy::geometry::{CLIP_CROSSING, PERSPECTIVE_W};
use umbra_cases::strategy::plan::MAX_STEPS;
use umbra_cases::strategy::{case, case_key, generate, plan_tree, scene, ValueTree, SIZE};
use umbra_cases::validate::validate;

#[test]
fn generated_scenes_validate() {
    for s in generate(1, 400) {
        if let Err(e) = validate(&s) {
            panic!(
                "{}: {}: {}\n{}",
                s.name,
                e.path,
                e.message,
                umbra_cases::to_ron(&s)
            );
        }
    }
}

#[test]
fn generation_is_deterministic_for_a_seed() {
    let a = generate(7, 50);
    let b = generate(7, 50);
    assert_eq!(a, b);
    // A prefix of a longer run is the shorter run: scene i does not depend on n.
    assert_eq!(&generate(7, 80)[..50], &a[..]);
    // Another seed gives other scenes (the names differ by construction; compare the content).
    let c = generate(8, 50);
    let same = a
        .iter()
        .zip(&c)
        .filter(|(x, y)| x.commands == y.commands)
        .count();
    assert!(
        same < 5,
        "{same} of 50 scenes identical across seeds 7 and 8"
    );
}

fn is_state_or_draw(c: &Command) -> bool {
    !matches!(
        c,
        Command::ReadBack(_)
            | Command::BindFramebuffer(_)
            | Command::BindReadFramebuffer(_)
            | Command::BindDrawFramebuffer(_)
            | Command::Viewport(_)
    )
}

#[test]
fn scenes_have_the_promised_shape() {
    let (mut draws, mut crossing, mut passes) = (0, 0, 0);
    for i in 0..300 {
        let s = case(3, i);
        let plan = plan_tree(&case_key(3, i)).current();
        assert_eq!(
            (s.default_framebuffer.width, s.default_framebuffer.height),
            (SIZE, SIZE)
        );
        // Every buffer is cleared first: the default framebuffer's, and the FBO's after its bind.
        let full = |c: &Command| {
            matches!(
                c,
                Command::Clear(Clear {
                    color: Some(_),
                    depth: Some(_),
                    stencil: Some(_)
                })
            )
        };
        assert!(full(&s.commands[0]), "{}: {:?}", s.name, s.commands[0]);
        // (A framebuffer with no images is the one a command with two errors reads from.)
        let opening = if plan.fbo.is_none() {
            1
        } else {
            assert_eq!(
                s.commands[1],
                Command::BindFramebuffer(FramebufferRef::Fbo(0))
            );
            // An MRT FBO draws to both attachments before its clear.
            let mrt = s.framebuffers[0]
                .attachments
                .iter()
                .any(|(p, _)| *p == AttachmentPoint::Color(1));
            let clear_at = if mrt {
                assert_eq!(
                    s.commands[3],
                    Command::DrawBuffers(vec![
                        ColorBuffer::Attachment(0),
                        ColorBuffer::Attachment(1)
                    ])
                );
                4
            } else {
                3
            };
            assert!(
                full(&s.commands[clear_at]),
                "{}: {:?}",
                s.name,
                s.commands[clear_at]
            );
            clear_at + 1
        };
        // The steps end with read-backs, colour first (an MRT FBO's second attachment is
        // selected for its own colour read-back); then the post-processing pass, if planned.
        let first_read = s
            .commands
            .iter()
            .position(|c| matches!(c, Command::ReadBack(_)))
            .expect("a read-back");
        assert_eq!(s.commands[first_read], Command::ReadBack(ReadBuffer::Color));
        let reads = s.commands[first_read..]
            .iter()
            .take_while(|c| {
                matches!(
                    c,
                    Command::ReadBack(_) | Command::ReadBuffer(ColorBuffer::Attachment(1))
                )
            })
            .count();
        let (steps, post) = s.commands.split_at(first_read + reads);
        // 3 to MAX_STEPS steps; a StencilEdge step is two commands (clear, stencil), a blit
        // step one blit among binds, so the non-structural commands number 3..=2 * MAX_STEPS.
        let n = steps[opening..]
            .iter()
            .filter(|c| is_state_or_draw(c))
            .count();
        assert!((3..=2 * MAX_STEPS).contains(&n), "{}: {n} commands", s.name);
        // The pass: its last draw is the post program, its one read-back the last command.
        match plan.post {
            None => assert!(post.is_empty(), "{}: {post:?}", s.name),
            Some(_) => {
                passes += 1;
                assert_eq!(post.last(), Some(&Command::ReadBack(ReadBuffer::Color)));
                let read_backs = post.iter().filter(|c| matches!(c, Command::ReadBack(_)));
                assert_eq!(read_backs.count(), 1, "{}", s.name);
                let last_draw = post.iter().rev().find_map(|c| match c {
                    Command::Draw(d) => Some(&d.program),
                    _ => None,
                });
                assert!(
                    matches!(
                        last_draw,
                        Some(Program::DepthOfField(_) | Program::MotionBlur(_))
                    ),
                    "{}: {last_draw:?}",
                    s.name
                );
            }
        }
        for c in &s.commands {
            if let Command::Draw(d) = c {
                // A draw is generated inside the clip volume, or (with CLIP_CROSSING) crossing
                // it: the same kind of draw with x and y scaled by 2 and z mapped to 2z - 0.5.
                let inside = d.vertices.iter().all(|v| on_grid(v.position, 1.0).is_ok());
                if !inside {
                    if !CLIP_CROSSING {
                        panic!("{}: a draw leaves the clip volume", s.name);
                    }
                    for v in &d.vertices {
                        if let Err(e) = on_grid(v.position, 2.0) {
                            panic!("{}: neither inside nor crossing: {e}", s.name);
                        }
                    }
                    crossing += 1;
                }
                draws += 1;
            }
        }
    }
    // About one scene in ten ends with a post-processing pass.
    assert!(
        (10..=60).contains(&passes),
        "{passes} of 300 scenes with a pass"
    );
    // A tenth of the generated draws cross (fewer are seen: a crossing draw near the centre
    // stays inside, and covering, sampling and stencil-edge draws never cross).
    if CLIP_CROSSING {
        assert!(crossing * 40 >= draws, "{crossing} of {draws} draws cross");
    } else {
        assert_eq!(crossing, 0);
    }
}

/// Whether clip position `[x, y, z, w]` is a generated vertex scaled by `reach` (1 inside the
/// clip volume, 2 crossing it): w > 0 one of the perspective values (the oracle clips only
/// what crosses); window z, mapped back by `(z + (reach - 1) / 2) / reach`, in [0, 1]; and
/// `x / reach` (likewise y) on the subpixel grid.
fn on_grid([x, y, z, w]: [f32; 4], reach: f32) -> Result<(), String> {
    if !PERSPECTIVE_W.contains(&w) {
        return Err(format!("w = {w}"));
    }
    let z = (z / w + (reach - 1.0) / 2.0) / reach;
    if !(0.0..=1.0).contains(&z) {
        return Err(format!("z / w maps back to {z}"));
    }
    // Clip x is `x_ndc * reach * w` rounded once, where x_ndc is on the 1/256 grid of a 64, 32
    // or 16 pixel target: (x_ndc + 1) * size * 128 is an integer for the target's size; 16 is
    // the coarsest, so the 64 grid (which every coarser grid is part of) holds it. Recover the
    // grid point k from x / w (within an ulp of it) and check that k's x_ndc times w is x
    // exactly (reach is a power of two, so it changes no rounding).
    for p in [x, y] {
        let k = ((p / w / reach + 1.0) * 64.0 * 128.0).round();
        let ndc = k / 8192.0 - 1.0;
        if ndc * reach * w != p || !(-1.0..=1.0).contains(&ndc) {
            return Err(format!("{p} (w {w}) is off the grid"));
        }
    }
    Ok(())
}

/// The edges the generators are biased towards appear in a thousand scenes (each has a weight
/// of a few percent per step, so a thousand scenes hold dozens of each).
#[test]
fn edge_values_occur() {
    let scenes = generate(11, 1000);
    let commands: Vec<&Command> = scenes.iter().flat_map(|s| &s.commands).collect();
    let faces = || {
        commands.iter().filter_map(|c| match c {
            Command::Stencil(s) => Some([s.front, s.back]),
            _ => None,
        })
    };
    let any_face = |f: &dyn Fn(&StencilFace) -> bool| faces().flatten().any(|x| f(&x));
    assert!(any_face(&|f| f.reference == 0));
    assert!(any_face(&|f| f.reference == 255));
    assert!(any_face(&|f| f.reference > 255 || f.reference < 0));
    assert!(any_face(&|f| f.write_mask.count_ones() == 1));
    assert!(any_face(&|f| f.value_mask.count_ones() == 1));
    assert!(any_face(
        &|f| f.write_mask == 0x0F && f.dppass == StencilOp::Invert
    ));
    assert!(
        faces().any(|[f, b]| f != b),
        "no scene with distinct back-face state"
    );
    // INCR right after a clear to 255, DECR right after a clear to 0.
    let after_clear = |value: i32, op: StencilOp| {
        commands.windows(2).any(|w| match (w[0], w[1]) {
            (Command::Clear(c), Command::Stencil(s)) => {
                c.stencil == Some(value) && s.front.dppass == op
            }
            _ => false,
        })
    };
    assert!(after_clear(255, StencilOp::Incr));
    assert!(after_clear(0, StencilOp::Decr));
    let constants: Vec<[f32; 4]> = commands
        .iter()
        .filter_map(|c| match c {
            Command::BlendColor(k) => Some(*k),
            _ => None,
        })
        .collect();
    assert!(constants.contains(&[0.0; 4]));
    assert!(constants.contains(&[1.0; 4]));
    assert!(constants.iter().any(|k| k.iter().any(|&v| v > 1.0)));
    assert!(commands.iter().any(|c| matches!(c, Command::Blit(_))));
    assert!(commands.iter().any(|c| matches!(
        c,
        Command::Raster(RasterState {
            cull: Some(CullFace::FrontAndBack),
            ..
        })
    )));
    let draws = || {
        commands.iter().filter_map(|c| match c {
            Command::Draw(d) => Some(d),
            _ => None,
        })
    };
    assert!(draws().any(|d| d.vertices[0].varyings.is_empty()));
    assert!(draws().any(|d| d.vertices[0].varyings.len() == 1));
    // Sloped depth: some triangle whose three z differ.
    assert!(draws().any(|d| d
        .vertices
        .chunks(3)
        .any(|t| t[0].position[2] != t[1].position[2])));
    assert!(scenes.iter().any(|s| !s.framebuffers.is_empty()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The strategy itself, shrinking included, only produces valid scenes.
    #[test]
    fn strategy_scenes_validate(s in scene()) {
        prop_assert!(validate(&s).is_ok(), "{:?}", validate(&s));
    }
}

/// The triangles of a draw as grid points of the 64-pixel reference target (1/256 pixel steps):
/// `round((x / w + 1) * 8192)` (exact for powers of two; x / w is within an ulp otherwise), with
/// each vertex's w.
fn grid_triangles(d: &Draw) -> Vec<[(i64, i64, f32); 3]> {
    let g = |p: f32, w: f32| ((p / w + 1.0) * 8192.0).round() as i64;
    d.vertices
        .chunks(3)
        .map(|t| {
            [0, 1, 2].map(|k| {
                let [x, y, _, w] = t[k].position;
                (g(x, w), g(y, w), w)
            })
        })
        .collect()
}

/// Twice the signed area (positive counter-clockwise, y up).
fn area2(t: &[(i64, i64, f32); 3]) -> i64 {
    let [a, b, c] = *t;
    (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
}

fn draws(scenes: &[Scene]) -> impl Iterator<Item = &Draw> {
    scenes
        .iter()
        .flat_map(|s| &s.commands)
        .filter_map(|c| match c {
            Command::Draw(d) => Some(d),
            _ => None,
        })
}

/// Draws of seeds 1..=3, 300 scenes each, that have property `p`, per seed.
fn draws_with(p: impl Fn(&[[(i64, i64, f32); 3]], &Draw) -> bool) -> Vec<usize> {
    (1..=3)
        .map(|seed| {
            draws(&generate(seed, 300))
                .filter(|d| p(&grid_triangles(d), d))
                .count()
        })
        .collect()
}

/// Two triangles share an edge when two vertices of one are two of the other, traversed in
/// opposite directions, and both have the same non-zero winding (the halves of a quad).
fn shares_an_edge(a: &[(i64, i64, f32); 3], b: &[(i64, i64, f32); 3]) -> bool {
    let pos = |v: (i64, i64, f32)| (v.0, v.1);
    let same_winding = area2(a).signum() == area2(b).signum() && area2(a) != 0;
    same_winding
        && (0..3).any(|i| {
            let (p, q) = (pos(a[i]), pos(a[(i + 1) % 3]));
            (0..3).any(|j| pos(b[j]) == q && pos(b[(j + 1) % 3]) == p)
        })
}

/// `b` is `a` mirrored, vertex by vertex, about one vertical or one horizontal line, so the two
/// have opposite non-zero windings.
fn mirrors(a: &[(i64, i64, f32); 3], b: &[(i64, i64, f32); 3]) -> bool {
    let vertical = (0..3).all(|k| a[k].1 == b[k].1 && a[k].0 + b[k].0 == a[0].0 + b[0].0);
    let horizontal = (0..3).all(|k| a[k].0 == b[k].0 && a[k].1 + b[k].1 == a[0].1 + b[0].1);
    area2(a) != 0 && area2(a) == -area2(b) && (vertical || horizontal)
}

fn any_pair(
    ts: &[[(i64, i64, f32); 3]],
    p: impl Fn(&[(i64, i64, f32); 3], &[(i64, i64, f32); 3]) -> bool,
) -> bool {
    ts.iter()
        .enumerate()
        .any(|(i, a)| ts[i + 1..].iter().any(|b| p(a, b)))
}

/// Geometry classes. A draw step is one of about 9 steps per scene-chunk, and a scene holds
/// about 5 draws; of the draws, 2/9 are split quads, 2/9 mirrored pairs, 1/9 hold zero-area
/// triangles and 1/5 are in perspective, so 300 scenes hold hundreds of each. A free triangle
/// pair shares an edge or mirrors another with negligible probability (about 1 in 16385^2 per
/// coordinate pair), so without these classes the counts are near 0; the bounds below are a
/// fraction of what the weights give, per seed.
#[test]
fn geometry_classes_occur() {
    let quads = draws_with(|ts, _| any_pair(ts, shares_an_edge));
    assert!(
        quads.iter().all(|&n| n >= 60),
        "split quads per seed: {quads:?}"
    );
    let mirrored = draws_with(|ts, _| any_pair(ts, mirrors));
    assert!(
        mirrored.iter().all(|&n| n >= 60),
        "mirrored pairs per seed: {mirrored:?}"
    );
    // Zero-area triangles (collinear or repeated vertices) beside real ones.
    let degenerate =
        draws_with(|ts, _| ts.iter().any(|t| area2(t) == 0) && ts.iter().any(|t| area2(t) != 0));
    assert!(
        degenerate.iter().all(|&n| n >= 30),
        "with zero-area triangles: {degenerate:?}"
    );
    // Perspective: w varying over an interpolated triangle (so perspective correction matters).
    let perspective = draws_with(|ts, d| {
        !d.vertices[0].varyings.is_empty()
            && ts.iter().any(|t| t[0].2 != t[1].2 || t[0].2 != t[2].2)
    });
    assert!(
        perspective.iter().all(|&n| n >= 30),
        "perspective, interpolated: {perspective:?}"
    );
    // Both kinds of w: powers of two (exact window positions) and others (1/w rounds).
    for ws in [[0.5f32, 2.0, 4.0], [1.5, 3.0, 3.0]] {
        let n = draws_with(|ts, _| ts.iter().flatten().any(|v| ws.contains(&v.2)));
        assert!(n.iter().all(|&n| n >= 30), "w in {ws:?}: {n:?}");
    }
}

/// What the commands before a point of a scene left set: enough to tell whether a draw shows a
/// given edge.
#[derive(Default, Clone)]
struct Tracked {
    stencil: StencilState,
    stencil_clear: Option<i32>,
    blend: BlendState,
    blend_color: [f32; 4],
    raster: RasterState,
    in_fbo: bool,
    drew_in_fbo: bool,
}

/// Calls `at` with the state before each command of `s`.
fn walk(s: &Scene, mut at: impl FnMut(&Tracked, &Command)) {
    let mut t = Tracked::default();
    for c in &s.commands {
        at(&t, c);
        match c {
            Command::Stencil(st) => t.stencil = *st,
            Command::Clear(Clear {
                stencil: Some(v), ..
            }) => t.stencil_clear = Some(*v),
            Command::Blend { state, .. } => t.blend = *state,
            Command::BlendColor(k) => t.blend_color = *k,
            Command::Raster(r) => t.raster = *r,
            Command::BindFramebuffer(f) | Command::BindDrawFramebuffer(f) => {
                t.in_fbo = *f != FramebufferRef::Default
            }
            Command::Draw(_) => {
                t.drew_in_fbo |= t.in_fbo;
                // Stored stencil values are no longer the clear value's.
                t.stencil_clear = None;
            }
            _ => {}
        }
    }
}

/// Per seed 1..=5, how many of the first 200 scenes hold a command `p` accepts in the state
/// before it.
fn scenes_with(p: impl Fn(&Tracked, &Command) -> bool) -> Vec<usize> {
    (1..=5)
        .map(|seed| {
            generate(seed, 200)
                .iter()
                .filter(|s| {
                    let mut hit = false;
                    walk(s, |t, c| hit |= p(t, c));
                    hit
                })
                .count()
        })
        .collect()
}

fn faces(st: &StencilState) -> [StencilFace; 2] {
    [st.front, st.back]
}

fn ops(f: &StencilFace) -> [StencilOp; 3] {
    [f.sfail, f.dpfail, f.dppass]
}

/// Both windings among a draw's triangles.
fn two_faced(d: &Draw) -> bool {
    let ts = grid_triangles(d);
    ts.iter().any(|t| area2(t) > 0) && ts.iter().any(|t| area2(t) < 0)
}

/// The edges of the injected faults of the fuzzer (src/fuzz/fault.rs) occur in a form that
/// shows them, in every seed: each recipe is 1 in 6 chunks, a scene holds 3-6 chunks, so about
/// 70% of the scenes hold a recipe and each of the four recipes (blit: only with an FBO, a
/// quarter of the plans) appears in 10-20% of them: 200 scenes give 20-40 of each, the bounds
/// below are a third of that. Without the recipes a random step sequence hits these edges in a
/// few scenes per 200 (measured before them: the constant-alpha fault was found on seeds 1 and 4
/// only, in one scene each; INCR-wrap in 1 or 2 scenes per seed).
#[test]
fn fault_edges_occur_on_every_seed() {
    // A draw with blending enabled, CONSTANT_ALPHA or ONE_MINUS_CONSTANT_ALPHA on the colour
    // part under ADD/SUBTRACT/REVERSE_SUBTRACT, and a constant whose alpha differs from every
    // colour channel once clamped to [0, 1].
    let constant_alpha = scenes_with(|t, c| {
        let uses = |f: BlendFactor| {
            matches!(
                f,
                BlendFactor::ConstantAlpha | BlendFactor::OneMinusConstantAlpha
            )
        };
        let k = t.blend_color;
        matches!(c, Command::Draw(_))
            && t.blend.enabled
            && !matches!(
                t.blend.color.equation,
                BlendEquation::Min | BlendEquation::Max
            )
            && (uses(t.blend.color.src) || uses(t.blend.color.dst))
            && k[..3].iter().all(|&v| v.clamp(0.0, 1.0) != k[3])
    });
    assert!(
        constant_alpha.iter().all(|&n| n >= 8),
        "constant alpha: {constant_alpha:?}"
    );
    // A draw right after a stencil clear to 255 under INCR on both faces.
    let incr = scenes_with(|t, c| {
        matches!(c, Command::Draw(_))
            && t.stencil.enabled
            && t.stencil_clear == Some(255)
            && faces(&t.stencil)
                .iter()
                .all(|f| ops(f).contains(&StencilOp::Incr))
    });
    assert!(incr.iter().all(|&n| n >= 5), "INCR at 255: {incr:?}");
    // A draw under INVERT (and only KEEP besides) with a partial write mask.
    let invert = scenes_with(|t, c| {
        matches!(c, Command::Draw(_))
            && t.stencil.enabled
            && faces(&t.stencil).iter().any(|f| {
                let m = f.write_mask & 0xFF;
                ops(f).contains(&StencilOp::Invert)
                    && ops(f)
                        .iter()
                        .all(|o| matches!(o, StencilOp::Keep | StencilOp::Invert))
                    && m != 0
                    && m != 0xFF
            })
    });
    assert!(
        invert.iter().all(|&n| n >= 5),
        "INVERT, partial mask: {invert:?}"
    );
    // A draw facing both ways, no culling, under differing front and back stencil state.
    let swapped = scenes_with(|t, c| match c {
        Command::Draw(d) => {
            t.stencil.enabled
                && t.stencil.front != t.stencil.back
                && t.raster.cull.is_none()
                && two_faced(d)
        }
        _ => false,
    });
    assert!(swapped.iter().all(|&n| n >= 8), "two-faced: {swapped:?}");
    // A LINEAR blit scaled on an axis, of an FBO drawn into.
    let linear = scenes_with(|t, c| match c {
        Command::Blit(b) => {
            let span = |r: [i32; 4], axis: usize| (r[axis + 2] - r[axis]).abs();
            b.filter == Filter::Linear
                && t.drew_in_fbo
                && (0..2).any(|a| span(b.src, a) != span(b.dst, a))
        }
        _ => false,
    });
    assert!(
        linear.iter().all(|&n| n >= 5),
        "scaled LINEAR blits: {linear:?}"
    );
}

/// MRT: some FBOs have a second colour attachment, drawn to through DrawBuffers with two
/// different outputs, with per-buffer blend state and colour masks, and both buffers read back.
#[test]
fn mrt_with_per_buffer_state_occurs() {
    let (mut mrt, mut indexed, mut read_both) = (0, 0, 0);
    for s in generate(1, 300) {
        let two = s.commands.contains(&Command::DrawBuffers(vec![
            ColorBuffer::Attachment(0),
            ColorBuffer::Attachment(1),
        ]));
        if !two {
            continue;
        }
        mrt += 1;
        if s.commands.iter().any(|c| {
            matches!(
                c,
                Command::Blend {
                    draw_buffer: Some(1),
                    ..
                } | Command::ColorMask {
                    draw_buffer: Some(1),
                    ..
                }
            )
        }) {
            indexed += 1;
        }
        let reads = s
            .commands
            .iter()
            .filter(|c| **c == Command::ReadBack(ReadBuffer::Color))
            .count();
        if reads == 2 {
            read_both += 1;
        }
        // Every draw into it (after its DrawBuffers, before a blit binds the default
        // framebuffer or the read-backs) writes two outputs, one per buffer, which differ.
        let start = s
            .commands
            .iter()
            .position(|c| matches!(c, Command::DrawBuffers(_)))
            .expect("DrawBuffers");
        for c in s.commands[start..].iter().take_while(|c| {
            !matches!(
                c,
                Command::BindReadFramebuffer(_)
                    | Command::BindFramebuffer(_)
                    | Command::ReadBack(_)
            )
        }) {
            if let Command::Draw(d) = c {
                let Program::Outputs(o) = &d.program else {
                    panic!("{}: {:?}", s.name, d.program)
                };
                assert_eq!(o.len(), 2, "{}: {:?}", s.name, d.program);
                assert_ne!(o[0], o[1], "{}", s.name);
            }
        }
    }
    // 3 in 10 scenes have an FBO, 2 in 5 of those two attachments: 38 in 300. Both buffers are
    // read where no program samples an image and no depth blit leaves the FBO: 5 of them.
    assert!(mrt >= 10, "{mrt} MRT scenes");
    assert!(indexed >= 5, "{indexed} MRT scenes with per-buffer state");
    assert!(
        read_both >= 5,
        "{read_both} of {mrt} MRT scenes reading both buffers"
    );
}

/// State before a command, for the classes of GL 4.6 Appendix A and §17.3.6.5.
#[derive(Default)]
struct Seen {
    /// The colour format draws land in (the FBO's, or RGBA8 on the default framebuffer).
    target: Option<Format>,
    blend: BlendState,
    blend_color: [f32; 4],
    depth: DepthState,
    depth_blit: bool,
    /// Earlier draws: vertex positions and program.
    draws: Vec<(Vec<[f32; 4]>, Program)>,
}

fn positions(d: &Draw) -> Vec<[f32; 4]> {
    d.vertices.iter().map(|v| v.position).collect()
}

/// Per seed 1..=5, how many of the first 200 scenes hold a draw `p` accepts in the state
/// before it.
fn scenes_drawing(p: impl Fn(&Seen, &Draw) -> bool) -> Vec<usize> {
    (1..=5)
        .map(|seed| {
            generate(seed, 200)
                .iter()
                .filter(|s| {
                    let fbo_format = s.textures.first().map(|t| t.format);
                    let mut t = Seen {
                        target: Some(Format::Rgba8),
                        ..Seen::default()
                    };
                    let mut hit = false;
                    for c in &s.commands {
                        match c {
                            Command::Draw(d) => {
                                hit |= p(&t, d);
                                t.draws.push((positions(d), d.program.clone()));
                            }
                            Command::Blend {
                                draw_buffer: None,
                                state,
                            } => t.blend = *state,
                            Command::BlendColor(k) => t.blend_color = *k,
                            Command::Depth(d) => t.depth = *d,
                            Command::Blit(b) => t.depth_blit |= b.mask.depth,
                            Command::BindFramebuffer(f) | Command::BindDrawFramebuffer(f) => {
                                t.target = match f {
                                    FramebufferRef::Default => Some(Format::Rgba8),
                                    FramebufferRef::Fbo(_) => fbo_format,
                                }
                            }
                            _ => {}
                        }
                    }
                    hit
                })
                .count()
        })
        .collect()
}

/// Blending on with a factor made of the constant, which has a channel beyond [-1, 1].
fn constant_beyond_one(t: &Seen) -> bool {
    use BlendFactor::*;
    let constant = |f: BlendFactor| {
        matches!(
            f,
            ConstantColor | OneMinusConstantColor | ConstantAlpha | OneMinusConstantAlpha
        )
    };
    let c = t.blend.color;
    t.blend.enabled
        && !matches!(c.equation, BlendEquation::Min | BlendEquation::Max)
        && (constant(c.src) || constant(c.dst))
        && t.blend_color.iter().any(|k| k.abs() > 1.0)
}

fn depth_equal(t: &Seen) -> bool {
    t.depth.enabled && t.depth.func == CompareFunc::Equal
}

/// The classes where a driver that clamps the blend constant, treats EQUAL as LEQUAL, or reuses
/// a depth across programs or blits shows: before the invariance-and-constant recipe, 200 cases
/// of seed 1 let such a driver pass. Measured per 200 scenes of seeds 1..=5: SNORM 2-9, float
/// 3-8, EQUAL after a depth blit 4-8, another program over the same geometry 21-35, other
/// geometry under EQUAL 27-40; the bounds are at or below the least of each.
#[test]
fn invariance_and_blend_constant_classes_occur_on_every_seed() {
    let snorm =
        scenes_drawing(|t, _| t.target == Some(Format::Rgba8Snorm) && constant_beyond_one(t));
    assert!(
        snorm.iter().all(|&n| n >= 2),
        "SNORM, constant beyond 1: {snorm:?}"
    );
    let float = scenes_drawing(|t, _| {
        matches!(t.target, Some(Format::Rgba16f | Format::Rgba32f)) && constant_beyond_one(t)
    });
    assert!(
        float.iter().all(|&n| n >= 2),
        "float, constant beyond 1: {float:?}"
    );
    let after_depth_blit = scenes_drawing(|t, _| t.depth_blit && depth_equal(t));
    assert!(
        after_depth_blit.iter().all(|&n| n >= 3),
        "EQUAL after a depth blit: {after_depth_blit:?}"
    );
    let other_program = scenes_drawing(|t, d| {
        let p = positions(d);
        t.draws
            .iter()
            .any(|(q, prog)| *q == p && *prog != d.program)
    });
    assert!(
        other_program.iter().all(|&n| n >= 8),
        "same geometry, another program: {other_program:?}"
    );
    let other_geometry = scenes_drawing(|t, d| {
        let p = positions(d);
        depth_equal(t) && !t.draws.is_empty() && t.draws.iter().all(|(q, _)| *q != p)
    });
    assert!(
        other_geometry.iter().all(|&n| n >= 8),
        "other geometry under EQUAL: {other_geometry:?}"
    );
}
