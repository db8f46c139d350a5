//! WGSL for the IR's fragment programs (cases/src/ir/draw.rs).

use umbra_cases::ir::{DepthOfField, Filter, Format, MotionBlur, Program, Scene, Source};

use super::device::Caps;
use super::resources::{Image, ImageRef};
use super::run::{BindRes, Uniforms};
use super::shader::{fragment, BindKind, Builder, Module};

/// A program ready to bind: its module, the resources of its bindings, its uniforms.
pub struct Built {
    pub module: Module,
    pub binds: Vec<BindRes>,
    pub uniforms: Uniforms,
}

/// Builds `program` writing the locations in `written` (draw buffers with an image). `Err` is
/// why this stack cannot run it.
pub fn build(
    scene: &Scene,
    caps: &Caps,
    program: &Program,
    written: &[u8],
) -> Result<Built, String> {
    let mut b = Builder::new();
    let mut binds = Vec::new();
    let mut uniforms = Uniforms::default();
    let mut exprs = Vec::new();
    let mut prologue = String::new();
    match program {
        Program::Outputs(outputs) => {
            for &l in written {
                let Some(src) = outputs.get(l as usize) else {
                    continue;
                };
                let e = match *src {
                    Source::Constant(c) => {
                        uniforms.c[l as usize] = c;
                        format!("u.c[{l}]")
                    }
                    Source::Varying(v) => format!("in.v{v}"),
                    Source::Texture {
                        texture,
                        level,
                        filter,
                        coord,
                    } => sampled(
                        scene, caps, &mut b, &mut binds, texture, level, filter, coord,
                    )?,
                };
                exprs.push((l, e));
            }
        }
        Program::DepthOfField(d) => {
            if written.contains(&0) {
                prologue = depth_of_field(scene, &mut b, &mut binds, &mut uniforms, d)?;
                exprs.push((0, "res".to_string()));
            }
        }
        Program::MotionBlur(m) => {
            if written.contains(&0) {
                prologue = motion_blur(scene, &mut b, &mut binds, &mut uniforms, m)?;
                exprs.push((0, "res".to_string()));
            }
        }
    }
    b.push(&fragment(&prologue, &exprs));
    Ok(Built {
        module: b.finish(),
        binds,
        uniforms,
    })
}

fn level0(texture: u32) -> ImageRef {
    ImageRef {
        image: Image::Texture(texture),
        level: 0,
    }
}

#[allow(clippy::too_many_arguments)]
fn sampled(
    scene: &Scene,
    caps: &Caps,
    b: &mut Builder,
    binds: &mut Vec<BindRes>,
    texture: u32,
    level: u32,
    filter: Filter,
    coord: u8,
) -> Result<String, String> {
    let format = scene.textures[texture as usize].format;
    let linear = filter == Filter::Linear;
    let r = ImageRef {
        image: Image::Texture(texture),
        level,
    };
    // GL rows are stored reversed: GL's v is wgpu's 1 - v.
    let uv = format!("vec2<f32>(in.v{coord}.x, 1.0 - in.v{coord}.y)");
    if format.has_depth() {
        if linear {
            return Err(format!(
                "LINEAR sampling of depth texture {texture} ({format:?}): WebGPU filters depth only in comparisons"
            ));
        }
        // Bound as unfilterable float with a non-filtering sampler (WebGPU allows it for depth
        // formats; naga's GLSL output has no non-comparison sampling of texture_depth_2d).
        // GL's depth texture in core profile reads as (d, 0, 0, 1).
        let t = b.bind(BindKind::Float { filterable: false });
        let s = b.bind(BindKind::Sampler { filtering: false });
        binds.push(BindRes::View(r, wgpu::TextureAspect::DepthOnly));
        binds.push(BindRes::Sampler(false));
        return Ok(format!(
            "vec4<f32>(textureSampleLevel({t}, {s}, {uv}, 0.0).r, 0.0, 0.0, 1.0)"
        ));
    }
    let float32 = matches!(format, Format::Rgba32f | Format::R32f | Format::Rgb32f);
    if linear && float32 && !caps.float32_filterable {
        return Err(format!(
            "LINEAR sampling of {format:?} texture {texture} needs Features::FLOAT32_FILTERABLE, which the adapter lacks"
        ));
    }
    let t = b.bind(BindKind::Float { filterable: linear });
    let s = b.bind(BindKind::Sampler { filtering: linear });
    binds.push(BindRes::View(r, wgpu::TextureAspect::All));
    binds.push(BindRes::Sampler(linear));
    Ok(format!("textureSampleLevel({t}, {s}, {uv}, 0.0)"))
}

