//! Framebuffer completeness (GL 4.6 §9.4) and what commands do on an incomplete framebuffer.

use umbra_cases::conformance::kit::{fbo, flat, full_viewport, renderbuffer, test_scene};
use umbra_cases::ir::*;
use umbra_oracle::completeness::status;
use umbra_oracle::range::Range;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Driver, Model};

fn with_fbo(renderbuffers: Vec<Format>, attachments: Vec<(AttachmentPoint, u32)>) -> Scene {
    let mut s = test_scene(4, 4, vec![]);
    s.renderbuffers = renderbuffers
        .into_iter()
        .map(|format| renderbuffer(format, 4, 4))
        .collect();
    s.framebuffers = vec![fbo(attachments
        .into_iter()
        .map(|(p, r)| (p, Attachment::Renderbuffer(r)))
        .collect())];
    s
}

use AttachmentPoint::*;
use FramebufferStatus::*;

#[test]
fn statuses_by_rule() {
    let fbo = FramebufferRef::Fbo(0);
    let spec = Model::GL_SPEC;
    // §9.4.2: no image attached.
    assert_eq!(
        status(spec, &with_fbo(vec![], vec![]), fbo),
        vec![IncompleteMissingAttachment]
    );
    // §9.4.1: a depth format at a colour attachment point, a colour format at DEPTH.
    let s = with_fbo(vec![Format::Depth24Stencil8], vec![(Color(0), 0)]);
    assert_eq!(status(spec, &s, fbo), vec![IncompleteAttachment]);
    let s = with_fbo(vec![Format::Rgba8], vec![(Depth, 0)]);
    assert_eq!(status(spec, &s, fbo), vec![IncompleteAttachment]);
    // DEPTH_STENCIL needs both components.
    let s = with_fbo(vec![Format::Depth32f], vec![(DepthStencil, 0)]);
    assert_eq!(status(spec, &s, fbo), vec![IncompleteAttachment]);
    // Required formats: complete everywhere.
    let s = with_fbo(
        vec![Format::Rgba8, Format::Rgba32f, Format::Depth24Stencil8],
        vec![(Color(0), 0), (Color(1), 1), (DepthStencil, 2)],
    );
    assert_eq!(status(spec, &s, fbo), vec![Complete]);
    assert_eq!(
        status(Model::profile(Driver::Llvmpipe), &s, fbo),
        vec![Complete]
    );
    // §9.4.2: separate depth and stencil images need not be supported; Mesa refuses them.
    let s = with_fbo(
        vec![Format::Depth32f, Format::Stencil8],
        vec![(Depth, 0), (Stencil, 1)],
    );
    assert_eq!(status(spec, &s, fbo), vec![Complete, Unsupported]);
    assert_eq!(
        status(Model::profile(Driver::Llvmpipe), &s, fbo),
        vec![Unsupported]
    );
    // Either alone is enough: separate images that both have depth, a stencil-only image.
    let s = with_fbo(
        vec![Format::Depth32f, Format::Depth24Stencil8],
        vec![(Depth, 0), (Stencil, 1)],
    );
    assert_eq!(status(spec, &s, fbo), vec![Complete, Unsupported]);
    let s = with_fbo(vec![Format::Stencil8], vec![(Stencil, 0)]);
    assert_eq!(status(spec, &s, fbo), vec![Complete, Unsupported]);
    // RGB32F is not a required colour-renderable format (GL 4.6 Table 8.12).
    let s = with_fbo(vec![Format::Rgb32f], vec![(Color(0), 0)]);
    assert_eq!(
        status(spec, &s, fbo),
        vec![Complete, IncompleteAttachment, Unsupported]
    );
    assert_eq!(
        status(Model::profile(Driver::Llvmpipe), &s, fbo),
        vec![Complete]
    );
    // The default framebuffer is always complete.
    assert_eq!(status(spec, &s, FramebufferRef::Default), vec![Complete]);
}

#[test]
fn binding_reports_the_status_and_drawing_raises_invalid_framebuffer_operation() {
    let mut s = with_fbo(vec![Format::Depth24Stencil8], vec![(Color(0), 0)]);
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::Clear(Clear {
            color: Some([1.0; 4]),
            ..Clear::default()
        }),
        flat(full_viewport(0.5), [1.0; 4]),
        Command::ReadBack(ReadBuffer::Color),
    ];
    let p = predict(&s, Model::GL_SPEC);
    assert_eq!(
        p.diagnostics_of(0),
        vec![vec![
            Diagnostic::DrawFramebufferStatus(IncompleteAttachment),
            Diagnostic::ReadFramebufferStatus(IncompleteAttachment)
        ]]
    );
    let invalid = vec![vec![Diagnostic::Error(
        GlError::InvalidFramebufferOperation,
    )]];
    assert_eq!(p.diagnostics_of(1), invalid);
    assert_eq!(p.diagnostics_of(2), invalid);
    assert_eq!(p.diagnostics_of(3), invalid, "glReadPixels too");
    assert!(p.readbacks.is_empty());
    assert!(
        p.lints.iter().any(|l| l.to_string().contains("incomplete")),
        "{:?}",
        p.lints
    );
}

