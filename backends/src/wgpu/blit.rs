//! glBlitFramebuffer emulated with a render pass: wgpu has no blit command.
//!
//! The quad covers the destination rectangle (clipped to the scissor and the destination). For
//! destination pixel `i` (GL window coordinates, per axis) the source coordinate is the exact
//! rational
//!   `u = x_src0 + (i + 1/2 - x_dst0) * (x_src1 - x_src0) / (x_dst1 - x_dst0)`,
//! evaluated in integers as `u = num / den` with
//! `num = (2(i - x_dst0) + 1)(x_src1 - x_src0) + 2 x_src0 (x_dst1 - x_dst0)` and
//! `den = 2(x_dst1 - x_dst0)` (signs normalised so den > 0).
//! Reversed rectangles flip through the signs. A pixel whose `floor(u)` lies outside the read
//! image is discarded (left untouched).
//!
//! - NEAREST: the texel `floor(u)` (a tie at a texel boundary takes the upper texel).
//! - LINEAR: `n = num - den/2` (u - 1/2), `t0 = floor(n / den)`, weight
//!   `w = f32(n - t0*den) / f32(den)`, texels `t0` and `t0 + 1` clamped to the read image (not
//!   to the source rectangle), result `v0 + w * (v1 - v0)` in x then y, in binary32; the
//!   destination's conversion (float to UNORM8: round to nearest) applies to the result.
//!   This is the arithmetic of the oracle's lavapipe profile (oracle/src/blit.rs).
//!
//! Depth is copied by a shader writing `frag_depth` from a `textureLoad` of the source depth.
//! Stencil cannot be written from a shader in WebGPU; blit_stencil.rs writes it bit by bit.

use umbra_cases::ir::{Blit, Filter, GlError, Rect};

use super::draw::common_size;
use super::geometry::{gl_rect_to_wgpu, intersect, scissor_rect};
use super::pass::{self, Call, ColorTarget, DsTarget};
use super::pipeline::PipelineKey;
use super::resources::ImageRef;
use super::run::{BindRes, Run, Step, Uniforms};
use super::shader::{BindKind, Builder};
use super::target::{color_buffer, depth_stencil};

pub const AXIS: &str = "
// u = num / den for pixel i of the destination span [d0, d1) mapped onto [s0, s1).
fn axis(i: i32, s0: i32, s1: i32, d0: i32, d1: i32) -> vec2<i32> {
    var num = (2 * (i - d0) + 1) * (s1 - s0) + 2 * s0 * (d1 - d0);
    var den = 2 * (d1 - d0);
    if (den < 0) { num = -num; den = -den; }
    return vec2<i32>(num, den);
}
// The rows of the source are GL rows reversed.
fn src_at(x: i32, y: i32) -> vec2<i32> { return vec2<i32>(x, u.i[2].y - 1 - y); }
";

pub const PROLOGUE: &str = "
    let p = gl_pixel(in.pos);
    let ax = axis(p.x, u.i[0].x, u.i[0].y, u.i[0].z, u.i[0].w);
    let ay = axis(p.y, u.i[1].x, u.i[1].y, u.i[1].z, u.i[1].w);
    let tx = floor_div(ax.x, ax.y);
    let ty = floor_div(ay.x, ay.y);
    if (tx < 0 || ty < 0 || tx >= u.i[2].x || ty >= u.i[2].y) { discard; }
";

