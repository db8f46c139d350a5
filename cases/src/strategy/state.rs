//! Strategies for per-fragment state: stencil (both faces), depth, blend, blend colour, colour
//! mask, culling and winding. Each is biased towards the values where implementations go wrong.

use proptest::prelude::*;

use crate::ir::{
    BlendComponent, BlendEquation, BlendFactor, BlendState, CompareFunc, CullFace, DepthState,
    FrontFace, RasterState, StencilFace, StencilOp, StencilState,
};

pub fn compare_func() -> impl Strategy<Value = CompareFunc> {
    proptest::sample::select(CompareFunc::ALL.to_vec())
}

pub fn stencil_op() -> impl Strategy<Value = StencilOp> {
    proptest::sample::select(StencilOp::ALL.to_vec())
}

/// A stencil reference as passed to GL: the ends of the 8-bit range, one past them (GL clamps,
/// Vulkan truncates), single bits, and anything in range.
pub fn stencil_reference() -> impl Strategy<Value = i32> {
    prop_oneof![
        3 => Just(0),
        3 => Just(255),
        1 => Just(1),
        1 => Just(254),
        1 => Just(256),
        1 => Just(-1),
        1 => Just(300),
        2 => (0u32..8).prop_map(|b| 1 << b),
        4 => 0i32..=255,
    ]
}

/// A stencil value or write mask: all ones, none, one bit, the low byte, or anything.
pub fn stencil_mask() -> impl Strategy<Value = u32> {
    prop_oneof![
        4 => Just(u32::MAX),
        2 => Just(0xFF),
        1 => Just(0),
        3 => (0u32..8).prop_map(|b| 1 << b),
        1 => Just(0x0F),
        1 => Just(0xF0),
        2 => any::<u32>(),
    ]
}

pub fn stencil_face() -> impl Strategy<Value = StencilFace> {
    (
        compare_func(),
        stencil_reference(),
        stencil_mask(),
        stencil_mask(),
        (stencil_op(), stencil_op(), stencil_op()),
    )
        .prop_map(
            |(func, reference, value_mask, write_mask, (sfail, dpfail, dppass))| StencilFace {
                func,
                reference,
                value_mask,
                write_mask,
                sfail,
                dpfail,
                dppass,
            },
        )
}

/// Stencil state; the back face is often the front face (the common case), else independent.
pub fn stencil_state() -> impl Strategy<Value = StencilState> {
    (
        prop::bool::weighted(0.85),
        stencil_face(),
        prop::option::weighted(0.5, stencil_face()),
    )
        .prop_map(|(enabled, front, back)| StencilState {
            enabled,
            front,
            back: back.unwrap_or(front),
        })
}

/// Stencil enabled with front and back state that differ where a draw shows it: either both
/// faces REPLACE everything with distinct references, or independent faces (made to differ).
pub fn two_faced_stencil_state() -> impl Strategy<Value = StencilState> {
    let replace = |reference: i32| StencilFace {
        func: CompareFunc::Always,
        reference,
        value_mask: u32::MAX,
        write_mask: u32::MAX,
        sfail: StencilOp::Replace,
        dpfail: StencilOp::Replace,
        dppass: StencilOp::Replace,
    };
    prop_oneof![
        (0i32..=255, 1i32..=255).prop_map(move |(f, d)| StencilState {
            enabled: true,
            front: replace(f),
            back: replace((f + d) % 256),
        }),
        (stencil_face(), stencil_face()).prop_map(|(front, mut back)| {
            if back == front {
                back.func = CompareFunc::Never;
                back.sfail = StencilOp::Invert;
                back.write_mask = u32::MAX;
                if front.func == CompareFunc::Never {
                    back.func = CompareFunc::Always;
                    back.dpfail = StencilOp::Invert;
                    back.dppass = StencilOp::Invert;
                }
            }
            StencilState {
                enabled: true,
                front,
                back,
            }
        }),
    ]
}

/// A depth range end: the ends, the middle, quarter steps, or anything in [0, 1].
fn depth_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => Just(0.0f32),
        3 => Just(1.0f32),
        2 => Just(0.5f32),
        2 => (0u32..=4).prop_map(|q| q as f32 / 4.0),
        1 => 0.0f32..=1.0,
    ]
}

