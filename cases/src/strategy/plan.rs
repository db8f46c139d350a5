//! A generated scene before assembly: an optional small framebuffer object and 3-8 steps, each
//! one IR command (or a short recipe aimed at a known edge), then read-backs.

use proptest::prelude::*;

use super::geometry::{draw, GenDraw};
use super::state::{
    blend_color, blend_state, color, color_mask, depth_state, raster_state, stencil_state,
};
use crate::ir::{
    BlendState, Clear, CompareFunc, DepthState, Filter, Format, RasterState, StencilFace,
    StencilOp, StencilState,
};

/// A framebuffer object: a `size` x `size` colour texture and an optional depth/stencil
/// renderbuffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FboSpec {
    pub size: u32,
    pub color: Format,
    pub depth_stencil: Option<Format>,
}

/// One generated step.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Clear(Clear),
    Stencil(StencilState),
    Depth(DepthState),
    Blend(BlendState),
    BlendColor([f32; 4]),
    ColorMask([bool; 4]),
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
            1 => Just(Format::Rgba16f),
            1 => Just(Format::Rgba32f),
        ],
        prop_oneof![
            3 => Just(Some(Format::Depth24Stencil8)),
            1 => Just(Some(Format::Depth32fStencil8)),
            1 => Just(None),
        ],
    )
        .prop_map(|(size, color, depth_stencil)| FboSpec {
            size,
            color,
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
        Just((255, StencilOp::Incr, u32::MAX)),
        Just((0, StencilOp::Decr, u32::MAX)),
        Just((255, StencilOp::IncrWrap, u32::MAX)),
        Just((0, StencilOp::DecrWrap, u32::MAX)),
        (0i32..=255, (0u32..8).prop_map(|b| 1 << b)).prop_map(|(c, m)| (c, StencilOp::Invert, m)),
        (0i32..=255).prop_map(|c| (c, StencilOp::Invert, 0x0F)),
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

fn blit() -> impl Strategy<Value = Step> {
    (
        [0i32..=64, 0i32..=64, 0i32..=64, 0i32..=64],
        prop_oneof![Just(Filter::Nearest), Just(Filter::Linear)],
        prop::bool::weighted(0.2),
    )
        .prop_map(|(dst, filter, depth_stencil)| Step::Blit {
            dst,
            // Depth and stencil blits must use NEAREST (LINEAR is INVALID_OPERATION).
            filter: if depth_stencil {
                Filter::Nearest
            } else {
                filter
            },
            depth_stencil,
        })
}

fn step(with_fbo: bool) -> impl Strategy<Value = Step> {
    // Without an FBO there is nothing to blit from: the blit's share goes to draws.
    let blit_or_draw = if with_fbo {
        blit().boxed()
    } else {
        draw().prop_map(Step::Draw).boxed()
    };
    prop_oneof![
        3 => clear().prop_map(Step::Clear),
        3 => stencil_state().prop_map(Step::Stencil),
        3 => depth_state().prop_map(Step::Depth),
        3 => blend_state().prop_map(Step::Blend),
        1 => blend_color().prop_map(Step::BlendColor),
        1 => color_mask().prop_map(Step::ColorMask),
        1 => raster_state().prop_map(Step::Raster),
        1 => scissor().prop_map(Step::Scissor),
        6 => draw().prop_map(Step::Draw),
        2 => blit_or_draw,
        1 => stencil_edge(),
    ]
}

/// A plan: a quarter of the scenes draw into a small FBO first; 3-8 steps.
pub fn plan() -> impl Strategy<Value = Plan> {
    prop::option::weighted(0.25, fbo_spec()).prop_flat_map(|fbo| {
        (
            Just(fbo),
            [full_clear(), full_clear()],
            prop::collection::vec(step(fbo.is_some()), 3..=8),
            prop::bool::weighted(0.7),
            prop::bool::weighted(0.7),
        )
            .prop_map(|(fbo, initial, steps, read_depth, read_stencil)| Plan {
                fbo,
                initial,
                steps,
                read_depth,
                read_stencil,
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
