//! The GL context the translator talks to, able to record the calls it issues: every GL call
//! of a case goes through [`Gl`]'s methods, which (only while recording) append a [`Call`] with
//! the call's arguments. [`replay`] issues a recorded tape again with no IR translation, the
//! "bare" GL work of a case that the benchmark compares the harness against.
//!
//! The method names shadow glow's, so the translator's code reads as plain glow; methods that are
//! not shadowed (setup, program compilation, capability queries) reach glow through `Deref` and
//! are not recorded.

use std::cell::{Cell, RefCell};
use std::num::NonZeroU32;
use std::ops::Deref;

use glow::{
    HasContext, NativeBuffer, NativeFramebuffer, NativeProgram, NativeRenderbuffer, NativeSampler,
    NativeTexture, NativeUniformLocation, NativeVertexArray, PixelPackData, PixelUnpackData,
};

/// A glow context with an optional recording of the calls issued through it.
pub struct Gl {
    raw: glow::Context,
    recording: Cell<bool>,
    tape: RefCell<Vec<Call>>,
}

impl Deref for Gl {
    type Target = glow::Context;
    fn deref(&self) -> &glow::Context {
        &self.raw
    }
}

/// Queries the translator issues to report diagnostics and find read-back targets; recorded so
/// that a replay can count them, issued by a replay only when asked.
#[derive(Debug, Clone, PartialEq)]
pub enum Query {
    GetError,
    CheckFramebufferStatus(u32),
    GetParameterI32(u32),
    GetParameterFramebuffer(u32),
}

/// Names a replay creates anew, by the names the recording saw.
#[derive(Default)]
struct Names {
    textures: Vec<(NonZeroU32, NativeTexture)>,
    renderbuffers: Vec<(NonZeroU32, NativeRenderbuffer)>,
    framebuffers: Vec<(NonZeroU32, NativeFramebuffer)>,
}

/// An argument as the replay passes it: names of objects the tape created are swapped for the
/// replay's own; everything else (values, and long-lived names such as programs) is as recorded.
trait Remap: Copy {
    fn remap(self, _names: &Names) -> Self {
        self
    }
}

impl Remap for u32 {}
impl Remap for i32 {}
impl Remap for f32 {}
impl Remap for f64 {}
impl Remap for bool {}
impl Remap for Option<NativeProgram> {}
impl Remap for Option<NativeSampler> {}
impl Remap for Option<NativeVertexArray> {}
impl Remap for Option<NativeBuffer> {}

fn lookup<T: Copy>(table: &[(NonZeroU32, T)], old: NonZeroU32) -> Option<T> {
    table.iter().rev().find(|(o, _)| *o == old).map(|(_, n)| *n)
}

impl Remap for NativeTexture {
    fn remap(self, names: &Names) -> Self {
        lookup(&names.textures, self.0).unwrap_or(self)
    }
}
impl Remap for NativeRenderbuffer {
    fn remap(self, names: &Names) -> Self {
        lookup(&names.renderbuffers, self.0).unwrap_or(self)
    }
}
impl Remap for NativeFramebuffer {
    fn remap(self, names: &Names) -> Self {
        lookup(&names.framebuffers, self.0).unwrap_or(self)
    }
}
impl Remap for Option<NativeTexture> {
    fn remap(self, names: &Names) -> Self {
        self.map(|v| v.remap(names))
    }
}
impl Remap for Option<NativeRenderbuffer> {
    fn remap(self, names: &Names) -> Self {
        self.map(|v| v.remap(names))
    }
}
impl Remap for Option<NativeFramebuffer> {
    fn remap(self, names: &Names) -> Self {
        self.map(|v| v.remap(names))
    }
}

