//! GLSL 330 core for the IR's fragment programs, compiled once per program shape (the
//! structure of the program, not its constant values) and kept across cases.

use std::collections::HashMap;
use std::fmt::Write;

use glow::HasContext;
use umbra_cases::ir::{Program, Source};

/// What decides a program's GLSL: everything but constant values, texture names, levels and
/// filters (uniforms and sampler objects carry those).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Shape {
    Outputs {
        varyings: usize,
        outputs: Vec<SourceShape>,
    },
    DepthOfField,
    MotionBlur,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SourceShape {
    Constant,
    Varying(u8),
    Texture { coord: u8 },
}

impl Shape {
    pub fn of(program: &Program, varyings: usize) -> Shape {
        match program {
            Program::Outputs(o) => Shape::Outputs {
                varyings,
                outputs: o
                    .iter()
                    .map(|s| match *s {
                        Source::Constant(_) => SourceShape::Constant,
                        Source::Varying(i) => SourceShape::Varying(i),
                        Source::Texture { coord, .. } => SourceShape::Texture { coord },
                    })
                    .collect(),
            },
            Program::DepthOfField(_) => Shape::DepthOfField,
            Program::MotionBlur(_) => Shape::MotionBlur,
        }
    }

    /// Number of vec4 varyings the vertex stage passes on.
    pub fn varyings(&self) -> usize {
        match self {
            Shape::Outputs { varyings, .. } => *varyings,
            _ => 0,
        }
    }
}

/// A linked program and the locations of its uniforms, named as the generator names them.
pub struct Linked {
    pub program: glow::Program,
    uniforms: HashMap<String, glow::UniformLocation>,
}

impl Linked {
    /// The location of uniform `name`; `None` when the linker removed it.
    pub fn uniform(&self, name: &str) -> Option<&glow::UniformLocation> {
        self.uniforms.get(name)
    }
}

/// Compiled programs by shape.
#[derive(Default)]
pub struct Cache {
    programs: HashMap<Shape, Linked>,
}

impl Cache {
    /// The program of `shape`, compiling and linking it on first use.
    pub fn get(&mut self, gl: &glow::Context, shape: &Shape) -> Result<&Linked, String> {
        if !self.programs.contains_key(shape) {
            let linked = build(gl, shape)?;
            self.programs.insert(shape.clone(), linked);
        }
        Ok(&self.programs[shape])
    }

    pub fn delete(&mut self, gl: &glow::Context) {
        for (_, l) in self.programs.drain() {
            // SAFETY: the program was created on this context.
            unsafe { gl.delete_program(l.program) };
        }
    }
}

fn build(gl: &glow::Context, shape: &Shape) -> Result<Linked, String> {
    let (vs, fs) = (vertex_source(shape.varyings()), fragment_source(shape));
    // SAFETY: shader objects created, compiled, linked and deleted on the current context.
    unsafe {
        let program = gl.create_program()?;
        let mut shaders = Vec::new();
        for (kind, src) in [(glow::VERTEX_SHADER, &vs), (glow::FRAGMENT_SHADER, &fs)] {
            let s = gl.create_shader(kind)?;
            gl.shader_source(s, src);
            gl.compile_shader(s);
            if !gl.get_shader_compile_status(s) {
                let log = gl.get_shader_info_log(s);
                gl.delete_shader(s);
                gl.delete_program(program);
                return Err(format!("GLSL compile failed for {shape:?}: {log}\n{src}"));
            }
            gl.attach_shader(program, s);
            shaders.push(s);
        }
        gl.link_program(program);
        for s in shaders {
            gl.detach_shader(program, s);
            gl.delete_shader(s);
        }
        if !gl.get_program_link_status(program) {
            let log = gl.get_program_info_log(program);
            gl.delete_program(program);
            return Err(format!("GLSL link failed for {shape:?}: {log}"));
        }
        let mut uniforms = HashMap::new();
        for i in 0..gl.get_active_uniforms(program) {
            if let Some(u) = gl.get_active_uniform(program, i) {
                let name = u.name.trim_end_matches("[0]").to_string();
                if let Some(loc) = gl.get_uniform_location(program, &name) {
                    uniforms.insert(name, loc);
                }
            }
        }
        Ok(Linked { program, uniforms })
    }
}

