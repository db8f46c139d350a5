//! Depth family: every func against a cleared depth and against a drawn quad, the depth write
//! mask, EQUAL and LEQUAL passes over the same geometry (invariance), glDepthRange, and the
//! depth formats D16, D24S8 and D32F (textures and renderbuffers).
//!
//! Depths compared are far apart (0.125 or more), so every conforming conversion to D16/D24
//! decides each test the same way; pass colours have channels 0 and 1 only (exact in UNORM8).

use super::kit::*;
use crate::ir::*;

const W: u32 = 16;
const H: u32 = 4;

/// Columns 0..7: func k against the cleared 0.5 with quads at 0.25 (rows 0..1) and 0.75 (rows
/// 2..3). Columns 8..15: func k against a quad drawn at 0.25 (ALWAYS) with quads at 0.125 (rows
/// 0..1) and 0.375 (rows 2..3). Depth writes on: a passing fragment stores its depth.
fn funcs(target: Target) -> Scene {
    let suffix = match target {
        Target::Fbo {
            ds: Some((f, _, t)),
            ..
        } => format!(
            "fbo-{}-{}",
            format_name(f),
            if t { "texture" } else { "renderbuffer" }
        ),
        _ => "default-d24s8".into(),
    };
    let mut s = scene(
        &format!("depth-funcs-vs-clear-and-quad-{suffix}"),
        "depth",
        W,
        H,
    );
    let mut c = target.bind(&mut s, W, H);
    c.push(clear(Some([0.0, 0.0, 0.0, 1.0]), Some(0.5), None));
    c.push(depth_test(CompareFunc::Always, true));
    c.push(flat(
        quad(W, H, [8.0, 0.0, 16.0, 4.0], 0.25, Winding::Ccw),
        [1.0, 1.0, 1.0, 1.0],
    ));
    for (k, func) in CompareFunc::ALL.into_iter().enumerate() {
        c.push(depth_test(func, true));
        let x = k as f32;
        let mut v = quad(W, H, [x, 0.0, x + 1.0, 2.0], 0.25, Winding::Ccw);
        v.extend(quad(W, H, [x, 2.0, x + 1.0, 4.0], 0.75, Winding::Ccw));
        v.extend(quad(
            W,
            H,
            [x + 8.0, 0.0, x + 9.0, 2.0],
            0.125,
            Winding::Ccw,
        ));
        v.extend(quad(
            W,
            H,
            [x + 8.0, 2.0, x + 9.0, 4.0],
            0.375,
            Winding::Ccw,
        ));
        c.push(flat(v, bits(k + 1)));
    }
    c.extend(read_color(target.color_buffer()));
    c.push(Command::ReadBack(ReadBuffer::Depth));
    s.commands = c;
    s
}

/// Depth cleared to 0.5; LESS with writes off over columns 0..7 at 0.25 (red, depth stays 0.5);
/// then GREATER with writes on over everything at 0.375: fails everywhere (0.375 < 0.5), which
/// it would not over columns 0..7 had the first draw stored 0.25. Expected: red on 0..7, black
/// elsewhere, depth 0.5 everywhere.
fn write_mask_off() -> Scene {
    let mut s = scene("depth-write-mask-off-keeps-depth", "depth", W, H);
    s.commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(0.5), None),
        depth_test(CompareFunc::Less, false),
        flat(
            quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.25, Winding::Ccw),
            [1.0, 0.0, 0.0, 1.0],
        ),
        depth_test(CompareFunc::Greater, true),
        flat(
            quad(W, H, [0.0, 0.0, 16.0, 4.0], 0.375, Winding::Ccw),
            [0.0, 1.0, 0.0, 1.0],
        ),
        Command::ReadBack(ReadBuffer::Color),
        Command::ReadBack(ReadBuffer::Depth),
    ];
    s
}

