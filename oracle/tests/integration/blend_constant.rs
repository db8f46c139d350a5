//! The blend constant on fixed-point destinations (GL 4.6 §17.3.6.5, §17.3.6.1): clamped to
//! [0, 1] for UNORM, kept as set for SNORM, whose factors alone are clamped to [-1, 1].

use umbra_cases::ir::{BlendComponent, BlendEquation, BlendFactor, BlendState, Format};
use umbra_oracle::blend::output;
use umbra_oracle::model::{Api, Model};
use umbra_oracle::range::{rgba_exact, Range};

/// `0 * Cs + Cd * (1 - Kc)` on every channel.
fn one_minus_constant_over_destination() -> BlendState {
    let c = BlendComponent {
        equation: BlendEquation::Add,
        src: BlendFactor::Zero,
        dst: BlendFactor::OneMinusConstantColor,
    };
    BlendState {
        enabled: true,
        color: c,
        alpha: c,
    }
}

fn blend(model: Model, format: Format, dst_raw: f32, constant: f32) -> Range {
    let st = one_minus_constant_over_destination();
    output(
        model,
        format,
        &st,
        rgba_exact([0.25; 4]),
        rgba_exact([dst_raw; 4]),
        [constant; 4],
    )
    .0[0]
}

/// RGBA8_SNORM, destination 64 (64/127), constant 1.5: the factor is 1 - 1.5 = -0.5, so the
/// exact result is 64 * -0.5 = -32 units; the destination's precision (§17.3.6) allows the
/// neighbours -33 and -31 at most. Clamping the constant to 1 first would give factor 0 and 0.
#[test]
fn snorm_constant_beyond_one_is_not_clamped_before_one_minus() {
    let vulkan = Model {
        api: Api::Vulkan,
        ..Model::GL_SPEC
    };
    for model in [Model::GL_SPEC, vulkan] {
        let r = blend(model, Format::Rgba8Snorm, 64.0, 1.5);
        assert!(r.contains(-32.0), "{model:?}: {r:?}");
        assert!(r.lo >= -33.0 && r.hi <= -31.0, "{model:?}: {r:?}");
    }
}

/// RGBA8_SNORM, destination -64, constant -1.5: factor 1 - (-1.5) = 2.5 clamps to 1
/// (§17.3.6.1), so the destination stays -64 exactly.
#[test]
fn snorm_factor_from_a_constant_is_clamped_to_one() {
    let r = blend(Model::GL_SPEC, Format::Rgba8Snorm, -64.0, -1.5);
    assert_eq!(r, Range::exact(-64.0));
}

/// RGBA8 (UNORM), destination 128, constant 1.5: §17.3.6.5 clamps the constant to 1, the
/// factor is 0, the result 0.
#[test]
fn unorm_constant_is_clamped_to_one() {
    let r = blend(Model::GL_SPEC, Format::Rgba8, 128.0, 1.5);
    assert_eq!(r, Range::exact(0.0));
}
