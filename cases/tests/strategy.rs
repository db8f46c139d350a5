//! The scene generators: every scene validates, generation is a function of the seed, the
//! shape of a scene is what the generators promise, and the edge values they are biased towards
//! do occur.

use proptest::prelude::*;
use umbra_cases::ir::*;
use umbra_cases::strategy::{generate, scene, SIZE};
use umbra_cases::validate::validate;

#[test]
fn generated_scenes_validate() {
    for s in generate(1, 400) {
        if let Err(e) = validate(&s) {
            panic!(
                "{}: {}: {}\n{}",
                s.name,
                e.path,
                e.message,
                umbra_cases::to_ron(&s)
            );
        }
    }
}

#[test]
fn generation_is_deterministic_for_a_seed() {
    let a = generate(7, 50);
    let b = generate(7, 50);
    assert_eq!(a, b);
    // A prefix of a longer run is the shorter run: scene i does not depend on n.
    assert_eq!(&generate(7, 80)[..50], &a[..]);
    // Another seed gives other scenes (the names differ by construction; compare the content).
    let c = generate(8, 50);
    let same = a
        .iter()
        .zip(&c)
        .filter(|(x, y)| x.commands == y.commands)
        .count();
    assert!(
        same < 5,
        "{same} of 50 scenes identical across seeds 7 and 8"
    );
}

fn is_state_or_draw(c: &Command) -> bool {
    !matches!(
        c,
        Command::ReadBack(_)
            | Command::BindFramebuffer(_)
            | Command::BindReadFramebuffer(_)
            | Command::BindDrawFramebuffer(_)
            | Command::Viewport(_)
    )
}

#[test]
fn scenes_have_the_promised_shape() {
    for s in generate(3, 300) {
        assert_eq!(
            (s.default_framebuffer.width, s.default_framebuffer.height),
            (SIZE, SIZE)
        );
        // Every buffer is cleared first: the default framebuffer's, and the FBO's after its bind.
        let full = |c: &Command| {
            matches!(
                c,
                Command::Clear(Clear {
                    color: Some(_),
                    depth: Some(_),
                    stencil: Some(_)
                })
            )
        };
        assert!(full(&s.commands[0]), "{}: {:?}", s.name, s.commands[0]);
        let opening = if s.framebuffers.is_empty() {
            1
        } else {
            assert_eq!(
                s.commands[1],
                Command::BindFramebuffer(FramebufferRef::Fbo(0))
            );
            assert!(full(&s.commands[3]), "{}: {:?}", s.name, s.commands[3]);
            4
        };
        // 3-8 steps; a StencilEdge step is two commands (clear, stencil), a blit step one
        // blit among binds, so the non-structural commands number 3..=16.
        let n = s.commands[opening..]
            .iter()
            .filter(|c| is_state_or_draw(c))
            .count();
        assert!((3..=16).contains(&n), "{}: {n} commands", s.name);
        // It ends with read-backs, colour first.
        let first_read = s
            .commands
            .iter()
            .position(|c| matches!(c, Command::ReadBack(_)))
            .expect("a read-back");
        assert_eq!(s.commands[first_read], Command::ReadBack(ReadBuffer::Color));
        assert!(s.commands[first_read..]
            .iter()
            .all(|c| matches!(c, Command::ReadBack(_))));
        for c in &s.commands {
            if let Command::Draw(d) = c {
                for v in &d.vertices {
                    let [x, y, z, w] = v.position;
                    assert_eq!(w, 1.0);
                    assert!((0.0..=1.0).contains(&z), "{}: z = {z}", s.name);
                    // On the 1/256 grid of a 64, 32 or 16 pixel target: (x + 1) * size * 128
                    // is an integer for the target's size; 16 is the coarsest, so checking that
                    // the 64 grid holds it (which every coarser grid is part of) suffices.
                    for p in [x, y] {
                        let k = (p + 1.0) * 64.0 * 128.0;
                        assert_eq!(k, k.round(), "{}: {p} is off the subpixel grid", s.name);
                        assert!((-1.0..=1.0).contains(&p));
                    }
                }
            }
        }
    }
}

/// The edges the generators are biased towards appear in a thousand scenes (each has a weight
/// of a few percent per step, so a thousand scenes hold dozens of each).
#[test]
fn edge_values_occur() {
    let scenes = generate(11, 1000);
    let commands: Vec<&Command> = scenes.iter().flat_map(|s| &s.commands).collect();
    let faces = || {
        commands.iter().filter_map(|c| match c {
            Command::Stencil(s) => Some([s.front, s.back]),
            _ => None,
        })
    };
    let any_face = |f: &dyn Fn(&StencilFace) -> bool| faces().flatten().any(|x| f(&x));
    assert!(any_face(&|f| f.reference == 0));
    assert!(any_face(&|f| f.reference == 255));
    assert!(any_face(&|f| f.reference > 255 || f.reference < 0));
    assert!(any_face(&|f| f.write_mask.count_ones() == 1));
    assert!(any_face(&|f| f.value_mask.count_ones() == 1));
    assert!(any_face(
        &|f| f.write_mask == 0x0F && f.dppass == StencilOp::Invert
    ));
    assert!(
        faces().any(|[f, b]| f != b),
        "no scene with distinct back-face state"
    );
    // INCR right after a clear to 255, DECR right after a clear to 0.
    let after_clear = |value: i32, op: StencilOp| {
        commands.windows(2).any(|w| match (w[0], w[1]) {
            (Command::Clear(c), Command::Stencil(s)) => {
                c.stencil == Some(value) && s.front.dppass == op
            }
            _ => false,
        })
    };
    assert!(after_clear(255, StencilOp::Incr));
    assert!(after_clear(0, StencilOp::Decr));
    let constants: Vec<[f32; 4]> = commands
        .iter()
        .filter_map(|c| match c {
            Command::BlendColor(k) => Some(*k),
            _ => None,
        })
        .collect();
    assert!(constants.contains(&[0.0; 4]));
    assert!(constants.contains(&[1.0; 4]));
    assert!(constants.iter().any(|k| k.iter().any(|&v| v > 1.0)));
    assert!(commands.iter().any(|c| matches!(c, Command::Blit(_))));
    assert!(commands.iter().any(|c| matches!(
        c,
        Command::Raster(RasterState {
            cull: Some(CullFace::FrontAndBack),
            ..
        })
    )));
    let draws = || {
        commands.iter().filter_map(|c| match c {
            Command::Draw(d) => Some(d),
            _ => None,
        })
    };
    assert!(draws().any(|d| d.vertices[0].varyings.is_empty()));
    assert!(draws().any(|d| d.vertices[0].varyings.len() == 1));
    // Sloped depth: some triangle whose three z differ.
    assert!(draws().any(|d| d
        .vertices
        .chunks(3)
        .any(|t| t[0].position[2] != t[1].position[2])));
    assert!(scenes.iter().any(|s| !s.framebuffers.is_empty()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The strategy itself, shrinking included, only produces valid scenes.
    #[test]
    fn strategy_scenes_validate(s in scene()) {
        prop_assert!(validate(&s).is_ok(), "{:?}", validate(&s));
    }
}
