//! glReadPixels of a whole buffer of the read framebuffer, returned with GL's bottom-up rows.
//!
//! Colour is copied with `copy_texture_to_buffer` (rows padded to 256 bytes). Stencil is the
//! stencil aspect copied out, or on adapters without depth/stencil copies (wgpu's GL backend)
//! assembled bit by bit with eight stencil-tested passes (`stencil_by_tests`). Depth: Depth32Float and the depth aspect of
//! Depth32FloatStencil8 and Depth16Unorm are copied when the adapter allows depth copies;
//! Depth24Plus has no copyable depth aspect, so D24 (and every depth format without depth
//! copies) is read by a shader pass that loads the depth and stores its bits in an R32Uint
//! target (R32Float is not renderable on wgpu's GL backend), and UNORM
//! depths are returned as `round(d * (2^bits - 1))` of that float.

use umbra_cases::ir::{
    ChannelType, Format, GlError, Image, Observation, ReadBuffer, Readback, Texels,
};

use super::pass::{self, Call, ColorTarget};
use super::pipeline::PipelineKey;
use super::resources::ImageRef;
use super::run::{BindRes, Run, Step, Uniforms};
use super::shader::{BindKind, Builder};
use super::target::color_buffer;

/// Reads `buffer` of the read framebuffer into the run's output.
pub fn readback(run: &mut Run, buffer: ReadBuffer) -> Step {
    let fb = match run.complete_fb(run.st.read_framebuffer) {
        Ok(fb) => fb,
        Err(e) => return Ok(Some(e)),
    };
    let image = match buffer {
        ReadBuffer::Color => color_buffer(&fb, run.st.read_buffer_of(run.st.read_framebuffer)),
        ReadBuffer::Depth => fb.depth,
        ReadBuffer::Stencil => fb.stencil,
    };
    // GL 4.6 §18.2.1: no buffer to read is INVALID_OPERATION.
    let Some(image) = image else {
        return Ok(Some(GlError::InvalidOperation));
    };
    let format = run.res.tex(image.image).ir_format;
    let (w, h) = run.res.size(image);
    let (channels, texels, observed) = match buffer {
        ReadBuffer::Color => {
            let (c, t) = color(run, image, format, w, h)?;
            (c, t, Observation::Stored)
        }
        ReadBuffer::Depth => {
            let (t, o) = depth(run, image, format, w, h)?;
            (1, t, o)
        }
        ReadBuffer::Stencil => (1, stencil(run, image, w, h)?, Observation::Stored),
    };
    run.out.readbacks.push(Readback {
        command: run.index,
        buffer,
        format,
        image: Image {
            width: w,
            height: h,
            channels,
            texels,
        },
        observed,
    });
    Ok(None)
}

fn color(
    run: &Run,
    image: ImageRef,
    format: Format,
    w: u32,
    h: u32,
) -> Result<(u8, Texels), String> {
    let channels = format.color_channels() as u8;
    let size = match format.color_type() {
        Some(ChannelType::Unorm(_) | ChannelType::Snorm(_)) => 1,
        Some(ChannelType::Float16) => 2,
        _ => 4,
    };
    let tex = &run.res.tex(image.image).texture;
    let bytes = copy(
        run,
        tex,
        image.level,
        wgpu::TextureAspect::All,
        channels as u32 * size,
        w,
        h,
    )?;
    let texels = match format.color_type() {
        Some(ChannelType::Unorm(_)) => Texels::Unorm(bytes.iter().map(|b| *b as u32).collect()),
        Some(ChannelType::Snorm(_)) => {
            Texels::Snorm(bytes.iter().map(|b| *b as i8 as i32).collect())
        }
        Some(ChannelType::Float16) => Texels::Float(
            bytes
                .chunks_exact(2)
                .map(|c| half_to_f32(u16::from_le_bytes([c[0], c[1]])))
                .collect(),
        ),
        _ => Texels::Float(f32s(&bytes)),
    };
    Ok((channels, texels))
}

