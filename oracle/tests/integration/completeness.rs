//! Framebuffer completeness (GL 4.6 §9.4) and what commands do on an incomplete framebuffer.

use umbra_cases::conformance::kit::{fbo, flat, full_viewport, renderbuffer, test_scene};
use umbra_cases::ir::*;
use umbra_oracle::completeness::status;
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
