//! Proptest strategies for random scenes on a 64x64 default framebuffer (and small FBOs): random
//! per-fragment state, triangles on the 1/256 subpixel grid, flat and interpolated colour,
//! 3 to plan::MAX_STEPS (10) steps of clears, state, draws and blits, then read-backs. [`generate`] makes a fixed,
//! reproducible set from a seed.

pub mod geometry;
pub mod plan;
pub mod post;
pub mod regression;
pub mod state;

use proptest::strategy::Strategy;
pub use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use crate::ir::{
    Attachment, AttachmentPoint, Blit, BlitMask, Clear, ColorBuffer, Command, DefaultFramebuffer,
    Draw, Filter, Format, Framebuffer, FramebufferRef, Program, ReadBuffer, Rect, Renderbuffer,
    Scene, Source, Texture, Vertex,
};
use geometry::{GenDraw, GenVertex, Shading, GRID};
use plan::{edge_state, FboSpec, Plan, Replaced, SampledImage, Step};

/// Width and height of the default framebuffer of generated scenes.
pub const SIZE: u32 = 64;

/// Every generated scene: a [`Plan`] assembled into IR.
pub fn scene() -> impl Strategy<Value = Scene> {
    plan::plan().prop_map(|p| assemble(&p, "generated"))
}

/// The ChaCha key of case `index` of `seed`: each case has its own RNG, so a case is
/// regenerated from `(seed, index)` alone, and its key is what a regression file stores.
pub fn case_key(seed: u64, index: usize) -> [u8; 32] {
    let mut key = [0u8; 32];
    for (k, chunk) in key.chunks_exact_mut(8).enumerate() {
        // splitmix64 over (seed, index, word): nearby seeds and indices share no key bytes.
        let mut z = seed
            .wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index as u64 * 4 + k as u64 + 1));
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        chunk.copy_from_slice(&(z ^ (z >> 31)).to_le_bytes());
    }
    key
}

/// The shrinkable proptest value tree of the plan drawn with ChaCha key `key`.
pub fn plan_tree(key: &[u8; 32]) -> Box<dyn ValueTree<Value = Plan>> {
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, key);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    // A plan strategy never rejects values, so a tree is always produced.
    match plan::plan().boxed().new_tree(&mut runner) {
        Ok(tree) => tree,
        Err(reason) => unreachable!("the plan strategy has no filters: {reason}"),
    }
}

/// The name of case `index` of `seed`: `gen-<seed>-<index>`.
pub fn case_name(seed: u64, index: usize) -> String {
    format!("gen-{seed}-{index}")
}

/// `plan` assembled as a generated scene called `name`.
pub fn named(plan: &Plan, name: &str) -> Scene {
    let mut scene = assemble(plan, "generated");
    scene.name = name.to_string();
    scene
}

/// Case `index` of `seed`, the same on every machine and run.
pub fn case(seed: u64, index: usize) -> Scene {
    named(
        &plan_tree(&case_key(seed, index)).current(),
        &case_name(seed, index),
    )
}

/// Cases `0..n` of `seed`; scene `i` is [`case`]`(seed, i)`.
pub fn generate(seed: u64, n: usize) -> Vec<Scene> {
    (0..n).map(|i| case(seed, i)).collect()
}

/// Where draws currently land.
#[derive(Clone, Copy)]
struct Target {
    width: u32,
    height: u32,
    depth_stencil: bool,
    /// Colour buffers drawn to (2 in an MRT FBO).
    outputs: usize,
}

