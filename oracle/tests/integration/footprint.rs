//! The memory bound's parts (footprint.rs) for scenes small enough to count by hand: the
//! stack's storage per declared image, the planes a command may write, each read-back, and
//! the largest temporary. limits.rs checks that the bound holds over the suite; these check
//! what each command adds to it.

use std::mem::size_of;

use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::footprint::{of, Footprint};
use umbra_oracle::range::Rgba;
use umbra_oracle::store::Texel;

/// Bytes of one texel the oracle holds.
const T: u64 = size_of::<Texel>() as u64;
/// softpipe's held binary32 colour per texel of a colour image drawn to.
const HELD: u64 = size_of::<Option<[f32; 4]>>() as u64;
/// The 4x4 default framebuffer's stack storage: RGBA8 and D24S8, 4 bytes a texel each.
const DEFAULT_STORAGE: u64 = 16 * (4 + 4);
/// The default framebuffer's planes once written: colour (with its held colour), depth and
/// stencil.
const DEFAULT_WRITTEN: u64 = 16 * (T + HELD) + 16 * 2 * T;

fn parts(mut scene: Scene, commands: Vec<Command>) -> Footprint {
    scene.commands = commands;
    of(&scene)
}

#[test]
fn storage_counts_every_declared_image_in_the_stacks_bytes() {
    let mut s = test_scene(4, 4, vec![]);
    s.textures = vec![
        texture(Format::Rgba16f, 8, 8, 2),
        texture(Format::Rgb32f, 2, 2, 1),
    ];
    s.renderbuffers = vec![renderbuffer(Format::R8, 2, 2)];
    let fp = of(&s);
    // 8x8 and 4x4 binary16 x4, RGB32F padded to four channels, R8 one byte.
    assert_eq!(fp.storage, DEFAULT_STORAGE + (64 + 16) * 8 + 4 * 16 + 4);
    assert_eq!((fp.written, fp.readbacks, fp.transient), (0, 0, 0));
    assert_eq!(fp.total(), fp.storage);
}

#[test]
fn a_read_back_keeps_a_dense_copy_and_judging_holds_one_more() {
    let fp = parts(
        test_scene(4, 4, vec![]),
        vec![Command::ReadBack(ReadBuffer::Color)],
    );
    // The oracle's copy and the stack's four 32-bit channels; judged: the copy and four f64.
    assert_eq!(fp.readbacks, 16 * (T + 16));
    assert_eq!(fp.transient, 16 * (T + 32));
    assert_eq!(fp.total(), DEFAULT_STORAGE + fp.readbacks + fp.transient);
}

#[test]
fn written_planes_follow_the_bound_draw_framebuffer() {
    let mut s = test_scene(4, 4, vec![]);
    s.textures = vec![texture(Format::Rgba8, 8, 8, 1)];
    s.framebuffers = vec![texture_fbo(0, 0)];
    let clear = clear(Some([0.0; 4]), None, None);
    assert_eq!(
        parts(s.clone(), vec![clear.clone()]).written,
        DEFAULT_WRITTEN
    );
    // Drawing to the FBO writes its one colour plane, not the default framebuffer.
    let fbo = 64 * (T + HELD);
    for bind in [
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(0)),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
    ] {
        assert_eq!(parts(s.clone(), vec![bind, clear.clone()]).written, fbo);
    }
    // Binding it for reading only leaves the writes on the default framebuffer.
    let read = Command::BindReadFramebuffer(FramebufferRef::Fbo(0));
    assert_eq!(parts(s.clone(), vec![read, clear]).written, DEFAULT_WRITTEN);
}

#[test]
fn a_blit_copies_its_largest_source_plane_and_writes_the_draw_framebuffer() {
    let mut s = test_scene(4, 4, vec![]);
    s.textures = vec![texture(Format::Rgba8, 8, 8, 1)];
    s.framebuffers = vec![texture_fbo(0, 0)];
    let blit = color_blit([0, 0, 4, 4], [0, 0, 4, 4], Filter::Nearest);
    let fp = parts(
        s,
        vec![Command::BindReadFramebuffer(FramebufferRef::Fbo(0)), blit],
    );
    assert_eq!(fp.transient, 64 * T, "the 8x8 source plane");
    assert_eq!(fp.written, DEFAULT_WRITTEN);
}

#[test]
fn generating_mipmaps_writes_every_level() {
    let mut s = test_scene(4, 4, vec![]);
    s.textures = vec![texture(Format::Rgba8, 8, 8, 3)];
    let fp = parts(s, vec![Command::GenerateMipmap(0)]);
    assert_eq!(fp.written, (64 + 16 + 4) * (T + HELD));
}

#[test]
fn a_draw_holds_two_candidates_per_covered_pixel_each_with_its_outputs() {
    // Each triangle of a full-viewport quad covers its bounding box within the viewport; a
    // triangle of unknown facing is rasterized once per face, so two candidates per pixel.
    let draw = |n: usize| outputs(full_viewport(0.5), vec![Source::Constant([1.0; 4]); n]);
    let one = parts(test_scene(4, 4, vec![]), vec![draw(1)]).transient;
    let three = parts(test_scene(4, 4, vec![]), vec![draw(3)]).transient;
    let fragments = 2 * 16;
    assert_eq!(three - one, fragments * 2 * 2 * size_of::<Rgba>() as u64);
    // The viewport bounds the boxes: 2x2 of 4x4 holds a quarter.
    let small = parts(
        test_scene(4, 4, vec![]),
        vec![
            Command::Viewport(Rect {
                x: 0,
                y: 0,
                width: 2,
                height: 2,
            }),
            draw(1),
        ],
    );
    assert_eq!(small.transient * 4, one);
    assert_eq!(small.written, DEFAULT_WRITTEN);
}

#[test]
fn a_small_triangle_holds_its_bounding_box_with_a_pixel_of_slack_at_any_w() {
    // pixel_triangle at (2, 1) on 8x8 spans x 2..3.75, y 1..2.75: boxes x 1..5 and y 0..4 with
    // a pixel each side (clamped at 0), 16 pixels, an eighth of a full-viewport quad's 128.
    let full = parts(
        test_scene(8, 8, vec![]),
        vec![flat(full_viewport(0.5), [1.0; 4])],
    );
    for w in [1.0f32, 2.0] {
        let mut small = pixel_triangle(8, 8, 2, 1, 0.5, &[]);
        for v in &mut small {
            v.position = v.position.map(|c| c * w);
        }
        let fp = parts(test_scene(8, 8, vec![]), vec![flat(small, [1.0; 4])]);
        assert_eq!(fp.transient * 8, full.transient, "w = {w}");
    }
}
