//! Blits and framebuffer sizes (GL 4.6 §9.4.2: a framebuffer whose attachments differ in size
//! is their intersection) and blits within one buffer (§18.3.1: overlapping rectangles give an
//! undefined result). Planes are 4x1 ramps, red 10, 20, 30, 40; untouched texels hold 238.

use umbra_cases::conformance::{blit_frames, kit};
use umbra_cases::ir::{ColorBuffer, Command, Filter, Format, FramebufferRef, Rect};
use umbra_oracle::blit::{
    blit_framed, inside, overlap_read, rects_overlap, Axis, Frame, Overlap, OverlapRead,
};
use umbra_oracle::lint::LintKind;
use umbra_oracle::range::{Range, Rgba};
use umbra_oracle::rule::Rule;
use umbra_oracle::store::{Aspect, Plane, Texel};
use umbra_oracle::transform::Rows;
use umbra_oracle::{explain, predict, Driver, Model};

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
        overlap: None,
        top_down: (false, false),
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
        overlap: None,
        top_down: (false, false),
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
        overlap: Some(Overlap {
            rows: Rows::BottomUp,
            rows_contiguous: Some(false),
            copyable: true,
        }),
        top_down: (false, false),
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

/// The pattern's 0/1 colour at `(x, y)` in UNORM8 (blit_frames.rs).
fn pattern_rgba8(x: u32, y: u32) -> [f64; 4] {
    let k = (5 * x + 3 * y) % 7 + 1;
    let c = [0, 1, 2].map(|b| ((k >> b) & 1) as f64 * 255.0);
    [c[0], c[1], c[2], 255.0]
}

/// GL 4.6 §18.3.1: "the result of the blit operation" is undefined, not only the buffer that
/// overlaps: draw buffer 0 (texture 1) is written first, from the untouched source, and spec
/// mode still admits anything there. The drivers copy it (the profile's shifted pattern).
#[test]
fn an_overlapping_blit_leaves_every_draw_buffer_undefined_in_spec_mode() {
    let s = family_scene("blit-overlapping-itself-every-draw-buffer-undefined");
    let spec = predict(&s, Model::GL_SPEC);
    let plane = &spec.readbacks[0].plane;
    let anything = [123.0, 45.0, 6.0, 7.0];
    for y in 0..8 {
        for x in 0..2 {
            let t = plane.texel(x, y);
            assert!(
                t.is_exact() && t.admits(&[0.0, 0.0, 255.0, 255.0], 4),
                "{t:?}"
            );
        }
        for x in 2..8 {
            let t = plane.texel(x, y);
            assert!(t.rules.contains(Rule::BlitOverlap), "({x}, {y}) {t:?}");
            assert!(t.admits(&anything, 4), "({x}, {y}) {t:?}");
        }
    }
    // The trace of texture 1's pixel says why it is open; texture 0's, that it overlaps.
    let traced = explain(&s, Model::GL_SPEC, 4, 4);
    let text: Vec<&str> = traced.trace.iter().map(|e| e.text.as_str()).collect();
    let blit_to = |image: &str| -> Vec<&str> {
        let to = format!("to {image} (Rgba8)");
        text.iter().copied().filter(|t| t.contains(&to)).collect()
    };
    let (other, itself) = (blit_to("texture 1 level 0"), blit_to("texture 0 level 0"));
    assert!(!other.is_empty() && !itself.is_empty(), "{text:?}");
    assert!(
        other
            .iter()
            .all(|t| t.contains("; overlapping itself in another buffer: undefined")),
        "{other:?}"
    );
    assert!(
        itself
            .iter()
            .all(|t| t.contains("; overlapping itself: undefined")),
        "{itself:?}"
    );
    let llvmpipe = predict(&s, Model::profile(Driver::Llvmpipe));
    let copied = &llvmpipe.readbacks[0].plane;
    for y in 0..8 {
        for x in 2..8 {
            let t = copied.texel(x, y);
            assert!(t.is_exact(), "{t:?}");
            assert!(t.admits(&pattern_rgba8(x - 2, y), 4), "({x}, {y}) {t:?}");
        }
    }
}

