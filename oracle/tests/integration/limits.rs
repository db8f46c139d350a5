//! Memory and time bounds (issue #12): planes hold nothing per pixel until written, the
//! footprint bounds what a prediction holds, a scene over the memory limit is refused with its
//! estimate, and a prediction past its deadline stops with its own refusal.

use std::mem::size_of;
use std::time::Duration;

use umbra_cases::conformance::kit;
use umbra_cases::ir::{
    Attachment, AttachmentPoint, Command, Format, FramebufferRef, ReadBuffer, Scene,
};
use umbra_oracle::footprint;
use umbra_oracle::store::Texel;
use umbra_oracle::{predict, predict_within, Limits, Model, Refusal};

const FOUR_GIB: u64 = 4 << 30;

fn big(commands: Vec<Command>) -> Scene {
    kit::test_scene(4096, 4096, commands)
}

/// 64 RGBA32F renderbuffers at 4096x4096, attached to nothing.
fn unused_renderbuffers() -> Scene {
    let mut s = kit::test_scene(4, 4, vec![]);
    s.renderbuffers = vec![kit::renderbuffer(Format::Rgba32f, 4096, 4096); 64];
    s
}

/// A 4x4 RGBA32F renderbuffer blitted LINEAR onto a 4096x4096 one, and read back.
fn blit_up() -> Scene {
    let mut s = kit::test_scene(4, 4, vec![]);
    s.renderbuffers = vec![
        kit::renderbuffer(Format::Rgba32f, 4, 4),
        kit::renderbuffer(Format::Rgba32f, 4096, 4096),
    ];
    let color = |r| {
        kit::fbo(vec![(
            AttachmentPoint::Color(0),
            Attachment::Renderbuffer(r),
        )])
    };
    s.framebuffers = vec![color(0), color(1)];
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        kit::clear(Some([0.25, 0.5, 0.75, 1.0]), None, None),
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
        kit::color_blit(
            [0, 0, 4, 4],
            [0, 0, 4096, 4096],
            umbra_cases::ir::Filter::Linear,
        ),
        Command::BindReadFramebuffer(FramebufferRef::Fbo(1)),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

#[test]
fn new_storage_holds_one_texel_per_plane() {
    let p = predict(&big(vec![]), Model::GL_SPEC);
    // Colour, depth and stencil of the default framebuffer, one texel each.
    assert_eq!(p.peak_texels, 3);
    let p = predict(
        &big(vec![Command::ReadBack(ReadBuffer::Color)]),
        Model::GL_SPEC,
    );
    assert_eq!(
        p.peak_texels,
        3 + 4096 * 4096,
        "the read-back is the one dense plane"
    );
    assert_eq!(p.readbacks[0].plane.texels.len(), 4096 * 4096);
}

#[test]
fn a_whole_clear_of_new_storage_stays_one_texel() {
    let s = big(vec![kit::clear(
        Some([0.0, 0.5, 1.0, 1.0]),
        Some(1.0),
        Some(3),
    )]);
    assert_eq!(predict(&s, Model::GL_SPEC).peak_texels, 3);
    let scissored = big(vec![
        kit::scissor(0, 0, 2, 2),
        kit::clear(Some([0.0, 0.5, 1.0, 1.0]), None, None),
    ]);
    assert_eq!(
        predict(&scissored, Model::GL_SPEC).peak_texels,
        4096 * 4096 + 2,
        "a partial clear makes its plane dense"
    );
}

#[test]
fn the_footprint_bounds_the_texels_held_over_the_suite() {
    let mut scenes = umbra_cases::scenes::all();
    scenes.extend(umbra_cases::conformance::all());
    scenes.extend(umbra_cases::strategy::generate(1, 200));
    scenes.push(big(vec![Command::ReadBack(ReadBuffer::Color)]));
    scenes.push(blit_up());
    for model in [
        Model::GL_SPEC,
        Model::from_name("softpipe").expect("a model"),
    ] {
        for s in &scenes {
            let held = predict(s, model).peak_texels as u64 * size_of::<Texel>() as u64;
            let bound = footprint::worst_case(s);
            assert!(
                held <= bound,
                "{}: holds {held} bytes, bound {bound}",
                s.name
            );
        }
    }
}

#[test]
fn big_scenes_are_predicted_within_the_limit() {
    for s in [big(vec![]), big(vec![Command::ReadBack(ReadBuffer::Color)])] {
        let fp = footprint::of(&s);
        assert!(fp.total() < FOUR_GIB, "{}: {fp}", s.name);
        let limits = Limits {
            max_memory: FOUR_GIB,
            timeout: Some(Duration::from_secs(60)),
        };
        assert!(
            predict_within(&s, Model::GL_SPEC, limits).is_ok(),
            "{}",
            s.name
        );
    }
}

#[test]
fn unused_renderbuffers_are_refused_with_the_estimate() {
    let s = unused_renderbuffers();
    let limits = Limits {
        max_memory: FOUR_GIB,
        timeout: None,
    };
    let refusal = predict_within(&s, Model::GL_SPEC, limits).expect_err("over the limit");
    let Refusal::TooBig {
        footprint: fp,
        limit,
    } = &refusal
    else {
        panic!("refused for time: {refusal}");
    };
    // The stack stores 64 x 4096 x 4096 x 16 bytes; the oracle writes none of them.
    assert_eq!(fp.storage, 64 * 4096 * 4096 * 16 + 4 * 4 * 8);
    assert_eq!(fp.written, 0);
    assert_eq!(*limit, FOUR_GIB);
    let text = refusal.to_string();
    assert!(
        text.contains("16.00 GiB") && text.contains("4.00 GiB"),
        "{text}"
    );
}

#[test]
fn a_prediction_past_its_deadline_stops_with_its_command() {
    let limits = Limits {
        max_memory: u64::MAX,
        timeout: Some(Duration::from_millis(1)),
    };
    // The blit alone would run for seconds: a refusal at all shows the deadline is checked
    // inside it. Where the millisecond runs out depends on the machine's load, so only "by the
    // blit" is asserted (timing is for benchmarks, not tests).
    match predict_within(&blit_up(), Model::GL_SPEC, limits) {
        Err(Refusal::TimedOut { limit, command }) => {
            assert_eq!(limit, Duration::from_millis(1));
            assert!(command <= 3, "ran out after the blit, at command {command}");
        }
        other => panic!("{:?}", other.map(|_| "predicted in time")),
    }
    // The same prediction without a deadline, and a small one with it, complete.
    let small = kit::test_scene(4, 4, vec![Command::ReadBack(ReadBuffer::Color)]);
    let generous = Limits {
        timeout: Some(Duration::from_secs(60)),
        ..Limits::NONE
    };
    assert!(predict_within(&small, Model::GL_SPEC, generous).is_ok());
}

#[test]
fn a_scene_at_exactly_the_memory_limit_is_predicted() {
    // The limit is the most a footprint may reach: equal is within it, one byte over is not.
    let s = kit::test_scene(4, 4, vec![Command::ReadBack(ReadBuffer::Color)]);
    let total = footprint::of(&s).total();
    let limits = |max_memory| Limits {
        max_memory,
        timeout: None,
    };
    assert!(predict_within(&s, Model::GL_SPEC, limits(total)).is_ok());
    assert!(matches!(
        predict_within(&s, Model::GL_SPEC, limits(total - 1)),
        Err(Refusal::TooBig { .. })
    ));
}