fn f32s(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Depth values: copied where WebGPU allows it, otherwise read by a shader and returned as
/// the sampled binary32 values (`Observation::Sampled`; converting them back to a stored
/// UNORM value would depend on the driver's UNORM-to-float conversion).
fn depth(
    run: &mut Run,
    image: ImageRef,
    format: Format,
    w: u32,
    h: u32,
) -> Result<(Texels, Observation), String> {
    let copyable = run.gpu.caps.depth_copies && format != Format::Depth24Stencil8;
    if copyable {
        let tex = &run.res.tex(image.image).texture;
        let texels = match format {
            Format::Depth16 => {
                let b = copy(
                    run,
                    tex,
                    image.level,
                    wgpu::TextureAspect::DepthOnly,
                    2,
                    w,
                    h,
                )?;
                Texels::Unorm(
                    b.chunks_exact(2)
                        .map(|c| u16::from_le_bytes([c[0], c[1]]) as u32)
                        .collect(),
                )
            }
            _ => Texels::Float(f32s(&copy(
                run,
                tex,
                image.level,
                wgpu::TextureAspect::DepthOnly,
                4,
                w,
                h,
            )?)),
        };
        return Ok((texels, Observation::Stored));
    }
    let body = "@fragment fn fs(in: V) -> @location(0) vec4<u32> {
    return vec4<u32>(bitcast<u32>(textureLoad(b1, vec2<i32>(floor(in.pos.xy)), 0).r), 0u, 0u, 1u);
}\n";
    let b = shader_pass(
        run,
        image,
        BindKind::Float { filterable: false },
        wgpu::TextureAspect::DepthOnly,
        wgpu::TextureFormat::R32Uint,
        body,
        w,
        h,
    )?;
    Ok((Texels::Float(f32s(&b)), Observation::Sampled))
}

fn stencil(run: &mut Run, image: ImageRef, w: u32, h: u32) -> Result<Texels, String> {
    if run.gpu.caps.depth_copies {
        let tex = &run.res.tex(image.image).texture;
        return Ok(Texels::Stencil(copy(
            run,
            tex,
            image.level,
            wgpu::TextureAspect::StencilOnly,
            1,
            w,
            h,
        )?));
    }
    stencil_by_tests(run, image, w, h).map(Texels::Stencil)
}

