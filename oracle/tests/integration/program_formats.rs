//! Every fragment program against every texture format, and every other use of a texture
//! (mipmap generation, attachment, clear, read-back, blit) of every format: a scene either is
//! refused by validation or the oracle predicts it, under every model, without panicking.

use std::panic::{catch_unwind, AssertUnwindSafe};

use umbra_cases::ir::*;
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

fn program_scene(probe: Format, program: Program) -> Scene {
    let textures = [probe, Format::Rgba8, Format::Depth32f, Format::Rgba32f].map(texture);
    let draw = Command::Draw(Draw {
        vertices: full_screen(),
        program,
    });
    scene(
        textures.to_vec(),
        vec![clear_all(), draw, Command::ReadBack(ReadBuffer::Color)],
    )
}

/// A 4x4 single-level texture.
fn texture(format: Format) -> Texture {
    Texture {
        format,
        width: 4,
        height: 4,
        levels: 1,
    }
}

/// Two triangles covering the viewport, varying 0 the texture coordinates.
fn full_screen() -> Vec<Vertex> {
    [
        (-1.0, -1.0),
        (1.0, -1.0),
        (1.0, 1.0),
        (-1.0, -1.0),
        (1.0, 1.0),
        (-1.0, 1.0),
    ]
    .map(|(x, y): (f32, f32)| Vertex {
        position: [x, y, 0.5, 1.0],
        varyings: vec![[(x + 1.0) / 2.0, (y + 1.0) / 2.0, 0.0, 0.0]],
    })
    .to_vec()
}

/// A 4x4 scene running `commands` with `textures`.
fn scene(textures: Vec<Texture>, commands: Vec<Command>) -> Scene {
    Scene {
        name: "formats".into(),
        group: "formats".into(),
        default_framebuffer: DefaultFramebuffer {
            width: 4,
            height: 4,
        },
        textures,
        renderbuffers: vec![],
        framebuffers: vec![],
        commands,
    }
}

/// Clears every buffer of the bound draw framebuffer.
fn clear_all() -> Command {
    Command::Clear(Clear {
        color: Some([0.25, 0.5, 0.75, 1.0]),
        depth: Some(0.5),
        stencil: Some(7),
    })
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
            let s = program_scene(format, program.clone());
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

/// Texture 0 of `format` (two levels) mipmapped, attached at `point`, cleared, drawn into,
/// read back and blitted to the default framebuffer.
fn attachment_scene(format: Format, point: AttachmentPoint) -> Scene {
    let buffers = [ReadBuffer::Color, ReadBuffer::Depth, ReadBuffer::Stencil];
    let mask = BlitMask {
        color: true,
        depth: true,
        stencil: true,
    };
    let mut commands = vec![
        Command::GenerateMipmap(0),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        clear_all(),
        Command::Draw(Draw {
            vertices: full_screen(),
            program: Program::Outputs(vec![Source::Constant([1.0, 0.0, 0.0, 1.0])]),
        }),
    ];
    commands.extend(buffers.map(Command::ReadBack));
    commands.extend([
        Command::BindDrawFramebuffer(FramebufferRef::Default),
        Command::Blit(Blit {
            src: [0, 0, 4, 4],
            dst: [0, 0, 4, 4],
            mask,
            filter: Filter::Nearest,
        }),
        Command::BindFramebuffer(FramebufferRef::Default),
    ]);
    commands.extend(buffers.map(Command::ReadBack));
    let mut s = scene(
        vec![Texture {
            levels: 2,
            ..texture(format)
        }],
        commands,
    );
    s.framebuffers = vec![Framebuffer {
        attachments: vec![(
            point,
            Attachment::Texture {
                texture: 0,
                level: 0,
            },
        )],
    }];
    s
}

#[test]
fn every_format_at_every_attachment_point_is_refused_or_predicted() {
    let points = [
        AttachmentPoint::Color(0),
        AttachmentPoint::Depth,
        AttachmentPoint::Stencil,
        AttachmentPoint::DepthStencil,
    ];
    let mut panics = Vec::new();
    for format in Format::ALL {
        for point in points {
            let s = attachment_scene(format, point);
            validate(&s).unwrap_or_else(|e| panic!("{format:?} at {point:?}: {e:?}"));
            for model in models() {
                if catch_unwind(AssertUnwindSafe(|| predict(&s, model))).is_err() {
                    panics.push(format!("{format:?} at {point:?} under {model:?}"));
                }
            }
        }
    }
    assert!(
        panics.is_empty(),
        "validated scenes panicked the oracle:\n{}",
        panics.join("\n")
    );
}