const LINEAR: &str = "
    let nx = ax.x - ax.y / 2;
    let ny = ay.x - ay.y / 2;
    let x0 = floor_div(nx, ax.y);
    let y0 = floor_div(ny, ay.y);
    let wx = f32(nx - x0 * ax.y) / f32(ax.y);
    let wy = f32(ny - y0 * ay.y) / f32(ay.y);
    let xa = clamp(x0, 0, u.i[2].x - 1);
    let xb = clamp(x0 + 1, 0, u.i[2].x - 1);
    let ya = clamp(y0, 0, u.i[2].y - 1);
    let yb = clamp(y0 + 1, 0, u.i[2].y - 1);
    let a0 = textureLoad(b1, src_at(xa, ya), 0);
    let a1 = textureLoad(b1, src_at(xb, ya), 0);
    let c0 = textureLoad(b1, src_at(xa, yb), 0);
    let c1 = textureLoad(b1, src_at(xb, yb), 0);
    let bot = a0 + wx * (a1 - a0);
    let top = c0 + wx * (c1 - c0);
    let res = bot + wy * (top - bot);
";

/// Runs the blit `b` from the read to the draw framebuffer.
pub fn blit(run: &mut Run, b: &Blit) -> Step {
    let read = match run.complete_fb(run.st.read_framebuffer) {
        Ok(fb) => fb,
        Err(e) => return Ok(Some(e)),
    };
    let draw = match run.complete_fb(run.st.draw_framebuffer) {
        Ok(fb) => fb,
        Err(e) => return Ok(Some(e)),
    };
    // GL 4.6 §18.3.1: LINEAR with depth or stencil, and differing depth/stencil formats, are
    // INVALID_OPERATION (checked before anything is copied).
    if b.filter == Filter::Linear && (b.mask.depth || b.mask.stencil) {
        return Ok(Some(GlError::InvalidOperation));
    }
    let fmt = |r: Option<ImageRef>| r.map(|r| run.res.tex(r.image).ir_format);
    if b.mask.depth
        && read.depth.is_some()
        && draw.depth.is_some()
        && fmt(read.depth) != fmt(draw.depth)
        || b.mask.stencil
            && read.stencil.is_some()
            && draw.stencil.is_some()
            && fmt(read.stencil) != fmt(draw.stencil)
    {
        return Ok(Some(GlError::InvalidOperation));
    }
    if b.mask.stencil
        && read.stencil.is_some()
        && draw.stencil.is_some()
        && !run.gpu.caps.stencil_loads
    {
        return Err(
            "stencil blit: WebGPU cannot write stencil from a shader, and this adapter cannot load stencil in one (the bitwise emulation needs both)".into(),
        );
    }
    if b.mask.color {
        if let Some(src) = color_buffer(&read, run.st.read_buffer_of(run.st.read_framebuffer)) {
            for buf in run.st.draw_buffers_of(run.st.draw_framebuffer) {
                if let Some(dst) = color_buffer(&draw, buf) {
                    one(run, b, src, dst, false)?;
                }
            }
        }
    }
    if b.mask.depth {
        if let (Some(src), Some(_)) = (read.depth, draw.depth) {
            let dst = depth_stencil(&draw).ok_or("no depth image")?;
            one(run, b, src, dst, true)?;
        }
    }
    if b.mask.stencil {
        if let (Some(src), Some(dst)) = (read.stencil, draw.stencil) {
            super::blit_stencil::blit(run, b, src, dst)?;
        }
    }
    Ok(None)
}

/// Where a blit draws: the destination size, the covered area (wgpu coordinates, clipped to
/// the scissor) and the uniforms of the mapping.
pub struct Setup {
    pub w: u32,
    pub h: u32,
    pub area: [u32; 4],
    pub u: Uniforms,
}

