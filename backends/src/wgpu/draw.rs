//! glDrawArrays(GL_TRIANGLES): the IR draw as one render pass with a cached pipeline.

use umbra_cases::ir::{CullFace, Draw, FrontFace, Program};

use super::conv;
use super::geometry::{faces, gl_rect_to_wgpu, scissor_rect, viewport};
use super::pass::{self, Call, ColorTarget, DsTarget};
use super::pipeline::PipelineKey;
use super::programs;
use super::resources::{Image, ImageRef};
use super::run::{Run, Step};
use super::target::{color_buffer, depth_stencil};

/// Runs `d` against the bound draw framebuffer with the current state.
pub fn draw(run: &mut Run, d: &Draw) -> Step {
    let fb = match run.complete_fb(run.st.draw_framebuffer) {
        Ok(fb) => fb,
        Err(e) => return Ok(Some(e)),
    };
    let raster = run.st.raster;
    let (mut front, mut back) = faces(d, raster.front_face == FrontFace::Ccw);
    match raster.cull {
        Some(CullFace::Front) => front = false,
        Some(CullFace::Back) => back = false,
        Some(CullFace::FrontAndBack) => return Ok(None),
        None => {}
    }
    if (!front && !back) || d.vertices.is_empty() {
        return Ok(None);
    }
    let buffers = run.st.draw_buffers_of(run.st.draw_framebuffer);
    let images: Vec<Option<ImageRef>> = buffers.iter().map(|b| color_buffer(&fb, *b)).collect();
    let ds = depth_stencil(&fb);
    if images.iter().all(Option::is_none) && ds.is_none() {
        // Every draw buffer NONE and no depth/stencil: GL rasterizes but writes nothing.
        return Ok(None);
    }
    let (w, h) = common_size(run, images.iter().flatten().copied().chain(ds))?;
    distinct_targets(&images)?;
    let written: Vec<u8> = images
        .iter()
        .enumerate()
        .filter(|(_, i)| i.is_some())
        .map(|(l, _)| l as u8)
        .collect();
    check_feedback(&d.program, &images, ds)?;
    let mut built = programs::build(run.scene, &run.gpu.caps, &d.program, &written)?;
    built.uniforms.set_framebuffer_height(h);
    let written_by_program: Vec<u8> = written
        .iter()
        .copied()
        .filter(|l| match &d.program {
            Program::Outputs(o) => (*l as usize) < o.len(),
            _ => *l == 0,
        })
        .collect();

    let mut uses = Vec::new();
    let mut any_constant = false;
    let mut targets = Vec::new();
    let mut colors = Vec::new();
    for (l, image) in images.iter().enumerate() {
        let Some(image) = image.filter(|_| written_by_program.contains(&(l as u8))) else {
            targets.push(None);
            colors.push(None);
            continue;
        };
        let tex = run.res.tex(image.image);
        if !tex.renderable {
            return Err(format!(
                "{:?} is not renderable on this adapter",
                tex.ir_format
            ));
        }
        let blend = conv::blend(&run.st.blend[l], &mut uses, &mut any_constant);
        if blend.is_some() {
            let features = run.gpu.adapter.get_texture_format_features(tex.format);
            if !features
                .flags
                .contains(wgpu::TextureFormatFeatureFlags::BLENDABLE)
            {
                return Err(format!(
                    "blending into {:?} ({:?}) is not supported by the adapter (FLOAT32_BLENDABLE: {})",
                    tex.ir_format, tex.format, run.gpu.caps.float32_blendable
                ));
            }
        }
        targets.push(Some(wgpu::ColorTargetState {
            format: tex.format,
            blend,
            write_mask: conv::write_mask(run.st.color_mask[l]),
        }));
        colors.push(Some(ColorTarget {
            view: run.res.view(image, wgpu::TextureAspect::All),
            load: wgpu::LoadOp::Load,
        }));
    }
    let blend_constant = conv::blend_constant(&uses, any_constant, run.st.blend_color)?;
    if colors.iter().all(Option::is_none) && ds.is_none() {
        // The program writes none of the draw buffers that have an image.
        return Ok(None);
    }

    let (ds_state, ds_target, reference) = match ds {
        None => (None, None, 0),
        Some(image) => {
            let tex = run.res.tex(image.image);
            let (depth_compare, depth_write) = if fb.depth.is_some() {
                conv::depth(&run.st.depth)
            } else {
                (wgpu::CompareFunction::Always, false)
            };
            let (stencil, reference) = if fb.stencil.is_some() {
                conv::stencil(&run.st.stencil, front, back)?
            } else {
                (wgpu::StencilState::default(), 0)
            };
            let has_depth = tex.ir_format.has_depth();
            let has_stencil = tex.ir_format.has_stencil();
            (
                Some(wgpu::DepthStencilState {
                    format: tex.format,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil,
                    bias: Default::default(),
                }),
                Some(DsTarget {
                    view: run.res.view(image, wgpu::TextureAspect::All),
                    depth: has_depth.then_some(wgpu::LoadOp::Load),
                    stencil: has_stencil.then_some(wgpu::LoadOp::Load),
                }),
                reference,
            )
        }
    };
    let [n, f] = run.st.depth.range;
    if n > f {
        return Err(format!(
            "glDepthRange({n}, {f}) with near > far: WebGPU requires minDepth <= maxDepth"
        ));
    }
    let Some(scissor) = scissor_rect(run.st.scissor, w, h) else {
        return Ok(None);
    };
    let vp = gl_rect_to_wgpu(run.st.viewport, h);
    let primitive = wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face: match raster.front_face {
            FrontFace::Ccw => wgpu::FrontFace::Ccw,
            FrontFace::Cw => wgpu::FrontFace::Cw,
        },
        cull_mode: match raster.cull {
            Some(CullFace::Front) => Some(wgpu::Face::Front),
            Some(CullFace::Back) => Some(wgpu::Face::Back),
            _ => None,
        },
        ..Default::default()
    };
    let p = run.cache.get(
        &run.gpu.device,
        PipelineKey {
            module: built.module,
            targets,
            depth_stencil: ds_state,
            primitive,
        },
    )?;
    let ub = run.uniform_buffer(&built.uniforms);
    let bg = run.bind_group(&p.layout, &ub, &built.binds);
    let verts: Vec<([f32; 4], &[[f32; 4]])> = d
        .vertices
        .iter()
        .map(|v| (v.position, v.varyings.as_slice()))
        .collect();
    let vb = run.vertex_buffer(&verts);
    let mut enc = run.encoder();
    pass::encode(
        &mut enc,
        &colors,
        ds_target.as_ref(),
        Some(Call {
            pipeline: &p.pipeline,
            bind_group: &bg,
            vertices: &vb,
            count: d.vertices.len() as u32,
            viewport: viewport(vp, n, f),
            scissor,
            stencil_reference: reference,
            blend_constant,
        }),
    );
    run.submit(enc);
    Ok(None)
}

