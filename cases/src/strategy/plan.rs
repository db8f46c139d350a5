//! A generated scene before assembly: an optional small framebuffer object and 3 to
//! [`MAX_STEPS`] steps, each one IR command or a short recipe aimed at a known edge, then
//! read-backs.

use proptest::prelude::*;

use super::geometry::{
    covering_draw, draw, geometry, other_program, split_quad_draws, two_faced_draw, GenDraw,
    GenVertex,
};
use super::post::{post, Post};
use super::state::{
    alpha_apart_blend_color, blend_color, blend_color_beyond_one, blend_state, color, color_mask,
    constant_alpha_blend_state, constant_factor_blend_state, depth_state, raster_state,
    stencil_state, two_faced_stencil_state,
};
use super::SIZE;
use crate::ir::{
    AttachmentPoint, BlendState, Clear, CompareFunc, DepthState, Filter, Format, FrontFace,
    RasterState, StencilFace, StencilOp, StencilState,
};

/// A framebuffer object: a `size` x `size` colour texture and an optional depth/stencil
/// renderbuffer or texture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FboSpec {
    pub size: u32,
    pub color: Format,
    /// A second colour texture at COLOR_ATTACHMENT1, both drawn to (MRT).
    pub color1: Option<Format>,
    /// Width and height of the second colour texture: `size`, or twice or half of it (GL 4.6
    /// §9.4.2: rendering is limited to the intersection of the attachments).
    pub color1_size: u32,
    pub depth_stencil: Option<Format>,
    /// The depth/stencil image is a texture (which a program can sample), not a renderbuffer.
    pub depth_texture: bool,
}

/// An image of the FBO that a program samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampledImage {
    Color0,
    Color1,
    Depth,
}

/// One generated step.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Clear(Clear),
    Stencil(StencilState),
    Depth(DepthState),
    Blend(BlendState),
    /// Blend state of one draw buffer (glBlendFuncSeparatei and friends).
    BlendIndexed {
        draw_buffer: u8,
        state: BlendState,
    },
    BlendColor([f32; 4]),
    ColorMask([bool; 4]),
    /// Colour mask of one draw buffer (glColorMaski).
    ColorMaskIndexed {
        draw_buffer: u8,
        mask: [bool; 4],
    },
    Raster(RasterState),
    /// Scissor box as fractions (in 1/16) of the target: x, y, width, height.
    Scissor(Option<[u32; 4]>),
    Draw(GenDraw),
    /// Blit the FBO's colour (and, with `depth_stencil`, its depth and stencil with NEAREST)
    /// onto the default framebuffer at `dst`, then draw to the default framebuffer.
    Blit {
        dst: [i32; 4],
        filter: Filter,
        depth_stencil: bool,
    },
    /// An edge of the stencil arithmetic: the clear value and the op every outcome applies,
    /// with a write mask.
    StencilEdge {
        clear: i32,
        op: StencilOp,
        write_mask: u32,
    },
    /// Draw `triangles` onto the default framebuffer with a program sampling `image` of the
    /// FBO (`textureLod` at level 0, the texture mapped onto the target), then draw there.
    Sample {
        image: SampledImage,
        filter: Filter,
        triangles: Vec<[GenVertex; 3]>,
    },
    /// A blit within the bound framebuffer whose destination overlaps its source (GL 4.6
    /// §18.3.1: undefined where they overlap). Rectangles are in 1/16 of the target.
    SelfBlit {
        src: [u32; 4],
        dst: [i32; 4],
        filter: Filter,
        depth_stencil: bool,
    },
    /// A LINEAR blit of colour, depth and stencil (INVALID_OPERATION) from a framebuffer with
    /// no attachments (INVALID_FRAMEBUFFER_OPERATION): two errors, in no specified order.
    TwoErrors {
        dst: [i32; 4],
    },
}

/// A whole generated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub fbo: Option<FboSpec>,
    /// Clears of every buffer that open the scene, of the default framebuffer and of the FBO
    /// (GL leaves new storage undefined; a scene that reads it tests nothing).
    pub initial: [Clear; 2],
    pub steps: Vec<Step>,
    /// Read back depth and stencil too (colour is always read back).
    pub read_depth: bool,
    pub read_stencil: bool,
    /// A post-processing pass over what the scene leaves, after its read-backs.
    pub post: Option<Post>,
    /// An image attached to the FBO before its DEPTH_STENCIL image replaces it.
    pub replaced: Option<Replaced>,
}

