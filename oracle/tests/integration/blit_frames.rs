//! Blits and framebuffer sizes (GL 4.6 §9.4.2: a framebuffer whose attachments differ in size
//! is their intersection) and blits within one buffer (§18.3.1: overlapping rectangles give an
//! undefined result). Planes are 4x1 ramps, red 10, 20, 30, 40; untouched texels hold 238.

use umbra_cases::conformance::blit_frames;
use umbra_cases::ir::{Filter, Format, Rect};
use umbra_oracle::blit::{blit_framed, rects_overlap, Frame};
use umbra_oracle::lint::LintKind;
use umbra_oracle::range::{Range, Rgba};
use umbra_oracle::rule::Rule;
use umbra_oracle::store::{Aspect, Plane, Texel};
use umbra_oracle::{predict, Driver, Model};

fn rgba8(v: f64) -> Rgba {
    [v, 0.0, 0.0, 255.0].map(Range::exact)
}

fn ramp() -> Plane {
    let mut p = Plane::filled(Format::Rgba8, Aspect::Color, 4, 1, rgba8(0.0));
    for x in 0..4 {
        *p.texel_mut(x, 0) = Texel::exact(rgba8(10.0 * (x + 1) as f64));
    }
    p
}

fn untouched() -> Plane {
    Plane::filled(Format::Rgba8, Aspect::Color, 4, 1, rgba8(238.0))
}

/// A 1:1 blit of the whole 4x1 ramp under `frame`.
fn copy(model: Model, frame: Frame) -> Plane {
    let mut dst = untouched();
    blit_framed(
        model,
        &ramp(),
        [0, 0, 4, 1],
        &mut dst,
        [0, 0, 4, 1],
        Filter::Nearest,
        None,
        frame,
    );
    dst
}

fn red(p: &Plane, x: u32) -> Option<f64> {
    p.texel(x, 0).is_exact().then(|| p.texel(x, 0).hull()[0].lo)
}

#[test]
fn source_beyond_a_smaller_read_framebuffer_is_outside_it() {
    let frame = Frame {
        read: (2, 1),
        source: (2, 1),
        draw: (4, 1),
        overlap: false,
    };
    let spec = copy(Model::GL_SPEC, frame);
    assert_eq!((red(&spec, 0), red(&spec, 1)), (Some(10.0), Some(20.0)));
    for x in 2..4 {
        let t = spec.texel(x, 0);
        assert!(t.rules.contains(Rule::BlitSourceOutside), "{t:?}");
        assert!(t.admits(&[30.0, 0.0, 0.0, 255.0], 4) && t.admits(&[0.0; 4], 4));
    }
    // Mesa clips the source to the read framebuffer: those pixels keep what they held.
    let llvmpipe = copy(Model::profile(Driver::Llvmpipe), frame);
    let reds: Vec<_> = (0..4).map(|x| red(&llvmpipe, x)).collect();
    assert_eq!(reds, [Some(10.0), Some(20.0), Some(238.0), Some(238.0)]);
}

#[test]
fn a_smaller_draw_framebuffer_bounds_what_a_blit_writes() {
    let frame = Frame {
        read: (4, 1),
        source: (4, 1),
        draw: (3, 1),
        overlap: false,
    };
    for model in [Model::GL_SPEC, Model::profile(Driver::Softpipe)] {
        let p = copy(model, frame);
        let reds: Vec<_> = (0..4).map(|x| red(&p, x)).collect();
        assert_eq!(
            reds,
            [Some(10.0), Some(20.0), Some(30.0), Some(238.0)],
            "{model:?}"
        );
    }
    // umbra's wgpu backend blits into the attachment's own texture.
    let p = copy(Model::profile(Driver::Lavapipe), frame);
    assert_eq!(red(&p, 3), Some(40.0));
}

/// The ramp blitted onto itself one texel to the right in spec mode, x 0..3 to x 1..4 (the
/// rectangles overlap), under `scissor`.
fn overlapping_blit(scissor: Option<Rect>) -> (Plane, umbra_oracle::rule::Rules) {
    let frame = Frame {
        read: (4, 1),
        source: (4, 1),
        draw: (4, 1),
        overlap: true,
    };
    let mut p = ramp();
    let src = p.clone();
    let rules = blit_framed(
        Model::GL_SPEC,
        &src,
        [0, 0, 3, 1],
        &mut p,
        [1, 0, 4, 1],
        Filter::Nearest,
        scissor,
        frame,
    );
    (p, rules)
}