/// Sloped, non-axis-aligned triangles (depth varying across them, edges through arbitrary
/// points) drawn with LESS, then the same vertices again with `second` and another colour.
/// GL 4.6 Appendix A (invariance): the same geometry gives the same depths, so EQUAL and LEQUAL
/// pass wherever the first pass wrote: green exactly where red was.
fn same_geometry(second: CompareFunc) -> Scene {
    let (w, h) = (16, 8);
    let name = format!("depth-{}-second-pass-same-geometry", func_name(second));
    let mut s = scene(&name, "depth", w, h);
    let tris = sloped_triangles(w, h);
    s.commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None),
        depth_test(CompareFunc::Less, true),
        flat(tris.clone(), [1.0, 0.0, 0.0, 1.0]),
        depth_test(second, true),
        flat(tris, [0.0, 1.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
        Command::ReadBack(ReadBuffer::Depth),
    ];
    s
}

/// Three sloped triangles over a `w` x `h` viewport (16x8 in the scenes using them).
fn sloped_triangles(w: u32, h: u32) -> Vec<Vertex> {
    let v = |x: f32, y: f32, z: f32| vertex(w, h, x, y, z, vec![]);
    vec![
        v(0.3, 0.7, 0.1),
        v(9.6, 1.2, 0.9),
        v(4.1, 7.4, 0.45),
        v(9.6, 1.2, 0.9),
        v(15.8, 6.1, 0.2),
        v(4.1, 7.4, 0.45),
        v(2.2, 0.1, 0.7),
        v(13.3, 0.4, 0.05),
        v(8.5, 3.9, 0.6),
    ]
}