pub fn depth_state() -> impl Strategy<Value = DepthState> {
    (
        prop::bool::weighted(0.8),
        compare_func(),
        prop::bool::weighted(0.75),
        prop_oneof![
            4 => Just([0.0f32, 1.0]),
            1 => Just([1.0f32, 0.0]),
            2 => (depth_value(), depth_value()).prop_map(|(n, f)| [n, f]),
        ],
    )
        .prop_map(|(enabled, func, write, range)| DepthState {
            enabled,
            func,
            write,
            range,
        })
}

fn blend_component() -> impl Strategy<Value = BlendComponent> {
    (
        proptest::sample::select(BlendEquation::ALL.to_vec()),
        proptest::sample::select(BlendFactor::ALL.to_vec()),
        proptest::sample::select(BlendFactor::ALL.to_vec()),
    )
        .prop_map(|(equation, src, dst)| BlendComponent { equation, src, dst })
}

/// Blend state; RGB and alpha share their component half of the time.
pub fn blend_state() -> impl Strategy<Value = BlendState> {
    (
        prop::bool::weighted(0.8),
        blend_component(),
        prop::option::weighted(0.5, blend_component()),
    )
        .prop_map(|(enabled, color, alpha)| BlendState {
            enabled,
            color,
            alpha: alpha.unwrap_or(color),
        })
}

/// A colour channel: 0, 1, a half, an 8-bit step, or out of [0, 1] (clamped by fixed-point
/// targets, kept by float targets).
pub fn channel() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => Just(0.0f32),
        3 => Just(1.0f32),
        2 => Just(0.5f32),
        4 => (0u32..=255).prop_map(|v| v as f32 / 255.0),
        2 => 0.0f32..=1.0,
        1 => Just(-0.5f32),
        1 => Just(1.5f32),
    ]
}

pub fn color() -> impl Strategy<Value = [f32; 4]> {
    [channel(), channel(), channel(), channel()]
}

/// glBlendColor: all zero, all one, above one (stored unclamped in GL core), or a colour.
pub fn blend_color() -> impl Strategy<Value = [f32; 4]> {
    prop_oneof![
        2 => Just([0.0f32; 4]),
        2 => Just([1.0f32; 4]),
        2 => (1.0f32..4.0).prop_map(|v| [v, v, v, v]),
        1 => Just([2.0f32, 0.5, 0.0, 1.5]),
        3 => alpha_apart_blend_color(),
        4 => color(),
    ]
}

/// A blend constant whose alpha differs from each of its colour channels (so CONSTANT_ALPHA
/// and CONSTANT_COLOR give different results), alpha in [0, 1] and colour possibly above 1.
pub fn alpha_apart_blend_color() -> impl Strategy<Value = [f32; 4]> {
    let rgb = prop_oneof![
        2 => Just(0.0f32),
        2 => Just(1.0f32),
        1 => Just(2.0f32),
        3 => (0u32..=255).prop_map(|v| v as f32 / 255.0),
    ];
    (
        [rgb.clone(), rgb.clone(), rgb],
        prop_oneof![
            Just(0.0f32),
            Just(0.25f32),
            Just(0.5f32),
            Just(0.75f32),
            Just(1.0f32),
            (0u32..=255).prop_map(|v| v as f32 / 255.0),
        ],
    )
        .prop_map(|([r, g, b], a)| {
            // Move each colour channel that equals alpha once clamped to [0, 1] (as fixed-point
            // targets clamp it) to the far end of [0, 1].
            let apart = |c: f32| {
                if c.clamp(0.0, 1.0) != a {
                    c
                } else if a < 0.5 {
                    1.0
                } else {
                    0.0
                }
            };
            [apart(r), apart(g), apart(b), a]
        })
}

