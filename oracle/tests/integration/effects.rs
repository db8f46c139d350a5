//! The lecture's multi-pass effects (cases/src/scenes/effects) on the oracle in spec mode:
//! each scene validates and runs, effect-specific facts derived by hand from the geometry hold
//! exactly, and every driver profile predicts values the spec allows.
//!
//! Screen regions come from the scene's own matrices (glam): the screen outline of a convex
//! object is the convex hull of its projected corners. A pixel "deep inside" a region has its
//! centre at least `MARGIN` pixels inside every edge, "deep outside" at least `MARGIN` pixels
//! outside one edge: farther than any tie, snapping (1/32 px) or interpolation slack reaches,
//! so the spec fixes its coverage, except near a mesh edge the clip volume cuts (within
//! `CLIP_MARGIN`), where the two triangles sharing it need not meet.

use crate::sweep::DRIVERS;
use umbra_cases::ir::{Command, Format, Rect, Scene};
use umbra_cases::scenes::effects::glam::{Mat4, Vec2, Vec3};
use umbra_cases::scenes::effects::kit::Solid;
use umbra_cases::scenes::effects::{self, accumulation, blit, dof, kit, motion_blur, mrt};
use umbra_cases::scenes::effects::{reflection, shadow};
use umbra_oracle::lint::LintKind;
use umbra_oracle::prediction::Prediction;
use umbra_oracle::rule::Rule;
use umbra_oracle::store::Plane;
use umbra_oracle::Driver;
use umbra_oracle::{predict, Model};

const MARGIN: f32 = 1.0;

/// A convex screen region, counter-clockwise.
struct Hull(Vec<Vec2>);

impl Hull {
    /// The convex hull of `points` (Andrew's monotone chain).
    fn of(mut p: Vec<Vec2>) -> Hull {
        p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
        let mut h: Vec<Vec2> = Vec::new();
        for pass in 0..2 {
            let start = h.len();
            let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
                Box::new(p.iter())
            } else {
                Box::new(p.iter().rev())
            };
            for &q in iter {
                while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                    h.pop();
                }
                h.push(q);
            }
            h.pop();
        }
        Hull(h)
    }

    /// The screen outline of world points under `mvp` on a `size` viewport.
    fn projected(mvp: Mat4, points: &[Vec3], size: u32) -> Hull {
        Hull::of(
            points
                .iter()
                .map(|p| kit::window(mvp, *p, size).truncate())
                .collect(),
        )
    }

    /// Signed distance of pixel (x, y)'s centre to the nearest edge, positive inside.
    fn depth(&self, x: u32, y: u32) -> f32 {
        let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let n = self.0.len();
        (0..n)
            .map(|i| {
                let (a, b) = (self.0[i], self.0[(i + 1) % n]);
                (b - a).perp_dot(c - a) / (b - a).length()
            })
            .fold(f32::INFINITY, f32::min)
    }

    fn inside(&self, x: u32, y: u32) -> bool {
        self.depth(x, y) >= MARGIN
    }

    fn outside(&self, x: u32, y: u32) -> bool {
        self.depth(x, y) <= -MARGIN
    }
}

/// How close to an edge cut by the clip volume a pixel centre may be for its coverage to be
/// open. Clipping makes a new vertex on the cut edge (GL 4.6 §13.7), snapped like any other
/// (half a 1/16 px) and computed in floating point (§2.3.4.1: 8e-5 x its distance from the
/// viewport centre, well under 0.01 px in these views); each polygon on a shared edge makes its
/// own, so the edge's clipped endpoints need not be identical and §14.6.1's "exactly one of the
/// polygons" no longer holds along it: 0, 1 or 2 fragments within sqrt(2) x 0.04 px (0.06) of
/// the line, the reach of the ends' boxes, which the oracle bounds exactly. Pixels farther than
/// this margin are decided (an edge on the pixel grid, 0.5 px from the centres, stays decided).
const CLIP_MARGIN: f32 = 0.1;

