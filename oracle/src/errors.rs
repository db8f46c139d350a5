//! Commands with more than one error at once (GL 4.6 §2.3.1): each error condition of a command
//! is stated on its own and the spec orders none before another, so a command for which several
//! apply may report any one of them; whichever it reports, the command has no other effect.

use umbra_cases::ir::{Diagnostic, FramebufferRef, FramebufferStatus, GlError, ReadBuffer};

use crate::completeness;
use crate::execute::Executor;
use crate::framebuffer;
use crate::lint::LintKind;

/// The diagnostic lists of a command for which every error of `errors` applies: spec mode, any
/// one of them; a profile, the first (listed in the order its driver checks them).
pub fn any_one_of(spec: bool, errors: &[GlError]) -> Vec<Vec<Diagnostic>> {
    let mut out: Vec<Vec<Diagnostic>> = Vec::new();
    for e in errors {
        let d = vec![Diagnostic::Error(*e)];
        if !out.contains(&d) {
            out.push(d);
        }
        if !spec {
            break;
        }
    }
    out
}

impl Executor<'_> {
    /// Command `i` fails with one of `errors` (each applies whatever the framebuffers' status),
    /// or with INVALID_FRAMEBUFFER_OPERATION (GL 4.6 §9.4.4) when one of `fbs`, which it needs
    /// complete, may be incomplete. Mesa and umbra's wgpu backend check completeness first, so
    /// a profile reports that one when its framebuffer is incomplete.
    pub(crate) fn fail(&mut self, i: usize, errors: &[GlError], fbs: &[FramebufferRef]) {
        let mut all = Vec::new();
        for fb in fbs {
            let statuses = completeness::status(self.model, self.scene, *fb);
            if statuses.iter().any(|s| *s != FramebufferStatus::Complete) {
                self.lint(
                    i,
                    LintKind::IncompleteFramebuffer {
                        detail: format!("{fb:?} may be {statuses:?}"),
                    },
                );
                let assumed_complete = self.assumed_complete(*fb) == Some(true);
                if !assumed_complete && !all.contains(&GlError::InvalidFramebufferOperation) {
                    all.push(GlError::InvalidFramebufferOperation);
                }
            }
        }
        all.extend_from_slice(errors);
        let alternatives = any_one_of(self.model.is_spec(), &all);
        self.expect(i, alternatives);
    }

    /// Whether `buffer` of `fb` has an image attached (GL 4.6 §18.2.3: reading a depth or
    /// stencil buffer that does not exist, or colour while the read buffer is NONE or names an
    /// attachment with no image, is INVALID_OPERATION). An image of the wrong kind makes the
    /// framebuffer incomplete instead (§9.4.1), which the caller checks.
    pub(crate) fn read_buffer_exists(&self, fb: FramebufferRef, buffer: ReadBuffer) -> bool {
        match buffer {
            ReadBuffer::Color => {
                framebuffer::color_image(self.scene, fb, self.ctx.read_buffer_of(fb)).is_some()
            }
            ReadBuffer::Depth => framebuffer::depth_image(self.scene, fb).is_some(),
            ReadBuffer::Stencil => framebuffer::stencil_image(self.scene, fb).is_some(),
        }
    }
}