/// A renderbuffer attached at the FBO's depth or stencil point and then replaced there by the
/// FBO's DEPTH_STENCIL attachment (GL 4.6 §9.2.7): the scene renders as it would without it,
/// and the replaced image, of another size two times in three, takes no part in the
/// framebuffer's size or completeness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Replaced {
    /// Depth or Stencil.
    pub point: AttachmentPoint,
    /// A format that suits `point`.
    pub format: Format,
    /// Its width and height over the FBO's: 1, 2 or 1/2 (as `size * num / den`).
    pub scale: (u32, u32),
}

fn replaced() -> impl Strategy<Value = Replaced> {
    let depth = prop_oneof![
        Just(Format::Depth16),
        Just(Format::Depth32f),
        Just(Format::Depth24Stencil8),
    ]
    .prop_map(|format| (AttachmentPoint::Depth, format));
    let stencil = prop_oneof![
        Just(Format::Depth24Stencil8),
        Just(Format::Depth32fStencil8),
    ]
    .prop_map(|format| (AttachmentPoint::Stencil, format));
    (
        prop_oneof![2 => depth, 1 => stencil],
        prop_oneof![Just((1, 1)), Just((2, 1)), Just((1, 2))],
    )
        .prop_map(|((point, format), scale)| Replaced {
            point,
            format,
            scale,
        })
}

fn fbo_spec() -> impl Strategy<Value = FboSpec> {
    (
        prop_oneof![Just(16u32), Just(32u32)],
        prop_oneof![
            4 => Just(Format::Rgba8),
            1 => Just(Format::R8),
            4 => Just(Format::Rgba8Snorm),
            2 => Just(Format::Rgba16f),
            2 => Just(Format::Rgba32f),
            1 => Just(Format::R32f),
        ],
        prop_oneof![
            3 => Just(Some(Format::Depth24Stencil8)),
            2 => Just(Some(Format::Depth32fStencil8)),
            1 => Just(None),
        ],
        // A second colour attachment (MRT) in 2/5 of the FBOs, of any colour format (so that
        // each is sampled), of another size in half.
        prop::option::weighted(
            0.4,
            (
                prop_oneof![
                    2 => Just(Format::Rgba8),
                    1 => Just(Format::R8),
                    1 => Just(Format::Rgba8Snorm),
                    1 => Just(Format::Rgba16f),
                    1 => Just(Format::Rgba32f),
                    1 => Just(Format::R32f),
                    2 => Just(Format::Rgb32f),
                ],
                prop_oneof![2 => Just(1u32), 1 => Just(2u32), 1 => Just(0u32)],
            ),
        ),
        prop::bool::weighted(0.75),
    )
        .prop_map(|(size, color, depth_stencil, second, depth_texture)| {
            // Size code: 1 the same, 2 twice, 0 half.
            let color1_size = match second {
                Some((_, 2)) => 2 * size,
                Some((_, 0)) => size / 2,
                _ => size,
            };
            FboSpec {
                size,
                color,
                color1: second.map(|(f, _)| f),
                color1_size,
                depth_stencil,
                depth_texture,
            }
        })
}

/// Every colour format a generated FBO holds, each chosen as often as a program's input.
const COLOR_FORMATS: [Format; 7] = [
    Format::Rgba8,
    Format::R8,
    Format::Rgba8Snorm,
    Format::Rgba16f,
    Format::Rgba32f,
    Format::R32f,
    Format::Rgb32f,
];

/// An FBO built around the image a program will sample: the image first (each colour format
/// equally often, the depth texture twice as often), then an FBO holding it: a colour format
/// as colour 0, RGB32F as the second attachment, depth as a D24S8 or D32FS8 texture.
fn sampling_fbo() -> impl Strategy<Value = (FboSpec, SampledImage)> {
    let image = prop_oneof![
        7 => proptest::sample::select(&COLOR_FORMATS[..]).prop_map(Some),
        2 => Just(None),
    ];
    (image, fbo_spec()).prop_map(|(format, mut fbo)| match format {
        Some(Format::Rgb32f) => {
            if fbo.color1.is_none() {
                fbo.color1_size = fbo.size;
            }
            fbo.color1 = Some(Format::Rgb32f);
            (fbo, SampledImage::Color1)
        }
        Some(format) => {
            fbo.color = format;
            (fbo, SampledImage::Color0)
        }
        None => {
            fbo.depth_texture = true;
            fbo.depth_stencil.get_or_insert(Format::Depth24Stencil8);
            (fbo, SampledImage::Depth)
        }
    })
}

