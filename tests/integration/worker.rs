//! The worker processes through the harness-side client: scenes run in `umbra worker`, a hang
//! becomes a Timeout and an abort a Crash (both with the worker's stderr), and the next case on
//! the same client runs in a fresh worker.
//!
//! With UMBRA_REQUIRE_BACKENDS=1 a stack that cannot be opened fails; otherwise it is reported
//! and the test returns.

use std::time::{Duration, Instant};

use umbra_backends::worker::{CaseResult, Request, Worker, WorkerOptions};
use umbra_backends::{Outcome, Stack};
use umbra_cases::conformance::kit;
use umbra_cases::ir::*;

use crate::common;

fn spawn(stack: Stack, options: WorkerOptions) -> Option<Worker> {
    common::spawn_with_or_skip(stack, options, "the worker test")
}

fn hooks(timeout: Duration) -> WorkerOptions {
    WorkerOptions {
        timeout,
        test_hooks: true,
        ..WorkerOptions::default()
    }
}

fn assert_red(result: CaseResult) {
    let CaseResult::Outcome(Outcome::Ran(out)) = result else {
        panic!("expected a run, got {result:?}");
    };
    assert_eq!(out.diagnostics, vec![]);
    assert_eq!(out.readbacks.len(), 1);
    assert_eq!(
        out.readbacks[0].image.texels,
        Texels::Unorm([255, 0, 0, 255].repeat(6))
    );
}

#[test]
fn each_gl_stack_runs_in_its_worker() {
    for stack in [Stack::gl_llvmpipe(), Stack::gl_softpipe(), Stack::gl_zink()] {
        let Some(mut w) = spawn(stack.clone(), WorkerOptions::default()) else {
            continue;
        };
        assert_eq!(w.info().stack, stack);
        assert_red(w.run(&common::red_scene()));
        // One context per worker, reused: a second case on the same worker.
        assert_red(w.run(&common::red_scene()));
    }
}

#[test]
fn hang_is_a_timeout_and_the_next_case_runs() {
    let timeout = Duration::from_millis(1500);
    let Some(mut w) = spawn(Stack::gl_llvmpipe(), hooks(timeout)) else {
        return;
    };
    let t = Instant::now();
    match w.request(&Request::Hang) {
        CaseResult::Timeout { after, stderr } => {
            assert_eq!(after, timeout);
            assert!(stderr.contains("hanging on request"), "stderr: {stderr}");
        }
        other => panic!("expected a timeout, got {other:?}"),
    }
    assert!(t.elapsed() >= timeout, "answered before the timeout");
    assert_red(w.run(&common::red_scene()));
}

#[test]
fn abort_is_a_crash_and_the_next_case_runs() {
    let Some(mut w) = spawn(Stack::gl_llvmpipe(), hooks(Duration::from_secs(20))) else {
        return;
    };
    assert_red(w.run(&common::red_scene()));
    match w.request(&Request::Abort) {
        CaseResult::Crash { status, stderr } => {
            // abort() raises SIGABRT (6 on Linux).
            assert!(status.contains("signal 6"), "status: {status}");
            assert!(stderr.contains("aborting on request"), "stderr: {stderr}");
        }
        other => panic!("expected a crash, got {other:?}"),
    }
    assert_red(w.run(&common::red_scene()));
}

#[test]
fn hooks_are_refused_without_the_flag() {
    let Some(mut w) = spawn(Stack::gl_llvmpipe(), WorkerOptions::default()) else {
        return;
    };
    assert!(matches!(w.request(&Request::Abort), CaseResult::Refused(_)));
    assert!(matches!(w.request(&Request::Hang), CaseResult::Refused(_)));
    assert_red(w.run(&common::red_scene()));
}

#[test]
fn an_invalid_scene_is_refused_with_its_path() {
    let Some(mut w) = spawn(Stack::gl_llvmpipe(), WorkerOptions::default()) else {
        return;
    };
    let mut s = common::red_scene();
    s.commands
        .insert(0, Command::BindFramebuffer(FramebufferRef::Fbo(3)));
    match w.run(&s) {
        CaseResult::Refused(why) => assert!(why.contains("commands[0]"), "{why}"),
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert_red(w.run(&common::red_scene()));
}

/// A 256x256 RGBA32F read-back through the worker: the texels come back exactly (the clear
/// values are binary32 values stored unclamped in a float buffer). Reports the round-trip time.
#[test]
fn large_float_readback_round_trips() {
    let Some(mut w) = spawn(Stack::gl_llvmpipe(), WorkerOptions::default()) else {
        return;
    };
    let mut s = common::red_scene();
    s.default_framebuffer = DefaultFramebuffer {
        width: 4,
        height: 4,
    };
    s.textures.push(kit::texture(Format::Rgba32f, 256, 256, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), kit::tex(0, 0))],
    });
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::Clear(Clear {
            color: Some([0.1, -7.5, 1e-30, 65504.0]),
            ..Clear::default()
        }),
        Command::ReadBack(ReadBuffer::Color),
    ];
    let t = Instant::now();
    let result = w.run(&s);
    eprintln!("256x256 RGBA32F case through the worker: {:?}", t.elapsed());
    let CaseResult::Outcome(Outcome::Ran(out)) = result else {
        panic!("expected a run, got {result:?}");
    };
    assert_eq!(out.diagnostics, vec![]);
    assert_eq!(
        out.readbacks[0].image.texels,
        Texels::Float([0.1, -7.5, 1e-30, 65504.0].repeat(256 * 256))
    );
}
