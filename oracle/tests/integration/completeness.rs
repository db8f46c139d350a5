//! Framebuffer completeness (GL 4.6 §9.4) and what commands do on an incomplete framebuffer.

use umbra_cases::conformance::kit::{fbo, flat, full_viewport, renderbuffer, test_scene};
use umbra_cases::ir::*;
use umbra_oracle::completeness::status;
use umbra_oracle::range::Range;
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