/// A clear of colour, depth and stencil.
fn full_clear() -> impl Strategy<Value = Clear> {
    (
        color(),
        prop_oneof![Just(1.0f32), Just(0.0f32), Just(0.5f32), 0.0f32..=1.0],
        prop_oneof![Just(0), Just(255), Just(128), 0i32..=255],
    )
        .prop_map(|(color, depth, stencil)| Clear {
            color: Some(color),
            depth: Some(depth),
            stencil: Some(stencil),
        })
}

fn clear() -> impl Strategy<Value = Clear> {
    (
        prop::option::weighted(0.8, color()),
        prop::option::weighted(0.6, prop_oneof![Just(0.0f32), Just(1.0f32), 0.0f32..=1.0]),
        prop::option::weighted(
            0.6,
            prop_oneof![
                Just(0),
                Just(255),
                Just(1),
                Just(254),
                Just(128),
                0i32..=255
            ],
        ),
    )
        .prop_map(|(color, depth, stencil)| Clear {
            color,
            depth,
            stencil,
        })
}

/// INCR at 255, DECR at 0, the wrapping ops at both ends, INVERT under a partial write mask.
fn stencil_edge() -> impl Strategy<Value = Step> {
    prop_oneof![
        3 => Just((255, StencilOp::Incr, u32::MAX)),
        1 => (0u32..8).prop_map(|b| (255, StencilOp::Incr, !(1 << b))),
        2 => Just((0, StencilOp::Decr, u32::MAX)),
        1 => Just((255, StencilOp::IncrWrap, u32::MAX)),
        1 => Just((0, StencilOp::DecrWrap, u32::MAX)),
        2 => (0i32..=255, (0u32..8).prop_map(|b| 1 << b))
            .prop_map(|(c, m)| (c, StencilOp::Invert, m)),
        1 => (0i32..=255).prop_map(|c| (c, StencilOp::Invert, 0x0F)),
    ]
    .prop_map(|(clear, op, write_mask)| Step::StencilEdge {
        clear,
        op,
        write_mask,
    })
}

fn scissor() -> impl Strategy<Value = Option<[u32; 4]>> {
    prop::option::weighted(
        0.7,
        (0u32..16, 0u32..16, 0u32..=16, 0u32..=16).prop_map(|(x, y, w, h)| [x, y, w, h]),
    )
}

/// One axis of a blit destination for a source `size` wide, inside the 64-pixel default
/// framebuffer: the same size, scaled by 2, 1/2, 4, 3/2, 2/3 or to 6 (ratios whose NEAREST
/// centres tie or round), or any; reversed a fifth of the time. `scaled` excludes ratio 1.
fn blit_span(size: u32, scaled: bool) -> impl Strategy<Value = (i32, i32)> {
    let s = size as i32;
    let mut widths = vec![2 * s, s / 2, 4 * s, 3 * s / 2, 2 * s / 3, 6];
    if !scaled {
        widths.push(s);
        widths.push(s);
    }
    let widths: Vec<i32> = widths
        .into_iter()
        .map(|w| w.clamp(1, SIZE as i32))
        .filter(|&w| !scaled || w != s)
        .collect();
    (
        prop_oneof![
            3 => proptest::sample::select(widths),
            1 => 0i32..=SIZE as i32,
        ],
        0.0f64..=1.0,
        prop::bool::weighted(0.2),
    )
        .prop_map(|(w, at, flip)| {
            let x0 = ((SIZE as i32 - w) as f64 * at) as i32;
            if flip {
                (x0 + w, x0)
            } else {
                (x0, x0 + w)
            }
        })
}

fn blit(fbo: FboSpec) -> impl Strategy<Value = Step> {
    let size = fbo.size;
    (
        blit_span(size, false),
        blit_span(size, false),
        prop_oneof![Just(Filter::Nearest), Just(Filter::Linear)],
        prop::bool::weighted(0.2),
    )
        .prop_map(
            move |((x0, x1), (y0, y1), filter, depth_stencil)| Step::Blit {
                dst: [x0, y0, x1, y1],
                // Depth and stencil blits must use NEAREST (LINEAR is INVALID_OPERATION).
                filter: if depth_stencil {
                    Filter::Nearest
                } else {
                    filter
                },
                depth_stencil,
            },
        )
}

