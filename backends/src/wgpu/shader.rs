//! WGSL for every fragment program the backend runs: IR programs, clears, blits, read-backs.
//!
//! Conventions: every module has the same vertex stage (`vs`: a clip position and four vec4
//! varyings, perspective-interpolated) and a uniform block `u` at binding 0. Textures are stored
//! with GL's rows reversed (wgpu row `r` holds GL row `h - 1 - r`), so sampled lookups use
//! `v' = 1 - v` and texel loads use row `h - 1 - y`.

use std::fmt::Write;

/// The resource a binding (1, 2, ...) of a module expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BindKind {
    /// `texture_2d<f32>`, filterable or not.
    Float { filterable: bool },
    /// `texture_2d<u32>` (a stencil aspect).
    Uint,
    /// `sampler`, filtering or not.
    Sampler { filtering: bool },
}

impl BindKind {
    fn wgsl(self) -> &'static str {
        match self {
            BindKind::Float { .. } => "texture_2d<f32>",
            BindKind::Uint => "texture_2d<u32>",
            BindKind::Sampler { .. } => "sampler",
        }
    }
}

/// A generated module: its text and the bindings after the uniform block.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Module {
    pub wgsl: String,
    pub binds: Vec<BindKind>,
}

/// Vec4 slots of the uniform block: `c` (colours) then `i` (integer parameters).
pub const UNIFORM_SLOTS: usize = 8;
/// Size of the uniform block in bytes.
pub const UNIFORM_BYTES: u64 = (2 * UNIFORM_SLOTS * 16) as u64;

/// Slots of the uniform block's `i` array that mean the same in every module; the prelude
/// declares each as a WGSL `const` of the same name.
pub mod uniforms {
    /// `i[FRAMEBUFFER_HEIGHT].x`: the height of the framebuffer drawn to (`gl_pixel`).
    pub const FRAMEBUFFER_HEIGHT: usize = super::UNIFORM_SLOTS - 1;
}

/// The uniform block's declaration, sized by [`UNIFORM_SLOTS`], and the named slots.
fn uniform_block() -> String {
    format!(
        "const FRAMEBUFFER_HEIGHT: u32 = {}u;\n\
         struct U {{ c: array<vec4<f32>, {UNIFORM_SLOTS}>, i: array<vec4<i32>, {UNIFORM_SLOTS}>, }}\n",
        uniforms::FRAMEBUFFER_HEIGHT
    )
}

const PRELUDE: &str = "\
@group(0) @binding(0) var<uniform> u: U;
// @invariant: every module computes the position the same way, so redrawn geometry gets the same
// depth whatever the fragment shader (WGSL: invariant across entry points with the same data and
// control flow); the oracle's invariance rule relies on it.
struct V {
    @invariant @builtin(position) pos: vec4<f32>,
    @location(0) v0: vec4<f32>,
    @location(1) v1: vec4<f32>,
    @location(2) v2: vec4<f32>,
    @location(3) v3: vec4<f32>,
}
@vertex fn vs(@location(0) p: vec4<f32>, @location(1) a0: vec4<f32>, @location(2) a1: vec4<f32>,
              @location(3) a2: vec4<f32>, @location(4) a3: vec4<f32>) -> V {
    return V(p, a0, a1, a2, a3);
}
// floor(a / b) for b > 0, with no `%` or `/` of a negative operand: naga writes WGSL's `%` as
// GLSL's, whose result GLSL 4.60 §5.9 leaves undefined for negative operands.
fn floor_div(a: i32, b: i32) -> i32 {
    if (a >= 0) { return a / b; }
    return -((b - 1 - a) / b);
}
// The GL window position (x, y up) of a fragment.
fn gl_pixel(pos: vec4<f32>) -> vec2<i32> {
    return vec2<i32>(i32(floor(pos.x)), u.i[FRAMEBUFFER_HEIGHT].x - 1 - i32(floor(pos.y)));
}
";

/// Builder of one module: the prelude, declared bindings, then a fragment body.
pub struct Builder {
    text: String,
    binds: Vec<BindKind>,
}

impl Builder {
    pub fn new() -> Builder {
        Builder {
            text: uniform_block() + PRELUDE,
            binds: Vec::new(),
        }
    }

    /// Declares the next binding and returns its WGSL name.
    pub fn bind(&mut self, kind: BindKind) -> String {
        let binding = self.binds.len() + 1;
        let name = format!("b{binding}");
        let _ = writeln!(
            self.text,
            "@group(0) @binding({binding}) var {name}: {};",
            kind.wgsl()
        );
        self.binds.push(kind);
        name
    }

    /// Appends WGSL text (helper functions, the fragment entry point).
    pub fn push(&mut self, text: &str) {
        self.text.push_str(text);
    }

    pub fn finish(self) -> Module {
        Module {
            wgsl: self.text,
            binds: self.binds,
        }
    }
}

/// A fragment entry point that runs `prologue` then writes `exprs` (`(location, vec4<f32>
/// expression)`); with no outputs it returns nothing (depth/stencil-only passes).
pub fn fragment(prologue: &str, exprs: &[(u8, String)]) -> String {
    if exprs.is_empty() {
        return format!("@fragment fn fs(in: V) {{\n{prologue}}}\n");
    }
    let mut s = String::from("struct F {\n");
    for (l, _) in exprs {
        let _ = writeln!(s, "    @location({l}) o{l}: vec4<f32>,");
    }
    s.push_str("}\n@fragment fn fs(in: V) -> F {\n");
    s.push_str(prologue);
    s.push_str("    var o: F;\n");
    for (l, e) in exprs {
        let _ = writeln!(s, "    o.o{l} = {e};");
    }
    s.push_str("    return o;\n}\n");
    s
}
