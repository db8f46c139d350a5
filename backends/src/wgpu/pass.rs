//! One render pass with at most one draw: the unit every command is encoded as.

/// A colour attachment and how the pass loads it.
pub struct ColorTarget {
    pub view: wgpu::TextureView,
    pub load: wgpu::LoadOp<wgpu::Color>,
}

/// The depth/stencil attachment; an aspect the format has must have a load op.
pub struct DsTarget {
    pub view: wgpu::TextureView,
    pub depth: Option<wgpu::LoadOp<f32>>,
    pub stencil: Option<wgpu::LoadOp<u32>>,
}

/// A draw with all its dynamic state.
pub struct Call<'a> {
    pub pipeline: &'a wgpu::RenderPipeline,
    pub bind_group: &'a wgpu::BindGroup,
    pub vertices: &'a wgpu::Buffer,
    pub count: u32,
    /// x, y (top-left origin), width, height, min depth, max depth.
    pub viewport: [f32; 6],
    /// x, y (top-left origin), width, height; non-empty and inside the attachments.
    pub scissor: [u32; 4],
    pub stencil_reference: u32,
    pub blend_constant: Option<wgpu::Color>,
}

impl<'a> Call<'a> {
    /// One full-screen triangle over a `w` x `h` target: viewport and scissor the whole target,
    /// stencil reference 0, no blend constant.
    pub fn full_target(
        pipeline: &'a wgpu::RenderPipeline,
        bind_group: &'a wgpu::BindGroup,
        vertices: &'a wgpu::Buffer,
        w: u32,
        h: u32,
    ) -> Call<'a> {
        Call {
            pipeline,
            bind_group,
            vertices,
            count: 3,
            viewport: [0.0, 0.0, w as f32, h as f32, 0.0, 1.0],
            scissor: [0, 0, w, h],
            stencil_reference: 0,
            blend_constant: None,
        }
    }
}

/// Records the pass into `encoder`.
pub fn encode(
    encoder: &mut wgpu::CommandEncoder,
    colors: &[Option<ColorTarget>],
    ds: Option<&DsTarget>,
    call: Option<Call<'_>>,
) {
    let color_attachments: Vec<_> = colors
        .iter()
        .map(|c| {
            c.as_ref().map(|c| wgpu::RenderPassColorAttachment {
                view: &c.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: c.load,
                    store: wgpu::StoreOp::Store,
                },
            })
        })
        .collect();
    let depth_stencil_attachment = ds.map(|d| wgpu::RenderPassDepthStencilAttachment {
        view: &d.view,
        depth_ops: d.depth.map(|load| wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: d.stencil.map(|load| wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        }),
    });
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: None,
        color_attachments: &color_attachments,
        depth_stencil_attachment,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    if let Some(c) = call {
        pass.set_pipeline(c.pipeline);
        pass.set_bind_group(0, c.bind_group, &[]);
        pass.set_vertex_buffer(0, c.vertices.slice(..));
        let [x, y, w, h, n, f] = c.viewport;
        pass.set_viewport(x, y, w, h, n, f);
        let [sx, sy, sw, sh] = c.scissor;
        pass.set_scissor_rect(sx, sy, sw, sh);
        pass.set_stencil_reference(c.stencil_reference);
        if let Some(b) = c.blend_constant {
            pass.set_blend_constant(b);
        }
        pass.draw(0..c.count, 0..1);
    }
}