/// Declares the calls with only plain (copyable) arguments: the `Call` variant, the recording
/// method on `Gl`, and their replay.
macro_rules! plain_calls {
    ($( $variant:ident => $name:ident($($arg:ident : $ty:ty),*); )*) => {
        /// One recorded GL call and its arguments.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Call {
            $( $variant { $($arg: $ty),* }, )*
            DrawBuffers(Vec<u32>),
            BufferData { target: u32, data: Vec<u8>, usage: u32 },
            ClearBufferF32 { target: u32, draw_buffer: u32, values: Vec<f32> },
            Uniform1I32(Option<NativeUniformLocation>, i32),
            Uniform1F32(Option<NativeUniformLocation>, f32),
            Uniform4F32(Option<NativeUniformLocation>, [f32; 4]),
            TexImage2d { target: u32, level: i32, internal: i32, width: i32, height: i32,
                         border: i32, format: u32, ty: u32, data: Option<Vec<u8>> },
            /// glReadPixels into a buffer of `len` bytes; `digest` is the FNV-1a hash of what
            /// the recorded run read.
            ReadPixels { x: i32, y: i32, width: i32, height: i32, format: u32, ty: u32,
                         len: usize, digest: u64 },
            CreateTexture(NativeTexture),
            CreateRenderbuffer(NativeRenderbuffer),
            CreateFramebuffer(NativeFramebuffer),
            Query(Query),
        }

        impl Gl {
            $(
                /// Issues the glow call of the same name, recording it while recording.
                ///
                /// # Safety
                /// As glow's method of the same name.
                #[allow(clippy::too_many_arguments)]
                pub unsafe fn $name(&self, $($arg: $ty),*) {
                    self.record(|| Call::$variant { $($arg),* });
                    self.raw.$name($($arg),*)
                }
            )*
        }

        /// Issues a plain call; `false` when `call` is not one.
        unsafe fn issue_plain(gl: &glow::Context, names: &Names, call: &Call) -> bool {
            match *call {
                $( Call::$variant { $($arg),* } => gl.$name($($arg.remap(names)),*), )*
                _ => return false,
            }
            true
        }
    };
}

