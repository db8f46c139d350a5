//! Mistaken or hostile scene input is refused with its position, never run: misspelt fields,
//! out-of-range integers, oversized lists and endless streams; a byte order mark is accepted;
//! every program input has a format the program can read.

use std::io::Read;

use umbra_cases::conformance::kit;
use umbra_cases::ir::*;
use umbra_cases::limits::MAX_COMMANDS;
use umbra_cases::load::{load_reader, MAX_FILE_BYTES};
use umbra_cases::validate::validate;
use umbra_cases::{load_file, parse, LoadError};

/// A valid scene using every IR type a misspelling is tried in.
const BASE: &str = r#"(
    name: "refusal",
    default_framebuffer: (width: 4, height: 4),
    textures: [(format: Rgba8, width: 4, height: 4)],
    framebuffers: [(attachments: [(Color(0), Texture(texture: 0, level: 0))])],
    commands: [
        Clear((color: Some((1.0, 0.0, 0.0, 1.0)), stencil: Some(3))),
        ClearColorBuffer(draw_buffer: 0, color: (0.0, 0.0, 0.0, 1.0)),
        Stencil((enabled: true, front: (func: Equal, reference: 3, dppass: Incr))),
        Blend(draw_buffer: None, state: (enabled: true, color: (src: One))),
        Draw((
            vertices: [
                (position: (-1.0, -1.0, 0.5, 1.0), varyings: [(0.0, 0.0, 0.0, 0.0)]),
                (position: (1.0, -1.0, 0.5, 1.0), varyings: [(1.0, 0.0, 0.0, 0.0)]),
                (position: (1.0, 1.0, 0.5, 1.0), varyings: [(1.0, 1.0, 0.0, 0.0)]),
            ],
            program: Outputs([Texture(texture: 0, level: 0, filter: Nearest, coord: 0)]),
        )),
        Blit((src: (0, 0, 4, 4), dst: (0, 0, 4, 4), mask: (color: true), filter: Nearest)),
        ReadBack(Color),
    ],
)"#;

/// Line and column (1-based, in characters) of byte `offset` of `text`.
fn position(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rsplit('\n')
        .next()
        .unwrap_or_default()
        .chars()
        .count()
        + 1;
    (line, column)
}