/// The IR scene of `plan`: the FBO's objects; a clear of the default framebuffer, then the
/// FBO's bind and clear when there is one; the steps; and a read-back of colour (and of depth
/// and stencil, when planned and present) at the end; then the post-processing pass, if any.
pub fn assemble(plan: &Plan, group: &str) -> Scene {
    let default = Target {
        width: SIZE,
        height: SIZE,
        depth_stencil: true,
        outputs: 1,
    };
    let mut scene = Scene {
        name: String::new(),
        group: group.into(),
        default_framebuffer: DefaultFramebuffer {
            width: SIZE,
            height: SIZE,
        },
        textures: vec![],
        renderbuffers: vec![],
        framebuffers: vec![],
        commands: vec![],
    };
    let mut target = default;
    // The bound framebuffer, and the one with no attachments that `TwoErrors` reads from.
    let mut current = FramebufferRef::Default;
    let mut broken: Option<u32> = None;
    scene.commands.push(Command::Clear(plan.initial[0]));
    if let Some(fbo) = plan.fbo {
        add_fbo(&mut scene, fbo, plan.replaced);
        scene
            .commands
            .push(Command::BindFramebuffer(FramebufferRef::Fbo(0)));
        scene
            .commands
            .push(Command::Viewport(full(fbo.size, fbo.size)));
        if fbo.color1.is_some() {
            scene.commands.push(Command::DrawBuffers(vec![
                ColorBuffer::Attachment(0),
                ColorBuffer::Attachment(1),
            ]));
        }
        scene.commands.push(Command::Clear(plan.initial[1]));
        current = FramebufferRef::Fbo(0);
        target = Target {
            width: fbo.size,
            height: fbo.size,
            depth_stencil: fbo.depth_stencil.is_some(),
            outputs: if fbo.color1.is_some() { 2 } else { 1 },
        };
    }
    for step in &plan.steps {
        let c = &mut scene.commands;
        match step {
            Step::Clear(clear) => c.push(Command::Clear(*clear)),
            Step::Stencil(s) => c.push(Command::Stencil(*s)),
            Step::Depth(d) => c.push(Command::Depth(*d)),
            Step::Blend(b) => c.push(Command::Blend {
                draw_buffer: None,
                state: *b,
            }),
            Step::BlendColor(k) => c.push(Command::BlendColor(*k)),
            Step::BlendIndexed { draw_buffer, state } => c.push(Command::Blend {
                draw_buffer: Some(*draw_buffer),
                state: *state,
            }),
            Step::ColorMaskIndexed { draw_buffer, mask } => c.push(Command::ColorMask {
                draw_buffer: Some(*draw_buffer),
                mask: *mask,
            }),
            Step::ColorMask(mask) => c.push(Command::ColorMask {
                draw_buffer: None,
                mask: *mask,
            }),
            Step::Raster(r) => c.push(Command::Raster(*r)),
            Step::Scissor(s) => c.push(Command::Scissor(s.map(|[x, y, w, h]| {
                let (tw, th) = (target.width, target.height);
                Rect {
                    x: (x * tw / 16) as i32,
                    y: (y * th / 16) as i32,
                    width: w * tw / 16,
                    height: h * th / 16,
                }
            }))),
            Step::Draw(d) => c.push(Command::Draw(d.to_ir_outputs(
                target.width,
                target.height,
                target.outputs,
            ))),
            Step::Blit {
                dst,
                filter,
                depth_stencil,
            } => {
                let Some(fbo) = plan.fbo else { continue };
                let s = fbo.size as i32;
                let ds = *depth_stencil && fbo.depth_stencil.is_some();
                c.push(Command::BindReadFramebuffer(FramebufferRef::Fbo(0)));
                c.push(Command::BindDrawFramebuffer(FramebufferRef::Default));
                c.push(Command::Blit(Blit {
                    src: [0, 0, s, s],
                    dst: *dst,
                    mask: BlitMask {
                        color: true,
                        depth: ds,
                        stencil: ds,
                    },
                    filter: *filter,
                }));
                c.push(Command::BindFramebuffer(FramebufferRef::Default));
                c.push(Command::Viewport(full(SIZE, SIZE)));
                target = default;
                current = FramebufferRef::Default;
            }
            Step::Sample {
                image,
                filter,
                triangles,
            } => {
                let Some(fbo) = plan.fbo else { continue };
                c.push(Command::BindFramebuffer(FramebufferRef::Default));
                c.push(Command::Viewport(full(SIZE, SIZE)));
                c.push(Command::Draw(sampling_draw(
                    triangles,
                    sampled_texture(fbo, *image),
                    *filter,
                )));
                target = default;
                current = FramebufferRef::Default;
            }
            Step::SelfBlit {
                src,
                dst,
                filter,
                depth_stencil,
            } => {
                let (tw, th) = (target.width as i32, target.height as i32);
                let scale = |r: [i32; 4]| {
                    [
                        r[0] * tw / 16,
                        r[1] * th / 16,
                        r[2] * tw / 16,
                        r[3] * th / 16,
                    ]
                };
                let ds = *depth_stencil && target.depth_stencil;
                c.push(Command::Blit(Blit {
                    src: scale(src.map(|v| v as i32)),
                    dst: scale(*dst),
                    mask: BlitMask {
                        color: true,
                        depth: ds,
                        stencil: ds,
                    },
                    filter: *filter,
                }));
            }
            Step::TwoErrors { dst } => {
                let index = *broken.get_or_insert_with(|| {
                    scene.framebuffers.push(Framebuffer::default());
                    scene.framebuffers.len() as u32 - 1
                });
                let c = &mut scene.commands;
                c.push(Command::BindReadFramebuffer(FramebufferRef::Fbo(index)));
                c.push(Command::Blit(Blit {
                    src: [0, 0, 16, 16],
                    dst: *dst,
                    mask: BlitMask {
                        color: true,
                        depth: true,
                        stencil: true,
                    },
                    filter: Filter::Linear,
                }));
                c.push(Command::BindReadFramebuffer(current));
            }
            Step::StencilEdge {
                clear,
                op,
                write_mask,
            } => {
                c.push(Command::Clear(Clear {
                    stencil: Some(*clear),
                    ..Clear::default()
                }));
                c.push(Command::Stencil(edge_state(*op, *write_mask)));
            }
        }
    }
    let c = &mut scene.commands;
    c.push(Command::ReadBack(ReadBuffer::Color));
    if target.outputs == 2 {
        c.push(Command::ReadBuffer(ColorBuffer::Attachment(1)));
        c.push(Command::ReadBack(ReadBuffer::Color));
    }
    if target.depth_stencil && plan.read_depth {
        c.push(Command::ReadBack(ReadBuffer::Depth));
    }
    if target.depth_stencil && plan.read_stencil {
        c.push(Command::ReadBack(ReadBuffer::Stencil));
    }
    if let Some(p) = &plan.post {
        let depth = match (current, plan.fbo) {
            (FramebufferRef::Default, _) => Some(Format::Depth24Stencil8),
            (_, Some(fbo)) => fbo.depth_stencil,
            (_, None) => None,
        };
        post::assemble(&mut scene, p, current, (target.width, target.height), depth);
    }
    scene
}

