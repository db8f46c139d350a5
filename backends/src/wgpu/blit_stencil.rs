//! Stencil blits, exact, bit by bit: WebGPU cannot write stencil from a fragment shader, but a
//! stencil op can. Over the blit's area (same mapping and discards as blit.rs): pass 0
//! REPLACEs every covered pixel with 0 (write mask 0xFF), then pass `k` (k = 0..8) discards
//! the pixels whose source texel has bit `k` clear and REPLACEs with reference 0xFF under write
//! mask `1 << k`, setting that bit. Blits ignore the stencil write mask and test (GL 4.6
//! §18.3.1 applies only the pixel ownership and scissor tests).

use umbra_cases::ir::Blit;

use super::blit::{setup, Setup, AXIS, PROLOGUE};
use super::pass::{self, Call, DsTarget};
use super::pipeline::PipelineKey;
use super::resources::ImageRef;
use super::run::{BindRes, Run};
use super::shader::{BindKind, Builder};

/// Blits the stencil of `src` to `dst` with NEAREST.
pub fn blit(run: &mut Run, b: &Blit, src: ImageRef, dst: ImageRef) -> Result<(), String> {
    let Some(Setup { w, h, area, mut u }) = setup(run, b, src, dst)? else {
        return Ok(());
    };
    let tex = run.res.tex(dst.image);
    let (format, has_depth) = (tex.format, tex.ir_format.has_depth());
    for pass_index in 0..9u32 {
        // Pass 0 clears the area; pass k + 1 sets bit k.
        let bit = pass_index.checked_sub(1);
        let mut m = Builder::new();
        m.bind(BindKind::Uint);
        m.push(AXIS);
        let test = if bit.is_some() {
            "    if (((textureLoad(b1, src_at(tx, ty), 0).r >> u32(u.i[3].x)) & 1u) == 0u) { discard; }\n"
        } else {
            ""
        };
        m.push(&format!("@fragment fn fs(in: V) {{\n{PROLOGUE}{test}}}\n"));
        u.i[3] = [bit.unwrap_or(0) as i32, 0, 0, 0];
        let face = wgpu::StencilFaceState {
            compare: wgpu::CompareFunction::Always,
            fail_op: wgpu::StencilOperation::Keep,
            depth_fail_op: wgpu::StencilOperation::Keep,
            pass_op: wgpu::StencilOperation::Replace,
        };
        let p = run.cache.get(
            &run.gpu.device,
            PipelineKey {
                module: m.finish(),
                targets: vec![],
                depth_stencil: Some(wgpu::DepthStencilState {
                    format,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: wgpu::StencilState {
                        front: face,
                        back: face,
                        read_mask: 0xFF,
                        write_mask: bit.map_or(0xFF, |k| 1 << k),
                    },
                    bias: Default::default(),
                }),
                primitive: Default::default(),
            },
        )?;
        let ub = run.uniform_buffer(&u);
        let bg = run.bind_group(
            &p.layout,
            &ub,
            &[BindRes::View(src, wgpu::TextureAspect::StencilOnly)],
        );
        let vb = run.fullscreen(0.0);
        let mut enc = run.encoder();
        pass::encode(
            &mut enc,
            &[],
            Some(&DsTarget {
                view: run.res.view(dst, wgpu::TextureAspect::All),
                depth: has_depth.then_some(wgpu::LoadOp::Load),
                stencil: Some(wgpu::LoadOp::Load),
            }),
            Some(Call {
                scissor: area,
                stencil_reference: if bit.is_some() { 0xFF } else { 0 },
                ..Call::full_target(&p.pipeline, &bg, &vb, w, h)
            }),
        );
        run.submit(enc);
    }
    Ok(())
}