/// A LINEAR colour blit scaled on at least one axis (where LINEAR and NEAREST differ).
fn scaled_linear_blit(fbo: FboSpec) -> impl Strategy<Value = Step> {
    let size = fbo.size;
    (blit_span(size, true), blit_span(size, false), any::<bool>()).prop_map(move |(a, b, swap)| {
        let ((x0, x1), (y0, y1)) = if swap { (b, a) } else { (a, b) };
        Step::Blit {
            dst: [x0, y0, x1, y1],
            filter: Filter::Linear,
            depth_stencil: false,
        }
    })
}

fn step(fbo: Option<FboSpec>) -> impl Strategy<Value = Step> {
    // Without an FBO there is nothing to blit from: the blit's share goes to draws.
    let blit_or_draw = match fbo {
        Some(f) => blit(f).boxed(),
        None => draw().prop_map(Step::Draw).boxed(),
    };
    let mut arms = vec![
        (3, clear().prop_map(Step::Clear).boxed()),
        (3, stencil_state().prop_map(Step::Stencil).boxed()),
        (3, depth_state().prop_map(Step::Depth).boxed()),
        (3, blend_state().prop_map(Step::Blend).boxed()),
        (1, blend_color().prop_map(Step::BlendColor).boxed()),
        (1, color_mask().prop_map(Step::ColorMask).boxed()),
        (1, raster_state().prop_map(Step::Raster).boxed()),
        (1, scissor().prop_map(Step::Scissor).boxed()),
        (6, draw().prop_map(Step::Draw).boxed()),
        (2, blit_or_draw),
        (1, stencil_edge().boxed()),
    ];
    // Per-draw-buffer state differing between the buffers (only an MRT FBO has two).
    if fbo.is_some_and(|f| f.color1.is_some()) {
        arms.push((
            3,
            (0u8..2, blend_state())
                .prop_map(|(draw_buffer, state)| Step::BlendIndexed { draw_buffer, state })
                .boxed(),
        ));
        arms.push((
            3,
            (0u8..2, color_mask())
                .prop_map(|(draw_buffer, mask)| Step::ColorMaskIndexed { draw_buffer, mask })
                .boxed(),
        ));
    }
    proptest::strategy::Union::new_weighted(arms)
}

/// Culling off, either winding front.
fn no_culling() -> impl Strategy<Value = Step> {
    prop_oneof![Just(FrontFace::Ccw), Just(FrontFace::Cw)].prop_map(|front_face| {
        Step::Raster(RasterState {
            cull: None,
            front_face,
        })
    })
}

/// Depth testing with writes under `func`.
fn depth_with(func: CompareFunc, write: bool) -> Step {
    Step::Depth(DepthState {
        enabled: true,
        func,
        write,
        range: [0.0, 1.0],
    })
}

/// A draw with LESS (writing depth), then EQUAL over it: the same triangles drawn by another
/// program (GL 4.6 Appendix A with invariant gl_Position: passes where the first drew) or other
/// geometry (passes only where the depths happen to be equal; LEQUAL would pass wherever it is
/// nearer).
fn equal_redraw() -> impl Strategy<Value = Vec<Step>> {
    let first = prop_oneof![covering_draw().boxed(), draw()];
    (first, any::<bool>(), draw())
        .prop_flat_map(|(d, same_geometry, other)| {
            let second = if same_geometry {
                other_program(d.clone()).boxed()
            } else {
                Just(other).boxed()
            };
            (Just(d), second)
        })
        .prop_map(|(d, second)| {
            vec![
                depth_with(CompareFunc::Less, true),
                Step::Draw(d),
                depth_with(CompareFunc::Equal, true),
                Step::Draw(second),
            ]
        })
}

/// A draw into the FBO (LESS, writing depth), its depth and stencil blitted (NEAREST, offset,
/// scaled or reversed) onto the default framebuffer, then the same triangles drawn there by
/// another program with EQUAL: the blitted depth is another pixel's (GL 4.6 Appendix A).
fn depth_blit_equal(size: u32) -> impl Strategy<Value = Vec<Step>> {
    (
        covering_draw(),
        blit_span(size, false),
        blit_span(size, false),
    )
        .prop_flat_map(|(d, x, y)| (Just(d.clone()), other_program(d), Just((x, y))))
        .prop_map(|(d, again, ((x0, x1), (y0, y1)))| {
            vec![
                depth_with(CompareFunc::Less, true),
                Step::Draw(d),
                Step::Blit {
                    dst: [x0, y0, x1, y1],
                    filter: Filter::Nearest,
                    depth_stencil: true,
                },
                depth_with(CompareFunc::Equal, false),
                Step::Draw(again),
            ]
        })
}

