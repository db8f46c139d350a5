//! Stacks as data on this machine's drivers: the profile follows what the driver reports, not
//! the stack's name; a built-in stack on another driver, a missing adapter and a missing EGL
//! device are refused with what was found.

use umbra::harness::stack_defs::{named, parse_definition};
use umbra::harness::stacks::{profile_name, Judging};
use umbra_backends::worker::{Worker, WorkerOptions};
use umbra_backends::{Stack, SWIFTSHADER_ICD};

use crate::common;

/// The profile a stack is judged with once its worker is up, or `None` when it cannot start.
fn profile_of(stack: Stack) -> Option<String> {
    let worker = common::spawn_or_skip(stack, "the stack-definition test")?;
    let judging = Judging::of(worker.info());
    eprintln!(
        "{}: renderer '{}', driver '{}': profile {}",
        judging.column,
        worker.info().renderer,
        worker.info().driver,
        profile_name(judging.profile)
    );
    Some(profile_name(judging.profile).to_string())
}

#[test]
fn the_bare_gl_kind_is_llvmpipe_here_and_gets_its_profile() {
    let gl = Stack::from_name("gl").expect("gl is a kind");
    assert!(gl.env.is_empty() && gl.driver.is_none(), "{gl:?}");
    if let Some(p) = profile_of(gl) {
        assert_eq!(p, "llvmpipe");
    }
}

#[test]
fn a_user_stack_selecting_softpipe_gets_softpipe_profile() {
    let s = parse_definition("mine=gl,GALLIUM_DRIVER=softpipe").expect("valid definition");
    if let Some(p) = profile_of(s) {
        assert_eq!(p, "softpipe");
    }
}

#[test]
fn swiftshader_chosen_by_adapter_has_no_profile() {
    let spec = format!("vulkan:adapter=SwiftShader,VK_ADD_DRIVER_FILES={SWIFTSHADER_ICD}");
    let s = named(&spec, &[]).expect("valid definition");
    assert!(!s.name.contains('/'), "{}", s.name);
    if let Some(p) = profile_of(s) {
        assert_eq!(p, "none");
    }
    if let Some(p) = profile_of(Stack::wgpu_swiftshader()) {
        assert_eq!(p, "none");
    }
}

#[test]
fn a_stack_on_another_driver_than_it_requires_is_refused() {
    let s = parse_definition("fake-llvmpipe=gl,GALLIUM_DRIVER=softpipe,driver=llvmpipe")
        .expect("valid definition");
    let Err(e) = Worker::spawn(common::exe(), s, WorkerOptions::default()) else {
        panic!("softpipe opened as a stack that requires llvmpipe");
    };
    assert!(
        e.contains("requires the llvmpipe driver") && e.contains("softpipe"),
        "{e}"
    );
}

#[test]
fn a_missing_adapter_or_device_lists_what_was_found() {
    let adapter = named("vulkan:adapter=NoSuchAdapter", &[]).expect("valid definition");
    let Err(e) = Worker::spawn(common::exe(), adapter, WorkerOptions::default()) else {
        panic!("an adapter that is not there was opened");
    };
    assert!(
        e.contains("NoSuchAdapter") && e.contains("adapters found"),
        "{e}"
    );
    let device = named("gl:device=NoSuchDevice", &[]).expect("valid definition");
    let Err(e) = Worker::spawn(common::exe(), device, WorkerOptions::default()) else {
        panic!("an EGL device that is not there was opened");
    };
    assert!(
        e.contains("NoSuchDevice") && e.contains("devices found"),
        "{e}"
    );
}
