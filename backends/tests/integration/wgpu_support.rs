//! Shared by the wgpu_* tests: both wgpu stacks, opened once per test process and used one
//! test at a time, and small scene builders.
//!
//! With UMBRA_REQUIRE_BACKENDS=1 a stack that cannot be opened fails the test; otherwise it is
//! reported (with the package that provides it) and skipped.

use std::sync::Mutex;

use umbra_backends::wgpu::WgpuBackend;
use umbra_backends::{Backend, Outcome, Stack};
use umbra_cases::ir::*;

/// The group of every wgpu test scene.
pub const GROUP: &str = "wgpu-test";

type Opened = Vec<(Stack, Result<WgpuBackend, String>)>;

static STACKS: Mutex<Option<Opened>> = Mutex::new(None);

/// Runs `f` on every wgpu stack that opens.
pub fn each_stack(mut f: impl FnMut(&Stack, &mut WgpuBackend)) {
    let mut guard = STACKS.lock().unwrap_or_else(|e| e.into_inner());
    let stacks = guard.get_or_insert_with(|| {
        [Stack::wgpu_vulkan(), Stack::wgpu_gl()]
            .into_iter()
            .map(|s| {
                for (k, v) in &s.env {
                    if std::env::var_os(k).is_none() {
                        std::env::set_var(k, v);
                    }
                }
                let opened = WgpuBackend::open(&s);
                (s, opened)
            })
            .collect()
    });
    let require = umbra_backends::backends_required();
    for (stack, b) in stacks.iter_mut() {
        match b {
            Ok(b) => f(stack, b),
            Err(e) if require => panic!(
                "{}: cannot open ({e}); install {}",
                stack.name(),
                stack.package()
            ),
            Err(e) => eprintln!(
                "skipping {}: {e} (package: {})",
                stack.name(),
                stack.package()
            ),
        }
    }
}

/// Runs `scene` and returns its output, failing the test if the stack refused it.
pub fn ran(stack: &Stack, b: &mut WgpuBackend, scene: &Scene) -> RunOutput {
    match b.run(scene) {
        Outcome::Ran(out) => out,
        Outcome::Unsupported(why) => panic!("{}: {}: unsupported: {why}", stack.name(), scene.name),
    }
}

fn v(x: f32, y: f32, z: f32) -> Vertex {
    Vertex {
        position: [x, y, z, 1.0],
        varyings: vec![],
    }
}

/// The NDC rectangle [x0, x1] x [y0, y1] at depth `z` as two triangles, counter-clockwise in
/// GL window coordinates (y up) when `ccw`, clockwise otherwise.
pub fn rect(x0: f32, y0: f32, x1: f32, y1: f32, z: f32, ccw: bool, program: Program) -> Command {
    let mut t = vec![
        v(x0, y0, z),
        v(x1, y0, z),
        v(x1, y1, z),
        v(x0, y0, z),
        v(x1, y1, z),
        v(x0, y1, z),
    ];
    if !ccw {
        t.swap(1, 2);
        t.swap(4, 5);
    }
    Command::Draw(Draw {
        vertices: t,
        program,
    })
}

/// A counter-clockwise rectangle.
pub fn quad(x0: f32, y0: f32, x1: f32, y1: f32, z: f32, program: Program) -> Command {
    rect(x0, y0, x1, y1, z, true, program)
}

/// The read-backs of buffer `buffer`, in order.
pub fn readbacks(out: &RunOutput, buffer: ReadBuffer) -> Vec<&Readback> {
    out.readbacks
        .iter()
        .filter(|r| r.buffer == buffer)
        .collect()
}

/// Texel (x, y) (GL: y up from the bottom row) of a UNORM/stencil read-back, all channels.
pub fn texel_u32(r: &Readback, x: u32, y: u32) -> Vec<u32> {
    let c = r.image.channels as usize;
    let i = (y * r.image.width + x) as usize * c;
    match &r.image.texels {
        Texels::Unorm(t) => t[i..i + c].to_vec(),
        Texels::Stencil(t) => t[i..i + c].iter().map(|v| *v as u32).collect(),
        other => panic!("expected integer texels, got {other:?}"),
    }
}

/// A D24 read-back checked against raw stored values: wgpu reads depth24plus through a shader
/// (`Observation::Sampled`), so each texel must be the binary32 value lavapipe's sampler returns
/// for the raw value, `fl(raw * fl(1 / (2^24 - 1)))` (measured; the reciprocal rounds up).
pub fn check_d24(stack: &Stack, what: &str, r: &Readback, expect: impl Fn(u32, u32) -> u32) {
    assert_eq!(r.observed, Observation::Sampled, "{}: {what}", stack.name());
    for y in 0..r.image.height {
        for x in 0..r.image.width {
            let got = texel_f32(r, x, y);
            let want = expect(x, y) as f32 * (1.0f32 / 16_777_215.0f32);
            assert_eq!(
                got,
                vec![want],
                "{}: {what}: texel ({x}, {y})",
                stack.name()
            );
        }
    }
}

/// Texel (x, y) of a float read-back.
pub fn texel_f32(r: &Readback, x: u32, y: u32) -> Vec<f32> {
    let c = r.image.channels as usize;
    let i = (y * r.image.width + x) as usize * c;
    match &r.image.texels {
        Texels::Float(t) => t[i..i + c].to_vec(),
        other => panic!("expected float texels, got {other:?}"),
    }
}

/// Checks every texel of `r` against `expect(x, y)`, naming the first mismatch.
pub fn check_u32(stack: &Stack, what: &str, r: &Readback, expect: impl Fn(u32, u32) -> Vec<u32>) {
    for y in 0..r.image.height {
        for x in 0..r.image.width {
            let got = texel_u32(r, x, y);
            let want = expect(x, y);
            assert_eq!(got, want, "{}: {what}: texel ({x}, {y})", stack.name());
        }
    }
}

/// Runs `scene` on every stack and checks its first colour read-back against `expect(x, y)`.
pub fn expect_color(scene: &Scene, expect: impl Fn(u32, u32) -> Vec<u32>) {
    each_stack(|stack, b| {
        let out = ran(stack, b, scene);
        check_u32(
            stack,
            "colour",
            readbacks(&out, ReadBuffer::Color)[0],
            &expect,
        );
    });
}