/// A blend constant beyond [-1, 1] under a constant factor, then a draw: float targets use it
/// as set, UNORM clamps it, SNORM clamps only the factors (GL 4.6 §17.3.6.1, §17.3.6.5).
fn constant_beyond_one() -> impl Strategy<Value = Vec<Step>> {
    (
        blend_color_beyond_one(),
        constant_factor_blend_state(),
        draw(),
    )
        .prop_map(|(k, b, d)| vec![Step::BlendColor(k), Step::Blend(b), Step::Draw(d)])
}

/// Short sequences aimed at the edges where implementations go wrong, each ending in the draw
/// or blit that shows it: a blend constant whose alpha differs from its colour under a
/// CONSTANT_ALPHA factor; a stencil edge (INCR at 255, INVERT under a partial mask, ...) then a
/// large draw; differing front and back stencil state then a triangle with its mirror image;
/// a draw then a scaled LINEAR blit.
fn recipe(fbo: Option<FboSpec>) -> impl Strategy<Value = Vec<Step>> {
    let constant_alpha = (
        alpha_apart_blend_color(),
        constant_alpha_blend_state(),
        draw(),
    )
        .prop_map(|(k, b, d)| vec![Step::BlendColor(k), Step::Blend(b), Step::Draw(d)])
        .boxed();
    let stencil_edge = (stencil_edge(), covering_draw())
        .prop_map(|(edge, d)| vec![edge, Step::Draw(d)])
        .boxed();
    let two_faced = (
        two_faced_stencil_state(),
        prop::option::weighted(0.5, no_culling()),
        two_faced_draw(),
    )
        .prop_map(|(st, raster, d)| {
            let mut v = vec![Step::Stencil(st)];
            v.extend(raster);
            v.push(Step::Draw(d));
            v
        })
        .boxed();
    // Blits happen only with an FBO (a quarter of the plans): those plans favour them.
    let blit_weight = if fbo.is_some() { 3 } else { 1 };
    let blit = match fbo {
        Some(f) => (draw(), scaled_linear_blit(f))
            .prop_map(|(d, b)| vec![Step::Draw(d), b])
            .boxed(),
        None => draw().prop_map(|d| vec![Step::Draw(d)]).boxed(),
    };
    prop_oneof![
        1 => constant_alpha,
        2 => stencil_edge,
        1 => two_faced,
        blit_weight => blit,
    ]
}

/// Float and SNORM FBOs (where the blend constant beyond [-1, 1] shows) favour the recipes below.
fn signed_or_float(fbo: Option<FboSpec>) -> bool {
    fbo.is_some_and(|f| {
        matches!(
            f.color,
            Format::Rgba8Snorm | Format::Rgba16f | Format::Rgba32f
        )
    })
}

fn invariance_weight(fbo: Option<FboSpec>) -> u32 {
    if signed_or_float(fbo) {
        4
    } else {
        1
    }
}

/// The recipes for the classes of GL 4.6 Appendix A and §17.3.6.5: a redraw under EQUAL (by
/// another program, or of other geometry), a depth blit then EQUAL (with an FBO that has
/// depth), and a blend constant beyond [-1, 1] (favoured on float and SNORM FBOs).
fn invariance_and_constant_recipe(fbo: Option<FboSpec>) -> impl Strategy<Value = Vec<Step>> {
    let mut arms = vec![
        (2, equal_redraw().boxed()),
        (
            if signed_or_float(fbo) { 6 } else { 1 },
            constant_beyond_one().boxed(),
        ),
    ];
    if let Some(f) = fbo.filter(|f| f.depth_stencil.is_some()) {
        arms.push((5, depth_blit_equal(f.size).boxed()));
    }
    proptest::strategy::Union::new_weighted(arms)
}