#[test]
fn invalid_draw_and_read_buffers_raise_errors() {
    let mut s = with_fbo(vec![Format::Rgba8], vec![(Color(0), 0)]);
    s.commands = vec![
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0)]),
        Command::ReadBuffer(ColorBuffer::Attachment(1)),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::DrawBuffers(vec![ColorBuffer::Back]),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(0)]),
        Command::ReadBuffer(ColorBuffer::Back),
        Command::ReadBuffer(ColorBuffer::Attachment(3)),
        Command::ReadBack(ReadBuffer::Color),
    ];
    let p = predict(&s, Model::GL_SPEC);
    let op = vec![Diagnostic::Error(GlError::InvalidOperation)];
    let op_or_enum = vec![op.clone(), vec![Diagnostic::Error(GlError::InvalidEnum)]];
    assert_eq!(
        p.diagnostics_of(0),
        op_or_enum,
        "COLOR_ATTACHMENT0 on the default framebuffer"
    );
    assert_eq!(p.diagnostics_of(1), vec![op.clone()]);
    assert_eq!(p.diagnostics_of(2), vec![vec![]]);
    assert_eq!(
        p.diagnostics_of(3),
        op_or_enum,
        "BACK on a framebuffer object"
    );
    assert_eq!(p.diagnostics_of(4), op_or_enum, "the same attachment twice");
    assert_eq!(p.diagnostics_of(5), vec![op.clone()]);
    // COLOR_ATTACHMENT3 is a valid read buffer with nothing attached: the read fails.
    assert_eq!(p.diagnostics_of(6), vec![vec![]]);
    assert_eq!(p.diagnostics_of(7), vec![op]);
}

#[test]
fn a_profile_refuses_only_the_optional_formats_its_driver_does_not_render() {
    let fbo = FramebufferRef::Fbo(0);
    // docs/drivers.md, "Completeness": lavapipe has no RGB32F attachment; the GL drivers do.
    let rgb32f = with_fbo(vec![Format::Rgb32f], vec![(Color(0), 0)]);
    let lavapipe = Model::profile(Driver::Lavapipe);
    assert_eq!(status(lavapipe, &rgb32f, fbo), vec![IncompleteAttachment]);
    for d in [Driver::Llvmpipe, Driver::Softpipe, Driver::Zink] {
        assert_eq!(
            status(Model::profile(d), &rgb32f, fbo),
            vec![Complete],
            "{d:?}"
        );
    }
    // RGBA8_SNORM is optional too (Table 8.12) and every modelled driver renders to it.
    let snorm = with_fbo(vec![Format::Rgba8Snorm], vec![(Color(0), 0)]);
    assert_eq!(
        status(Model::GL_SPEC, &snorm, fbo),
        vec![Complete, IncompleteAttachment, Unsupported]
    );
    for d in [
        Driver::Llvmpipe,
        Driver::Softpipe,
        Driver::Zink,
        Driver::Lavapipe,
    ] {
        assert_eq!(
            status(Model::profile(d), &snorm, fbo),
            vec![Complete],
            "{d:?}"
        );
    }
}

#[test]
fn unsupported_by_driver_names_the_framebuffers_the_spec_allows_and_the_driver_refuses() {
    use umbra_oracle::completeness::unsupported_by_driver;
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    let separate = with_fbo(
        vec![Format::Depth32f, Format::Stencil8],
        vec![(Depth, 0), (Stencil, 1)],
    );
    assert_eq!(unsupported_by_driver(llvmpipe, &separate), vec![0]);
    // Spec mode refuses nothing it allows.
    assert_eq!(
        unsupported_by_driver(Model::GL_SPEC, &separate),
        Vec::<u32>::new()
    );
    let rgb32f = with_fbo(vec![Format::Rgb32f], vec![(Color(0), 0)]);
    assert_eq!(
        unsupported_by_driver(Model::profile(Driver::Lavapipe), &rgb32f),
        vec![0]
    );
    assert_eq!(unsupported_by_driver(llvmpipe, &rgb32f), Vec::<u32>::new());
    // Complete on the driver, or incomplete under the spec too: not the driver's limit.
    let complete = with_fbo(vec![Format::Rgba8], vec![(Color(0), 0)]);
    assert_eq!(
        unsupported_by_driver(llvmpipe, &complete),
        Vec::<u32>::new()
    );
    let wrong_point = with_fbo(vec![Format::Rgba8], vec![(Depth, 0)]);
    assert_eq!(
        unsupported_by_driver(llvmpipe, &wrong_point),
        Vec::<u32>::new()
    );
}

