//! Small scene builders shared by the oracle's tests (included with `mod`).

#![allow(dead_code)]

use umbra_cases::ir::*;

/// A w = 1 quad over window pixels [x0, x1) x [y0, y1) of a `w` x `h` viewport at depth z,
/// counter-clockwise (front-facing by default) unless `clockwise`.
pub fn quad(w: u32, h: u32, [x0, y0, x1, y1]: [f32; 4], z: f32, clockwise: bool) -> Vec<Vertex> {
    let cx = |x: f32| x / w as f32 * 2.0 - 1.0;
    let cy = |y: f32| y / h as f32 * 2.0 - 1.0;
    let v = |x: f32, y: f32| Vertex {
        position: [cx(x), cy(y), z, 1.0],
        varyings: vec![],
    };
    let (a, b, c, d) = (v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1));
    if clockwise {
        vec![a.clone(), c.clone(), b, a, d, c]
    } else {
        vec![a.clone(), b, c.clone(), a, c, d]
    }
}

pub fn flat(vertices: Vec<Vertex>, color: [f32; 4]) -> Command {
    Command::Draw(Draw {
        vertices,
        program: Program::Outputs(vec![Source::Constant(color)]),
    })
}

pub fn scene(w: u32, h: u32, commands: Vec<Command>) -> Scene {
    Scene {
        name: "test".into(),
        group: "test".into(),
        default_framebuffer: DefaultFramebuffer {
            width: w,
            height: h,
        },
        textures: vec![],
        renderbuffers: vec![],
        framebuffers: vec![],
        commands,
    }
}