/// The one size of `images`, or why wgpu cannot render to them together.
pub fn common_size(
    run: &Run,
    images: impl Iterator<Item = ImageRef>,
) -> Result<(u32, u32), String> {
    let mut size = None;
    for i in images {
        let s = run.res.size(i);
        match size {
            None => size = Some(s),
            Some(t) if t != s => {
                return Err(format!(
                    "attachments of different sizes ({}x{} and {}x{}): complete in GL (rendering is limited to their intersection), but a wgpu render pass needs equal sizes",
                    t.0, t.1, s.0, s.1
                ))
            }
            _ => {}
        }
    }
    size.ok_or_else(|| "a draw framebuffer with no image to render to".to_string())
}

/// One image selected by two draw buffers (attached at two colour points) is a wgpu render pass
/// with the same view as two colour targets, which wgpu's validation refuses.
pub fn distinct_targets(images: &[Option<ImageRef>]) -> Result<(), String> {
    let images: Vec<ImageRef> = images.iter().flatten().copied().collect();
    for (k, a) in images.iter().enumerate() {
        if images[..k].contains(a) {
            return Err(
                "one image at two draw buffers: GL renders to it through both, but a wgpu render pass cannot take one view as two colour targets"
                    .to_string(),
            );
        }
    }
    Ok(())
}

/// Sampling an image attached to the draw framebuffer is undefined in GL (GL 4.6 §9.3.1) and a
/// usage conflict in wgpu.
fn check_feedback(
    program: &Program,
    images: &[Option<ImageRef>],
    ds: Option<ImageRef>,
) -> Result<(), String> {
    let sampled: Vec<(u32, Option<u32>)> = match program {
        Program::Outputs(o) => o
            .iter()
            .filter_map(|s| match *s {
                umbra_cases::ir::Source::Texture { texture, level, .. } => {
                    Some((texture, Some(level)))
                }
                _ => None,
            })
            .collect(),
        Program::DepthOfField(d) => vec![(d.color, Some(0)), (d.depth, Some(0))],
        Program::MotionBlur(m) => vec![(m.color, Some(0)), (m.velocity, Some(0))],
    };
    for r in images.iter().flatten().chain(ds.iter()) {
        if let Image::Texture(t) = r.image {
            if sampled
                .iter()
                .any(|(s, l)| *s == t && l.is_none_or(|l| l == r.level))
            {
                return Err(format!(
                    "texture {t} level {} is sampled while attached to the draw framebuffer: a feedback loop (undefined in GL, a usage conflict in wgpu)",
                    r.level
                ));
            }
        }
    }
    Ok(())
}