#[test]
fn the_default_framebuffer_takes_back_alone_or_none_as_its_draw_buffers() {
    // GL 4.6 §17.4.1: BACK or NONE alone (glDrawBuffer), or only NONEs; BACK in a longer list
    // is an error (INVALID_ENUM for glDrawBuffers, INVALID_OPERATION for glDrawBuffer).
    let s = test_scene(
        4,
        4,
        vec![
            Command::DrawBuffers(vec![ColorBuffer::Back]),
            Command::DrawBuffers(vec![ColorBuffer::None]),
            Command::DrawBuffers(vec![ColorBuffer::None, ColorBuffer::None]),
            Command::DrawBuffers(vec![ColorBuffer::Back, ColorBuffer::None]),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    for i in 0..3 {
        assert_eq!(p.diagnostics_of(i), vec![vec![]], "command {i}");
    }
    assert_eq!(
        p.diagnostics_of(3),
        vec![
            vec![Diagnostic::Error(GlError::InvalidOperation)],
            vec![Diagnostic::Error(GlError::InvalidEnum)]
        ]
    );
}

/// DEPTH D32F (4x2, the others 4x4) then DEPTH_STENCIL D24S8 (`depth_first`), or the other
/// order, cleared to depth 0.3 and stencil 5, both read back; then a red quad over the viewport
/// at depth 0.25 (passing LESS), the colour read back.
fn depth_and_depth_stencil(depth_first: bool) -> Scene {
    let (d32f, d24s8) = ((Depth, 1), (DepthStencil, 2));
    let order = if depth_first {
        [d32f, d24s8]
    } else {
        [d24s8, d32f]
    };
    let mut s = with_fbo(
        vec![Format::Rgba8, Format::Depth32f, Format::Depth24Stencil8],
        [(Color(0), 0)].into_iter().chain(order).collect(),
    );
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::Clear(Clear {
            depth: Some(0.3),
            stencil: Some(5),
            ..Clear::default()
        }),
        Command::ReadBack(ReadBuffer::Depth),
        Command::ReadBack(ReadBuffer::Stencil),
        Command::Depth(DepthState {
            enabled: true,
            ..DepthState::default()
        }),
        flat(full_viewport(0.25), [1.0, 0.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s.renderbuffers[1].height = 2;
    s
}

#[test]
fn a_later_attachment_replaces_what_an_earlier_one_put_at_depth_or_stencil() {
    // GL 4.6 §9.2.7: DEPTH_STENCIL_ATTACHMENT sets both the depth and the stencil point, and a
    // point holds the last image attached to it.
    let fbo = FramebufferRef::Fbo(0);
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    // D32F, then D24S8 at both points: one image, complete everywhere, 4x4 (§9.4.2: the
    // replaced 4x2 image is not attached, so the quad covers every pixel); the depth is stored in
    // 24 bits: fl(0.3) * (2^24 - 1) = 5033164.70, so 5033165 (5033164 too in spec mode,
    // §2.3.5.2's two nearest), never the D32F image's fl(0.3).
    let s = depth_and_depth_stencil(true);
    for model in [Model::GL_SPEC, llvmpipe] {
        assert_eq!(status(model, &s, fbo), vec![Complete], "{model:?}");
        let p = predict(&s, model);
        assert_eq!(p.readbacks.len(), 3, "{model:?}");
        assert_eq!(p.readbacks[0].format, Format::Depth24Stencil8, "{model:?}");
        let depth = p.readbacks[0].plane.texel(0, 0);
        assert!(depth.admits(&[5_033_165.0], 1), "{model:?}: {depth:?}");
        assert!(!depth.admits(&[5_033_166.0], 1), "{model:?}: {depth:?}");
        let stencil = p.readbacks[1].plane.texel(0, 0);
        assert!(stencil.admits(&[5.0], 1), "{model:?}: {stencil:?}");
        let color = &p.readbacks[2].plane;
        for (x, y) in (0..4).flat_map(|y| (0..4).map(move |x| (x, y))) {
            let t = color.texel(x, y);
            let red = [255.0, 0.0, 0.0, 255.0].map(Range::exact);
            assert!(
                t.is_exact() && t.hull() == red,
                "{model:?} ({x},{y}): {t:?}"
            );
        }
    }
    // D24S8 at both points, then D32F at depth: depth and stencil are separate images, which
    // §9.4.2 need not support and Mesa refuses.
    let s = depth_and_depth_stencil(false);
    assert_eq!(status(Model::GL_SPEC, &s, fbo), vec![Complete, Unsupported]);
    assert_eq!(status(llvmpipe, &s, fbo), vec![Unsupported]);
    // Where it is complete, the depth is the D32F image's: fl(0.3) exactly.
    let p = predict(&s, Model::GL_SPEC);
    assert_eq!(p.readbacks[0].format, Format::Depth32f);
    let depth = p.readbacks[0].plane.texel(0, 0);
    assert!(depth.admits(&[0.3f32 as f64], 1), "{depth:?}");
    assert_eq!(p.readbacks[1].format, Format::Depth24Stencil8);
}

/// Renderbuffers 0..3 (RGBA8, D32F, S8) and texture 0 (RGBA8), all 4x4. Framebuffer 0 has
/// separate depth and stencil images (§9.4.2: complete or UNSUPPORTED, implementation-
/// dependent; Mesa refuses it); framebuffer 1 renders into texture 0.
fn maybe_incomplete(color: Attachment, commands: Vec<Command>) -> Scene {
    use umbra_cases::conformance::kit::{tex, texture};
    let mut s = with_fbo(
        vec![Format::Rgba8, Format::Depth32f, Format::Stencil8],
        vec![(Depth, 1), (Stencil, 2)],
    );
    s.framebuffers[0].attachments.insert(0, (Color(0), color));
    s.textures = vec![texture(Format::Rgba8, 4, 4, 1)];
    s.framebuffers.push(fbo(vec![(Color(0), tex(0, 0))]));
    s.commands = commands;
    s
}

fn clear_to(color: [f32; 4]) -> Command {
    Command::Clear(Clear {
        color: Some(color),
        ..Clear::default()
    })
}

const RED: [f64; 4] = [255.0, 0.0, 0.0, 255.0];
const GREEN: [f64; 4] = [0.0, 255.0, 0.0, 255.0];

/// Framebuffer 1 (texture 0) cleared red, framebuffer 0 (may be incomplete) cleared green and
/// blitted into it (command 5), framebuffer 1 read back (command 7).
fn blit_from_maybe_incomplete() -> Scene {
    use umbra_cases::conformance::kit::color_blit;
    let (fbo0, fbo1) = (FramebufferRef::Fbo(0), FramebufferRef::Fbo(1));
    maybe_incomplete(
        Attachment::Renderbuffer(0),
        vec![
            Command::BindFramebuffer(fbo1),
            clear_to([1.0, 0.0, 0.0, 1.0]),
            Command::BindFramebuffer(fbo0),
            clear_to([0.0, 1.0, 0.0, 1.0]),
            Command::BindDrawFramebuffer(fbo1),
            color_blit([0, 0, 4, 4], [0, 0, 4, 4], Filter::Nearest),
            Command::BindReadFramebuffer(fbo1),
            Command::ReadBack(ReadBuffer::Color),
        ],
    )
}

/// `n` framebuffers with separate depth and stencil images (renderbuffers 0 and 1), each
/// complete or not (implementation-dependent); the last also has `last`.
fn undecided_framebuffers(n: u32, last: Vec<(AttachmentPoint, Attachment)>) -> Vec<Framebuffer> {
    (0..n)
        .map(|k| {
            let mut a = vec![
                (Depth, Attachment::Renderbuffer(0)),
                (Stencil, Attachment::Renderbuffer(1)),
            ];
            if k == n - 1 {
                a.extend(last.iter().cloned());
            }
            fbo(a)
        })
        .collect()
}

#[test]
fn a_blit_from_a_framebuffer_that_may_be_incomplete_may_not_happen() {
    let s = blit_from_maybe_incomplete();
    // Spec: framebuffer 1 is complete, so its read-back happens; the blit from framebuffer 0
    // happens only if the implementation calls 0 complete: red or green.
    let p = predict(&s, Model::GL_SPEC);
    let read = &p.readbacks[0];
    assert!(!read.optional);
    for (x, y) in [(0, 0), (3, 3)] {
        let t = read.plane.texel(x, y);
        assert!(t.admits(&RED, 4) && t.admits(&GREEN, 4), "{x},{y}: {t:?}");
        assert!(t.rules.contains(Rule::IncompleteFramebuffer), "{t:?}");
        assert!(!t.admits(&[0.0, 0.0, 0.0, 255.0], 4), "{t:?}");
    }
    // Mesa calls it UNSUPPORTED: the blit fails, framebuffer 1 stays red.
    let p = predict(&s, Model::profile(Driver::Llvmpipe));
    let t = p.readbacks[0].plane.texel(0, 0);
    assert!(t.admits(&RED, 4) && !t.admits(&GREEN, 4), "{t:?}");
}

#[test]
fn a_draw_into_a_texture_a_maybe_incomplete_framebuffer_holds_may_not_happen() {
    use umbra_cases::conformance::kit::{full_viewport_uv, outputs, texture_lookup};
    let (fbo0, fbo1) = (FramebufferRef::Fbo(0), FramebufferRef::Fbo(1));
    let s = maybe_incomplete(
        Attachment::Texture {
            texture: 0,
            level: 0,
        },
        vec![
            Command::BindFramebuffer(fbo1),
            clear_to([1.0, 0.0, 0.0, 1.0]),
            Command::BindFramebuffer(fbo0),
            flat(full_viewport(0.5), [0.0, 1.0, 0.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
            Command::BindFramebuffer(FramebufferRef::Default),
            outputs(
                full_viewport_uv(0.5),
                vec![texture_lookup(0, 0, Filter::Nearest)],
            ),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    // Read through framebuffer 0 itself: only if it is complete, and then the draw happened.
    let own = &p.readbacks[0];
    assert!(own.optional);
    let t = own.plane.texel(1, 1);
    assert!(t.admits(&GREEN, 4) && !t.admits(&RED, 4), "{t:?}");
    // Sampled in the default framebuffer (always complete): red if the draw failed.
    let sampled = &p.readbacks[1];
    assert!(!sampled.optional);
    let t = sampled.plane.texel(1, 1);
    assert!(t.admits(&RED, 4) && t.admits(&GREEN, 4), "{t:?}");
    assert!(!t.admits(&[0.0, 0.0, 255.0, 255.0], 4), "{t:?}");
}

#[test]
fn an_image_only_a_maybe_incomplete_framebuffer_reaches_is_not_widened() {
    // The renderbuffer at framebuffer 0's colour point is read only through framebuffer 0:
    // if that read happens, so did the clear.
    let fbo0 = FramebufferRef::Fbo(0);
    let s = maybe_incomplete(
        Attachment::Renderbuffer(0),
        vec![
            Command::BindFramebuffer(fbo0),
            clear_to([1.0, 0.0, 0.0, 1.0]),
            clear_to([0.0, 1.0, 0.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(2, 2);
    assert!(t.admits(&GREEN, 4) && !t.admits(&RED, 4), "{t:?}");
    assert!(!t.rules.contains(Rule::IncompleteFramebuffer), "{t:?}");
}

#[test]
fn past_the_worlds_decided_a_framebuffer_is_widened_command_by_command() {
    use umbra_cases::conformance::kit::{full_viewport_uv, outputs, tex, texture, texture_lookup};
    use umbra_oracle::worlds::MAX_DECIDED;
    // MAX_DECIDED + 1 framebuffers with separate depth and stencil images, each bound and
    // cleared; the last holds texture 0, cleared red through a complete framebuffer first,
    // then drawn green there and sampled in the default framebuffer, and renderbuffer 2 at
    // COLOR1, which nothing else reaches: read through that framebuffer, it holds the clear;
    // and texture 1 at COLOR2, attached nowhere else but sampled: the clear or undefined.
    // Last, COLOR1 is blitted into renderbuffer 3 (red) of a complete framebuffer: red or
    // the clear.
    let n = MAX_DECIDED as u32 + 1;
    let mut s = with_fbo(
        vec![
            Format::Depth32f,
            Format::Stencil8,
            Format::Rgba8,
            Format::Rgba8,
        ],
        vec![],
    );
    s.textures = vec![
        texture(Format::Rgba8, 4, 4, 1),
        texture(Format::Rgba8, 4, 4, 1),
    ];
    s.framebuffers = undecided_framebuffers(
        n,
        vec![
            (Color(0), tex(0, 0)),
            (Color(1), Attachment::Renderbuffer(2)),
            (Color(2), tex(1, 0)),
        ],
    );
    s.framebuffers.push(fbo(vec![(Color(0), tex(0, 0))]));
    s.framebuffers
        .push(fbo(vec![(Color(0), Attachment::Renderbuffer(3))]));
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(n)),
        clear_to([1.0, 0.0, 0.0, 1.0]),
    ];
    for k in 0..n {
        s.commands
            .push(Command::BindFramebuffer(FramebufferRef::Fbo(k)));
        let all = (0..3).map(ColorBuffer::Attachment).collect();
        if k == n - 1 {
            s.commands.push(Command::DrawBuffers(all));
        }
        s.commands.push(clear_to([0.0, 0.0, 0.0, 1.0]));
    }
    s.commands.extend([
        Command::ReadBuffer(ColorBuffer::Attachment(1)),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    s.commands.extend([
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0)]),
        flat(full_viewport(0.5), [0.0, 1.0, 0.0, 1.0]),
        Command::BindFramebuffer(FramebufferRef::Default),
        outputs(
            full_viewport_uv(0.5),
            vec![texture_lookup(0, 0, Filter::Nearest)],
        ),
        Command::ReadBack(ReadBuffer::Color),
        outputs(
            full_viewport_uv(0.5),
            vec![texture_lookup(1, 0, Filter::Nearest)],
        ),
        Command::ReadBack(ReadBuffer::Color),
        Command::BindFramebuffer(FramebufferRef::Fbo(n + 1)),
        clear_to([1.0, 0.0, 0.0, 1.0]),
        Command::BindReadFramebuffer(FramebufferRef::Fbo(n - 1)),
        umbra_cases::conformance::kit::color_blit([0, 0, 4, 4], [0, 0, 4, 4], Filter::Nearest),
        Command::BindReadFramebuffer(FramebufferRef::Fbo(n + 1)),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    assert_eq!(
        umbra_oracle::worlds::undecided(&s, Model::GL_SPEC).len(),
        MAX_DECIDED
    );
    let p = predict(&s, Model::GL_SPEC);
    let own = &p.readbacks[0];
    assert!(own.optional);
    let black = [0.0, 0.0, 0.0, 255.0];
    assert_eq!(own.plane.texel(1, 2).hull().map(|r| r.lo), black, "{own:?}");
    assert!(own.plane.texel(1, 2).is_exact());
    let t = p.readbacks[1].plane.texel(1, 2);
    // The clear and the draw each may or may not have happened.
    for v in [RED, GREEN, [0.0, 0.0, 0.0, 255.0]] {
        assert!(t.admits(&v, 4), "{v:?}: {t:?}");
    }
    assert!(!t.admits(&[0.0, 0.0, 255.0, 255.0], 4), "{t:?}");
    let sampled = p.readbacks[2].plane.texel(1, 2);
    for v in [black, [0.0, 0.0, 255.0, 255.0]] {
        assert!(sampled.admits(&v, 4), "{v:?}: {sampled:?}");
    }
    let blitted = p.readbacks[3].plane.texel(1, 2);
    assert!(!p.readbacks[3].optional);
    for v in [black, RED] {
        assert!(blitted.admits(&v, 4), "{v:?}: {blitted:?}");
    }
}

#[test]
fn an_explain_trace_says_which_status_each_event_assumes() {
    let s = blit_from_maybe_incomplete();
    let p = umbra_oracle::explain(&s, Model::GL_SPEC, 1, 1);
    let blits = |status: &str| {
        p.trace
            .iter()
            .filter(|e| e.command == 5 && e.text.starts_with(&format!("[Fbo(0) {status}]")))
            .count()
    };
    assert!(blits("complete") > 0, "{:#?}", p.trace);
    assert_eq!(blits("incomplete"), 0, "{:#?}", p.trace);
    assert!(p
        .trace
        .iter()
        .any(|e| e.command == 7 && e.text.starts_with("[Fbo(0) incomplete]")));
}

#[test]
fn an_implementation_must_match_one_world_the_status_it_reports_included() {
    use umbra_oracle::verdict::judge;
    let s = blit_from_maybe_incomplete();
    let spec = predict(&s, Model::GL_SPEC);
    assert_eq!(spec.worlds.len(), 2);
    // Mesa: UNSUPPORTED at the bind, the clear and the blit fail, framebuffer 1 stays red.
    let mesa = predict(&s, Model::profile(Driver::Llvmpipe))
        .as_run_output()
        .expect("exact");
    assert!(mesa
        .diagnostics
        .contains(&(2, Diagnostic::DrawFramebufferStatus(Unsupported))));
    assert!(judge(&spec, &mesa).passed(), "{:?}", judge(&spec, &mesa));
    let green = |out: &mut RunOutput| {
        let Texels::Unorm(v) = &mut out.readbacks[0].image.texels else {
            panic!("RGBA8 reads back as UNORM");
        };
        for px in v.chunks_mut(4) {
            px.copy_from_slice(&[0, 255, 0, 255]);
        }
    };
    let complete_world = |out: &mut RunOutput| out.diagnostics.retain(|(c, _)| *c == 7);
    // Complete: no status at the bind, no errors, green.
    let mut complete = mesa.clone();
    complete_world(&mut complete);
    green(&mut complete);
    assert!(
        judge(&spec, &complete).passed(),
        "{:?}",
        judge(&spec, &complete)
    );
    // Reported complete, yet the blit did not happen: no world explains it.
    let mut unblitted = mesa.clone();
    complete_world(&mut unblitted);
    assert!(!judge(&spec, &unblitted).passed());
    // Reported UNSUPPORTED, yet the blit happened.
    let mut blitted = mesa.clone();
    green(&mut blitted);
    let v = judge(&spec, &blitted);
    assert!(!v.passed() && v.problems.is_empty(), "{v:?}");
}

#[test]
fn a_draw_after_a_widened_one_blends_over_either_value() {
    use umbra_cases::conformance::kit::{blend_all, tex, texture};
    use umbra_oracle::worlds::MAX_DECIDED;
    // As past_the_worlds_decided_...: the last of MAX_DECIDED + 1 undecided framebuffers draws
    // green into texture 0 (red before), widened to red or green. A complete framebuffer on
    // texture 0 then adds blue (ONE, ONE) over either: red + blue or green + blue.
    let n = MAX_DECIDED as u32 + 1;
    let mut s = with_fbo(vec![Format::Depth32f, Format::Stencil8], vec![]);
    s.textures = vec![texture(Format::Rgba8, 4, 4, 1)];
    s.framebuffers = undecided_framebuffers(n, vec![(Color(0), tex(0, 0))]);
    s.framebuffers.push(fbo(vec![(Color(0), tex(0, 0))]));
    let complete = FramebufferRef::Fbo(n);
    s.commands = vec![
        Command::BindFramebuffer(complete),
        clear_to([1.0, 0.0, 0.0, 1.0]),
    ];
    for k in 0..n {
        s.commands
            .push(Command::BindFramebuffer(FramebufferRef::Fbo(k)));
    }
    s.commands.extend([
        flat(full_viewport(0.5), [0.0, 1.0, 0.0, 1.0]),
        Command::BindFramebuffer(complete),
        blend_all(BlendEquation::Add, BlendFactor::One, BlendFactor::One),
        flat(full_viewport(0.5), [0.0, 0.0, 1.0, 0.0]),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    let p = predict(&s, Model::GL_SPEC);
    let t = p.readbacks[0].plane.texel(1, 2);
    assert!(t.admits(&[255.0, 0.0, 255.0, 255.0], 4), "{t:?}");
    assert!(t.admits(&[0.0, 255.0, 255.0, 255.0], 4), "{t:?}");
    assert!(!t.admits(&[0.0, 0.0, 255.0, 255.0], 4), "{t:?}");
}

#[test]
fn a_command_failing_anyway_reports_an_incomplete_framebuffer_only_in_the_world_it_is() {
    use umbra_oracle::verdict::judge;
    // Read buffer NONE on framebuffer 0 (which may be incomplete): glReadPixels fails with
    // INVALID_OPERATION (§18.2.3) and, if the framebuffer is incomplete, may report
    // INVALID_FRAMEBUFFER_OPERATION instead (§2.3.1: either error).
    let fbo0 = FramebufferRef::Fbo(0);
    let s = maybe_incomplete(
        Attachment::Renderbuffer(0),
        vec![
            Command::BindFramebuffer(fbo0),
            Command::ReadBuffer(ColorBuffer::None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let (op, fb) = (
        Diagnostic::Error(GlError::InvalidOperation),
        Diagnostic::Error(GlError::InvalidFramebufferOperation),
    );
    assert_eq!(p.worlds.len(), 2);
    assert_eq!(p.worlds[0].diagnostics_of(2), vec![vec![op.clone()]]);
    let incomplete = p.worlds[1].diagnostics_of(2);
    assert!(incomplete.contains(&vec![op.clone()]) && incomplete.contains(&vec![fb.clone()]));
    // Reported complete at the bind, yet INVALID_FRAMEBUFFER_OPERATION: no world explains it.
    let out = RunOutput {
        diagnostics: vec![(2, fb)],
        ..RunOutput::default()
    };
    assert!(!judge(&p, &out).passed());
    let out = RunOutput {
        diagnostics: vec![(2, op)],
        ..RunOutput::default()
    };
    assert!(judge(&p, &out).passed(), "{:?}", judge(&p, &out));
}

#[test]
fn a_prediction_in_a_world_is_that_worlds() {
    let s = maybe_incomplete(
        Attachment::Renderbuffer(0),
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear_to([0.0, 1.0, 0.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let reads = |p: &umbra_oracle::Prediction| p.readbacks.len();
    assert_eq!((reads(&p.worlds[0]), reads(&p.worlds[1])), (1, 0));
    assert_eq!(reads(p.in_world(Some(1))), 0);
    assert_eq!(reads(p.in_world(Some(0))), 1);
    assert!(std::ptr::eq(p.in_world(None), &p));
    assert!(std::ptr::eq(p.in_world(Some(2)), &p), "no such world");
    assert_eq!(reads(&p.clone().into_world(Some(1))), 0);
    assert_eq!(p.clone().into_world(Some(0)).worlds.len(), 0);
    assert_eq!(
        p.clone().into_world(Some(2)).worlds.len(),
        2,
        "no such world"
    );
    assert_eq!(p.clone().into_world(None).worlds.len(), 2);
}

#[test]
fn two_undecided_framebuffers_make_four_worlds_all_complete_first() {
    use umbra_cases::conformance::kit::{color_blit, tex, texture};
    // Framebuffers 0 and 1: separate depth and stencil images, colour renderbuffers 0 and 1
    // (cleared green, blue). Framebuffer 2 renders into texture 0, cleared red, then takes a
    // blit from 0 and one from 1 into its two halves: each half is what its source holds or
    // red, independently.
    let mut s = with_fbo(
        vec![
            Format::Rgba8,
            Format::Rgba8,
            Format::Depth32f,
            Format::Stencil8,
        ],
        vec![],
    );
    let separate = |color: u32| {
        fbo(vec![
            (Color(0), Attachment::Renderbuffer(color)),
            (Depth, Attachment::Renderbuffer(2)),
            (Stencil, Attachment::Renderbuffer(3)),
        ])
    };
    s.textures = vec![texture(Format::Rgba8, 4, 4, 1)];
    s.framebuffers = vec![separate(0), separate(1), fbo(vec![(Color(0), tex(0, 0))])];
    let (f0, f1, f2) = (
        FramebufferRef::Fbo(0),
        FramebufferRef::Fbo(1),
        FramebufferRef::Fbo(2),
    );
    s.commands = vec![
        Command::BindFramebuffer(f2),
        clear_to([1.0, 0.0, 0.0, 1.0]),
        Command::BindFramebuffer(f0),
        clear_to([0.0, 1.0, 0.0, 1.0]),
        Command::BindFramebuffer(f1),
        clear_to([0.0, 0.0, 1.0, 1.0]),
        Command::BindDrawFramebuffer(f2),
        Command::BindReadFramebuffer(f0),
        color_blit([0, 0, 2, 4], [0, 0, 2, 4], Filter::Nearest),
        Command::BindReadFramebuffer(f1),
        color_blit([2, 0, 4, 4], [2, 0, 4, 4], Filter::Nearest),
        Command::BindReadFramebuffer(f2),
        Command::ReadBack(ReadBuffer::Color),
    ];
    let p = predict(&s, Model::GL_SPEC);
    assert_eq!(p.worlds.len(), 4);
    let blue = [0.0, 0.0, 255.0, 255.0];
    let halves = |w: &umbra_oracle::Prediction| {
        let plane = &w.readbacks[0].plane;
        let value = |x| {
            let t = plane.texel(x, 0);
            assert!(t.is_exact(), "{t:?}");
            t.hull().map(|r| r.lo)
        };
        (value(0), value(3))
    };
    // Every combination once, all complete first (the order `worlds::all` documents).
    let seen: Vec<_> = p.worlds.iter().map(halves).collect();
    assert_eq!(seen[0], (GREEN, blue));
    for want in [(GREEN, blue), (RED, blue), (GREEN, RED), (RED, RED)] {
        assert_eq!(
            seen.iter().filter(|h| **h == want).count(),
            1,
            "{want:?} in {seen:?}"
        );
    }
    // The merged prediction: each half either value; every world's diagnostics, each once.
    let merged = p.readbacks[0].plane.texel(3, 0);
    assert!(merged.admits(&blue, 4) && merged.admits(&RED, 4));
    let error = vec![Diagnostic::Error(GlError::InvalidFramebufferOperation)];
    assert_eq!(p.diagnostics_of(10), vec![vec![], error.clone()]);
    assert_eq!(p.diagnostics_of(5), vec![vec![], error]);
    for l in &p.lints {
        assert_eq!(p.lints.iter().filter(|m| *m == l).count(), 1, "{l:?} once");
    }
    for w in &p.worlds {
        assert!(w.lints.iter().all(|l| p.lints.contains(l)));
    }
}

#[test]
fn of_worlds_failing_alike_the_first_is_reported() {
    use umbra_oracle::verdict::judged_world;
    // Complete: no diagnostics and a read-back. Incomplete: the status at the bind and
    // INVALID_FRAMEBUFFER_OPERATION for the clear and the read. An output with only the
    // clear's error fails each in two commands.
    let s = maybe_incomplete(
        Attachment::Renderbuffer(0),
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear_to([0.0, 1.0, 0.0, 1.0]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let p = predict(&s, Model::GL_SPEC);
    let out = RunOutput {
        diagnostics: vec![(1, Diagnostic::Error(GlError::InvalidFramebufferOperation))],
        ..RunOutput::default()
    };
    let each: Vec<usize> = p
        .worlds
        .iter()
        .map(|w| umbra_oracle::verdict::judge(w, &out).problems.len())
        .collect();
    assert_eq!(each, vec![2, 2]);
    assert_eq!(judged_world(&p, &out), Some(0));
}