/// A program sampling an image of the FBO after a draw into it: the depth texture with NEAREST
/// (a D24 or D32F value read as binary32, GL 4.6 §8.23) or a colour attachment of any format.
fn sample(fbo: FboSpec) -> impl Strategy<Value = Vec<Step>> {
    let mut images = vec![(1, Just(SampledImage::Color0).boxed())];
    // RGB32F is only ever a second attachment: sampled whenever it is there.
    match fbo.color1 {
        Some(Format::Rgb32f) => images = vec![(1, Just(SampledImage::Color1).boxed())],
        Some(_) => images.push((2, Just(SampledImage::Color1).boxed())),
        None => {}
    }
    if fbo.depth_texture && fbo.depth_stencil.is_some() {
        images.push((4, Just(SampledImage::Depth).boxed()));
    }
    proptest::strategy::Union::new_weighted(images).prop_flat_map(sample_of)
}

/// A draw into the FBO, then a program sampling `image` of it (depth with NEAREST, colour with
/// either filter).
fn sample_of(image: SampledImage) -> impl Strategy<Value = Vec<Step>> {
    (
        Just(image),
        prop_oneof![Just(Filter::Nearest), Just(Filter::Linear)],
        covering_draw(),
        prop_oneof![
            1 => covering_draw().prop_map(|d| d.triangles).boxed(),
            1 => geometry().boxed(),
        ],
    )
        .prop_map(|(image, filter, first, triangles)| {
            vec![
                depth_with(CompareFunc::Less, true),
                Step::Draw(first),
                Step::Sample {
                    image,
                    // Depth is read with NEAREST (the class GL 4.6 §8.23's conversion shows).
                    filter: if image == SampledImage::Depth {
                        Filter::Nearest
                    } else {
                        filter
                    },
                    triangles,
                },
            ]
        })
}

/// A blit of the bound framebuffer onto itself, the destination overlapping the source: offset
/// by up to 3/16 of the target, scaled by 2 on one axis or reversed.
fn self_blit() -> impl Strategy<Value = Step> {
    (
        (0u32..=10, 0u32..=10, 4u32..=6, 4u32..=6),
        (-3i32..=3, -3i32..=3),
        0u32..4,
        prop_oneof![Just(Filter::Nearest), Just(Filter::Linear)],
        prop::bool::weighted(0.3),
    )
        .prop_map(|((x, y, w, h), (dx, dy), shape, filter, depth_stencil)| {
            let src = [x, y, x + w, y + h];
            let (dx, dy) = if (dx, dy) == (0, 0) { (1, 1) } else { (dx, dy) };
            let (x0, y0) = (x as i32 + dx, y as i32 + dy);
            let (w, h) = (w as i32, h as i32);
            let dst = match shape {
                0 => [x0 + w, y0, x0, y0 + h],
                1 => [x0, y0, x0 + 2 * w, y0 + h],
                _ => [x0, y0, x0 + w, y0 + h],
            };
            Step::SelfBlit {
                src,
                dst,
                filter: if depth_stencil {
                    Filter::Nearest
                } else {
                    filter
                },
                depth_stencil,
            }
        })
}

fn two_errors() -> impl Strategy<Value = Step> {
    (blit_span(16, false), blit_span(16, false)).prop_map(|((x0, x1), (y0, y1))| Step::TwoErrors {
        dst: [x0, y0, x1, y1],
    })
}

/// The classes of the second review of issue #15 and the rasterization rules: a quad split
/// over two draws of one program, near-degenerate or mirrored triangles under two-sided stencil,
/// a self-overlapping blit, a command with two errors, and (with an FBO) a program sampling
/// one of its images.
fn spec_edge_recipe(fbo: Option<FboSpec>) -> impl Strategy<Value = Vec<Step>> {
    let two_faced = (two_faced_stencil_state(), no_culling(), two_faced_draw())
        .prop_map(|(st, raster, d)| vec![Step::Stencil(st), raster, Step::Draw(d)])
        .boxed();
    let split = split_quad_draws()
        .prop_map(|[a, b]| vec![Step::Draw(a), Step::Draw(b)])
        .boxed();
    let blit = (draw(), self_blit())
        .prop_map(|(d, b)| vec![Step::Draw(d), b])
        .boxed();
    let mut arms = vec![
        (2, split),
        (2, two_faced),
        (2, blit),
        (2, two_errors().prop_map(|s| vec![s]).boxed()),
    ];
    if let Some(f) = fbo {
        arms.push((8, sample(f).boxed()));
    }
    proptest::strategy::Union::new_weighted(arms)
}

/// Most steps a plan holds.
pub const MAX_STEPS: usize = 10;