/// [`sloped_triangles`] drawn with LESS by a flat-colour program, then again with EQUAL by a
/// different program (two varyings, outputting the second, green). Every backend declares
/// gl_Position `invariant` and computes it with the same expression from the same input (GLSL
/// 4.60 §4.8.1), and no program writes depth, so the window depths are the same (GL 4.6
/// Appendix A) and EQUAL passes wherever the first pass wrote: green exactly where red was.
fn same_geometry_other_program() -> Scene {
    let (w, h) = (16, 8);
    let mut s = scene("depth-equal-second-pass-other-program", "depth", w, h);
    let vertices = sloped_triangles(w, h);
    let green = vertices
        .iter()
        .map(|v| Vertex {
            position: v.position,
            varyings: vec![[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]],
        })
        .collect();
    s.commands = vec![
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None),
        depth_test(CompareFunc::Less, true),
        flat(vertices, [1.0, 0.0, 0.0, 1.0]),
        depth_test(CompareFunc::Equal, true),
        outputs(green, vec![Source::Varying(1)]),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

/// How [`equal_after_depth_blit`] moves the depth it copies.
#[derive(Debug, Clone, Copy)]
enum DepthBlitMove {
    /// One pixel to the right: `[0, 7) -> [1, 8)`.
    Offset,
    /// Reversed in x: `[0, 8) -> [8, 0)`.
    Flipped,
    /// Doubled in x: `[0, 4) -> [0, 8)`; pixel 0 copies its own texel (u = 0.25).
    Scaled,
}

/// 8x2: a quad sloped in x (window z 0.125 to 0.875, 0.09375 per pixel) drawn with ALWAYS into
/// FBO 0, its depth blitted (NEAREST) into FBO 1 cleared to depth 1, then the same quad drawn
/// in FBO 1 with EQUAL in green. GL 4.6 Appendix A guarantees the same depth only for the same
/// pixel under the same state: a texel the blit moved holds another pixel's depth, 0.09375 or
/// more away, so EQUAL fails there (black) and passes only where a pixel got its own value
/// back (green: pixel 0 of the scaled blit).
fn equal_after_depth_blit(how: DepthBlitMove) -> Scene {
    let (w, h) = (8, 2);
    let (what, src, dst) = match how {
        DepthBlitMove::Offset => ("offset", [0, 0, 7, 2], [1, 0, 8, 2]),
        DepthBlitMove::Flipped => ("flipped", [0, 0, 8, 2], [8, 0, 0, 2]),
        DepthBlitMove::Scaled => ("scaled", [0, 0, 4, 2], [0, 0, 8, 2]),
    };
    let mut s = scene(
        &format!("depth-equal-after-{what}-depth-blit"),
        "depth",
        w,
        h,
    );
    for _ in 0..2 {
        s.renderbuffers.push(renderbuffer(Format::Rgba8, w, h));
        s.renderbuffers
            .push(renderbuffer(Format::Depth24Stencil8, w, h));
        let r = s.renderbuffers.len() as u32;
        s.framebuffers.push(fbo(vec![
            (AttachmentPoint::Color(0), Attachment::Renderbuffer(r - 2)),
            (
                AttachmentPoint::DepthStencil,
                Attachment::Renderbuffer(r - 1),
            ),
        ]));
    }
    let v = |x: f32, y: f32| vertex(w, h, x, y, 0.125 + 0.75 * x / w as f32, vec![]);
    let sloped = vec![
        v(0.0, 0.0),
        v(8.0, 0.0),
        v(8.0, 2.0),
        v(0.0, 0.0),
        v(8.0, 2.0),
        v(0.0, 2.0),
    ];
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        viewport(w, h),
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None),
        depth_test(CompareFunc::Always, true),
        flat(sloped.clone(), [1.0, 0.0, 0.0, 1.0]),
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
        clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None),
        Command::Blit(Blit {
            src,
            dst,
            mask: BlitMask {
                color: false,
                depth: true,
                stencil: false,
            },
            filter: Filter::Nearest,
        }),
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        depth_test(CompareFunc::Equal, false),
        flat(sloped, [0.0, 1.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

/// glDepthRange(n, f): column k at clip z = Z[k] (w = 1) stores window depth n + (f - n) z
/// (ZERO_TO_ONE clip control), written with ALWAYS. Then LESS at z = 0.4375 over everything:
/// passes (blue) where the stored depth is above the new one.
fn range(near: f32, far: f32, target: Target, name: &str) -> Scene {
    const Z: [f32; 8] = [0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 1.0];
    let mut s = scene(name, "depth", W, H);
    let mut c = target.bind(&mut s, W, H);
    c.push(clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), None));
    c.push(Command::Depth(DepthState {
        enabled: true,
        func: CompareFunc::Always,
        write: true,
        range: [near, far],
    }));
    for (k, z) in Z.into_iter().enumerate() {
        let x = 2.0 * k as f32;
        c.push(flat(
            quad(W, H, [x, 0.0, x + 2.0, H as f32], z, Winding::Ccw),
            bits(k + 1),
        ));
    }
    c.push(Command::Depth(DepthState {
        enabled: true,
        func: CompareFunc::Less,
        write: false,
        range: [near, far],
    }));
    c.push(flat(
        quad(W, H, [0.0, 2.0, 16.0, 4.0], 0.4375, Winding::Ccw),
        [0.0, 0.0, 1.0, 1.0],
    ));
    c.extend(read_color(target.color_buffer()));
    c.push(Command::ReadBack(ReadBuffer::Depth));
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    let d32f = Target::with_ds(Format::Depth32f, AttachmentPoint::Depth, true);
    vec![
        funcs(Target::Default),
        funcs(Target::with_ds(
            Format::Depth16,
            AttachmentPoint::Depth,
            false,
        )),
        funcs(Target::with_ds(
            Format::Depth24Stencil8,
            AttachmentPoint::DepthStencil,
            true,
        )),
        funcs(d32f),
        funcs(Target::with_ds(
            Format::Depth32fStencil8,
            AttachmentPoint::DepthStencil,
            false,
        )),
        write_mask_off(),
        same_geometry(CompareFunc::Equal),
        same_geometry(CompareFunc::LessEqual),
        same_geometry_other_program(),
        range(
            0.25,
            0.75,
            Target::Default,
            "depth-range-quarter-to-three-quarters-d24s8",
        ),
        range(
            0.25,
            0.75,
            d32f,
            "depth-range-quarter-to-three-quarters-fbo-d32f",
        ),
        range(0.75, 0.25, d32f, "depth-range-reversed-fbo-d32f"),
        equal_after_depth_blit(DepthBlitMove::Offset),
        equal_after_depth_blit(DepthBlitMove::Flipped),
        equal_after_depth_blit(DepthBlitMove::Scaled),
    ]
}
