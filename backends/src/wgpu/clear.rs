//! glClear and glClearBufferfv. GL's clear honours the scissor and the write masks, so a clear
//! is a wgpu load op only when it covers a whole attachment unmasked; otherwise a quad writes
//! the clear value through the masks and the scissor (blending, tests and culling off).
//! Each cleared attachment gets its own pass, so attachments of different sizes can be cleared.

use umbra_cases::ir::{ChannelType, Clear, Program, Source};

use super::conv::write_mask;
use super::geometry::scissor_rect;
use super::pass::{self, Call, ColorTarget, DsTarget};
use super::pipeline::PipelineKey;
use super::programs;
use super::resources::ImageRef;
use super::run::{Run, Step};
use super::target::{color_buffer, depth_stencil};

/// Clears what `cl` names in the bound draw framebuffer; `only` restricts the colour clear to
/// one draw buffer (glClearBufferfv).
pub fn clear(run: &mut Run, cl: &Clear, only: Option<u8>) -> Step {
    let fb = match run.complete_fb(run.st.draw_framebuffer) {
        Ok(fb) => fb,
        Err(e) => return Ok(Some(e)),
    };
    if let Some(color) = cl.color {
        let buffers = run.st.draw_buffers_of(run.st.draw_framebuffer);
        for (l, b) in buffers.iter().enumerate() {
            if only.is_some_and(|o| o as usize != l) {
                continue;
            }
            if let Some(image) = color_buffer(&fb, *b) {
                clear_color(run, image, color, run.st.color_mask[l])?;
            }
        }
    }
    let Some(ds) = depth_stencil(&fb) else {
        return Ok(None);
    };
    let depth = cl
        .depth
        .filter(|_| fb.depth.is_some() && run.st.depth.write)
        .map(|d| d.clamp(0.0, 1.0));
    let stencil_mask = run.st.stencil.front.write_mask & 0xFF;
    let stencil = cl
        .stencil
        .filter(|_| fb.stencil.is_some() && stencil_mask != 0)
        .map(|s| s as u32 & 0xFF);
    if depth.is_some() || stencil.is_some() {
        clear_depth_stencil(run, ds, depth, stencil, stencil_mask)?;
    }
    Ok(None)
}

fn clamp_color(run: &Run, image: ImageRef, c: [f32; 4]) -> [f32; 4] {
    match run.res.tex(image.image).ir_format.color_type() {
        Some(ChannelType::Unorm(_)) => c.map(|v| v.clamp(0.0, 1.0)),
        Some(ChannelType::Snorm(_)) => c.map(|v| v.clamp(-1.0, 1.0)),
        _ => c,
    }
}

fn clear_color(
    run: &mut Run,
    image: ImageRef,
    color: [f32; 4],
    mask: [bool; 4],
) -> Result<(), String> {
    if mask == [false; 4] {
        return Ok(());
    }
    let tex = run.res.tex(image.image);
    if !tex.renderable {
        return Err(format!(
            "{:?} is not renderable on this adapter",
            tex.ir_format
        ));
    }
    let format = tex.format;
    let (w, h) = run.res.size(image);
    let Some(scissor) = scissor_rect(run.st.scissor, w, h) else {
        return Ok(());
    };
    let c = clamp_color(run, image, color);
    let view = run.res.view(image, wgpu::TextureAspect::All);
    let mut enc = run.encoder();
    if scissor == [0, 0, w, h] && mask == [true; 4] {
        let load = wgpu::LoadOp::Clear(wgpu::Color {
            r: c[0] as f64,
            g: c[1] as f64,
            b: c[2] as f64,
            a: c[3] as f64,
        });
        pass::encode(&mut enc, &[Some(ColorTarget { view, load })], None, None);
        run.submit(enc);
        return Ok(());
    }
    let program = Program::Outputs(vec![Source::Constant(c)]);
    let built = programs::build(run.scene, &run.gpu.caps, &program, &[0])?;
    let p = run.cache.get(
        &run.gpu.device,
        PipelineKey::one_target(built.module, format, write_mask(mask)),
    )?;
    let ub = run.uniform_buffer(&built.uniforms);
    let bg = run.bind_group(&p.layout, &ub, &built.binds);
    let vb = run.fullscreen(0.0);
    pass::encode(
        &mut enc,
        &[Some(ColorTarget {
            view,
            load: wgpu::LoadOp::Load,
        })],
        None,
        Some(Call {
            scissor,
            ..Call::full_target(&p.pipeline, &bg, &vb, w, h)
        }),
    );
    run.submit(enc);
    Ok(())
}

fn clear_depth_stencil(
    run: &mut Run,
    image: ImageRef,
    depth: Option<f32>,
    stencil: Option<u32>,
    stencil_mask: u32,
) -> Result<(), String> {
    let tex = run.res.tex(image.image);
    let format = tex.format;
    let (has_depth, has_stencil) = (tex.ir_format.has_depth(), tex.ir_format.has_stencil());
    let (w, h) = run.res.size(image);
    let Some(scissor) = scissor_rect(run.st.scissor, w, h) else {
        return Ok(());
    };
    let full = scissor == [0, 0, w, h];
    let stencil_by_load = full && stencil_mask == 0xFF;
    let mut target = DsTarget {
        view: run.res.view(image, wgpu::TextureAspect::All),
        depth: has_depth.then_some(wgpu::LoadOp::Load),
        stencil: has_stencil.then_some(wgpu::LoadOp::Load),
    };
    if let (Some(d), true) = (depth, full) {
        target.depth = Some(wgpu::LoadOp::Clear(d));
    }
    if let (Some(s), true) = (stencil, stencil_by_load) {
        target.stencil = Some(wgpu::LoadOp::Clear(s));
    }
    let quad_depth = depth.filter(|_| !full);
    let quad_stencil = stencil.filter(|_| !stencil_by_load);
    let mut enc = run.encoder();
    if quad_depth.is_none() && quad_stencil.is_none() {
        pass::encode(&mut enc, &[], Some(&target), None);
        run.submit(enc);
        return Ok(());
    }
    let face = wgpu::StencilFaceState {
        compare: wgpu::CompareFunction::Always,
        fail_op: wgpu::StencilOperation::Keep,
        depth_fail_op: wgpu::StencilOperation::Keep,
        pass_op: if quad_stencil.is_some() {
            wgpu::StencilOperation::Replace
        } else {
            wgpu::StencilOperation::Keep
        },
    };
    let built = programs::build(run.scene, &run.gpu.caps, &Program::Outputs(vec![]), &[])?;
    let p = run.cache.get(
        &run.gpu.device,
        PipelineKey {
            module: built.module,
            targets: vec![],
            depth_stencil: Some(wgpu::DepthStencilState {
                format,
                depth_write_enabled: Some(quad_depth.is_some()),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: wgpu::StencilState {
                    front: face,
                    back: face,
                    read_mask: 0xFF,
                    write_mask: if quad_stencil.is_some() {
                        stencil_mask
                    } else {
                        0
                    },
                },
                bias: Default::default(),
            }),
            primitive: Default::default(),
        },
    )?;
    let ub = run.uniform_buffer(&built.uniforms);
    let bg = run.bind_group(&p.layout, &ub, &built.binds);
    let vb = run.fullscreen(quad_depth.unwrap_or(0.0));
    pass::encode(
        &mut enc,
        &[],
        Some(&target),
        Some(Call {
            scissor,
            stencil_reference: quad_stencil.unwrap_or(0),
            ..Call::full_target(&p.pipeline, &bg, &vb, w, h)
        }),
    );
    run.submit(enc);
    Ok(())
}