plain_calls! {
    ActiveTexture => active_texture(unit: u32);
    BindBuffer => bind_buffer(target: u32, buffer: Option<NativeBuffer>);
    BindFramebuffer => bind_framebuffer(target: u32, framebuffer: Option<NativeFramebuffer>);
    BindRenderbuffer => bind_renderbuffer(target: u32, renderbuffer: Option<NativeRenderbuffer>);
    BindSampler => bind_sampler(unit: u32, sampler: Option<NativeSampler>);
    BindTexture => bind_texture(target: u32, texture: Option<NativeTexture>);
    BindVertexArray => bind_vertex_array(vao: Option<NativeVertexArray>);
    BlendColor => blend_color(r: f32, g: f32, b: f32, a: f32);
    BlendEquationSeparate => blend_equation_separate(color: u32, alpha: u32);
    BlendEquationSeparateDrawBuffer =>
        blend_equation_separate_draw_buffer(buffer: u32, color: u32, alpha: u32);
    BlendFuncSeparate => blend_func_separate(src_rgb: u32, dst_rgb: u32, src_a: u32, dst_a: u32);
    BlendFuncSeparateDrawBuffer => blend_func_separate_draw_buffer(
        buffer: u32, src_rgb: u32, dst_rgb: u32, src_a: u32, dst_a: u32);
    BlitFramebuffer => blit_framebuffer(
        sx0: i32, sy0: i32, sx1: i32, sy1: i32, dx0: i32, dy0: i32, dx1: i32, dy1: i32,
        mask: u32, filter: u32);
    Clear => clear(mask: u32);
    ClearColor => clear_color(r: f32, g: f32, b: f32, a: f32);
    ClearDepth => clear_depth_f64(depth: f64);
    ClearStencil => clear_stencil(stencil: i32);
    ColorMask => color_mask(r: bool, g: bool, b: bool, a: bool);
    ColorMaskDrawBuffer => color_mask_draw_buffer(buffer: u32, r: bool, g: bool, b: bool, a: bool);
    CullFace => cull_face(face: u32);
    DeleteFramebuffer => delete_framebuffer(framebuffer: NativeFramebuffer);
    DeleteRenderbuffer => delete_renderbuffer(renderbuffer: NativeRenderbuffer);
    DeleteTexture => delete_texture(texture: NativeTexture);
    DepthFunc => depth_func(func: u32);
    DepthMask => depth_mask(write: bool);
    DepthRange => depth_range_f64(near: f64, far: f64);
    Disable => disable(cap: u32);
    DisableDrawBuffer => disable_draw_buffer(cap: u32, buffer: u32);
    DisableVertexAttribArray => disable_vertex_attrib_array(index: u32);
    DrawArrays => draw_arrays(mode: u32, first: i32, count: i32);
    DrawBuffer => draw_buffer(buffer: u32);
    Enable => enable(cap: u32);
    EnableDrawBuffer => enable_draw_buffer(cap: u32, buffer: u32);
    EnableVertexAttribArray => enable_vertex_attrib_array(index: u32);
    FramebufferRenderbuffer => framebuffer_renderbuffer(
        target: u32, attachment: u32, rb_target: u32, renderbuffer: Option<NativeRenderbuffer>);
    FramebufferTexture2d => framebuffer_texture_2d(
        target: u32, attachment: u32, tex_target: u32, texture: Option<NativeTexture>, level: i32);
    FrontFace => front_face(mode: u32);
    GenerateMipmap => generate_mipmap(target: u32);
    ReadBuffer => read_buffer(buffer: u32);
    RenderbufferStorage => renderbuffer_storage(target: u32, format: u32, width: i32, height: i32);
    Scissor => scissor(x: i32, y: i32, width: i32, height: i32);
    StencilFuncSeparate => stencil_func_separate(face: u32, func: u32, reference: i32, mask: u32);
    StencilMaskSeparate => stencil_mask_separate(face: u32, mask: u32);
    StencilOpSeparate => stencil_op_separate(face: u32, sfail: u32, dpfail: u32, dppass: u32);
    TexParameterI32 => tex_parameter_i32(target: u32, parameter: u32, value: i32);
    TexStorage2d => tex_storage_2d(target: u32, levels: i32, format: u32, width: i32, height: i32);
    UseProgram => use_program(program: Option<NativeProgram>);
    VertexAttribPointerF32 => vertex_attrib_pointer_f32(
        index: u32, size: i32, data_type: u32, normalized: bool, stride: i32, offset: i32);
    Viewport => viewport(x: i32, y: i32, width: i32, height: i32);
}