#[test]
fn an_overlapping_blit_within_one_buffer_writes_anything_in_spec_mode() {
    let (p, rules) = overlapping_blit(None);
    assert!(rules.contains(Rule::BlitOverlap));
    assert_eq!(red(&p, 0), Some(10.0), "outside the destination");
    for x in 1..4 {
        let t = p.texel(x, 0);
        assert!(t.rules.contains(Rule::BlitOverlap), "{t:?}");
        assert!(t.admits(&[123.0, 45.0, 6.0, 7.0], 4), "{t:?}");
    }
}

#[test]
fn rectangles_overlap_when_they_share_a_pixel_in_either_order() {
    assert!(rects_overlap([0, 0, 6, 8], [2, 0, 8, 8]));
    assert!(rects_overlap([6, 0, 0, 8], [8, 8, 2, 0]));
    assert!(
        !rects_overlap([0, 0, 2, 2], [2, 0, 4, 2]),
        "edges touch, no pixel shared"
    );
    assert!(!rects_overlap([0, 0, 2, 2], [0, 2, 2, 4]));
}

/// The family's scene named `name`.
fn family_scene(name: &str) -> umbra_cases::ir::Scene {
    blit_frames::all()
        .into_iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no scene {name}"))
}

#[test]
fn the_overlapping_scene_lints_and_leaves_the_pixels_outside_the_destination_decided() {
    let s = family_scene("blit-overlapping-itself-shift-right-2");
    let p = predict(&s, Model::GL_SPEC);
    assert!(
        p.lints
            .iter()
            .any(|l| matches!(l.kind, LintKind::BlitOverlap { .. })),
        "{:?}",
        p.lints
    );
    // The pattern's 1s come from a varying, open by GL's float accuracy (254 or 255).
    let plane = &p.readbacks[0].plane;
    let anything = [123.0, 45.0, 6.0, 7.0];
    for y in 0..8 {
        for x in 0..2 {
            let t = plane.texel(x, y);
            assert!(!t.rules.contains(Rule::BlitOverlap) && !t.admits(&anything, 4));
        }
        assert!(plane.texel(2, y).rules.contains(Rule::BlitOverlap));
        assert!(plane.texel(2, y).admits(&anything, 4));
    }
}

#[test]
fn the_draw_framebuffer_scene_is_undefined_beyond_the_intersection_in_spec_mode() {
    let s = family_scene("blit-draw-framebuffer-smaller-than-its-color");
    let spec = predict(&s, Model::GL_SPEC);
    let plane = &spec.readbacks[0].plane;
    let inside = plane.texel(1, 0);
    assert!(
        !inside.admits(&[0.0, 0.0, 255.0, 255.0], 4),
        "inside the 4x4 intersection the blit wrote the pattern (cyan here): {inside:?}"
    );
    let outside = plane.texel(5, 5);
    assert!(
        outside.rules.contains(Rule::UndefinedContents),
        "{outside:?}"
    );
    // Mesa writes only the intersection: blue stays beyond it.
    let llvmpipe = predict(&s, Model::profile(Driver::Llvmpipe));
    let t = llvmpipe.readbacks[0].plane.texel(5, 5);
    assert!(
        t.is_exact() && t.admits(&[0.0, 0.0, 255.0, 255.0], 4),
        "{t:?}"
    );
}

#[test]
fn profiles_copy_an_overlapping_blit_first() {
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    let shift = predict(
        &family_scene("blit-overlapping-itself-shift-right-2"),
        llvmpipe,
    );
    let shifted = &shift.readbacks[0].plane;
    // Pixel x + 2 holds what pixel x held before the blit: the pattern's (5x + 3y) % 7 + 1.
    for y in 0..8 {
        for x in 0..6 {
            let k = (5 * x + 3 * y) % 7 + 1;
            let want = [0, 1, 2].map(|b| ((k >> b) & 1) as f64 * 255.0);
            let t = shifted.texel(x + 2, y);
            assert!(t.is_exact(), "{t:?}");
            assert!(
                t.admits(&[want[0], want[1], want[2], 255.0], 4),
                "({x}, {y}) {t:?}"
            );
        }
    }
}

