//! The scene classes issue #15 names, each counted over the first 200 cases of seed 1 by a
//! detector that reads only the IR: a class falling under its floor means the generators
//! stopped reaching it. The floors are about half of the counts measured (in the comments).

use umbra_cases::ir::*;
use umbra_cases::strategy::generate;
use umbra_cases::strategy::geometry::CLIP_CROSSING;

const SEED: u64 = 1;
const CASES: usize = 200;

/// A triangle as grid points of the 64-pixel reference target (1/256 pixel steps, from x / w).
type Tri = [(i64, i64); 3];

fn grid(d: &Draw) -> Vec<Tri> {
    let g = |p: f32, w: f32| ((p / w + 1.0) * 8192.0).round() as i64;
    d.vertices
        .chunks(3)
        .map(|t| {
            [0, 1, 2].map(|k| {
                (
                    g(t[k].position[0], t[k].position[3]),
                    g(t[k].position[1], t[k].position[3]),
                )
            })
        })
        .collect()
}

/// Twice the signed area (positive counter-clockwise).
fn area2(t: &Tri) -> i64 {
    let [a, b, c] = *t;
    (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
}

/// Which side of the line through `p`, `q` the point `r` lies on.
fn side(p: (i64, i64), q: (i64, i64), r: (i64, i64)) -> i64 {
    ((q.0 - p.0) * (r.1 - p.1) - (q.1 - p.1) * (r.0 - p.0)).signum()
}

/// The sides of a shared edge the two apexes lie on, for each edge `a` and `b` share (both
/// endpoints in common): `(side of a's apex, side of b's apex)`.
fn shared_edge_sides(a: &Tri, b: &Tri) -> Vec<(i64, i64)> {
    let mut out = Vec::new();
    for i in 0..3 {
        let (p, q, apex_a) = (a[i], a[(i + 1) % 3], a[(i + 2) % 3]);
        if p == q {
            continue;
        }
        for j in 0..3 {
            let (r, s, apex_b) = (b[j], b[(j + 1) % 3], b[(j + 2) % 3]);
            if (r, s) == (p, q) || (r, s) == (q, p) {
                out.push((side(p, q, apex_a), side(p, q, apex_b)));
            }
        }
    }
    out
}

fn pairs(ts: &[Tri]) -> impl Iterator<Item = (&Tri, &Tri)> {
    ts.iter()
        .enumerate()
        .flat_map(move |(i, a)| ts[i + 1..].iter().map(move |b| (a, b)))
}

/// Two triangles on one edge with both apexes on the same side, of the same winding.
fn fold(ts: &[Tri]) -> bool {
    pairs(ts).any(|(a, b)| {
        area2(a) != 0
            && area2(a).signum() == area2(b).signum()
            && shared_edge_sides(a, b)
                .iter()
                .any(|&(x, y)| x == y && x != 0)
    })
}

/// `b` is `a` mirrored vertex by vertex about a vertical or horizontal line, sharing an edge
/// on that line (opposite sides, opposite windings).
fn mirrored_on_an_edge(ts: &[Tri]) -> bool {
    pairs(ts).any(|(a, b)| {
        let vertical = (0..3).all(|k| a[k].1 == b[k].1 && a[k].0 + b[k].0 == a[0].0 + b[0].0);
        let horizontal = (0..3).all(|k| a[k].0 == b[k].0 && a[k].1 + b[k].1 == a[0].1 + b[0].1);
        area2(a) != 0
            && area2(a) == -area2(b)
            && (vertical || horizontal)
            && shared_edge_sides(a, b)
                .iter()
                .any(|&(x, y)| x == -y && x != 0)
    })
}

/// A triangle of non-zero area whose apex lies within 1/32 pixel (8 grid steps) of the line
/// through its longest edge: the vertex snapping the spec allows can flip its facing.
fn near_degenerate(t: &Tri) -> bool {
    let len2 = |p: (i64, i64), q: (i64, i64)| ((q.0 - p.0).pow(2) + (q.1 - p.1).pow(2)) as f64;
    let longest = (0..3)
        .map(|i| len2(t[i], t[(i + 1) % 3]))
        .fold(0.0, f64::max)
        .sqrt();
    let a = area2(t);
    a != 0 && longest >= 256.0 && (a.abs() as f64 / longest) < 8.0
}

/// Any vertex outside the clip volume in x, y or z.
fn crosses_clip_volume(d: &Draw) -> bool {
    d.vertices.iter().any(|v| {
        let [x, y, z, w] = v.position;
        x.abs() > w || y.abs() > w || z < 0.0 || z > w
    })
}

fn blend_constant_factor(b: &BlendState) -> bool {
    use BlendFactor::*;
    let k = |f: BlendFactor| {
        matches!(
            f,
            ConstantColor | OneMinusConstantColor | ConstantAlpha | OneMinusConstantAlpha
        )
    };
    let c = b.color;
    b.enabled
        && !matches!(c.equation, BlendEquation::Min | BlendEquation::Max)
        && (k(c.src) || k(c.dst) || k(b.alpha.src) || k(b.alpha.dst))
}

fn overlap(a: [i32; 4], b: [i32; 4]) -> bool {
    let span = |r: [i32; 4], k: usize| (r[k].min(r[k + 2]), r[k].max(r[k + 2]));
    (0..2).all(|k| {
        let ((a0, a1), (b0, b1)) = (span(a, k), span(b, k));
        a0 < b1 && b0 < a1
    })
}

/// The state a walk over a scene's commands keeps.
#[derive(Default)]
struct State {
    read: Option<FramebufferRef>,
    draw: Option<FramebufferRef>,
    stencil: StencilState,
    raster: RasterState,
    depth: DepthState,
    blend: BlendState,
    blend_color: [f32; 4],
    /// A depth blit whose destination is not its source rectangle (offset, scaled or flipped).
    moved_depth_blit: bool,
    /// Earlier draws: clip positions and program.
    draws: Vec<(Vec<[f32; 4]>, Program)>,
    /// The command before this one was a draw of this program and geometry.
    previous_draw: Option<(Vec<Tri>, Program)>,
}

/// Every class, by name, with what a scene shows of it.
#[derive(Default, Debug)]
struct Classes {
    fold: bool,
    mirrored_on_an_edge: bool,
    quad_over_two_draws: bool,
    depth_blit_then_equal: bool,
    snorm_constant_beyond_one: bool,
    float_constant_above_one: bool,
    near_degenerate_two_sided: bool,
    programs_over_the_same_geometry: bool,
    other_geometry_under_equal: bool,
    crosses_clip_volume: bool,
    sampled_depth: bool,
    mixed_size_attachments: bool,
    self_overlapping_blit: bool,
    several_errors: bool,
    sampled_color: Vec<Format>,
    /// A post-processing pass over what the scene drew (its colour, and depth or velocity).
    depth_of_field: bool,
    motion_blur: bool,
    /// A framebuffer drawn to with a DEPTH or STENCIL image that a later DEPTH_STENCIL
    /// attachment replaced.
    replaced_attachment: bool,
}

fn fbo(s: &Scene, f: Option<FramebufferRef>) -> Option<&Framebuffer> {
    match f {
        Some(FramebufferRef::Fbo(i)) => s.framebuffers.get(i as usize),
        _ => None,
    }
}

fn image_format(s: &Scene, a: &Attachment) -> Option<(Format, u32, u32)> {
    match *a {
        Attachment::Texture { texture, .. } => s
            .textures
            .get(texture as usize)
            .map(|t| (t.format, t.width, t.height)),
        Attachment::Renderbuffer(r) => s
            .renderbuffers
            .get(r as usize)
            .map(|r| (r.format, r.width, r.height)),
    }
}

/// The colour formats draws into `f` land in (RGBA8 for the default framebuffer).
fn color_formats(s: &Scene, f: Option<FramebufferRef>) -> Vec<Format> {
    match fbo(s, f) {
        Some(fb) => fb
            .attachments
            .iter()
            .filter(|(p, _)| matches!(p, AttachmentPoint::Color(_)))
            .filter_map(|(_, a)| image_format(s, a).map(|f| f.0))
            .collect(),
        None => vec![Format::Rgba8],
    }
}

fn classify(s: &Scene) -> Classes {
    let mut c = Classes::default();
    let mut t = State {
        read: Some(FramebufferRef::Default),
        draw: Some(FramebufferRef::Default),
        ..State::default()
    };
    for cmd in &s.commands {
        let mut drew = None;
        match cmd {
            Command::BindFramebuffer(f) => (t.read, t.draw) = (Some(*f), Some(*f)),
            Command::BindReadFramebuffer(f) => t.read = Some(*f),
            Command::BindDrawFramebuffer(f) => t.draw = Some(*f),
            Command::Stencil(st) => t.stencil = *st,
            Command::Raster(r) => t.raster = *r,
            Command::Depth(d) => t.depth = *d,
            Command::Blend {
                draw_buffer: None,
                state,
            } => t.blend = *state,
            Command::BlendColor(k) => t.blend_color = *k,
            Command::Blit(b) => {
                t.moved_depth_blit |= b.mask.depth && b.src != b.dst;
                c.self_overlapping_blit |= t.read == t.draw && overlap(b.src, b.dst);
                let broken_read = fbo(s, t.read).is_some_and(|f| f.attachments.is_empty());
                c.several_errors |=
                    broken_read && b.filter == Filter::Linear && (b.mask.depth || b.mask.stencil);
            }
            Command::Draw(d) => {
                let ts = grid(d);
                c.fold |= fold(&ts);
                c.mirrored_on_an_edge |= mirrored_on_an_edge(&ts);
                if let Some((prev, program)) = &t.previous_draw {
                    c.quad_over_two_draws |= *program == d.program
                        && prev.iter().any(|a| {
                            ts.iter().any(|b| {
                                area2(a).signum() == area2(b).signum()
                                    && shared_edge_sides(a, b)
                                        .iter()
                                        .any(|&(x, y)| x == -y && x != 0)
                            })
                        });
                }
                let equal = t.depth.enabled && t.depth.func == CompareFunc::Equal;
                c.depth_blit_then_equal |= equal && t.moved_depth_blit;
                let formats = color_formats(s, t.draw);
                let beyond = |limit: f32| t.blend_color.iter().any(|k| k.abs() > limit);
                let constant = blend_constant_factor(&t.blend);
                c.snorm_constant_beyond_one |=
                    constant && beyond(1.0) && formats.contains(&Format::Rgba8Snorm);
                c.float_constant_above_one |= constant
                    && t.blend_color.iter().any(|&k| k > 1.0)
                    && formats.iter().any(|f| f.is_float_color());
                c.near_degenerate_two_sided |= t.stencil.enabled
                    && t.stencil.front != t.stencil.back
                    && t.raster.cull.is_none()
                    && ts.iter().any(near_degenerate);
                let p: Vec<[f32; 4]> = d.vertices.iter().map(|v| v.position).collect();
                c.programs_over_the_same_geometry |= t
                    .draws
                    .iter()
                    .any(|(q, prog)| *q == p && *prog != d.program);
                c.other_geometry_under_equal |=
                    equal && !t.draws.is_empty() && t.draws.iter().all(|(q, _)| *q != p);
                c.crosses_clip_volume |= crosses_clip_volume(d);
                c.depth_of_field |= matches!(d.program, Program::DepthOfField(_));
                c.motion_blur |= matches!(d.program, Program::MotionBlur(_));
                if let Program::Outputs(outputs) = &d.program {
                    for o in outputs {
                        let Source::Texture {
                            texture, filter, ..
                        } = *o
                        else {
                            continue;
                        };
                        let Some(tex) = s.textures.get(texture as usize) else {
                            continue;
                        };
                        let depth = matches!(
                            tex.format,
                            Format::Depth24Stencil8 | Format::Depth32f | Format::Depth32fStencil8
                        );
                        c.sampled_depth |= depth && filter == Filter::Nearest;
                        if tex.format.is_color() && !c.sampled_color.contains(&tex.format) {
                            c.sampled_color.push(tex.format);
                        }
                    }
                }
                if let Some(fb) = fbo(s, t.draw) {
                    c.replaced_attachment |=
                        fb.attachments.iter().enumerate().any(|(k, (p, _))| {
                            matches!(p, AttachmentPoint::Depth | AttachmentPoint::Stencil)
                                && fb.attachments[k + 1..]
                                    .iter()
                                    .any(|(q, _)| *q == AttachmentPoint::DepthStencil)
                        });
                    let sizes: Vec<(u32, u32)> = fb
                        .attachments
                        .iter()
                        .filter(|(p, _)| matches!(p, AttachmentPoint::Color(_)))
                        .filter_map(|(_, a)| image_format(s, a).map(|f| (f.1, f.2)))
                        .collect();
                    c.mixed_size_attachments |= sizes.windows(2).any(|w| w[0] != w[1]);
                }
                t.draws.push((p, d.program.clone()));
                drew = Some((ts, d.program.clone()));
            }
            _ => {}
        }
        t.previous_draw = drew;
    }
    c
}

/// Commands per scene and texels allocated per scene (default framebuffer, textures and
/// renderbuffers), averaged.
fn sizes(scenes: &[Scene]) -> (f64, f64) {
    let n = scenes.len() as f64;
    let commands: usize = scenes.iter().map(|s| s.commands.len()).sum();
    let texels: u64 = scenes
        .iter()
        .map(|s| {
            let d = &s.default_framebuffer;
            d.width as u64 * d.height as u64
                + s.textures
                    .iter()
                    .map(|t| t.width as u64 * t.height as u64)
                    .sum::<u64>()
                + s.renderbuffers
                    .iter()
                    .map(|r| r.width as u64 * r.height as u64)
                    .sum::<u64>()
        })
        .sum();
    (commands as f64 / n, texels as f64 / n)
}

/// Each class reaches its floor in seed 1's first 200 cases, and the sampled colour formats are
/// every colour format. Counts measured when written (scenes of 200), floors about half:
/// see the table in the assertion message.
#[test]
fn every_class_of_issue_15_is_reached_in_seed_1() {
    let scenes = generate(SEED, CASES);
    let classes: Vec<Classes> = scenes.iter().map(classify).collect();
    let count = |f: &dyn Fn(&Classes) -> bool| classes.iter().filter(|c| f(c)).count();
    let table: Vec<(&str, usize, usize)> = vec![
        ("fold (same side, same winding)", count(&|c| c.fold), 10),
        (
            "mirror image on a shared edge",
            count(&|c| c.mirrored_on_an_edge),
            10,
        ),
        ("quad over two draws", count(&|c| c.quad_over_two_draws), 8),
        (
            "depth blit then EQUAL",
            count(&|c| c.depth_blit_then_equal),
            6,
        ),
        (
            "SNORM, constant beyond ±1",
            count(&|c| c.snorm_constant_beyond_one),
            6,
        ),
        (
            "float, constant above 1",
            count(&|c| c.float_constant_above_one),
            6,
        ),
        (
            "near-degenerate, two-sided stencil",
            count(&|c| c.near_degenerate_two_sided),
            6,
        ),
        (
            "programs over the same geometry",
            count(&|c| c.programs_over_the_same_geometry),
            10,
        ),
        (
            "other geometry under EQUAL",
            count(&|c| c.other_geometry_under_equal),
            10,
        ),
        ("sampled depth (NEAREST)", count(&|c| c.sampled_depth), 6),
        (
            "mixed-size colour attachments",
            count(&|c| c.mixed_size_attachments),
            6,
        ),
        (
            "self-overlapping blit",
            count(&|c| c.self_overlapping_blit),
            6,
        ),
        (
            "several errors in one command",
            count(&|c| c.several_errors),
            6,
        ),
        (
            "a colour texture sampled",
            count(&|c| !c.sampled_color.is_empty()),
            8,
        ),
        ("depth-of-field pass", count(&|c| c.depth_of_field), 4),
        ("motion-blur pass", count(&|c| c.motion_blur), 4),
        (
            "depth or stencil image replaced by DEPTH_STENCIL",
            count(&|c| c.replaced_attachment),
            6,
        ),
    ];
    let crossing = count(&|c| c.crosses_clip_volume);
    let (commands, texels) = sizes(&scenes);
    let report: String = table
        .iter()
        .map(|(name, n, floor)| format!("{name}: {n} (floor {floor})\n"))
        .collect();
    println!("{report}crossing the clip volume: {crossing}\nmean commands {commands:.2}, mean texels {texels:.0}");
    for (name, n, floor) in &table {
        assert!(n >= floor, "{name}: {n} of {CASES} under {floor}\n{report}");
    }
    // Clip-crossing geometry is generated exactly when it is switched on.
    if CLIP_CROSSING {
        assert!(crossing >= 6, "crossing the clip volume: {crossing}");
    } else {
        assert_eq!(crossing, 0, "crossing the clip volume while switched off");
    }
    // Every colour format is some program's input.
    let sampled: Vec<Format> = classes
        .iter()
        .flat_map(|c| c.sampled_color.iter().copied())
        .collect();
    let per_format: Vec<(Format, usize)> = Format::ALL
        .into_iter()
        .filter(|f| f.is_color())
        .map(|f| (f, sampled.iter().filter(|&&g| g == f).count()))
        .collect();
    println!("scenes sampling each colour format: {per_format:?}");
    for (f, n) in per_format {
        assert!(n >= 1, "{f:?} is no program's input in {CASES} cases");
    }
}

/// The detectors themselves tell each class from its neighbours, on hand-made triangles.
#[test]
fn the_detectors_tell_the_classes_apart() {
    let (a, b) = ((0, 0), (1024, 0));
    // Apexes (512, 512) and (256, 256) lie on one side of a-b: a fold.
    assert!(fold(&[[a, b, (512, 512)], [a, b, (256, 256)]]));
    // Opposite sides (a quad's halves): no fold.
    assert!(!fold(&[[a, b, (512, 512)], [b, a, (512, -512)]]));
    // Mirrored about x = 0 sharing the edge (0,0)-(0,1024).
    let t = [(0, 0), (0, 1024), (512, 300)];
    let m = [(0, 0), (0, 1024), (-512, 300)];
    assert!(mirrored_on_an_edge(&[t, m]));
    // Mirrored about x = 100: no shared edge.
    let m2 = [(200, 0), (200, 1024), (-312, 300)];
    assert!(!mirrored_on_an_edge(&[t, m2]));
    // Apex 4 steps from a 1024-step edge: near-degenerate; 64 steps is not; 0 is zero-area.
    assert!(near_degenerate(&[a, b, (512, 4)]));
    assert!(!near_degenerate(&[a, b, (512, 64)]));
    assert!(!near_degenerate(&[a, b, (512, 0)]));
    assert!(overlap([0, 0, 4, 4], [6, 6, 2, 2]));
    assert!(!overlap([0, 0, 4, 4], [4, 0, 8, 4]));
}