/// The setup of a blit of `src` to `dst`; `None` when nothing is covered.
pub fn setup(run: &Run, b: &Blit, src: ImageRef, dst: ImageRef) -> Result<Option<Setup>, String> {
    if src.image == dst.image && src.level == dst.level {
        return Err("a blit within one image: wgpu cannot read and render the same subresource in a pass (overlap is undefined in GL)".into());
    }
    let (sw, sh) = run.res.size(src);
    let (w, h) = common_size(run, [dst].into_iter())?;
    let [dx0, dy0, dx1, dy1] = b.dst;
    let rect = Rect {
        x: dx0.min(dx1),
        y: dy0.min(dy1),
        width: dx0.abs_diff(dx1),
        height: dy0.abs_diff(dy1),
    };
    let Some(sc) = scissor_rect(run.st.scissor, w, h) else {
        return Ok(None);
    };
    let Some(area) = intersect(
        gl_rect_to_wgpu(rect, h),
        [sc[0] as i64, sc[1] as i64, sc[2] as i64, sc[3] as i64],
    ) else {
        return Ok(None);
    };
    let [sx0, sy0, sx1, sy1] = b.src;
    let mut u = Uniforms::default();
    u.i[0] = [sx0, sx1, dx0, dx1];
    u.i[1] = [sy0, sy1, dy0, dy1];
    u.i[2] = [sw as i32, sh as i32, 0, 0];
    u.set_framebuffer_height(h);
    Ok(Some(Setup { w, h, area, u }))
}

/// Blits `src` to `dst`, colour or depth.
fn one(run: &mut Run, b: &Blit, src: ImageRef, dst: ImageRef, depth: bool) -> Result<(), String> {
    let Some(Setup { w, h, area, u }) = setup(run, b, src, dst)? else {
        return Ok(());
    };
    let mut m = Builder::new();
    let dst_tex = run.res.tex(dst.image);
    let (dst_format, ir) = (dst_tex.format, dst_tex.ir_format);
    let (bind, targets, ds_state, colors, ds_target);
    if depth {
        // Depth bound as unfilterable float: naga's GLSL output has no textureLoad of depth.
        m.bind(BindKind::Float { filterable: false });
        m.push(AXIS);
        m.push(&format!(
            "@fragment fn fs(in: V) -> @builtin(frag_depth) f32 {{\n{PROLOGUE}    return textureLoad(b1, src_at(tx, ty), 0).r;\n}}\n"
        ));
        bind = BindRes::View(src, wgpu::TextureAspect::DepthOnly);
        targets = vec![];
        ds_state = Some(wgpu::DepthStencilState {
            format: dst_format,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        });
        colors = vec![];
        ds_target = Some(DsTarget {
            view: run.res.view(dst, wgpu::TextureAspect::All),
            depth: Some(wgpu::LoadOp::Load),
            stencil: ir.has_stencil().then_some(wgpu::LoadOp::Load),
        });
    } else {
        m.bind(BindKind::Float { filterable: false });
        m.push(AXIS);
        let body = match b.filter {
            Filter::Nearest => "    let res = textureLoad(b1, src_at(tx, ty), 0);\n",
            Filter::Linear => LINEAR,
        };
        m.push(&format!(
            "@fragment fn fs(in: V) -> @location(0) vec4<f32> {{\n{PROLOGUE}{body}    return res;\n}}\n"
        ));
        bind = BindRes::View(src, wgpu::TextureAspect::All);
        if !dst_tex.renderable {
            return Err(format!("{ir:?} is not renderable on this adapter"));
        }
        targets = vec![Some(wgpu::ColorTargetState {
            format: dst_format,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        ds_state = None;
        colors = vec![Some(ColorTarget {
            view: run.res.view(dst, wgpu::TextureAspect::All),
            load: wgpu::LoadOp::Load,
        })];
        ds_target = None;
    }
    let p = run.cache.get(
        &run.gpu.device,
        PipelineKey {
            module: m.finish(),
            targets,
            depth_stencil: ds_state,
            primitive: Default::default(),
        },
    )?;
    let ub = run.uniform_buffer(&u);
    let bg = run.bind_group(&p.layout, &ub, &[bind]);
    let vb = run.fullscreen(0.0);
    let mut enc = run.encoder();
    pass::encode(
        &mut enc,
        &colors,
        ds_target.as_ref(),
        Some(Call {
            scissor: area,
            ..Call::full_target(&p.pipeline, &bg, &vb, w, h)
        }),
    );
    run.submit(enc);
    Ok(())
}