/// Position at location 0, varying `i` at location `1 + i`, passed through unchanged.
/// gl_Position is declared `invariant` (GLSL 4.60 §4.8.1): every program computes it with the
/// same expression from the same input, so redrawn geometry gets the same depth whatever the
/// other outputs and the fragment shader, which the oracle's invariance rule relies on.
pub fn vertex_source(varyings: usize) -> String {
    let mut s = String::from(
        "#version 330 core\ninvariant gl_Position;\nlayout(location = 0) in vec4 a_position;\n",
    );
    for i in 0..varyings {
        let _ = writeln!(
            s,
            "layout(location = {}) in vec4 a_v{i};\nout vec4 v{i};",
            i + 1
        );
    }
    s.push_str("void main() {\n    gl_Position = a_position;\n");
    for i in 0..varyings {
        let _ = writeln!(s, "    v{i} = a_v{i};");
    }
    s.push_str("}\n");
    s
}

/// Uniforms: `c{k}` (constant of output k), `t{k}` and `lod{k}` (texture of output k); the
/// post effects use `color`, `aux` and their parameters.
pub fn fragment_source(shape: &Shape) -> String {
    let mut s = String::from("#version 330 core\n");
    match shape {
        Shape::Outputs { varyings, outputs } => {
            for i in 0..*varyings {
                let _ = writeln!(s, "in vec4 v{i};");
            }
            let mut body = String::new();
            for (k, o) in outputs.iter().enumerate() {
                let _ = writeln!(s, "layout(location = {k}) out vec4 o{k};");
                match *o {
                    SourceShape::Constant => {
                        let _ = writeln!(s, "uniform vec4 c{k};");
                        let _ = writeln!(body, "    o{k} = c{k};");
                    }
                    SourceShape::Varying(i) => {
                        let _ = writeln!(body, "    o{k} = v{i};");
                    }
                    SourceShape::Texture { coord } => {
                        let _ = writeln!(s, "uniform sampler2D t{k};\nuniform float lod{k};");
                        let _ = writeln!(body, "    o{k} = textureLod(t{k}, v{coord}.xy, lod{k});");
                    }
                }
            }
            let _ = write!(s, "void main() {{\n{body}}}\n");
        }
        Shape::DepthOfField => s.push_str(DEPTH_OF_FIELD),
        Shape::MotionBlur => s.push_str(MOTION_BLUR),
    }
    s
}

/// `DepthOfField` as its doc comment defines it: texel `p`, radius from the depth texel, the
/// rounded integer mean of round(255 * c) over the clipped box.
const DEPTH_OF_FIELD: &str = r#"layout(location = 0) out vec4 o0;
uniform sampler2D color;
uniform sampler2D aux;
uniform float focal_depth;
uniform float radius_per_depth;
uniform int max_radius;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    float d = texelFetch(aux, p, 0).r;
    float rf = min(float(max_radius), floor(abs(d - focal_depth) * radius_per_depth));
    int r = int(rf);
    ivec2 size = textureSize(color, 0);
    ivec2 lo = max(p - ivec2(r), ivec2(0));
    ivec2 hi = min(p + ivec2(r), size - ivec2(1));
    ivec4 sum = ivec4(0);
    int n = 0;
    for (int y = lo.y; y <= hi.y; ++y) {
        for (int x = lo.x; x <= hi.x; ++x) {
            sum += ivec4(round(255.0 * texelFetch(color, ivec2(x, y), 0)));
            n += 1;
        }
    }
    o0 = vec4((sum + ivec4(n / 2)) / ivec4(n)) / 255.0;
}
"#;

/// `MotionBlur` as its doc comment defines it, with floor division written out (GLSL's integer
/// division of negative values is not a floor).
const MOTION_BLUR: &str = r#"layout(location = 0) out vec4 o0;
uniform sampler2D color;
uniform sampler2D aux;
uniform int samples;
int floor_div(int a, int b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 v = ivec2(floor(texelFetch(aux, p, 0).xy + 0.5));
    ivec2 size = textureSize(color, 0);
    int den = 2 * (samples - 1);
    ivec4 sum = ivec4(0);
    for (int k = 0; k < samples; ++k) {
        int m = 2 * k - (samples - 1);
        ivec2 q = p + ivec2(floor_div(v.x * m, den), floor_div(v.y * m, den));
        q = clamp(q, ivec2(0), size - ivec2(1));
        sum += ivec4(round(255.0 * texelFetch(color, q, 0)));
    }
    o0 = vec4((sum + ivec4(samples / 2)) / ivec4(samples)) / 255.0;
}
"#;