/// Reads stencil without a copy or a stencil texture load (wgpu's GL backend returns 0 for
/// `textureLoad` of a stencil view: the GL texture has no NEAREST sampler and is incomplete).
/// Eight passes over an R8Unorm target, pass `k` testing `(stored & 1 << k) != 0` (NOTEQUAL to
/// reference 0 with read mask `1 << k`, nothing written to stencil) and adding `2^k / 255` with
/// ONE/ONE blending: integers below 256 sum exactly in UNORM8.
fn stencil_by_tests(run: &mut Run, image: ImageRef, w: u32, h: u32) -> Result<Vec<u8>, String> {
    let tex = run.res.tex(image.image);
    let (format, has_depth) = (tex.format, tex.ir_format.has_depth());
    let target = scratch(run, wgpu::TextureFormat::R8Unorm, w, h);
    let view = target.create_view(&Default::default());
    let one = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    };
    let mut enc = run.encoder();
    for k in 0..8u32 {
        let built = super::programs::build(
            run.scene,
            &run.gpu.caps,
            &umbra_cases::ir::Program::Outputs(vec![umbra_cases::ir::Source::Constant([
                (1u32 << k) as f32 / 255.0,
                0.0,
                0.0,
                1.0,
            ])]),
            &[0],
        )?;
        let face = wgpu::StencilFaceState {
            compare: wgpu::CompareFunction::NotEqual,
            ..Default::default()
        };
        let p = run.cache.get(
            &run.gpu.device,
            PipelineKey {
                module: built.module,
                targets: vec![Some(wgpu::ColorTargetState {
                    format: wgpu::TextureFormat::R8Unorm,
                    blend: Some(wgpu::BlendState {
                        color: one,
                        alpha: one,
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                depth_stencil: Some(wgpu::DepthStencilState {
                    format,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: wgpu::StencilState {
                        front: face,
                        back: face,
                        read_mask: 1 << k,
                        write_mask: 0,
                    },
                    bias: Default::default(),
                }),
                primitive: Default::default(),
            },
        )?;
        let ub = run.uniform_buffer(&built.uniforms);
        let bg = run.bind_group(&p.layout, &ub, &built.binds);
        let vb = run.fullscreen(0.0);
        let load = if k == 0 {
            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)
        } else {
            wgpu::LoadOp::Load
        };
        pass::encode(
            &mut enc,
            &[Some(ColorTarget {
                view: view.clone(),
                load,
            })],
            Some(&super::pass::DsTarget {
                view: run.res.view(image, wgpu::TextureAspect::All),
                depth: has_depth.then_some(wgpu::LoadOp::Load),
                stencil: Some(wgpu::LoadOp::Load),
            }),
            Some(Call::full_target(&p.pipeline, &bg, &vb, w, h)),
        );
    }
    run.submit(enc);
    copy(run, &target, 0, wgpu::TextureAspect::All, 1, w, h)
}

/// A `w` x `h` render target to read back from.
fn scratch(run: &Run, format: wgpu::TextureFormat, w: u32, h: u32) -> wgpu::Texture {
    run.gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Renders `body` (reading binding `b1`, the image's `aspect`) into a fresh `w` x `h` target of
/// `format` and copies that out.
#[allow(clippy::too_many_arguments)]
fn shader_pass(
    run: &mut Run,
    image: ImageRef,
    kind: BindKind,
    aspect: wgpu::TextureAspect,
    format: wgpu::TextureFormat,
    body: &str,
    w: u32,
    h: u32,
) -> Result<Vec<u8>, String> {
    let mut m = Builder::new();
    m.bind(kind);
    m.push(body);
    let p = run.cache.get(
        &run.gpu.device,
        PipelineKey::one_target(m.finish(), format, wgpu::ColorWrites::ALL),
    )?;
    let target = scratch(run, format, w, h);
    let ub = run.uniform_buffer(&Uniforms::default());
    let bg = run.bind_group(&p.layout, &ub, &[BindRes::View(image, aspect)]);
    let vb = run.fullscreen(0.0);
    let mut enc = run.encoder();
    pass::encode(
        &mut enc,
        &[Some(ColorTarget {
            view: target.create_view(&Default::default()),
            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
        })],
        None,
        Some(Call::full_target(&p.pipeline, &bg, &vb, w, h)),
    );
    run.submit(enc);
    copy(run, &target, 0, wgpu::TextureAspect::All, 4, w, h)
}

/// Copies level `level` (`aspect`) of `tex` out and returns its rows bottom-up (GL order),
/// unpadded, `bpt` bytes per texel.
fn copy(
    run: &Run,
    tex: &wgpu::Texture,
    level: u32,
    aspect: wgpu::TextureAspect,
    bpt: u32,
    w: u32,
    h: u32,
) -> Result<Vec<u8>, String> {
    let row = w * bpt;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let device = &run.gpu.device;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: padded as u64 * h as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = run.encoder();
    enc.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: tex,
            mip_level: level,
            origin: wgpu::Origin3d::ZERO,
            aspect,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    run.submit(enc);
    run.flush();
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| format!("waiting for a read-back: {e}"))?;
    rx.recv()
        .map_err(|e| format!("read-back map callback dropped: {e}"))?
        .map_err(|e| format!("mapping the read-back buffer: {e}"))?;
    let view = buffer
        .get_mapped_range(..)
        .map_err(|e| format!("read-back buffer view: {e:?}"))?;
    let mut out = Vec::with_capacity((row * h) as usize);
    for r in (0..h).rev() {
        let start = (r * padded) as usize;
        out.extend_from_slice(&view[start..start + row as usize]);
    }
    drop(view);
    buffer.unmap();
    Ok(out)
}

/// IEEE binary16 to binary32 (exact).
fn half_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = ((h >> 10) & 0x1F) as i32;
    let man = (h & 0x3FF) as f32;
    sign * match exp {
        0 => man * 2f32.powi(-24),
        31 if man == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        e => (1.0 + man / 1024.0) * 2f32.powi(e - 15),
    }
}