/// Fewest steps a plan holds.
const MIN_STEPS: usize = 3;

/// An MRT FBO's plan with no image to sample draws in the FBO to the end, so that both of its
/// colour buffers are read back (after a blit or a sampling draw, drawing is on the default
/// framebuffer, whose one buffer is all that is read): `steps` without the steps that leave the
/// FBO (blits to the default framebuffer, sampling draws), topped up with `fillers` (draws) to
/// [`MIN_STEPS`]; unchanged when they blit depth (the depth-blit recipe is there for what
/// follows its blit on the default framebuffer).
fn stay_in_fbo(steps: &mut Vec<Step>, fillers: Vec<GenDraw>) {
    let depth_blit = |s: &Step| {
        matches!(
            s,
            Step::Blit {
                depth_stencil: true,
                ..
            }
        )
    };
    if steps.iter().any(depth_blit) {
        return;
    }
    steps.retain(|s| !matches!(s, Step::Blit { .. } | Step::Sample { .. }));
    let missing = MIN_STEPS.saturating_sub(steps.len());
    steps.extend(fillers.into_iter().take(missing).map(Step::Draw));
}

/// A plan: 3 in 10 scenes draw into a small FBO first, two of those built around the colour
/// format a program samples at the end; 3 to 6 single steps or recipes, at most [`MAX_STEPS`]
/// steps.
pub fn plan() -> impl Strategy<Value = Plan> {
    prop_oneof![
        7 => Just((None, None)).boxed(),
        1 => fbo_spec().prop_map(|f| (Some(f), None)).boxed(),
        2 => sampling_fbo().prop_map(|(f, image)| (Some(f), Some(image))).boxed(),
    ]
    .prop_flat_map(|(fbo, sampled)| {
        let chunk = prop_oneof![
            10 => step(fbo).prop_map(|s| vec![s]).boxed(),
            3 => recipe(fbo).boxed(),
            invariance_weight(fbo) => invariance_and_constant_recipe(fbo).boxed(),
            if fbo.is_some() { 4 } else { 2 } => spec_edge_recipe(fbo).boxed(),
        ];
        // A float or SNORM FBO opens with a blend constant beyond [-1, 1] more often than not,
        // before a blit or a sampling draw moves drawing to the default framebuffer.
        let opening = if signed_or_float(fbo) {
            prop::option::weighted(0.6, constant_beyond_one()).boxed()
        } else {
            Just(None).boxed()
        };
        // A program samples the FBO's format chosen for it last, after every other step.
        let last = match sampled {
            Some(image) => sample_of(image).boxed(),
            None => Just(Vec::new()).boxed(),
        };
        (
            Just(fbo),
            [full_clear(), full_clear()],
            opening,
            prop::collection::vec(chunk, 3..=5),
            last,
            prop::bool::weighted(0.7),
            prop::bool::weighted(0.8),
            // (Drawn last, so that every other value of a scene is what it was without them.)
            prop::collection::vec(draw(), MIN_STEPS),
            // (After the fillers, for the same reason.)
            prop::option::weighted(0.12, post()),
            // (Last of all, for the same reason.)
            prop::option::weighted(0.3, replaced()),
        )
            .prop_map(
                |(
                    fbo,
                    initial,
                    opening,
                    chunks,
                    last,
                    read_depth,
                    read_stencil,
                    fillers,
                    post,
                    replaced,
                )| {
                    let mut steps: Vec<Step> =
                        opening.into_iter().chain(chunks).flatten().collect();
                    steps.truncate(MAX_STEPS - last.len());
                    if last.is_empty() && fbo.is_some_and(|f| f.color1.is_some()) {
                        stay_in_fbo(&mut steps, fillers);
                    }
                    steps.extend(last);
                    Plan {
                        fbo,
                        initial,
                        steps,
                        read_depth,
                        read_stencil,
                        post,
                        replaced,
                    }
                },
            )
    })
}

/// The stencil state of a [`Step::StencilEdge`]: the test always passes and every outcome applies
/// `op` through `write_mask`, on both faces.
pub fn edge_state(op: StencilOp, write_mask: u32) -> StencilState {
    let face = StencilFace {
        func: CompareFunc::Always,
        reference: 0,
        value_mask: u32::MAX,
        write_mask,
        sfail: op,
        dpfail: op,
        dppass: op,
    };
    StencilState {
        enabled: true,
        front: face,
        back: face,
    }
}
