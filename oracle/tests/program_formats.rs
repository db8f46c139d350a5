//! Every fragment program against every texture format: a scene either is refused by
//! validation or the oracle predicts it, under every model, without panicking.

use std::panic::{catch_unwind, AssertUnwindSafe};

use umbra_cases::ir::*;
use umbra_cases::scenes::effects::kit;
use umbra_cases::validate::validate;
use umbra_oracle::{predict, Driver, Model};

/// Texture 0 is the probe; 1..=3 are inputs every program accepts in their slots.
const PROBE: u32 = 0;
const UNORM8_COLOR: u32 = 1;
const DEPTH: u32 = 2;
const VELOCITY: u32 = 3;

/// A program reading the probe in one of its texture slots, the other slot a valid input.
fn programs() -> Vec<(&'static str, Program)> {
    let lookup = |filter| {
        Program::Outputs(vec![Source::Texture {
            texture: PROBE,
            level: 0,
            filter,
            coord: 0,
        }])
    };
    let dof = |color, depth| {
        Program::DepthOfField(DepthOfField {
            color,
            depth,
            focal_depth: 0.5,
            radius_per_depth: 4.0,
            max_radius: 2,
        })
    };
    let blur = |color, velocity| {
        Program::MotionBlur(MotionBlur {
            color,
            velocity,
            samples: 3,
        })
    };
    vec![
        ("Texture NEAREST", lookup(Filter::Nearest)),
        ("Texture LINEAR", lookup(Filter::Linear)),
        ("DepthOfField.color", dof(PROBE, DEPTH)),
        ("DepthOfField.depth", dof(UNORM8_COLOR, PROBE)),
        ("MotionBlur.color", blur(PROBE, VELOCITY)),
        ("MotionBlur.velocity", blur(UNORM8_COLOR, PROBE)),
    ]
}

fn scene(probe: Format, program: Program) -> Scene {
    let mut s = kit::scene(
        "program-formats",
        "programs",
        4,
        vec![
            kit::clear_all([0.0, 0.0, 0.0, 1.0]),
            Command::Draw(Draw {
                vertices: kit::full_screen(),
                program,
            }),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures = vec![
        kit::texture(probe, 4, 4),
        kit::texture(Format::Rgba8, 4, 4),
        kit::texture(Format::Depth32f, 4, 4),
        kit::texture(Format::Rgba32f, 4, 4),
    ];
    s
}

fn models() -> Vec<Model> {
    let drivers = [
        Driver::Llvmpipe,
        Driver::Softpipe,
        Driver::Zink,
        Driver::Lavapipe,
    ];
    std::iter::once(Model::GL_SPEC)
        .chain(drivers.map(Model::profile))
        .collect()
}

#[test]
fn every_program_on_every_format_is_refused_or_predicted() {
    let mut panics = Vec::new();
    for (slot, program) in programs() {
        let mut accepted = 0;
        for format in Format::ALL {
            let s = scene(format, program.clone());
            if validate(&s).is_err() {
                continue;
            }
            accepted += 1;
            for model in models() {
                if catch_unwind(AssertUnwindSafe(|| predict(&s, model))).is_err() {
                    panics.push(format!("{slot} reading {format:?} under {model:?}"));
                }
            }
        }
        assert!(accepted > 0, "{slot}: validation refused every format");
    }
    assert!(
        panics.is_empty(),
        "validated scenes panicked the oracle:\n{}",
        panics.join("\n")
    );
}