/// A blend constant with at least one channel beyond [-1, 1]: GL core stores it unclamped, float
/// targets use it as set, UNORM targets clamp it to [0, 1] (GL 4.6 §17.3.6.5) and SNORM targets
/// clamp only the factors made of it (§17.3.6.1), so ONE_MINUS_CONSTANT differs per target.
pub fn blend_color_beyond_one() -> impl Strategy<Value = [f32; 4]> {
    let beyond = prop_oneof![
        Just(-2.0f32),
        Just(-1.5f32),
        Just(-1.25f32),
        Just(1.25f32),
        Just(1.5f32),
        Just(2.0f32),
        Just(3.0f32),
    ];
    let any_channel = prop_oneof![
        2 => beyond.clone(),
        1 => Just(0.0f32),
        1 => Just(0.5f32),
        1 => Just(1.0f32),
        1 => Just(-0.5f32),
    ];
    (
        [
            any_channel.clone(),
            any_channel.clone(),
            any_channel.clone(),
            any_channel,
        ],
        0usize..4,
        beyond,
    )
        .prop_map(|(mut k, at, v)| {
            if k.iter().all(|c| c.abs() <= 1.0) {
                k[at] = v;
            }
            k
        })
}

/// The factors made of the blend constant.
const CONSTANT_FACTORS: [BlendFactor; 4] = [
    BlendFactor::ConstantColor,
    BlendFactor::OneMinusConstantColor,
    BlendFactor::ConstantAlpha,
    BlendFactor::OneMinusConstantAlpha,
];

/// Blending enabled with a constant factor (CONSTANT_* or ONE_MINUS_CONSTANT_*) on the source or
/// destination of the colour and the alpha part, under an equation that uses the factors.
pub fn constant_factor_blend_state() -> impl Strategy<Value = BlendState> {
    let component = (
        proptest::sample::select(vec![
            BlendEquation::Add,
            BlendEquation::Subtract,
            BlendEquation::ReverseSubtract,
        ]),
        proptest::sample::select(CONSTANT_FACTORS.to_vec()),
        proptest::sample::select(BlendFactor::ALL.to_vec()),
        any::<bool>(),
    )
        .prop_map(|(equation, constant, other, on_src)| {
            let (src, dst) = if on_src {
                (constant, other)
            } else {
                (other, constant)
            };
            BlendComponent { equation, src, dst }
        });
    (component.clone(), prop::option::weighted(0.5, component)).prop_map(|(color, alpha)| {
        BlendState {
            enabled: true,
            color,
            alpha: alpha.unwrap_or(color),
        }
    })
}

/// The factors that read the constant's alpha.
const CONSTANT_ALPHA_FACTORS: [BlendFactor; 2] = [
    BlendFactor::ConstantAlpha,
    BlendFactor::OneMinusConstantAlpha,
];

/// Blending enabled with a factor of CONSTANT_ALPHA or ONE_MINUS_CONSTANT_ALPHA on the source
/// or destination of the colour part, under an equation that uses the factors (not MIN/MAX).
pub fn constant_alpha_blend_state() -> impl Strategy<Value = BlendState> {
    let equation = proptest::sample::select(vec![
        BlendEquation::Add,
        BlendEquation::Subtract,
        BlendEquation::ReverseSubtract,
    ]);
    (
        equation,
        proptest::sample::select(CONSTANT_ALPHA_FACTORS.to_vec()),
        proptest::sample::select(BlendFactor::ALL.to_vec()),
        any::<bool>(),
        prop::option::weighted(0.5, blend_component()),
    )
        .prop_map(|(equation, constant, other, on_src, alpha)| {
            let (src, dst) = if on_src {
                (constant, other)
            } else {
                (other, constant)
            };
            let color = BlendComponent { equation, src, dst };
            BlendState {
                enabled: true,
                color,
                alpha: alpha.unwrap_or(color),
            }
        })
}

pub fn color_mask() -> impl Strategy<Value = [bool; 4]> {
    prop_oneof![
        2 => Just([true; 4]),
        3 => [any::<bool>(), any::<bool>(), any::<bool>(), any::<bool>()],
    ]
}

pub fn raster_state() -> impl Strategy<Value = RasterState> {
    (
        prop::option::weighted(
            0.5,
            proptest::sample::select(vec![
                CullFace::Front,
                CullFace::Back,
                CullFace::FrontAndBack,
            ]),
        ),
        prop_oneof![Just(FrontFace::Ccw), Just(FrontFace::Cw)],
    )
        .prop_map(|(cull, front_face)| RasterState { cull, front_face })
}
