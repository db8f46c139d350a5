//! Scene files: RON round trips, and refusal of malformed or oversized files with the file,
//! line and field named.

use umbra_cases::{ir::*, parse, scenes, to_ron, LoadError};

const SMALL: &str = r#"(
    name: "small",
    default_framebuffer: (width: 4, height: 4),
    commands: [
        Clear((color: Some((1.0, 0.0, 0.0, 1.0)), stencil: Some(3))),
        Stencil((enabled: true, front: (func: Equal, reference: 3, dppass: Incr))),
        Draw((
            vertices: [
                (position: (-1.0, -1.0, 0.5, 1.0)),
                (position: (1.0, -1.0, 0.5, 1.0)),
                (position: (1.0, 1.0, 0.5, 1.0)),
            ],
            program: Outputs([Constant((0.0, 1.0, 0.0, 1.0))]),
        )),
        ReadBack(Stencil),
    ],
)"#;

#[test]
fn small_file_parses_with_defaults() {
    let s = parse(SMALL, "small.ron").expect("valid scene");
    assert_eq!(s.commands.len(), 4);
    let Command::Stencil(st) = &s.commands[1] else {
        panic!("command 1 is the stencil state")
    };
    // Fields left out take GL's initial values.
    assert_eq!(st.front.value_mask, u32::MAX);
    assert_eq!(st.front.sfail, StencilOp::Keep);
    assert_eq!(st.back, StencilFace::default());
}

#[test]
fn built_in_scenes_round_trip_through_ron() {
    for scene in scenes::all() {
        let text = to_ron(&scene);
        let back = parse(&text, &scene.name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back, scene, "{} changed in a RON round trip", scene.name);
    }
}

fn refusal(text: &str) -> LoadError {
    match parse(text, "bad.ron") {
        Ok(_) => panic!("a malformed scene was accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn syntax_errors_name_file_line_and_column() {
    let text = SMALL.replace("Equal", "Equall");
    match refusal(&text) {
        LoadError::Syntax {
            file,
            line,
            message,
            ..
        } => {
            assert_eq!(file, "bad.ron");
            assert_eq!(line, 6, "the Stencil command is on line 6");
            assert!(message.contains("Equall"), "{message}");
        }
        e => panic!("expected a syntax error, got {e}"),
    }
}

#[test]
fn missing_field_is_named() {
    let text = SMALL.replace("    default_framebuffer: (width: 4, height: 4),\n", "");
    let e = refusal(&text).to_string();
    assert!(e.contains("default_framebuffer"), "{e}");
    assert!(e.starts_with("bad.ron:"), "{e}");
}

#[test]
fn oversized_framebuffer_is_refused_at_its_line() {
    let text = SMALL.replace("width: 4", "width: 100000");
    match refusal(&text) {
        LoadError::Syntax { line, message, .. } => {
            assert_eq!(line, 3);
            assert!(message.contains("100000"), "{message}");
        }
        e => panic!("expected a position, got {e}"),
    }
}

#[test]
fn too_many_commands_are_refused() {
    let many = "ReadBack(Color),".repeat(umbra_cases::limits::MAX_COMMANDS + 1);
    let text =
        format!("(name: \"x\", default_framebuffer: (width: 1, height: 1), commands: [{many}])");
    let e = refusal(&text).to_string();
    assert!(e.contains("at most 4096"), "{e}");
}

#[test]
fn dangling_references_name_the_field() {
    let text = SMALL.replace("ReadBack(Stencil)", "BindDrawFramebuffer(Fbo(2))");
    match refusal(&text) {
        LoadError::Invalid { path, message, .. } => {
            assert_eq!(path, "commands[3]");
            assert!(
                message.contains("framebuffer 2 does not exist"),
                "{message}"
            );
        }
        e => panic!("expected a semantic error, got {e}"),
    }
}

#[test]
fn partial_triangles_and_missing_varyings_are_refused() {
    let two = SMALL.replace("(position: (1.0, 1.0, 0.5, 1.0)),", "");
    assert!(refusal(&two)
        .to_string()
        .contains("whole number of triangles"));
    let varying = SMALL.replace("Constant((0.0, 1.0, 0.0, 1.0))", "Varying(0)");
    let e = refusal(&varying).to_string();
    assert!(e.contains("commands[2].Draw.program.Outputs[0]"), "{e}");
    assert!(e.contains("varying 0 does not exist"), "{e}");
}

#[test]
fn non_finite_values_are_refused() {
    let text = SMALL.replace("(-1.0, -1.0, 0.5, 1.0)", "(-1.0, -1.0, inf, 1.0)");
    let e = refusal(&text).to_string();
    assert!(e.contains("vertices[0].position"), "{e}");
}

#[test]
fn unreadable_file_is_an_error_not_a_panic() {
    let e = umbra_cases::load_file(std::path::Path::new("/nonexistent/scene.ron"))
        .expect_err("no such file");
    assert!(
        e.to_string()
            .starts_with("/nonexistent/scene.ron: cannot read"),
        "{e}"
    );
}
