//! The fragment program (GL 4.6 §15): the fixed set of programs a scene may use, evaluated for
//! one fragment.

use umbra_cases::ir::{DepthOfField, MotionBlur, Program, Scene, Source};

use crate::interpolate::Interpolator;
use crate::memory::{ImageId, Memory};
use crate::model::Model;
use crate::range::{Range, Rgba};
use crate::rule::Rules;
use crate::sampling;
use crate::store::{Aspect, Plane};

/// The plane a texture lookup reads: level `level` of texture `t`, colour or else depth.
pub fn texture_plane(memory: &Memory, t: u32, level: u32) -> &Plane {
    let image = memory.image(ImageId::Texture { texture: t, level });
    image
        .plane(Aspect::Color)
        .or(image.plane(Aspect::Depth))
        .expect("validated scenes sample colour or depth textures")
}

/// A fragment's outputs by location; two inline (the MRT scenes write two).
pub type Outputs = smallvec::SmallVec<[Rgba; 2]>;

/// The fragment's outputs by location, as reals, and the rules that widened them.
pub fn shade(
    model: Model,
    scene: &Scene,
    program: &Program,
    memory: &Memory,
    interp: &Interpolator,
    x: i64,
    y: i64,
) -> (Outputs, Rules) {
    let _ = scene;
    let mut rules = Rules::NONE;
    let outputs = match program {
        Program::Outputs(sources) => {
            // Pushed one by one: collecting through the iterator cost more than the sources.
            let mut outputs = Outputs::new();
            for s in sources {
                let (v, r) = source(model, *s, memory, interp, x, y);
                rules = rules.union(r);
                outputs.push(v);
            }
            outputs
        }
        Program::DepthOfField(d) => {
            let (v, r) = depth_of_field(model, memory, d, x, y);
            rules = rules.union(r);
            smallvec::smallvec![v]
        }
        Program::MotionBlur(m) => {
            let (v, r) = motion_blur(memory, m, x, y);
            rules = rules.union(r);
            smallvec::smallvec![v]
        }
    };
    (outputs, rules)
}

fn varying(interp: &Interpolator, i: u8, x: i64, y: i64) -> Rgba {
    interp.varying(i as usize, x, y)
}

fn source(
    model: Model,
    s: Source,
    memory: &Memory,
    interp: &Interpolator,
    x: i64,
    y: i64,
) -> (Rgba, Rules) {
    match s {
        Source::Constant(c) => (c.map(|v| Range::exact(v as f64)), Rules::NONE),
        Source::Varying(i) => (varying(interp, i, x, y), Rules::NONE),
        Source::Texture {
            texture,
            level,
            filter,
            coord,
        } => {
            let c = varying(interp, coord, x, y);
            sampling::sample(
                model,
                texture_plane(memory, texture, level),
                [c[0], c[1]],
                filter,
            )
        }
    }
}

/// `round(255 * c)` of a UNORM colour channel read as a real: the stored integer.
fn unorm8(c: Range) -> Range {
    c.map_monotonic(|v| (v.clamp(0.0, 1.0) * 255.0).round())
}

/// `(sum + n/2) / n` in integers, written as `mean / 255`.
fn rounded_mean(sum: Range, n: u32) -> Range {
    let n = n as f64;
    sum.map_monotonic(|s| ((s + (n / 2.0).floor()) / n).floor() / 255.0)
}

/// The radius `DepthOfField` blurs over at depth `z`, as its IR doc comment defines it.
pub fn depth_of_field_radius(d: &DepthOfField, z: f32) -> u32 {
    let r = ((z - d.focal_depth).abs() * d.radius_per_depth).floor();
    (r.max(0.0) as u32).min(d.max_radius)
}

/// `DepthOfField` as its IR doc comment defines it. The depth is read as the shader holds it
/// (sampling::fetch_in_shader): where the spec leaves that binary32 value open, every radius its
/// bounds floor to is admitted, with the read's rules. The colour texels read bring theirs.
fn depth_of_field(
    model: Model,
    memory: &Memory,
    d: &DepthOfField,
    x: i64,
    y: i64,
) -> (Rgba, Rules) {
    let color = texture_plane(memory, d.color, 0);
    let (depth, depth_rules) =
        sampling::fetch_in_shader(model, texture_plane(memory, d.depth, 0), x, y);
    let depth = depth[0];
    let radius = |z: f64| depth_of_field_radius(d, z as f32);
    let (r_lo, r_hi) = {
        let (a, b) = (radius(depth.lo), radius(depth.hi));
        let focal_inside = depth.contains(d.focal_depth as f64);
        (if focal_inside { 0 } else { a.min(b) }, a.max(b))
    };
    let mut out: Option<Rgba> = None;
    let mut color_rules = Rules::NONE;
    for r in r_lo..=r_hi {
        let r = r as i64;
        let mut sum = [Range::exact(0.0); 4];
        let mut n = 0;
        for j in (y - r).max(0)..=(y + r).min(color.height as i64 - 1) {
            for i in (x - r).max(0)..=(x + r).min(color.width as i64 - 1) {
                let (t, rules) = sampling::fetch_rules(color, i, j);
                color_rules = color_rules.union(rules);
                for c in 0..4 {
                    sum[c] = sum[c] + unorm8(t[c]);
                }
                n += 1;
            }
        }
        let mean = sum.map(|s| rounded_mean(s, n));
        out = Some(match out {
            None => mean,
            Some(o) => [0, 1, 2, 3].map(|c| o[c].hull(mean[c])),
        });
    }
    let rules = if r_lo < r_hi {
        depth_rules.union(color_rules)
    } else {
        color_rules
    };
    (out.unwrap_or([Range::ANY; 4]), rules)
}

/// The colour texels `MotionBlur` reads for the fragment at `(x, y)` with velocity `v`, in
/// sample order, as its IR doc comment defines them, in a `size` texture.
pub fn motion_blur_taps(
    m: &MotionBlur,
    v: [f32; 2],
    (x, y): (i64, i64),
    (width, height): (u32, u32),
) -> impl Iterator<Item = (i64, i64)> {
    let vx = (v[0] + 0.5).floor() as i64;
    let vy = (v[1] + 0.5).floor() as i64;
    let n = m.samples as i64;
    let d = 2 * (n - 1);
    (0..n).map(move |k| {
        let t = 2 * k - (n - 1);
        let sx = (x + (vx * t).div_euclid(d)).clamp(0, width as i64 - 1);
        let sy = (y + (vy * t).div_euclid(d)).clamp(0, height as i64 - 1);
        (sx, sy)
    })
}

/// `MotionBlur` as its IR doc comment defines it, with the rules of the texels it reads.
fn motion_blur(memory: &Memory, m: &MotionBlur, x: i64, y: i64) -> (Rgba, Rules) {
    let color = texture_plane(memory, m.color, 0);
    let (v, mut rules) = sampling::fetch_rules(texture_plane(memory, m.velocity, 0), x, y);
    let (Some(vx), Some(vy)) = (v[0].value(), v[1].value()) else {
        // A velocity the spec leaves open blurs anywhere, by the velocity's rules.
        return ([Range::ANY; 4], rules);
    };
    let mut sum = [Range::exact(0.0); 4];
    for (sx, sy) in motion_blur_taps(
        m,
        [vx as f32, vy as f32],
        (x, y),
        (color.width, color.height),
    ) {
        let (c, r) = sampling::fetch_rules(color, sx, sy);
        rules = rules.union(r);
        for ch in 0..4 {
            sum[ch] = sum[ch] + unorm8(c[ch]);
        }
    }
    (sum.map(|s| rounded_mean(s, m.samples)), rules)
}