fn refusal(text: &str) -> LoadError {
    match parse(text, "bad.ron") {
        Ok(_) => panic!("a mistaken scene was accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn base_scene_is_valid() {
    parse(BASE, "base.ron").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn misspelt_fields_are_refused_naming_field_line_and_column() {
    // (text in BASE, its mistaken replacement, the unknown field in it)
    let cases = [
        ("textures:", "texturez:", "texturez"),
        (
            "(width: 4, height: 4)",
            "(width: 4, height: 4, samples: 4)",
            "samples",
        ),
        (
            "width: 4, height: 4)]",
            "width: 4, height: 4, level: 1)]",
            "level",
        ),
        ("attachments:", "attachment:", "attachment"),
        (
            "Texture(texture: 0, level: 0))",
            "Texture(texture: 0, level: 0, layer: 0))",
            "layer",
        ),
        ("stencil: Some(3)", "stencli: Some(3)", "stencli"),
        (
            "ClearColorBuffer(draw_buffer: 0,",
            "ClearColorBuffer(draw_buffer: 0, mask: 1,",
            "mask",
        ),
        ("dppass: Incr", "dppas: Incr", "dppas"),
        ("front: (", "frnt: (", "frnt"),
        (
            "color: (src: One)",
            "color: (src: One, sfactor: One)",
            "sfactor",
        ),
        ("state: (", "state: (enable: true, ", "enable"),
        (
            "(position: (-1.0",
            "(positon: (0.0, 0.0, 0.0, 1.0), position: (-1.0",
            "positon",
        ),
        ("coord: 0)", "coord: 0, bias: 0.0)", "bias"),
        ("program:", "programme: Outputs([]), program:", "programme"),
        ("mask: (color: true)", "mask: (colour: true)", "colour"),
        ("filter: Nearest))", "filter: Nearest, scale: 1))", "scale"),
    ];
    let mut failures = Vec::new();
    for (from, to, field) in cases {
        assert_eq!(BASE.matches(from).count(), 1, "{from:?} is not unique");
        let text = BASE.replacen(from, to, 1);
        let at = BASE.find(from).unwrap() + to.find(field).unwrap();
        match parse(&text, "bad.ron") {
            Err(LoadError::Syntax {
                line,
                column,
                message,
                ..
            }) if message.contains(&format!("field named `{field}`"))
                && (line, column) == position(&text, at) => {}
            other => failures.push(format!(
                "{field} (at {:?}): {:?}",
                position(&text, at),
                other.map(|_| "accepted")
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn byte_order_mark_is_accepted_and_positions_ignore_it() {
    let with_bom = format!("\u{feff}{BASE}");
    assert_eq!(
        parse(&with_bom, "bom.ron").unwrap_or_else(|e| panic!("{e}")),
        parse(BASE, "base.ron").unwrap()
    );
    let scene = load_reader(with_bom.as_bytes(), "bom.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.name, "refusal");
    let misspelt = with_bom.replacen("dppass", "dppas", 1);
    let at = BASE.find("dppass").unwrap();
    match refusal(&misspelt) {
        LoadError::Syntax { line, column, .. } => {
            assert_eq!((line, column), position(BASE, at))
        }
        e => panic!("expected a positioned refusal, got {e}"),
    }
}

#[test]
fn most_negative_blit_coordinate_is_refused() {
    for field in ["src", "dst"] {
        let from = format!("{field}: (0, 0, 4, 4)");
        let text = BASE.replacen(&from, &format!("{field}: (-2147483648, 0, 4, 4)"), 1);
        match refusal(&text) {
            LoadError::Invalid { path, message, .. } => {
                assert_eq!(path, format!("commands[5].Blit.{field}"));
                assert!(message.contains("-2147483648"), "{message}");
            }
            e => panic!("expected a semantic refusal, got {e}"),
        }
    }
}

fn refused_for_size(e: LoadError) {
    match e {
        LoadError::Invalid { path, message, .. } => {
            assert_eq!(path, "(file)");
            assert!(message.contains(&MAX_FILE_BYTES.to_string()), "{message}");
        }
        e => panic!("expected a size refusal, got {e}"),
    }
}

#[test]
fn endless_stream_is_refused_at_the_cap() {
    refused_for_size(load_reader(std::io::repeat(b' '), "endless").unwrap_err());
    // One byte over is refused; exactly the cap is read.
    let padded = |len: u64| BASE.as_bytes().chain(std::io::repeat(b' ').take(len));
    refused_for_size(
        load_reader(padded(MAX_FILE_BYTES + 1 - BASE.len() as u64), "over").unwrap_err(),
    );
    load_reader(padded(MAX_FILE_BYTES - BASE.len() as u64), "cap")
        .unwrap_or_else(|e| panic!("{e}"));
}

#[cfg(unix)]
#[test]
fn device_without_a_size_is_refused_at_the_cap() {
    refused_for_size(load_file(std::path::Path::new("/dev/zero")).unwrap_err());
}

#[test]
fn invalid_utf8_is_refused_at_its_position() {
    let mut bytes = BASE.as_bytes().to_vec();
    let at = BASE.find("refusal").unwrap();
    bytes[at] = 0xff;
    match load_reader(bytes.as_slice(), "latin1.ron").unwrap_err() {
        LoadError::Syntax { line, column, .. } => assert_eq!((line, column), position(BASE, at)),
        e => panic!("expected a positioned refusal, got {e}"),
    }
}

/// Asserts `text` is refused for a list longer than `limit` at byte `at`.
fn refused_at(text: &str, at: usize, limit: usize) {
    match refusal(text) {
        LoadError::Syntax {
            line,
            column,
            message,
            ..
        } => {
            assert!(message.contains(&format!("at most {limit}")), "{message}");
            assert_eq!((line, column), position(text, at), "{message}");
        }
        e => panic!("expected a positioned refusal, got {e}"),
    }
}

#[test]
fn too_many_commands_are_refused_at_the_first_one_beyond_the_limit() {
    let command = "        ReadBack(Color),\n";
    let many = command.repeat(MAX_COMMANDS + 10);
    let text = format!(
        "(\n    name: \"many\",\n    default_framebuffer: (width: 1, height: 1),\n    commands: [\n{many}    ],\n)"
    );
    let first = text.find(command).unwrap();
    let excess = first + MAX_COMMANDS * command.len() + command.find("ReadBack").unwrap();
    refused_at(&text, excess, MAX_COMMANDS);
}

#[test]
fn too_many_varyings_are_refused_at_the_first_one_beyond_the_limit() {
    let varying = "(0.0, 0.0, 0.0, 0.0), ";
    let list = varying.repeat(MAX_VARYINGS + 2);
    let text = BASE.replacen(
        "varyings: [(0.0, 0.0, 0.0, 0.0)]",
        &format!("varyings: [{list}]"),
        1,
    );
    let excess = text.find(varying).unwrap() + MAX_VARYINGS * varying.len();
    refused_at(&text, excess, MAX_VARYINGS);
}

/// The formats a program's definition allows in the slot named `field`.
fn allowed(program: &Program, field: &str) -> Vec<Format> {
    use Format::*;
    match (program, field) {
        (Program::Outputs(_), _) => Format::ALL.into_iter().filter(|f| *f != Stencil8).collect(),
        (_, "color") => vec![Rgba8, R8],
        (Program::DepthOfField(_), "depth") => {
            vec![R32f, Depth16, Depth24Stencil8, Depth32f, Depth32fStencil8]
        }
        (Program::MotionBlur(_), "velocity") => vec![Rgba16f, Rgba32f, Rgb32f],
        other => panic!("no rule for {other:?}"),
    }
}

#[test]
fn program_inputs_of_formats_the_program_cannot_read_are_refused() {
    for (field, program) in kit::probe_programs() {
        let allowed = allowed(&program, field);
        for format in Format::ALL {
            let result = validate(&kit::program_probe_scene(format, program.clone()));
            if allowed.contains(&format) {
                assert_eq!(result, Ok(()), "{program:?} on {format:?}");
                continue;
            }
            let e = result.expect_err(&format!("{program:?} accepted {format:?}"));
            assert_eq!(e.path, format!("commands[1].Draw.program.{field}"));
            assert!(
                e.message.contains(&format!("is {format:?};")),
                "{}",
                e.message
            );
        }
    }
}