/// FNV-1a of `bytes`.
pub fn digest(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

impl Gl {
    pub fn new(raw: glow::Context) -> Gl {
        Gl {
            raw,
            recording: Cell::new(false),
            tape: RefCell::new(Vec::new()),
        }
    }

    /// Starts a new recording (dropping any unfinished one).
    pub fn start_recording(&self) {
        self.tape.borrow_mut().clear();
        self.recording.set(true);
    }

    /// Ends the recording and returns its calls.
    pub fn stop_recording(&self) -> Vec<Call> {
        self.recording.set(false);
        std::mem::take(&mut *self.tape.borrow_mut())
    }

    fn record(&self, call: impl FnOnce() -> Call) {
        if self.recording.get() {
            self.tape.borrow_mut().push(call());
        }
    }

    /// # Safety
    /// As glow's `draw_buffers`.
    pub unsafe fn draw_buffers(&self, buffers: &[u32]) {
        self.record(|| Call::DrawBuffers(buffers.to_vec()));
        self.raw.draw_buffers(buffers)
    }

    /// # Safety
    /// As glow's `buffer_data_u8_slice`.
    pub unsafe fn buffer_data_u8_slice(&self, target: u32, data: &[u8], usage: u32) {
        self.record(|| Call::BufferData {
            target,
            data: data.to_vec(),
            usage,
        });
        self.raw.buffer_data_u8_slice(target, data, usage)
    }

    /// # Safety
    /// As glow's `clear_buffer_f32_slice`.
    pub unsafe fn clear_buffer_f32_slice(&self, target: u32, draw_buffer: u32, values: &[f32]) {
        self.record(|| Call::ClearBufferF32 {
            target,
            draw_buffer,
            values: values.to_vec(),
        });
        self.raw.clear_buffer_f32_slice(target, draw_buffer, values)
    }

    /// # Safety
    /// As glow's `uniform_1_i32`.
    pub unsafe fn uniform_1_i32(&self, location: Option<&NativeUniformLocation>, v: i32) {
        self.record(|| Call::Uniform1I32(location.copied(), v));
        self.raw.uniform_1_i32(location, v)
    }

    /// # Safety
    /// As glow's `uniform_1_f32`.
    pub unsafe fn uniform_1_f32(&self, location: Option<&NativeUniformLocation>, v: f32) {
        self.record(|| Call::Uniform1F32(location.copied(), v));
        self.raw.uniform_1_f32(location, v)
    }

    /// # Safety
    /// As glow's `uniform_4_f32`.
    pub unsafe fn uniform_4_f32(
        &self,
        location: Option<&NativeUniformLocation>,
        x: f32,
        y: f32,
        z: f32,
        w: f32,
    ) {
        self.record(|| Call::Uniform4F32(location.copied(), [x, y, z, w]));
        self.raw.uniform_4_f32(location, x, y, z, w)
    }

    /// # Safety
    /// As glow's `tex_image_2d`.
    #[allow(clippy::too_many_arguments)]
    pub unsafe fn tex_image_2d(
        &self,
        target: u32,
        level: i32,
        internal: i32,
        width: i32,
        height: i32,
        border: i32,
        format: u32,
        ty: u32,
        pixels: PixelUnpackData,
    ) {
        let data = match &pixels {
            PixelUnpackData::Slice(Some(d)) => Some(d.to_vec()),
            _ => None,
        };
        self.record(|| Call::TexImage2d {
            target,
            level,
            internal,
            width,
            height,
            border,
            format,
            ty,
            data,
        });
        self.raw.tex_image_2d(
            target, level, internal, width, height, border, format, ty, pixels,
        )
    }

    /// glReadPixels into `data` (the backend only reads into client memory).
    ///
    /// # Safety
    /// As glow's `read_pixels` with `PixelPackData::Slice(Some(data))`.
    #[allow(clippy::too_many_arguments)]
    pub unsafe fn read_pixels(
        &self,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        format: u32,
        ty: u32,
        data: &mut [u8],
    ) {
        self.raw.read_pixels(
            x,
            y,
            width,
            height,
            format,
            ty,
            PixelPackData::Slice(Some(data)),
        );
        self.record(|| Call::ReadPixels {
            x,
            y,
            width,
            height,
            format,
            ty,
            len: data.len(),
            digest: digest(data),
        });
    }

    /// # Safety
    /// As glow's `create_texture`.
    pub unsafe fn create_texture(&self) -> Result<NativeTexture, String> {
        let t = self.raw.create_texture()?;
        self.record(|| Call::CreateTexture(t));
        Ok(t)
    }

    /// # Safety
    /// As glow's `create_renderbuffer`.
    pub unsafe fn create_renderbuffer(&self) -> Result<NativeRenderbuffer, String> {
        let r = self.raw.create_renderbuffer()?;
        self.record(|| Call::CreateRenderbuffer(r));
        Ok(r)
    }

    /// # Safety
    /// As glow's `create_framebuffer`.
    pub unsafe fn create_framebuffer(&self) -> Result<NativeFramebuffer, String> {
        let f = self.raw.create_framebuffer()?;
        self.record(|| Call::CreateFramebuffer(f));
        Ok(f)
    }

    /// # Safety
    /// As glow's `get_error`.
    pub unsafe fn get_error(&self) -> u32 {
        self.record(|| Call::Query(Query::GetError));
        self.raw.get_error()
    }

    /// # Safety
    /// As glow's `check_framebuffer_status`.
    pub unsafe fn check_framebuffer_status(&self, target: u32) -> u32 {
        self.record(|| Call::Query(Query::CheckFramebufferStatus(target)));
        self.raw.check_framebuffer_status(target)
    }

    /// # Safety
    /// As glow's `get_parameter_i32`.
    pub unsafe fn get_parameter_i32(&self, parameter: u32) -> i32 {
        self.record(|| Call::Query(Query::GetParameterI32(parameter)));
        self.raw.get_parameter_i32(parameter)
    }

    /// # Safety
    /// As glow's `get_parameter_framebuffer`.
    pub unsafe fn get_parameter_framebuffer(&self, parameter: u32) -> Option<NativeFramebuffer> {
        self.record(|| Call::Query(Query::GetParameterFramebuffer(parameter)));
        self.raw.get_parameter_framebuffer(parameter)
    }
}

/// What a replay read: the bytes of each glReadPixels, in order.
pub type Reads = Vec<Vec<u8>>;

/// Issues `calls` on `gl` as recorded, creating the tape's objects anew; queries are issued only
/// with `queries` (their results are dropped). Returns the bytes each read-back read.
///
/// # Safety
/// `gl` is current and is the context the tape was recorded on (its long-lived objects, the
/// programs, vertex array, buffer and samplers the tape names, still exist).
pub unsafe fn replay(gl: &glow::Context, calls: &[Call], queries: bool) -> Result<Reads, String> {
    let mut names = Names::default();
    let mut reads = Vec::new();
    for call in calls {
        if issue_plain(gl, &names, call) {
            continue;
        }
        match call {
            Call::DrawBuffers(b) => gl.draw_buffers(b),
            Call::BufferData {
                target,
                data,
                usage,
            } => gl.buffer_data_u8_slice(*target, data, *usage),
            Call::ClearBufferF32 {
                target,
                draw_buffer,
                values,
            } => gl.clear_buffer_f32_slice(*target, *draw_buffer, values),
            Call::Uniform1I32(l, v) => gl.uniform_1_i32(l.as_ref(), *v),
            Call::Uniform1F32(l, v) => gl.uniform_1_f32(l.as_ref(), *v),
            Call::Uniform4F32(l, [x, y, z, w]) => gl.uniform_4_f32(l.as_ref(), *x, *y, *z, *w),
            Call::TexImage2d {
                target,
                level,
                internal,
                width,
                height,
                border,
                format,
                ty,
                data,
            } => gl.tex_image_2d(
                *target,
                *level,
                *internal,
                *width,
                *height,
                *border,
                *format,
                *ty,
                PixelUnpackData::Slice(data.as_deref()),
            ),
            Call::ReadPixels {
                x,
                y,
                width,
                height,
                format,
                ty,
                len,
                ..
            } => {
                let mut data = vec![0u8; *len];
                gl.read_pixels(
                    *x,
                    *y,
                    *width,
                    *height,
                    *format,
                    *ty,
                    PixelPackData::Slice(Some(&mut data)),
                );
                reads.push(data);
            }
            Call::CreateTexture(old) => names.textures.push((old.0, gl.create_texture()?)),
            Call::CreateRenderbuffer(old) => {
                names.renderbuffers.push((old.0, gl.create_renderbuffer()?))
            }
            Call::CreateFramebuffer(old) => {
                names.framebuffers.push((old.0, gl.create_framebuffer()?))
            }
            Call::Query(q) if queries => match *q {
                Query::GetError => {
                    gl.get_error();
                }
                Query::CheckFramebufferStatus(t) => {
                    gl.check_framebuffer_status(t);
                }
                Query::GetParameterI32(p) => {
                    gl.get_parameter_i32(p);
                }
                Query::GetParameterFramebuffer(p) => {
                    gl.get_parameter_framebuffer(p);
                }
            },
            Call::Query(_) => {}
            plain => unreachable!("{plain:?} is a plain call, issued above"),
        }
    }
    Ok(reads)
}
