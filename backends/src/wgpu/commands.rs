//! Runs one scene: walks the commands, keeps GL's state, and encodes each command as its own
//! command buffer, finished inside its own validation (and internal) error scope, so that a
//! wgpu error is reported on the command that caused it (as `Diagnostic::Error(
//! InvalidOperation)`; WebGPU has no GL error codes). Command buffers are submitted together
//! when a read-back needs them.

use umbra_cases::ir::{
    ColorBuffer, Command, Diagnostic, FramebufferRef, FramebufferStatus, GlError, RunOutput,
};
use umbra_cases::limits::MAX_DRAW_BUFFERS;

use super::run::{Run, Step};
use super::target::{resolve, status};
use super::{blit, clear, draw, mipmap, readback};

impl Run<'_> {
    /// Runs every command; `Err` is the reason the scene cannot run on this stack.
    pub fn all(mut self) -> Result<RunOutput, String> {
        for (i, c) in self.scene.commands.iter().enumerate() {
            self.index = i;
            let internal = self
                .gpu
                .device
                .push_error_scope(wgpu::ErrorFilter::Internal);
            let scope = self
                .gpu
                .device
                .push_error_scope(wgpu::ErrorFilter::Validation);
            let step = self.command(c).map_err(|e| format!("commands[{i}]: {e}"))?;
            if let Some(e) = step {
                self.out.diagnostics.push((i, Diagnostic::Error(e)));
            }
            let errors = [
                pollster::block_on(scope.pop()),
                pollster::block_on(internal.pop()),
            ];
            if let Some(err) = errors.into_iter().flatten().next() {
                if std::env::var_os("UMBRA_WGPU_VERBOSE").is_some() {
                    eprintln!("umbra wgpu: commands[{i}] ({c:?}): {err:?}");
                }
                self.out
                    .diagnostics
                    .push((i, Diagnostic::Error(GlError::InvalidOperation)));
            }
        }
        self.flush();
        Ok(self.out)
    }

    fn command(&mut self, c: &Command) -> Step {
        match c {
            Command::BindDrawFramebuffer(f) => {
                self.st.draw_framebuffer = *f;
                self.report_status(*f, true, false);
                Ok(None)
            }
            Command::BindReadFramebuffer(f) => {
                self.st.read_framebuffer = *f;
                self.report_status(*f, false, true);
                Ok(None)
            }
            Command::BindFramebuffer(f) => {
                self.st.draw_framebuffer = *f;
                self.st.read_framebuffer = *f;
                self.report_status(*f, true, true);
                Ok(None)
            }
            Command::DrawBuffers(bufs) => Ok(self.draw_buffers(bufs)),
            Command::ReadBuffer(b) => {
                let f = self.st.read_framebuffer;
                if !buffer_allowed(f, *b) {
                    return Ok(Some(GlError::InvalidOperation));
                }
                self.st.read_buffers.insert(f, *b);
                Ok(None)
            }
            Command::Viewport(r) => {
                self.st.viewport = *r;
                Ok(None)
            }
            Command::Scissor(s) => {
                self.st.scissor = *s;
                Ok(None)
            }
            Command::Clear(cl) => clear::clear(self, cl, None),
            Command::ClearColorBuffer { draw_buffer, color } => {
                let cl = umbra_cases::ir::Clear {
                    color: Some(*color),
                    depth: None,
                    stencil: None,
                };
                clear::clear(self, &cl, Some(*draw_buffer))
            }
            Command::Stencil(s) => {
                self.st.stencil = *s;
                Ok(None)
            }
            Command::Depth(d) => {
                let mut d = *d;
                d.range = d.range.map(|v| v.clamp(0.0, 1.0));
                self.st.depth = d;
                Ok(None)
            }
            Command::Blend { draw_buffer, state } => {
                match draw_buffer {
                    Some(i) => self.st.blend[*i as usize] = *state,
                    None => self.st.blend = [*state; MAX_DRAW_BUFFERS],
                }
                Ok(None)
            }
            Command::BlendColor(c) => {
                self.st.blend_color = *c;
                Ok(None)
            }
            Command::ColorMask { draw_buffer, mask } => {
                match draw_buffer {
                    Some(i) => self.st.color_mask[*i as usize] = *mask,
                    None => self.st.color_mask = [*mask; MAX_DRAW_BUFFERS],
                }
                Ok(None)
            }
            Command::Raster(r) => {
                self.st.raster = *r;
                Ok(None)
            }
            Command::Draw(d) => draw::draw(self, d),
            Command::Blit(b) => blit::blit(self, b),
            Command::GenerateMipmap(t) => mipmap::generate(self, *t),
            Command::ReadBack(b) => readback::readback(self, *b),
        }
    }

    fn draw_buffers(&mut self, bufs: &[ColorBuffer]) -> Option<GlError> {
        let f = self.st.draw_framebuffer;
        // GL 4.6 §17.4.1: BACK only on the default framebuffer, attachments only on FBOs, and no
        // attachment twice.
        let twice = bufs
            .iter()
            .enumerate()
            .any(|(i, b)| *b != ColorBuffer::None && bufs[..i].contains(b));
        if twice || bufs.iter().any(|b| !buffer_allowed(f, *b)) {
            return Some(GlError::InvalidOperation);
        }
        self.st.draw_buffers.insert(f, bufs.to_vec());
        None
    }

    /// Pushes the draw/read status of `f` when it is not complete (GL backends check after
    /// every bind).
    fn report_status(&mut self, f: FramebufferRef, draw: bool, read: bool) {
        let fb = resolve(self.scene, f);
        let s = status(&self.res, f, &fb);
        if s == FramebufferStatus::Complete {
            return;
        }
        if draw {
            self.out
                .diagnostics
                .push((self.index, Diagnostic::DrawFramebufferStatus(s)));
        }
        if read {
            self.out
                .diagnostics
                .push((self.index, Diagnostic::ReadFramebufferStatus(s)));
        }
    }
}

fn buffer_allowed(f: FramebufferRef, b: ColorBuffer) -> bool {
    matches!(
        (f, b),
        (_, ColorBuffer::None)
            | (FramebufferRef::Default, ColorBuffer::Back)
            | (FramebufferRef::Fbo(_), ColorBuffer::Attachment(_))
    )
}