#[test]
fn profiles_copy_an_overlapping_blit_first() {
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    let shift = predict(
        &family_scene("blit-overlapping-itself-shift-right-2"),
        llvmpipe,
    );
    let shifted = &shift.readbacks[0].plane;
    // Pixel x + 2 holds what pixel x held before the blit.
    for y in 0..8 {
        for x in 0..6 {
            let t = shifted.texel(x + 2, y);
            assert!(t.is_exact(), "{t:?}");
            assert!(t.admits(&pattern_rgba8(x, y), 4), "({x}, {y}) {t:?}");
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

/// A `w` x `h` RGBA8 plane whose texel (x, y) has red 10 x + 100 y + 1.
fn numbered(w: u32, h: u32) -> Plane {
    let mut p = Plane::filled(Format::Rgba8, Aspect::Color, w, h, rgba8(0.0));
    for y in 0..h {
        for x in 0..w {
            *p.texel_mut(x, y) = Texel::exact(rgba8((10 * x + 100 * y + 1) as f64));
        }
    }
    p
}

/// Blits `src` to `dst` within a `numbered(w, h)` plane under `model`, the buffer kept as `o`
/// says; each texel's red, `None` where it is open.
fn within_one_buffer(
    model: Model,
    (w, h): (u32, u32),
    src: [i32; 4],
    dst: [i32; 4],
    filter: Filter,
    o: Overlap,
) -> (Vec<Vec<Option<f64>>>, umbra_oracle::rule::Rules) {
    let frame = Frame {
        read: (w, h),
        source: (w, h),
        draw: (w, h),
        overlap: Some(o),
        top_down: (false, false),
    };
    let mut p = numbered(w, h);
    let before = p.clone();
    let rules = blit_framed(model, &before, src, &mut p, dst, filter, None, frame);
    let reds = (0..h)
        .map(|y| {
            (0..w)
                .map(|x| p.texel(x, y).is_exact().then(|| p.texel(x, y).hull()[0].lo))
                .collect()
        })
        .collect();
    (reds, rules)
}

fn column_reds(reds: &[Vec<Option<f64>>]) -> Vec<Option<f64>> {
    reds.iter().map(|row| row[0]).collect()
}

const COPY: Overlap = Overlap {
    rows: Rows::BottomUp,
    rows_contiguous: Some(false),
    copyable: true,
};

/// A 1x4 column, red 1, 101, 201, 301 from the bottom row, one row up (rows 0..3 to 1..4) or
/// down (1..4 to 0..3).
fn column_shift(model: Model, up: bool, o: Overlap, filter: Filter) -> Vec<Option<f64>> {
    let (src, dst) = if up {
        ([0, 0, 1, 3], [0, 1, 1, 4])
    } else {
        ([0, 1, 1, 4], [0, 0, 1, 3])
    };
    column_reds(&within_one_buffer(model, (1, 4), src, dst, filter, o).0)
}

#[test]
fn a_copy_within_one_buffer_goes_row_by_row_in_memory_order() {
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    let near = Filter::Nearest;
    let ex = |v: [f64; 4]| v.map(Some).to_vec();
    // Bottom row first: going up, each row reads the row below it, already written.
    assert_eq!(
        column_shift(llvmpipe, true, COPY, near),
        ex([1.0, 1.0, 1.0, 1.0])
    );
    assert_eq!(
        column_shift(llvmpipe, false, COPY, near),
        ex([101.0, 201.0, 301.0, 301.0])
    );
    // Top row first (a window buffer): going down, each row reads the row above it.
    let top_down = Overlap {
        rows: Rows::TopDown { height: 4 },
        ..COPY
    };
    assert_eq!(
        column_shift(llvmpipe, true, top_down, near),
        ex([1.0, 1.0, 101.0, 201.0])
    );
    assert_eq!(
        column_shift(llvmpipe, false, top_down, near),
        ex([301.0, 301.0, 301.0, 301.0])
    );
    // Whole rows lying end to end move at once: every row reads the source as it was.
    let contiguous = Overlap {
        rows_contiguous: Some(true),
        ..COPY
    };
    let softpipe = Model::profile(Driver::Softpipe);
    for model in [llvmpipe, softpipe] {
        assert_eq!(
            column_shift(model, true, contiguous, near),
            ex([1.0, 1.0, 101.0, 201.0])
        );
        assert_eq!(
            column_shift(model, false, contiguous, near),
            ex([101.0, 201.0, 301.0, 301.0])
        );
    }
}

#[test]
fn rows_end_to_end_move_at_once_only_when_the_blit_takes_whole_rows() {
    // A 3x4 plane, x 0..2 y 0..3 to x 1..3 y 1..4: (x, y) takes (x - 1, y - 1), bottom row
    // first. (2, 2) reads (1, 1), which row 1 wrote from (0, 0): 1, where the source as it was
    // held 111; (2, 3) reads (1, 2), written from (0, 1): 101, not 211.
    let contiguous = Overlap {
        rows_contiguous: Some(true),
        ..COPY
    };
    let model = Model::profile(Driver::Llvmpipe);
    let (reds, _) = within_one_buffer(
        model,
        (3, 4),
        [0, 0, 2, 3],
        [1, 1, 3, 4],
        Filter::Nearest,
        contiguous,
    );
    assert_eq!(reds[1][1..], [Some(1.0), Some(11.0)]);
    assert_eq!(reds[2][1..], [Some(101.0), Some(1.0)]);
    assert_eq!(reds[3][1..], [Some(201.0), Some(101.0)]);
    assert_eq!(
        reds[0],
        [Some(1.0), Some(11.0), Some(21.0)],
        "below the destination"
    );
}

#[test]
fn an_overlapping_blit_mesa_cannot_copy_is_a_draw() {
    let near = Filter::Nearest;
    let drawn = Overlap {
        copyable: false,
        ..COPY
    };
    // softpipe's draw reads the source as it was.
    let softpipe = Model::profile(Driver::Softpipe);
    let ex = [1.0, 1.0, 101.0, 201.0].map(Some).to_vec();
    assert_eq!(column_shift(softpipe, true, drawn, near), ex);
    // llvmpipe and zink read texels their draw has written, in an order not modelled: their
    // profiles predict the source as it was too (a profile is exact), and the trace says so.
    for d in [Driver::Llvmpipe, Driver::Zink] {
        for (o, filter) in [(drawn, near), (COPY, Filter::Linear)] {
            let (read, (reds, rules)) = (
                overlap_read(
                    Model::profile(d),
                    o,
                    Axis::new(0, 1, 0, 1),
                    Axis::new(0, 3, 1, 4),
                    filter,
                    1,
                ),
                within_one_buffer(
                    Model::profile(d),
                    (1, 4),
                    [0, 0, 1, 3],
                    [0, 1, 1, 4],
                    filter,
                    o,
                ),
            );
            assert_eq!(read, OverlapRead::NotModelled, "{d:?} {filter:?}");
            assert!(read.describe(Rows::BottomUp).contains("not modelled"));
            assert!(
                !rules.contains(Rule::Unmodelled),
                "{d:?} {filter:?}: {rules:?}"
            );
            assert_eq!(column_reds(&reds), ex, "{d:?} {filter:?}");
        }
    }
    // A mirrored blit is no copy either: rows 2, 1, 0 as they were into rows 1, 2, 3.
    let (reds, _) = within_one_buffer(
        Model::profile(Driver::Llvmpipe),
        (1, 4),
        [0, 3, 1, 0],
        [0, 1, 1, 4],
        near,
        COPY,
    );
    assert_eq!(
        column_reds(&reds),
        [1.0, 201.0, 101.0, 1.0].map(Some).to_vec()
    );
}

#[test]
fn scaling_or_mirroring_either_axis_alone_makes_an_overlapping_blit_a_draw() {
    // Mesa copies only an unscaled, unmirrored NEAREST blit; one axis scaled (2 -> 4) or
    // mirrored (1 -> 0 reversed) and the other plain is drawn: llvmpipe's draw is not
    // modelled, softpipe's reads the source as it was. Both axes plain: the copy.
    let plain = Axis::new(0, 4, 0, 4);
    let (scaled, mirrored) = (Axis::new(0, 2, 0, 4), Axis::new(0, 4, 4, 0));
    let read = |d: Driver, ax: Axis, ay: Axis| {
        overlap_read(Model::profile(d), COPY, ax, ay, Filter::Nearest, 4)
    };
    for (ax, ay) in [
        (scaled, plain),
        (plain, scaled),
        (mirrored, plain),
        (plain, mirrored),
    ] {
        assert_eq!(
            read(Driver::Llvmpipe, ax, ay),
            OverlapRead::NotModelled,
            "{ax:?} {ay:?}"
        );
        assert_eq!(
            read(Driver::Softpipe, ax, ay),
            OverlapRead::Snapshot,
            "{ax:?} {ay:?}"
        );
    }
    // Whole rows of a layout with row padding (COPY's): row by row in memory order.
    let copy = read(Driver::Llvmpipe, plain, plain);
    assert_eq!(copy, OverlapRead::RowsInMemoryOrder);
    // The wgpu stacks run no blit within one image: their profiles read it as it was.
    assert_eq!(read(Driver::Lavapipe, plain, plain), OverlapRead::Snapshot);
    assert_eq!(read(Driver::Lavapipe, scaled, plain), OverlapRead::Snapshot);
}

#[test]
fn whole_rows_of_an_unknown_layout_are_not_modelled() {
    let unknown = Overlap {
        rows_contiguous: None,
        ..COPY
    };
    let model = Model::profile(Driver::Llvmpipe);
    let (ax, ay) = (Axis::new(0, 1, 0, 1), Axis::new(0, 3, 1, 4));
    let read = overlap_read(model, unknown, ax, ay, Filter::Nearest, 1);
    assert_eq!(read, OverlapRead::NotModelled);
    let (reds, _) = within_one_buffer(
        model,
        (1, 4),
        [0, 0, 1, 3],
        [0, 1, 1, 4],
        Filter::Nearest,
        unknown,
    );
    assert_eq!(
        column_reds(&reds),
        [1.0, 1.0, 101.0, 201.0].map(Some).to_vec()
    );
}

#[test]
fn a_rectangle_is_inside_a_buffer_and_scissor_when_every_pixel_is() {
    let s = Rect {
        x: 1,
        y: 1,
        width: 2,
        height: 2,
    };
    assert!(inside([0, 0, 4, 4], (4, 4), None));
    assert!(inside([4, 4, 0, 0], (4, 4), None), "either order");
    assert!(!inside([0, -1, 4, 3], (4, 4), None));
    assert!(!inside([0, 0, 5, 4], (4, 4), None));
    assert!(!inside([0, 0, 4, 5], (4, 4), None));
    assert!(!inside([-1, 0, 3, 4], (4, 4), None));
    assert!(inside([1, 1, 3, 3], (4, 4), Some(s)));
    assert!(!inside([0, 1, 3, 3], (4, 4), Some(s)));
    assert!(!inside([1, 0, 3, 3], (4, 4), Some(s)));
    assert!(!inside([1, 1, 4, 3], (4, 4), Some(s)));
    assert!(!inside([1, 1, 3, 4], (4, 4), Some(s)));
}

/// The corpus scene, predicted by each GL profile: the values its notes give, measured.
#[test]
fn the_measured_overlap_scene_reads_as_measured() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../cases/corpus/measured-blit-overlap-rows-in-memory-order.ron");
    let scene = umbra_cases::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let column = |p: &umbra_oracle::Prediction, k: usize| -> Vec<f64> {
        let plane = &p.readbacks[k].plane;
        (0..4).map(|y| plane.texel(0, y).hull()[0].lo).collect()
    };
    let snapshot_up = vec![51.0, 51.0, 102.0, 153.0];
    let down = vec![102.0, 153.0, 204.0, 204.0];
    for d in [Driver::Llvmpipe, Driver::Softpipe, Driver::Zink] {
        let p = predict(&scene, Model::profile(d));
        assert_eq!(p.readbacks.len(), 6, "{d:?}");
        // The window buffer, top row first.
        assert_eq!(column(&p, 0), snapshot_up, "{d:?}");
        assert_eq!(column(&p, 1), vec![204.0; 4], "{d:?}");
        // The texture and the renderbuffer, bottom row first: softpipe's 4-byte rows lie end
        // to end and move at once.
        let up = if d == Driver::Softpipe {
            snapshot_up.clone()
        } else {
            vec![51.0; 4]
        };
        for k in [2, 4] {
            assert_eq!(column(&p, k), up, "{d:?} read-back {k}");
            assert_eq!(column(&p, k + 1), down, "{d:?} read-back {k}");
        }
    }
}

/// The second corpus scene: whole rows, and a blit Mesa clips and draws.
#[test]
fn the_measured_whole_rows_scene_reads_as_measured() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../cases/corpus/measured-blit-overlap-whole-rows-and-clipped.ron");
    let scene = umbra_cases::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let column = |p: &umbra_oracle::Prediction, k: usize, x: u32| -> Vec<Option<f64>> {
        let plane = &p.readbacks[k].plane;
        (0..3)
            .map(|y| {
                let t = plane.texel(x, y);
                t.is_exact().then(|| t.hull()[0].lo)
            })
            .collect()
    };
    let ex = |v: [f64; 3]| v.map(Some).to_vec();
    for d in [Driver::Llvmpipe, Driver::Softpipe, Driver::Zink] {
        let p = predict(&scene, Model::profile(d));
        assert_eq!(p.readbacks.len(), 4, "{d:?}");
        assert_eq!(
            column(&p, 0, 15),
            ex([51.0, 51.0, 153.0]),
            "{d:?} 16-wide texture"
        );
        let (texture8, window) = match d {
            Driver::Softpipe => (ex([51.0, 51.0, 153.0]), ex([153.0, 255.0, 255.0])),
            Driver::Zink => (ex([51.0, 51.0, 51.0]), ex([153.0, 255.0, 255.0])),
            _ => (ex([51.0, 51.0, 51.0]), ex([255.0, 255.0, 255.0])),
        };
        assert_eq!(column(&p, 1, 7), texture8, "{d:?} 8-wide texture");
        assert_eq!(column(&p, 2, 0), window, "{d:?} window");
        // Drawn: every profile predicts the source as it was, as all three gave here.
        assert_eq!(column(&p, 3, 0), ex([153.0, 255.0, 255.0]), "{d:?} clipped");
    }
}

/// A 1x4 column of `format` at `point` (four depths and stencil values, one per row), blitted
/// from `src` to `dst` within itself under the llvmpipe profile with `mask` (depth, stencil);
/// `read` read back before and after.
fn column_blit(
    format: umbra_cases::ir::Format,
    point: umbra_cases::ir::AttachmentPoint,
    (depth, stencil): (bool, bool),
    (src, dst): ([i32; 4], [i32; 4]),
    read: umbra_cases::ir::ReadBuffer,
) -> (Vec<Option<f64>>, Vec<Option<f64>>) {
    use umbra_cases::conformance::kit::{clear, fbo, renderbuffer, scissor, test_scene};
    use umbra_cases::ir::*;
    let mut s = test_scene(1, 4, vec![]);
    s.renderbuffers = vec![renderbuffer(format, 1, 4)];
    s.framebuffers = vec![fbo(vec![(point, Attachment::Renderbuffer(0))])];
    s.commands = vec![Command::BindFramebuffer(FramebufferRef::Fbo(0))];
    for y in 0..4 {
        s.commands.push(scissor(0, y, 1, y + 1));
        s.commands
            .push(clear(None, Some(0.2 * (y + 1) as f32), Some(y + 1)));
    }
    s.commands.extend([
        Command::Scissor(None),
        Command::ReadBack(read),
        Command::Blit(Blit {
            src,
            dst,
            mask: BlitMask {
                color: false,
                depth,
                stencil,
            },
            filter: Filter::Nearest,
        }),
        Command::ReadBack(read),
    ]);
    let p = predict(&s, Model::profile(Driver::Llvmpipe));
    assert_eq!(p.readbacks.len(), 2, "{format:?} complete on llvmpipe");
    let column = |k: usize| -> Vec<Option<f64>> {
        (0..4)
            .map(|y| {
                let t = p.readbacks[k].plane.texel(0, y);
                t.is_exact().then(|| t.hull()[0].lo)
            })
            .collect()
    };
    (column(0), column(1))
}

const UP: ([i32; 4], [i32; 4]) = ([0, 0, 1, 3], [0, 1, 1, 4]);

/// Mesa copies a depth/stencil blit only when its mask holds every aspect of the format, and
/// only when it needs no clipping (`Executor::overlap`'s `copyable`): then row by row from the
/// bottom (llvmpipe's rows are padded), each reading the row below as already written, so the
/// bottom value four times. Otherwise it is a draw, predicted as reading the column as it was.
#[test]
fn a_depth_blit_within_one_buffer_is_a_copy_only_with_every_aspect() {
    use umbra_cases::ir::{AttachmentPoint::*, Format::*, ReadBuffer};
    let (before, copied) = column_blit(
        Depth24Stencil8,
        DepthStencil,
        (true, true),
        UP,
        ReadBuffer::Depth,
    );
    assert!(
        before.windows(2).all(|w| w[0] < w[1]),
        "four depths: {before:?}"
    );
    assert_eq!(copied, vec![before[0]; 4], "{before:?}");
    let snapshot = |b: &[Option<f64>]| vec![b[0], b[0], b[1], b[2]];
    let (before, drawn) = column_blit(
        Depth24Stencil8,
        DepthStencil,
        (true, false),
        UP,
        ReadBuffer::Depth,
    );
    assert_eq!(drawn, snapshot(&before), "depth alone of D24S8");
    // A format with no stencil needs only depth in the mask.
    let (before, copied) = column_blit(Depth32f, Depth, (true, false), UP, ReadBuffer::Depth);
    assert_eq!(copied, vec![before[0]; 4], "D32F {before:?}");
    // A format with no depth needs only stencil.
    let (before, copied) = column_blit(Stencil8, Stencil, (false, true), UP, ReadBuffer::Stencil);
    assert!(
        before.windows(2).all(|w| w[0] < w[1]),
        "four stencil values: {before:?}"
    );
    assert_eq!(copied, vec![before[0]; 4], "S8 {before:?}");
    // A source that reaches outside the buffer (row -1) is clipped, so drawn: rows 1..3 read
    // rows 0..2 as they were.
    let (before, drawn) = column_blit(
        Depth32f,
        Depth,
        (true, false),
        ([0, -1, 1, 3], [0, 0, 1, 4]),
        ReadBuffer::Depth,
    );
    assert_eq!(
        drawn[1..],
        snapshot(&before)[1..],
        "clipped source {before:?}"
    );
}

/// The explain text of `dst`'s first pixel after a colour blit from x 0..2 on a 4x1 buffer:
/// within the default framebuffer, or (`across`) from a texture's framebuffer into it.
fn blit_trace(dst: [i32; 4], across: bool) -> String {
    let blit = kit::color_blit([0, 0, 2, 1], dst, Filter::Nearest);
    let mut commands = vec![kit::clear(Some([0.5; 4]), None, None)];
    if across {
        commands.insert(0, Command::BindFramebuffer(FramebufferRef::Fbo(0)));
        commands.push(Command::BindDrawFramebuffer(FramebufferRef::Default));
    }
    commands.push(blit);
    commands.push(Command::BindFramebuffer(FramebufferRef::Default));
    commands.extend(kit::read_color(ColorBuffer::Back));
    let mut s = kit::test_scene(4, 1, commands);
    s.textures.push(kit::texture(Format::Rgba8, 4, 1, 1));
    s.framebuffers.push(kit::texture_fbo(0, 0));
    let p = explain(&s, Model::profile(Driver::Llvmpipe), dst[0] as u32, 0);
    let text: Vec<&str> = p.trace.iter().map(|e| e.text.as_str()).collect();
    assert!(
        text.iter().any(|t| t.contains("blit Nearest Color")),
        "{text:?}"
    );
    text.join("\n")
}

#[test]
fn a_blit_is_traced_as_overlapping_itself_only_within_one_image() {
    // Within one buffer, x 0..2 to 1..3 overlap: the trace says how the driver reads it.
    assert!(blit_trace([1, 0, 3, 1], false).contains("overlapping itself"));
    // The same rectangles from another image, or apart within one buffer, overlap nothing.
    assert!(!blit_trace([1, 0, 3, 1], true).contains("overlapping itself"));
    assert!(!blit_trace([2, 0, 4, 1], false).contains("overlapping itself"));
}

#[test]
fn a_blit_is_traced_as_a_copy_only_when_scaled_on_neither_axis() {
    // GL 4.6 §18.3.1: equal dimensions apply no filter. x 0..2 to 2..4 is a copy; to 0..4 it is
    // scaled on x alone, which the trace must not call a copy.
    let copied = blit_trace([2, 0, 4, 1], true);
    assert!(copied.contains("same size (copied)"), "{copied}");
    let scaled = blit_trace([0, 0, 4, 1], true);
    assert!(
        scaled.contains(", scaled") && !scaled.contains("copied"),
        "{scaled}"
    );
}