/// GL 4.6 §18.3.1, §14.9.2: an overlapping blit whose destination the scissor leaves empty, in
/// x or in y, writes no pixel, so nothing it leaves is undefined and no rule is reported.
#[test]
fn an_overlapping_blit_the_scissor_empties_leaves_nothing_open() {
    // The destination is x 1..4, y 0..1: the first scissor keeps x 0..1 only, the second y 1..2.
    let scissors = [
        Rect {
            x: 0,
            y: 0,
            width: 1,
            height: 1,
        },
        Rect {
            x: 0,
            y: 1,
            width: 4,
            height: 1,
        },
    ];
    for scissor in scissors {
        let (p, rules) = overlapping_blit(Some(scissor));
        assert!(rules.is_empty(), "{scissor:?}: {rules:?}");
        assert_eq!(p, ramp(), "{scissor:?}");
    }
}

#[test]
fn an_attachment_taller_than_the_intersection_is_undefined_above_it() {
    // GL 4.6 §9.4.2: colour attachments 4x4 and 4x8 (the same width) make a 4x4 framebuffer;
    // after a clear through it, the taller image's rows 4..8 are undefined in spec mode and
    // keep what they held on the drivers.
    use umbra_cases::conformance::kit::*;
    use umbra_cases::ir::{AttachmentPoint, ColorBuffer, Command, FramebufferRef};
    let mut s = test_scene(4, 8, vec![]);
    s.textures = vec![
        texture(Format::Rgba8, 4, 4, 1),
        texture(Format::Rgba8, 4, 8, 1),
    ];
    s.framebuffers = vec![
        fbo(vec![
            (AttachmentPoint::Color(0), tex(0, 0)),
            (AttachmentPoint::Color(1), tex(1, 0)),
        ]),
        texture_fbo(1, 0),
    ];
    let blue = [0.0, 0.0, 1.0, 1.0];
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        clear(Some(blue), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(1)]),
        clear(Some([1.0; 4]), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
    ];
    s.commands.extend(read_color(ColorBuffer::Attachment(0)));
    let anything = [17.0, 99.0, 201.0, 3.0];
    let spec = predict(&s, Model::GL_SPEC);
    let plane = &spec.readbacks[0].plane;
    assert!(plane.texel(1, 2).is_exact() && plane.texel(1, 2).admits(&[255.0; 4], 4));
    let above = plane.texel(1, 6);
    assert!(above.admits(&anything, 4), "{above:?}");
    assert!(above.rules.contains(Rule::UndefinedContents), "{above:?}");
    let llvmpipe = predict(&s, Model::profile(Driver::Llvmpipe));
    let t = llvmpipe.readbacks[0].plane.texel(1, 6);
    assert!(
        t.is_exact() && t.admits(&[0.0, 0.0, 255.0, 255.0], 4),
        "{t:?}"
    );
}

#[test]
fn a_depth_or_stencil_blit_between_different_formats_is_invalid_operation() {
    // GL 4.6 §18.3.1: depth (stencil) formats of the read and draw buffers must match when
    // the mask names depth (stencil). D24S8 -> D32F_S8 differs in both; D24S8 -> D24S8 not.
    use umbra_cases::conformance::kit::*;
    use umbra_cases::ir::{
        Attachment, AttachmentPoint, Blit, BlitMask, Command, Diagnostic, FramebufferRef, GlError,
    };
    let blit_between = |to: Format, depth: bool, stencil: bool| {
        let mut s = test_scene(4, 4, vec![]);
        s.renderbuffers = vec![
            renderbuffer(Format::Depth24Stencil8, 4, 4),
            renderbuffer(to, 4, 4),
        ];
        s.framebuffers = (0..2)
            .map(|r| {
                fbo(vec![(
                    AttachmentPoint::DepthStencil,
                    Attachment::Renderbuffer(r),
                )])
            })
            .collect();
        s.commands = vec![
            Command::BindReadFramebuffer(FramebufferRef::Fbo(0)),
            Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
            Command::Blit(Blit {
                src: [0, 0, 4, 4],
                dst: [0, 0, 4, 4],
                mask: BlitMask {
                    color: false,
                    depth,
                    stencil,
                },
                filter: Filter::Nearest,
            }),
        ];
        predict(&s, Model::GL_SPEC).diagnostics_of(2)
    };
    let invalid = vec![vec![Diagnostic::Error(GlError::InvalidOperation)]];
    assert_eq!(blit_between(Format::Depth32fStencil8, true, false), invalid);
    assert_eq!(blit_between(Format::Depth32fStencil8, false, true), invalid);
    assert_eq!(
        blit_between(Format::Depth24Stencil8, true, true),
        vec![vec![]]
    );
}