/// The window segments (in their draw's viewport) of the triangle edges that the clip volume
/// -w <= x, y <= w, 0 <= z <= w cuts, with the index of the draw command.
fn clipped_edges(scene: &Scene) -> Vec<(usize, [Vec2; 2])> {
    let mut viewport = Rect {
        x: 0,
        y: 0,
        width: scene.default_framebuffer.width,
        height: scene.default_framebuffer.height,
    };
    let mut edges = Vec::new();
    for (i, c) in scene.commands.iter().enumerate() {
        match c {
            Command::Viewport(r) => viewport = *r,
            Command::Draw(d) => {
                let inside = |p: [f32; 4]| {
                    let [x, y, z, w] = p;
                    x.abs() <= w && y.abs() <= w && (0.0..=w).contains(&z)
                };
                let window = |p: [f32; 4]| {
                    Vec2::new(
                        viewport.x as f32 + (p[0] / p[3] + 1.0) * viewport.width as f32 / 2.0,
                        viewport.y as f32 + (p[1] / p[3] + 1.0) * viewport.height as f32 / 2.0,
                    )
                };
                for t in d.vertices.chunks_exact(3) {
                    for k in 0..3 {
                        let (a, b) = (t[k].position, t[(k + 1) % 3].position);
                        if !(inside(a) && inside(b)) {
                            edges.push((i, [window(a), window(b)]));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    edges
}

/// Whether pixel (x, y)'s centre lies within `CLIP_MARGIN` of one of the segments.
fn near_clipped_edge<'a>(edges: impl IntoIterator<Item = &'a [Vec2; 2]>, x: u32, y: u32) -> bool {
    let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
    edges.into_iter().any(|&[a, b]| {
        let t = ((c - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        (a + t * (b - a)).distance(c) < CLIP_MARGIN
    })
}

fn pixels(size: u32) -> impl Iterator<Item = (u32, u32)> {
    (0..size).flat_map(move |y| (0..size).map(move |x| (x, y)))
}

/// The texel's value when the spec fixes it to one.
fn exact(plane: &Plane, x: u32, y: u32) -> Option<Vec<f64>> {
    let t = plane.texel(x, y);
    t.is_exact().then(|| {
        t.alternatives[0].value[..plane.channels()]
            .iter()
            .map(|r| r.lo)
            .collect()
    })
}

/// The texel admits `want`; returns whether it is exactly `want`. A shared diagonal's tie is
/// exactly one of its two triangles and outcomes are joint per pixel, so region tests require
/// every texel to be exactly the derived value.
fn admits(plane: &Plane, x: u32, y: u32, want: &[f64], what: &str) -> bool {
    let t = plane.texel(x, y);
    assert!(
        t.admits(want, plane.channels()),
        "{what} at ({x},{y}): want {want:?}, {t:?}"
    );
    t.is_exact()
}

/// Every one of `n` region texels is exact.
fn all_exact(exact: usize, n: usize, what: &str) {
    assert!(n > 0 && exact == n, "{what}: {exact} of {n} exact");
}

fn assert_exact(plane: &Plane, x: u32, y: u32, want: &[f64], what: &str) {
    let t = plane.texel(x, y);
    assert_eq!(
        exact(plane, x, y).as_deref(),
        Some(want),
        "{what} at ({x},{y}): {t:?}"
    );
}

/// UNORM8 of a colour with channels 0 or 1 (exact by GL 4.6 §2.3.5.2).
fn u8s(c: [f32; 4]) -> Vec<f64> {
    c.iter().map(|v| (*v as f64) * 255.0).collect()
}

/// Validates and predicts in GL spec mode.
fn spec(scene: &Scene) -> Prediction {
    umbra_cases::validate::validate(scene)
        .unwrap_or_else(|e| panic!("{} does not validate: {e:?}", scene.name));
    predict(scene, Model::GL_SPEC)
}

/// Effect scenes where a profile models its driver's bug, and so breaks the spec there.
const MODELLED_BUGS: [(&str, Driver, &str); 1] = [(
    "effect-dof-forward",
    Driver::Zink,
    "zink passes a glBlendColor to Vulkan only when the blend state changes (constant_latch.rs): \
     the forward depth of field blends each layer with CONSTANT_ALPHA under one blend state",
)];

/// Every profile's prediction is a run output the spec prediction admits, except where it
/// models a driver bug ([`MODELLED_BUGS`]), where it must not.
fn assert_profiles_conform(scene: &Scene) {
    let spec = spec(scene);
    for d in DRIVERS {
        let model = Model::profile(d);
        if !umbra_oracle::completeness::unsupported_by_driver(model, scene).is_empty() {
            // The driver cannot render this framebuffer (e.g. RGB32F on lavapipe through wgpu).
            continue;
        }
        let p = predict(scene, model);
        let Some(out) = p.as_run_output() else {
            panic!("{}: the {d:?} profile left a texel open", scene.name);
        };
        let reference = if model.api == umbra_oracle::Api::Gl {
            &spec
        } else {
            &predict(scene, Model::spec(model.api))
        };
        let v = umbra_oracle::verdict::judge(reference, &out);
        if let Some((_, _, why)) = MODELLED_BUGS
            .iter()
            .find(|(name, driver, _)| *name == scene.name && *driver == d)
        {
            assert!(
                !v.passed(),
                "{} on {d:?} conforms: {why} is gone",
                scene.name
            );
            continue;
        }
        assert!(
            v.passed(),
            "{} on {d:?}: {:?} {:?}",
            scene.name,
            v.mismatches,
            v.problems
        );
    }
}

/// Every effect scene validates and predicts its read-backs, and every driver profile's
/// prediction of it is an output the spec prediction admits. How long they take is measured,
/// not asserted: `cargo run --release -p umbra-oracle --example timing -- --effects`.
#[test]
fn every_effect_scene_validates_and_every_profile_conforms() {
    let scenes = effects::all(32);
    let groups: std::collections::BTreeSet<&str> =
        scenes.iter().map(|s| s.group.as_str()).collect();
    assert_eq!(
        groups.into_iter().collect::<Vec<_>>(),
        [
            "effect-accumulation",
            "effect-blit",
            "effect-dof",
            "effect-motion-blur",
            "effect-mrt-false-colour",
            "effect-reflection",
            "effect-shadow",
            "effect-stencil"
        ]
    );
    for s in &scenes {
        assert!(s.name.starts_with("effect-"), "{}", s.name);
        let p = spec(s);
        assert!(!p.readbacks.is_empty(), "{}", s.name);
        assert_profiles_conform(s);
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Stencil basics.

#[test]
fn stencil_snippets_mark_the_receiver_and_lint_the_equal_shadow() {
    // At 64x64 the view [-1, 1] maps x to 32 (x + 1): the receiver [-0.75, 0.5] x [-0.5, 0.75]
    // covers pixels 8..48 x 16..56 (edges on pixel boundaries); the shadow of the occluder,
    // shifted by 0.5 * (0.5, 0.25), [-0.25, 0.25] x [-0.125, 0.375], covers 24..40 x 28..44:
    // 256 pixels compared with depth EQUAL against the receiver.
    let scenes = effects::stencil::scenes(64);
    for s in &scenes {
        let p = spec(s);
        let stencil = &p.readbacks[1].plane;
        for (x, y) in pixels(64) {
            let inside = (8..48).contains(&x) && (16..56).contains(&y);
            assert_exact(stencil, x, y, &[if inside { 1.0 } else { 0.0 }], &s.name);
        }
    }
    let p = spec(&scenes[1]);
    assert!(
        p.lints
            .iter()
            .any(|l| l.kind == LintKind::DepthEqualNotInvariant { pixels: 256 }),
        "{:?}",
        p.lints
    );
}

// ---------------------------------------------------------------------------------------------
// 2. Clipped projected shadows.

struct ShadowRegions {
    ground: Hull,
    shadow: Hull,
    occluder: Hull,
}

fn shadow_regions(s: &shadow::ShadowScene) -> ShadowRegions {
    let vp = s.view_projection();
    let ground = floor_corners(s.ground);
    ShadowRegions {
        ground: Hull::projected(vp, &ground, s.size),
        shadow: Hull::projected(vp, &s.shadow_corners(), s.size),
        occluder: Hull::projected(vp, &s.occluder.corners(), s.size),
    }
}

type Pixel = (u32, u32);

/// Shadow pixels deep inside the projected occluder, clear of the box itself, and lit ground
/// pixels deep outside it; enough of each (more than 50 and 500) for the tests to mean much.
fn shadow_pixels(s: &shadow::ShadowScene) -> (Vec<Pixel>, Vec<Pixel>) {
    let r = shadow_regions(s);
    let (mut dark, mut lit) = (Vec::new(), Vec::new());
    for (x, y) in pixels(s.size) {
        if !r.ground.inside(x, y) || !r.occluder.outside(x, y) {
            continue;
        }
        if r.shadow.inside(x, y) {
            dark.push((x, y));
        } else if r.shadow.outside(x, y) {
            lit.push((x, y));
        }
    }
    assert!(
        dark.len() > 50 && lit.len() > 500,
        "{} {}",
        dark.len(),
        lit.len()
    );
    (dark, lit)
}

#[test]
fn the_lecture_shadow_is_open_inside_and_lints_depth_equal() {
    let s = shadow::ShadowScene::default();
    let p = spec(&s.depth_equal_scene());
    assert!(
        p.lints
            .iter()
            .any(|l| matches!(l.kind, LintKind::DepthEqualNotInvariant { pixels } if pixels > 0)),
        "{:?}",
        p.lints
    );
    let color = &p.readbacks[0].plane;
    let (dark, lit) = shadow_pixels(&s);
    for &(x, y) in &dark {
        // GL 4.6 Appendix A: the projected polygon's depth need not equal the ground's: black
        // or lit white.
        let t = color.texel(x, y);
        assert!(
            t.admits(&u8s(kit::BLACK), 4) && t.admits(&u8s(kit::WHITE), 4),
            "({x},{y}) {t:?}"
        );
        assert!(t.rules.contains(Rule::DepthNotInvariant), "({x},{y}) {t:?}");
    }
    for &(x, y) in &lit {
        assert_exact(color, x, y, &u8s(kit::WHITE), "lit ground");
    }
}

/// 0.5 * 255 = 127.5: either neighbour (GL 4.6 §17.3.6); twice: 63.75, 63 or 64.
fn darkened(t: &umbra_oracle::store::Texel, times: u32) -> bool {
    let (lo, hi) = match times {
        1 => (127.0, 128.0),
        _ => (63.0, 64.0),
    };
    let (wrong_lo, wrong_hi) = match times {
        1 => (63.0, 64.0),
        _ => (127.0, 128.0),
    };
    let rgb = |v: f64| [v, v, v];
    let admits_rgb = |v: f64| {
        t.alternatives
            .iter()
            .any(|s| (0..3).all(|c| s.value[c].contains(rgb(v)[c])))
    };
    admits_rgb(lo)
        && admits_rgb(hi)
        && !admits_rgb(wrong_lo)
        && !admits_rgb(wrong_hi)
        && !admits_rgb(255.0)
}

#[test]
fn the_portable_shadow_darkens_once_and_only_the_stencilled_ground() {
    let point = shadow::ShadowScene::default();
    let directional = &point.scenes()[3];
    for (s, scene) in [
        (point.clone(), point.portable_scene()),
        (
            shadow::ShadowScene {
                light: shadow::Light::Directional(Vec3::new(-0.5, -0.6, -1.0)),
                ..point.clone()
            },
            directional.clone(),
        ),
    ] {
        let p = spec(&scene);
        assert!(p.lints.is_empty(), "{}: {:?}", scene.name, p.lints);
        let color = &p.readbacks[0].plane;
        let stencil = &p.readbacks[1].plane;
        let (dark, lit) = shadow_pixels(&s);
        let mut once = 0;
        let mut never_lit = 0;
        for &(x, y) in &dark {
            // The first covering fragment passes EQUAL 1, blends once and zeroes the stencil;
            // the projection's other layer fails the test.
            let t = color.texel(x, y);
            assert!(
                t.admits(&[127.0, 127.0, 127.0, 191.0], 4),
                "{} ({x},{y}) {t:?}",
                scene.name
            );
            // Colour and stencil outcomes are joint (outcome.rs): "lit" comes only with
            // stencil 1, which the certain fragment then darkens, so no pixel stays lit.
            never_lit += !t.admits(&u8s(kit::WHITE), 4) as usize;
            once += darkened(t, 1) as usize;
            assert_exact(stencil, x, y, &[0.0], "zeroed by the shadow");
        }
        assert_eq!(once, dark.len(), "{}: darkened exactly once", scene.name);
        assert_eq!(never_lit, dark.len(), "{}: never left lit", scene.name);
        let mut exact = 0;
        for &(x, y) in &lit {
            exact += (admits(color, x, y, &u8s(kit::WHITE), "lit ground")
                && admits(stencil, x, y, &[1.0], "receiver mark")) as usize;
        }
        all_exact(exact, lit.len(), "lit ground");
    }
}

#[test]
fn without_the_stencil_guard_the_overlapping_projection_darkens_twice() {
    // The box's light-facing and light-averted faces both project onto the whole shadow.
    let s = shadow::ShadowScene::default();
    let p = spec(&s.unguarded_scene());
    let color = &p.readbacks[0].plane;
    let (dark, _) = shadow_pixels(&s);
    let twice = dark
        .iter()
        .filter(|&&(x, y)| darkened(color.texel(x, y), 2))
        .count();
    all_exact(twice, dark.len(), "darkened twice");
}

// ---------------------------------------------------------------------------------------------
// 3. Planar reflections.

/// The corners of the rectangle `[x0, y0, x1, y1]` on the floor (z = 0).
fn floor_corners([x0, y0, x1, y1]: [f32; 4]) -> [Vec3; 4] {
    [
        Vec3::new(x0, y0, 0.0),
        Vec3::new(x1, y0, 0.0),
        Vec3::new(x1, y1, 0.0),
        Vec3::new(x0, y1, 0.0),
    ]
}

/// The reflection scenes at 32x32.
fn reflection_32() -> reflection::ReflectionScene {
    reflection::ReflectionScene {
        size: 32,
        ..Default::default()
    }
}

fn mirror_hull(r: &reflection::ReflectionScene) -> Hull {
    let corners = floor_corners(r.mirror);
    Hull::projected(r.view_projection(), &corners, r.size)
}

#[test]
fn the_stencil_is_one_exactly_on_the_mirror() {
    let r = reflection_32();
    let p = spec(&r.stencil_scene());
    let stencil = &p.readbacks[1].plane;
    let hull = mirror_hull(&r);
    let (mut inside, mut outside, mut exact) = (0, 0, 0);
    for (x, y) in pixels(32) {
        if hull.inside(x, y) {
            exact += admits(stencil, x, y, &[1.0], "mirror") as usize;
            assert!(
                !stencil.texel(x, y).admits(&[2.0], 1),
                "never twice: ({x},{y})"
            );
            inside += 1;
        } else if hull.outside(x, y) {
            assert_exact(stencil, x, y, &[0.0], "off the mirror");
            outside += 1;
        }
    }
    assert!(inside > 100 && outside > 100, "{inside} {outside}");
    all_exact(exact, inside, "mirror stencil");
}

#[test]
fn stencil_and_render_to_texture_reflections_agree_on_the_mirror() {
    // Metamorphic: both methods draw the same reflected vertices with the same state, (a)
    // masked by the stencil, (b) into a texture read back at each pixel's own texel (NEAREST
    // at the texel centre). Before the tint they must agree at every texel both determine.
    let r = reflection_32();
    let a = spec(&r.stencil_scene());
    let b = spec(&r.texture_scene());
    let hull = mirror_hull(&r);
    let background = u8s(r.background);
    let (mut mirror, mut compared, mut reflected) = (0, 0, 0);
    for (ra, rb) in [(0, 0), (2, 1)] {
        let (pa, pb) = (&a.readbacks[ra].plane, &b.readbacks[rb].plane);
        for (x, y) in pixels(32) {
            let (ea, eb) = (exact(pa, x, y), exact(pb, x, y));
            if let (Some(va), Some(vb)) = (&ea, &eb) {
                assert_eq!(va, vb, "read-backs {ra}/{rb} at ({x},{y})");
            }
            if ra == 0 && hull.inside(x, y) {
                mirror += 1;
                if ea.is_some() && eb.is_some() {
                    compared += 1;
                    if ea.as_ref() != Some(&background) {
                        reflected += 1;
                    }
                }
            }
        }
    }
    assert!(
        compared * 3 >= mirror * 2,
        "{compared} of {mirror} mirror pixels compared"
    );
    // The comparison is not of two empty mirrors: the reflected model shows.
    assert!(reflected > 50, "{reflected} reflected pixels");
}

// ---------------------------------------------------------------------------------------------
// 4. FBO as accumulation buffer.

/// Frame k's screen classification of pixel (x, y): Some(colour) when deep inside the ground
/// and deep outside or inside the moving box (clear of the still boxes), else None.
fn frame_color(s: &accumulation::AccumulationScene, k: u32, x: u32, y: u32) -> Option<[f32; 4]> {
    let vp = s.camera_of(k).view_projection();
    let ground = floor_corners(s.ground);
    let ground = Hull::projected(vp, &ground, s.size);
    if !ground.inside(x, y) {
        return None;
    }
    if s.still
        .iter()
        .any(|b| !Hull::projected(vp, &b.corners(), s.size).outside(x, y))
    {
        return None;
    }
    let moving = Hull::projected(vp, &s.moving_of(k).corners(), s.size);
    if moving.inside(x, y) {
        Some(s.moving.color)
    } else if moving.outside(x, y) {
        Some(s.ground_color)
    } else {
        None
    }
}

#[test]
fn accumulated_motion_blur_is_the_weighted_sum_of_the_frames() {
    // Each frame's RGBA8 value (0 or 1 per channel) times CONSTANT_ALPHA 1/4 added four times
    // into RGBA32F: the sum over frames of colour / 4, exactly representable.
    for static_scene in [true, false] {
        let s = accumulation::AccumulationScene {
            accumulation_format: Format::Rgba32f,
            motion: if static_scene {
                accumulation::Motion::Translate(Vec3::ZERO)
            } else {
                accumulation::Motion::Translate(Vec3::new(0.5, 0.0, 0.0))
            },
            ..Default::default()
        };
        let p = spec(&s.portable_scene());
        assert!(p.lints.is_empty(), "{:?}", p.lints);
        let acc = &p.readbacks[0].plane;
        assert_eq!(acc.format, Format::Rgba32f);
        let (mut checked, mut blurred) = (0, 0);
        for (x, y) in pixels(s.size) {
            let frames: Option<Vec<[f32; 4]>> =
                (0..s.frames).map(|k| frame_color(&s, k, x, y)).collect();
            let Some(frames) = frames else { continue };
            let sum: Vec<f64> = (0..4)
                .map(|c| frames.iter().map(|f| f[c] as f64).sum::<f64>() / s.frames as f64)
                .collect();
            let t = acc.texel(x, y);
            assert!(t.admits(&sum, 4), "({x},{y}) want {sum:?}: {t:?}");
            // One frame more or less of either colour is not allowed.
            let off: Vec<f64> = sum
                .iter()
                .enumerate()
                .map(|(c, v)| if c == 1 { v + 0.25 } else { *v })
                .collect();
            assert!(!t.admits(&off, 4), "({x},{y}) {t:?}");
            checked += 1;
            if frames.iter().any(|f| *f != frames[0]) {
                blurred += 1;
            }
        }
        assert!(checked > 200, "{checked}");
        assert_eq!(blurred > 8, !static_scene, "{blurred} blurred pixels");
    }
}

#[test]
fn the_lecture_accumulation_is_a_feedback_loop_and_rgb32f_is_implementation_dependent() {
    let s = accumulation::AccumulationScene::default();
    let p = spec(&s.lecture_scene());
    let loops = p
        .lints
        .iter()
        .filter(|l| {
            matches!(
                l.kind,
                LintKind::FeedbackLoop {
                    texture: 0,
                    level: 0
                }
            )
        })
        .count();
    assert_eq!(
        loops, s.frames as usize,
        "one per accumulated frame: {:?}",
        p.lints
    );
    // The portable RGB32F scene has no loop, but GL 4.6 does not require RGB32F to be
    // colour-renderable: the oracle says the framebuffer may be incomplete.
    let p = spec(&s.portable_scene());
    assert!(p
        .lints
        .iter()
        .all(|l| !matches!(l.kind, LintKind::FeedbackLoop { .. })));
    assert!(p
        .lints
        .iter()
        .any(|l| matches!(l.kind, LintKind::IncompleteFramebuffer { .. })));
}

// ---------------------------------------------------------------------------------------------
// 5. Depth of field.

/// Pixels of the `n` x `n` view whose whole (2m+1)^2 neighbourhood of pixel centres sees the
/// same height `z`.
fn uniform(d: &dof::DofScene, n: u32, m: i64, z: Option<f32>) -> Vec<(u32, u32)> {
    let world = |p: i64| ((p as f32 + 0.5) / n as f32 * 2.0 - 1.0) * d.half;
    pixels(n)
        .filter(|&(x, y)| {
            (-m..=m).all(|j| {
                (-m..=m).all(|i| {
                    let (px, py) = (x as i64 + i, y as i64 + j);
                    (0..n as i64).contains(&px)
                        && (0..n as i64).contains(&py)
                        && d.height_at(world(px), world(py)) == z
                })
            })
        })
        .collect()
}

#[test]
fn reverse_depth_of_field_keeps_the_focus_sharp_and_uniform_regions_uniform() {
    let d = dof::DofScene::default();
    // Window depth (2 - z) / 3: the focal box top (z = 0.8) at 0.4 has radius 0; the ground
    // (z = 0) at 2/3 has floor(0.2667 * 12) = 3. Where the radius-3 box of colour texels (plus
    // one pixel of margin) is all ground, the mean is the ground colour exactly; on the focal
    // top the output is the texel itself.
    assert_eq!(d.radius(d.depth_of_height(0.0)), 3);
    assert_eq!(d.radius(d.focal_depth()), 0);
    for scene in [d.reverse_depth_texture_scene(), d.reverse_r32f_scene()] {
        let p = spec(&scene);
        let out = &p.readbacks[2].plane;
        let ground = uniform(&d, d.size, 4, Some(0.0));
        let focus = uniform(&d, d.size, 1, Some(d.focal_height));
        assert!(
            ground.len() > 20 && focus.len() > 20,
            "{} {}",
            ground.len(),
            focus.len()
        );
        for (x, y) in ground {
            assert_exact(out, x, y, &u8s(d.ground_color), &scene.name);
        }
        for (x, y) in focus {
            assert_exact(out, x, y, &u8s(kit::RED), &scene.name);
        }
    }
}

#[test]
fn forward_depth_of_field_spreads_each_colour_over_its_circle() {
    // A pixel whose sources within max_radius + 1 are all ground (radius 3) receives 49
    // quads, each 1/49 of the ground colour: the ground colour, to binary32 rounding.
    // Ground over the whole view, one box in the upper right: a ground neighbourhood fits, and
    // at 32 x 32 one away from the sources whose quads the view clips.
    let d = dof::DofScene {
        forward_size: 32,
        ground: [-2.0, -2.0, 2.0, 2.0],
        boxes: vec![Solid::new([0.6, 0.6, 0.0], [1.4, 1.4, 1.2], kit::RED)],
        ..Default::default()
    };
    // Spread quads of sources near the border reach past the view and are clipped: along
    // their diagonals a quad gives 0, 1 or 2 fragments (see `CLIP_MARGIN`), so those pixels
    // are left out (the first pass's clipped ground only opens colours, not the alpha count).
    let n = d.forward_size;
    let scene = d.forward_scene();
    let spread = scene
        .commands
        .iter()
        .position(|c| matches!(c, Command::ReadBack(_)))
        .expect("the forward scene reads its first pass back");
    let clipped = clipped_edges(&scene);
    let p = spec(&scene);
    let acc = &p.readbacks[1].plane;
    let ground = uniform(&d, n, d.max_radius as i64 + 1, Some(0.0));
    let (all, mut left_out) = (ground.len(), 0);
    for (x, y) in ground {
        if near_clipped_edge(clipped.iter().filter(|e| e.0 > spread).map(|e| &e.1), x, y) {
            left_out += 1;
            continue;
        }
        let t = acc.texel(x, y);
        let c: Vec<f64> = d.ground_color.iter().map(|v| *v as f64).collect();
        assert!(t.admits(&c, 4), "({x},{y}) {t:?}");
        // One quad more or less (1/49) is outside the allowed set.
        let less: Vec<f64> = c.iter().map(|v| v * 48.0 / 49.0).collect();
        assert!(!t.admits(&less, 4), "({x},{y}) {t:?}");
    }
    assert!(
        all - left_out >= 50,
        "{left_out} of {all} ground pixels near a clipped edge"
    );
}

// ---------------------------------------------------------------------------------------------
// 6. Motion blur from a velocity buffer.

#[test]
fn velocity_motion_blur_keeps_still_and_uniform_regions() {
    for format in [Format::Rgba16f, Format::Rgba32f] {
        let m = motion_blur::MotionBlurScene {
            size: 64,
            velocity_format: format,
            ..Default::default()
        };
        let vp = m.camera.view_projection();
        let hulls: Vec<Hull> = m
            .objects
            .iter()
            .map(|o| Hull::projected(vp, &o.solid.corners(), m.size))
            .collect();
        let p = spec(&m.scene());
        let out = &p.readbacks[2].plane;
        let (mut still, mut moving, mut moving_exact) = (0, 0, 0);
        for (x, y) in pixels(m.size) {
            // Ground and sky have velocity 0: every sample is the pixel itself.
            if hulls.iter().all(|h| h.depth(x, y) <= -MARGIN) {
                let want = exact(&p.readbacks[0].plane, x, y);
                if let Some(w) = want {
                    assert_exact(out, x, y, &w, "still pixel");
                    still += 1;
                }
            }
            // Samples reach |v| / 2 along the velocity: deeper than that inside one box, all
            // samples are that box's colour.
            for (o, h) in m.objects.iter().zip(&hulls) {
                let reach = Vec2::from(o.velocity).length() / 2.0;
                let others = hulls.iter().all(|g| std::ptr::eq(g, h) || g.outside(x, y));
                if others && h.depth(x, y) >= reach + MARGIN {
                    moving_exact +=
                        admits(out, x, y, &u8s(o.solid.color), "inside a moving box") as usize;
                    moving += 1;
                }
            }
        }
        assert!(still > 1000 && moving > 10, "{still} {moving}");
        all_exact(moving_exact, moving, "moving boxes");
    }
}

// ---------------------------------------------------------------------------------------------
// 7. MRT in false colour.

#[test]
fn mrt_false_colours_show_ids_temperatures_and_the_legend() {
    let m = mrt::MrtScene::default();
    let h = m.half();
    let vp = m.view_projection();
    let scene = m.scene();
    let p = spec(&scene);
    let screen = &p.readbacks[1].plane;
    // The ground reaches past the view: its clipped diagonal gives 0, 1 or 2 fragments (an
    // object in front covers them either way). Object i is the i-th draw.
    let clipped = clipped_edges(&scene);
    let draws: Vec<usize> = (scene.commands.iter().enumerate())
        .filter_map(|(i, c)| matches!(c, Command::Draw(_)).then_some(i))
        .collect();
    assert_eq!(draws.len(), m.objects.len());
    let hull = |o: &mrt::Hot| {
        let points: Vec<Vec3> = o.mesh.iter().flatten().copied().collect();
        Hull::projected(vp, &points, h)
    };
    let hulls: Vec<Hull> = m.objects.iter().map(hull).collect();
    let mut seen = [0; 3];
    for (x, y) in pixels(h) {
        // Boxes are drawn after the ground and in front of it: the topmost deep-inside object.
        let Some(id) = (0..m.objects.len())
            .rev()
            .find(|&i| hulls[i].inside(x, y))
            .filter(|&i| hulls[i + 1..].iter().all(|g| g.outside(x, y)))
        else {
            continue;
        };
        let own = clipped.iter().filter(|e| e.0 == draws[id]).map(|e| &e.1);
        if near_clipped_edge(own, x, y) {
            continue;
        }
        seen[id] += 1;
        // Upper-left quadrant: the id palette, blitted 1:1.
        assert_exact(screen, x, y + h, &u8s(m.palette[id]), "id");
        // Lower-left: albedo.
        assert_exact(screen, x, y, &u8s(m.objects[id].albedo), "albedo");
        // Lower-right: temperature; below 1/8 or above 7/8 both LINEAR taps are the edge
        // texel (CLAMP_TO_EDGE), so the cold box is ramp[0] and the hot one ramp[3].
        match id {
            1 => assert_exact(screen, x + h, y, &u8s(m.ramp[0]), "cold"),
            2 => assert_exact(screen, x + h, y, &u8s(m.ramp[3]), "hot"),
            _ => {}
        }
    }
    assert!(seen.iter().all(|n| *n > 10), "{seen:?}");
    // Upper-right: the 4x1 ramp scaled to h x h: column i shows texel floor((i + 1/2) * 4 / h).
    for (x, y) in pixels(h) {
        let texel = ((x as f32 + 0.5) * 4.0 / h as f32) as usize;
        assert_exact(screen, x + h, y + h, &u8s(m.ramp[texel]), "legend");
    }
}

// ---------------------------------------------------------------------------------------------
// 8. Blits.

#[test]
fn blits_copy_scale_and_flip_exactly_where_the_source_is_determined() {
    let b = blit::BlitScene::default();
    let s = b.size;
    let scenes = b.scenes();
    // Read-back 0 is the FBO source, read-back 1 the default framebuffer after the blit.
    let check = |scene: &Scene, map: &dyn Fn(u32, u32) -> (u32, u32)| {
        let p = spec(scene);
        let (src, dst) = (&p.readbacks[0].plane, &p.readbacks[1].plane);
        let mut n = 0;
        for (x, y) in pixels(s) {
            let (sx, sy) = map(x, y);
            if let Some(v) = exact(src, sx, sy) {
                assert_exact(dst, x, y, &v, &scene.name);
                n += 1;
            }
        }
        assert!(n > 900, "{}: {n}", scene.name);
    };
    // 1:1 from COLOR_ATTACHMENT1.
    check(&scenes[0], &|x, y| (x, y));
    // 2x NEAREST: u = (i + 1/2) / 2, floor(u) = i / 2, never on a texel boundary.
    check(&scenes[1], &|x, y| (x / 2, y / 2));
    // Reversed: destination i reads s - 1 - i.
    check(&scenes[3], &|x, y| (s - 1 - x, s - 1 - y));
    // 2x LINEAR: where the 2x2 source footprint is one exact value, so is the result.
    let p = spec(&scenes[2]);
    let (src, dst) = (&p.readbacks[0].plane, &p.readbacks[1].plane);
    let mut n = 0;
    for (x, y) in pixels(s) {
        // u - 1/2 = (x + 1/2) / 2 - 1/2: taps floor of that and the next. A footprint reaching
        // past the source rectangle is left out: clamping to it is optional (GL 4.6 §18.3.1).
        let tap = |i: u32| {
            let t = ((i as f32 + 0.5) / 2.0 - 0.5).floor();
            (t >= 0.0 && t + 1.0 <= (s / 2 - 1) as f32).then(|| [t as u32, t as u32 + 1])
        };
        let (Some(tx), Some(ty)) = (tap(x), tap(y)) else {
            continue;
        };
        let values: Vec<Option<Vec<f64>>> = tx
            .iter()
            .flat_map(|&i| ty.map(|j| exact(src, i, j)))
            .collect();
        if let Some(Some(v)) = values.first() {
            if values.iter().all(|w| w.as_ref() == Some(v)) {
                assert_exact(dst, x, y, v, "LINEAR of a uniform footprint");
                n += 1;
            }
        }
    }
    assert!(n > 600, "{n}");
}

#[test]
fn depth_and_stencil_blits_copy_every_determined_value() {
    let b = blit::BlitScene::default();
    let p = spec(&b.scene(blit::BlitKind::DepthStencil));
    let vp = b.camera.view_projection();
    for (src, dst) in [(0, 2), (1, 3)] {
        let (ps, pd) = (&p.readbacks[src].plane, &p.readbacks[dst].plane);
        for (x, y) in pixels(b.size) {
            if let Some(v) = exact(ps, x, y) {
                assert_exact(pd, x, y, &v, "blitted");
            }
        }
    }
    // The stencil holds object ids: 2, 3 deep inside the boxes.
    let stencil = &p.readbacks[3].plane;
    let (mut n, mut e) = (0, 0);
    for (i, (solid, _)) in b.boxes.iter().enumerate() {
        let h = Hull::projected(vp, &solid.corners(), b.size);
        for (x, y) in pixels(b.size).filter(|&(x, y)| h.inside(x, y)) {
            e += admits(stencil, x, y, &[i as f64 + 2.0], "box id") as usize;
            n += 1;
        }
    }
    assert!(n > 50, "{n}");
    all_exact(e, n, "box ids");
}