/// Binds a level-0 texture for `textureLoad` and returns its name and whether it is depth.
fn loaded(
    scene: &Scene,
    b: &mut Builder,
    binds: &mut Vec<BindRes>,
    texture: u32,
) -> (String, bool) {
    let depth = scene.textures[texture as usize].format.has_depth();
    // Depth is bound as unfilterable float (WebGPU allows it; naga's GLSL output cannot
    // textureLoad a depth texture).
    let (kind, aspect) = if depth {
        (
            BindKind::Float { filterable: false },
            wgpu::TextureAspect::DepthOnly,
        )
    } else {
        (
            BindKind::Float { filterable: false },
            wgpu::TextureAspect::All,
        )
    };
    binds.push(BindRes::View(level0(texture), aspect));
    (b.bind(kind), depth)
}

/// Rows of texture `t` are GL rows reversed; `at(t, q)` loads GL texel `q`.
const LOAD_GL: &str = "
fn flip(size: vec2<i32>, q: vec2<i32>) -> vec2<i32> { return vec2<i32>(q.x, size.y - 1 - q.y); }
";

fn depth_of_field(
    scene: &Scene,
    b: &mut Builder,
    binds: &mut Vec<BindRes>,
    u: &mut Uniforms,
    d: &DepthOfField,
) -> Result<String, String> {
    let (c, _) = loaded(scene, b, binds, d.color);
    let (z, z_is_depth) = loaded(scene, b, binds, d.depth);
    b.push(LOAD_GL);
    u.c[0] = [d.focal_depth, d.radius_per_depth, d.max_radius as f32, 0.0];
    let _ = z_is_depth;
    let dval = ".r";
    Ok(format!(
        "    let p = gl_pixel(in.pos);
    let cs = vec2<i32>(textureDimensions({c}));
    let zs = vec2<i32>(textureDimensions({z}));
    let d = textureLoad({z}, flip(zs, p), 0){dval};
    let r = i32(min(u.c[0].z, floor(abs(d - u.c[0].x) * u.c[0].y)));
    var sum = vec4<i32>(0);
    var n = 0;
    for (var y = max(p.y - r, 0); y <= min(p.y + r, cs.y - 1); y++) {{
        for (var x = max(p.x - r, 0); x <= min(p.x + r, cs.x - 1); x++) {{
            sum += vec4<i32>(round(255.0 * textureLoad({c}, flip(cs, vec2<i32>(x, y)), 0)));
            n += 1;
        }}
    }}
    var res = vec4<f32>(0.0);
    if (n > 0) {{ res = vec4<f32>((sum + vec4<i32>(n / 2)) / n) / 255.0; }}
"
    ))
}

fn motion_blur(
    scene: &Scene,
    b: &mut Builder,
    binds: &mut Vec<BindRes>,
    u: &mut Uniforms,
    m: &MotionBlur,
) -> Result<String, String> {
    let (c, _) = loaded(scene, b, binds, m.color);
    let (v, v_is_depth) = loaded(scene, b, binds, m.velocity);
    if v_is_depth {
        return Err(format!(
            "MotionBlur velocity texture {} is a depth texture",
            m.velocity
        ));
    }
    b.push(LOAD_GL);
    u.i[0] = [m.samples as i32, 0, 0, 0];
    Ok(format!(
        "    let p = gl_pixel(in.pos);
    let cs = vec2<i32>(textureDimensions({c}));
    let vs = vec2<i32>(textureDimensions({v}));
    let vel = vec2<i32>(floor(textureLoad({v}, flip(vs, p), 0).xy + 0.5));
    let s = u.i[0].x;
    let den = 2 * (s - 1);
    var sum = vec4<i32>(0);
    for (var k = 0; k < s; k++) {{
        let t = vel * (2 * k - (s - 1));
        let q = clamp(p + vec2<i32>(floor_div(t.x, den), floor_div(t.y, den)), vec2<i32>(0), cs - 1);
        sum += vec4<i32>(round(255.0 * textureLoad({c}, flip(cs, q), 0)));
    }}
    let res = vec4<f32>((sum + vec4<i32>(s / 2)) / s) / 255.0;
"
    ))
}