fn full(width: u32, height: u32) -> Rect {
    Rect {
        x: 0,
        y: 0,
        width,
        height,
    }
}

/// The texture of `image` in a scene assembled with `fbo` ([`add_fbo`]'s order: colour 0, the
/// second colour texture, the depth texture).
fn sampled_texture(fbo: FboSpec, image: SampledImage) -> u32 {
    let second = fbo.color1.is_some() as u32;
    match image {
        SampledImage::Color0 => 0,
        SampledImage::Color1 => 1,
        SampledImage::Depth => 1 + second,
    }
}

/// `triangles` drawn with `textureLod(texture, uv, 0)`, uv mapping the target onto the texture
/// (varying 0 is the vertex's position on the grid, over [0, 1]).
fn sampling_draw(triangles: &[[GenVertex; 3]], texture: u32, filter: Filter) -> Draw {
    let at = GenDraw {
        triangles: triangles.to_vec(),
        shading: Shading::Flat([0.0; 4]),
        crossing: false,
    }
    .to_ir(SIZE, SIZE);
    let uv = triangles.iter().flatten().map(|v| {
        let g = GRID as f32;
        [v.x as f32 / g, v.y as f32 / g, 0.0, 1.0]
    });
    Draw {
        vertices: at
            .vertices
            .into_iter()
            .zip(uv)
            .map(|(v, uv)| Vertex {
                position: v.position,
                varyings: vec![uv],
            })
            .collect(),
        program: Program::Outputs(vec![Source::Texture {
            texture,
            level: 0,
            filter,
            coord: 0,
        }]),
    }
}

fn add_fbo(scene: &mut Scene, fbo: FboSpec, replaced: Option<Replaced>) {
    scene.textures.push(Texture {
        format: fbo.color,
        width: fbo.size,
        height: fbo.size,
        levels: 1,
    });
    let mut attachments = vec![(
        AttachmentPoint::Color(0),
        Attachment::Texture {
            texture: 0,
            level: 0,
        },
    )];
    if let Some(format) = fbo.color1 {
        scene.textures.push(Texture {
            format,
            width: fbo.color1_size,
            height: fbo.color1_size,
            levels: 1,
        });
        attachments.push((
            AttachmentPoint::Color(1),
            Attachment::Texture {
                texture: 1,
                level: 0,
            },
        ));
    }
    match fbo.depth_stencil {
        Some(format) if fbo.depth_texture => {
            scene.textures.push(Texture {
                format,
                width: fbo.size,
                height: fbo.size,
                levels: 1,
            });
            let texture = scene.textures.len() as u32 - 1;
            attachments.push((
                AttachmentPoint::DepthStencil,
                Attachment::Texture { texture, level: 0 },
            ));
        }
        Some(format) => {
            scene.renderbuffers.push(Renderbuffer {
                format,
                width: fbo.size,
                height: fbo.size,
            });
            attachments.push((AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0)));
        }
        None => {}
    }
    if let (Some(r), Some(_)) = (replaced, fbo.depth_stencil) {
        let (num, den) = r.scale;
        scene.renderbuffers.push(Renderbuffer {
            format: r.format,
            width: fbo.size * num / den,
            height: fbo.size * num / den,
        });
        let image = Attachment::Renderbuffer(scene.renderbuffers.len() as u32 - 1);
        let at = attachments.len() - 1;
        attachments.insert(at, (r.point, image));
    }
    // Its draw and read buffers are COLOR_ATTACHMENT0 by default (GL 4.6 §17.4.1); an MRT
    // FBO's draw buffers are set after it is bound.
    scene.framebuffers.push(Framebuffer { attachments });
}
