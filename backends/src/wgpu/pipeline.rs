//! Render pipelines bake state, so they are cached across scenes by everything they bake:
//! the module text, the colour targets, the depth/stencil state and the primitive state.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use super::shader::{BindKind, Module, UNIFORM_BYTES};

/// Everything a render pipeline bakes.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    pub module: Module,
    pub targets: Vec<Option<wgpu::ColorTargetState>>,
    pub depth_stencil: Option<wgpu::DepthStencilState>,
    pub primitive: wgpu::PrimitiveState,
}

impl PipelineKey {
    /// A pass writing one colour target without blending or depth/stencil (clears, mipmap
    /// generation and shader read-backs).
    pub fn one_target(
        module: Module,
        format: wgpu::TextureFormat,
        write_mask: wgpu::ColorWrites,
    ) -> PipelineKey {
        PipelineKey {
            module,
            targets: vec![Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask,
            })],
            depth_stencil: None,
            primitive: Default::default(),
        }
    }
}

/// Counters of the cache, for the report of pipeline cost.
#[derive(Debug, Clone, Copy, Default)]
pub struct CacheStats {
    pub created: u32,
    pub hits: u32,
    /// Total time spent creating modules and pipelines.
    pub create_time: Duration,
    /// Total time spent looking pipelines up (hits only).
    pub hit_time: Duration,
}

/// Shader modules, layouts and pipelines kept for the life of the backend.
#[derive(Default)]
pub struct Cache {
    modules: HashMap<String, wgpu::ShaderModule>,
    layouts: HashMap<Vec<BindKind>, (wgpu::BindGroupLayout, wgpu::PipelineLayout)>,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    pub stats: CacheStats,
}

/// A pipeline and the bind group layout its bind groups use.
pub struct Pipeline {
    pub pipeline: wgpu::RenderPipeline,
    pub layout: wgpu::BindGroupLayout,
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32x4, 4 => Float32x4
];

/// Bytes per vertex: a position and four varyings.
pub const VERTEX_BYTES: u64 = 5 * 16;

impl Cache {
    /// The pipeline for `key`, created on first use; `Err` carries wgpu's reason when it
    /// rejects the pipeline (a rejected pipeline is not cached).
    pub fn get(&mut self, device: &wgpu::Device, key: PipelineKey) -> Result<Pipeline, String> {
        let start = Instant::now();
        let hit = self.pipelines.contains_key(&key);
        if !hit {
            let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
            let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
            let module = self
                .modules
                .entry(key.module.wgsl.clone())
                .or_insert_with(|| {
                    device.create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: None,
                        source: wgpu::ShaderSource::Wgsl(key.module.wgsl.clone().into()),
                    })
                })
                .clone();
            let (_, layout) = self
                .layouts
                .entry(key.module.binds.clone())
                .or_insert_with(|| layouts(device, &key.module.binds));
            let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: VERTEX_BYTES,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &VERTEX_ATTRIBUTES,
                    })],
                },
                primitive: key.primitive,
                depth_stencil: key.depth_stencil.clone(),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs"),
                    compilation_options: Default::default(),
                    targets: &key.targets,
                }),
                multiview_mask: None,
                cache: None,
            });
            let errors = [
                pollster::block_on(validation.pop()),
                pollster::block_on(internal.pop()),
            ];
            if let Some(e) = errors.into_iter().flatten().next() {
                self.modules.remove(&key.module.wgsl);
                return Err(format!("wgpu rejected a render pipeline: {e}"));
            }
            self.pipelines.insert(key.clone(), pipeline);
            self.stats.created += 1;
            self.stats.create_time += start.elapsed();
        } else {
            self.stats.hits += 1;
            self.stats.hit_time += start.elapsed();
        }
        let (layout, _) = &self.layouts[&key.module.binds];
        Ok(Pipeline {
            pipeline: self.pipelines[&key].clone(),
            layout: layout.clone(),
        })
    }
}

fn layouts(
    device: &wgpu::Device,
    binds: &[BindKind],
) -> (wgpu::BindGroupLayout, wgpu::PipelineLayout) {
    let mut entries = vec![wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(UNIFORM_BYTES),
        },
        count: None,
    }];
    for (i, b) in binds.iter().enumerate() {
        let texture = |sample_type| wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        };
        let ty = match *b {
            BindKind::Float { filterable } => {
                texture(wgpu::TextureSampleType::Float { filterable })
            }
            BindKind::Uint => texture(wgpu::TextureSampleType::Uint),
            BindKind::Sampler { filtering } => wgpu::BindingType::Sampler(if filtering {
                wgpu::SamplerBindingType::Filtering
            } else {
                wgpu::SamplerBindingType::NonFiltering
            }),
        };
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: i as u32 + 1,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        });
    }
    let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &entries,
    });
    let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&bgl)],
        immediate_size: 0,
    });
    (bgl, pl)
}
