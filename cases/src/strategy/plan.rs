//! A generated scene before assembly: an optional small framebuffer object and 3 to
//! [`MAX_STEPS`] steps, each one IR command or a short recipe aimed at a known edge, then
//! read-backs.

use proptest::prelude::*;

use super::geometry::{covering_draw, draw, other_program, two_faced_draw, GenDraw};
use super::state::{
    alpha_apart_blend_color, blend_color, blend_color_beyond_one, blend_state, color, color_mask,
    constant_alpha_blend_state, constant_factor_blend_state, depth_state, raster_state,
    stencil_state, two_faced_stencil_state,
};
use super::SIZE;
use crate::ir::{
    BlendState, Clear, CompareFunc, DepthState, Filter, Format, FrontFace, RasterState,
    StencilFace, StencilOp, StencilState,
};

/// A framebuffer object: a `size` x `size` colour texture and an optional depth/stencil
/// renderbuffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FboSpec {
    pub size: u32,
    pub color: Format,
    /// A second colour texture at COLOR_ATTACHMENT1, both drawn to (MRT).
    pub color1: Option<Format>,
    pub depth_stencil: Option<Format>,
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
}

fn fbo_spec() -> impl Strategy<Value = FboSpec> {
    (
        prop_oneof![Just(16u32), Just(32u32)],
        prop_oneof![
            4 => Just(Format::Rgba8),
            1 => Just(Format::R8),
            2 => Just(Format::Rgba8Snorm),
            1 => Just(Format::Rgba16f),
            1 => Just(Format::Rgba32f),
        ],
        prop_oneof![
            3 => Just(Some(Format::Depth24Stencil8)),
            1 => Just(Some(Format::Depth32fStencil8)),
            1 => Just(None),
        ],
        // A second colour attachment (MRT) in a third of the FBOs.
        prop::option::weighted(
            0.35,
            prop_oneof![
                2 => Just(Format::Rgba8),
                1 => Just(Format::Rgba16f),
                1 => Just(Format::Rgba32f),
            ],
        ),
    )
        .prop_map(|(size, color, depth_stencil, color1)| FboSpec {
            size,
            color,
            color1,
            depth_stencil,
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

fn blit(size: u32) -> impl Strategy<Value = Step> {
    (
        blit_span(size, false),
        blit_span(size, false),
        prop_oneof![Just(Filter::Nearest), Just(Filter::Linear)],
        prop::bool::weighted(0.2),
    )
        .prop_map(|((x0, x1), (y0, y1), filter, depth_stencil)| Step::Blit {
            dst: [x0, y0, x1, y1],
            // Depth and stencil blits must use NEAREST (LINEAR is INVALID_OPERATION).
            filter: if depth_stencil {
                Filter::Nearest
            } else {
                filter
            },
            depth_stencil,
        })
}

/// A LINEAR colour blit scaled on at least one axis (where LINEAR and NEAREST differ).
fn scaled_linear_blit(size: u32) -> impl Strategy<Value = Step> {
    (blit_span(size, true), blit_span(size, false), any::<bool>()).prop_map(|(a, b, swap)| {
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
        Some(f) => blit(f.size).boxed(),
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
        Some(f) => (draw(), scaled_linear_blit(f.size))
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
        3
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
        arms.push((3, depth_blit_equal(f.size).boxed()));
    }
    proptest::strategy::Union::new_weighted(arms)
}

/// Most steps a plan holds.
pub const MAX_STEPS: usize = 10;

/// A plan: a quarter of the scenes draw into a small FBO first; 3 to 6 single steps or recipes,
/// at most [`MAX_STEPS`] steps.
pub fn plan() -> impl Strategy<Value = Plan> {
    prop::option::weighted(0.25, fbo_spec()).prop_flat_map(|fbo| {
        let chunk = prop_oneof![
            10 => step(fbo).prop_map(|s| vec![s]).boxed(),
            2 => recipe(fbo).boxed(),
            invariance_weight(fbo) => invariance_and_constant_recipe(fbo).boxed(),
        ];
        (
            Just(fbo),
            [full_clear(), full_clear()],
            prop::collection::vec(chunk, 3..=6),
            prop::bool::weighted(0.7),
            prop::bool::weighted(0.8),
        )
            .prop_map(|(fbo, initial, chunks, read_depth, read_stencil)| {
                let mut steps: Vec<Step> = chunks.into_iter().flatten().collect();
                steps.truncate(MAX_STEPS);
                Plan {
                    fbo,
                    initial,
                    steps,
                    read_depth,
                    read_stencil,
                }
            })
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
