//! `ReadBack`: which image of the bound read framebuffer a buffer names (asked of GL, not
//! tracked), and glReadPixels of all of it in its own format, rows bottom-up.

use super::tape::Gl;
use umbra_cases::ir::{
    Attachment, AttachmentPoint, Format, GlError, Image, ReadBuffer, Scene, Texels,
};

use super::conv;
use super::formats::{self, Pixels};
use super::objects::Objects;

/// The image a read would read: its format and size, and whether the read framebuffer also
/// has a stencil buffer (GL_DEPTH_STENCIL reads need one).
#[derive(Debug, Clone, Copy)]
struct Target {
    format: Format,
    width: u32,
    height: u32,
    has_stencil: bool,
}

/// What a `ReadBack` produced: the image (when there was one to read and GL raised no error)
/// and the errors GL raised.
pub struct Read {
    pub image: Option<(Format, Image)>,
    pub errors: Vec<GlError>,
}

/// Reads `buffer` of the bound read framebuffer. When the framebuffer has no such image, a 1x1
/// glReadPixels lets GL raise its own error; when a read raises an error, what GL wrote is not
/// an image and only the error is returned.
pub fn read(gl: &Gl, scene: &Scene, objects: &Objects, buffer: ReadBuffer) -> Read {
    let provoke = |gl: &Gl| {
        let mut scratch = [0u8; 16];
        let format = match buffer {
            ReadBuffer::Color => glow::RGBA,
            ReadBuffer::Depth => glow::DEPTH_COMPONENT,
            ReadBuffer::Stencil => glow::STENCIL_INDEX,
        };
        // SAFETY: a 1x1 read into a buffer larger than any one texel.
        unsafe { gl.read_pixels(0, 0, 1, 1, format, glow::FLOAT, &mut scratch) };
        Read {
            image: None,
            errors: conv::drain_errors(gl),
        }
    };
    let Some(t) = find(gl, scene, objects, buffer) else {
        return provoke(gl);
    };
    let (gl_format, gl_type, pixels, channels) = match buffer {
        ReadBuffer::Color => {
            // Not a colour format (a depth image at a colour attachment point): the read still
            // goes to GL, which reports the framebuffer's own error.
            let Some((f, p, c)) = formats::read_color(t.format) else {
                return provoke(gl);
            };
            (f, p.gl_type(), p, c)
        }
        ReadBuffer::Depth => match formats::read_depth(t.format) {
            // No stencil buffer to read GL_DEPTH_STENCIL with: GL_UNSIGNED_INT's top 24 bits.
            Some((_, Pixels::Depth24)) if !t.has_stencil => (
                glow::DEPTH_COMPONENT,
                glow::UNSIGNED_INT,
                Pixels::Depth24,
                1,
            ),
            Some((f, p)) => (f, p.gl_type(), p, 1),
            None => {
                return Read {
                    image: None,
                    errors: conv::drain_errors(gl),
                }
            }
        },
        ReadBuffer::Stencil => (
            glow::STENCIL_INDEX,
            glow::UNSIGNED_BYTE,
            Pixels::Stencil8,
            1,
        ),
    };
    let count = t.width as usize * t.height as usize * channels as usize;
    let mut bytes = vec![0u8; count * pixels.channel_bytes()];
    // SAFETY: `bytes` holds width * height texels of this format and type at PACK_ALIGNMENT 1.
    unsafe {
        gl.read_pixels(
            0,
            0,
            t.width as i32,
            t.height as i32,
            gl_format,
            gl_type,
            &mut bytes,
        );
    }
    let errors = conv::drain_errors(gl);
    let image = errors.is_empty().then(|| {
        let image = Image {
            width: t.width,
            height: t.height,
            channels,
            texels: decode(pixels, &bytes),
        };
        (t.format, image)
    });
    Read { image, errors }
}

fn decode(pixels: Pixels, bytes: &[u8]) -> Texels {
    let u32s = || {
        bytes
            .chunks_exact(4)
            .map(|c| u32::from_ne_bytes([c[0], c[1], c[2], c[3]]))
    };
    match pixels {
        Pixels::Unorm8 => Texels::Unorm(bytes.iter().map(|&b| b as u32).collect()),
        Pixels::Snorm8 => Texels::Snorm(bytes.iter().map(|&b| b as i8 as i32).collect()),
        Pixels::Float => Texels::Float(u32s().map(f32::from_bits).collect()),
        Pixels::Depth16 => Texels::Unorm(
            bytes
                .chunks_exact(2)
                .map(|c| u16::from_ne_bytes([c[0], c[1]]) as u32)
                .collect(),
        ),
        Pixels::Depth24 => Texels::Unorm(u32s().map(|v| v >> 8).collect()),
        Pixels::Stencil8 => Texels::Stencil(bytes.to_vec()),
    }
}

/// The image `buffer` names in the bound read framebuffer, from GL's own bindings.
fn find(gl: &Gl, scene: &Scene, objects: &Objects, buffer: ReadBuffer) -> Option<Target> {
    // SAFETY: queries of the current context.
    let bound = unsafe { gl.get_parameter_framebuffer(glow::READ_FRAMEBUFFER_BINDING) };
    let Some(fb) = bound else {
        let dfb = scene.default_framebuffer;
        let format = match buffer {
            // SAFETY: as above.
            ReadBuffer::Color
                if unsafe { gl.get_parameter_i32(glow::READ_BUFFER) } as u32 == glow::NONE =>
            {
                return None
            }
            ReadBuffer::Color => Format::Rgba8,
            ReadBuffer::Depth | ReadBuffer::Stencil => Format::Depth24Stencil8,
        };
        return Some(Target {
            format,
            width: dfb.width,
            height: dfb.height,
            has_stencil: true,
        });
    };
    let index = objects.framebuffers.iter().position(|&f| f == fb)?;
    let framebuffer = &scene.framebuffers[index];
    let attachment = match buffer {
        ReadBuffer::Color => {
            // SAFETY: as above.
            let rb = unsafe { gl.get_parameter_i32(glow::READ_BUFFER) } as u32;
            let i = rb.checked_sub(glow::COLOR_ATTACHMENT0).filter(|&i| i < 8)?;
            let point = AttachmentPoint::Color(i as u8);
            framebuffer
                .attachments
                .iter()
                .find_map(|(p, a)| (*p == point).then_some(*a))?
        }
        ReadBuffer::Depth => framebuffer.depth()?,
        ReadBuffer::Stencil => framebuffer.stencil()?,
    };
    let has_stencil = framebuffer.stencil().is_some();
    let (format, width, height) = match attachment {
        Attachment::Texture { texture, level } => {
            let t = &scene.textures[texture as usize];
            (
                t.format,
                (t.width >> level).max(1),
                (t.height >> level).max(1),
            )
        }
        Attachment::Renderbuffer(r) => {
            let r = &scene.renderbuffers[r as usize];
            (r.format, r.width, r.height)
        }
    };
    Some(Target {
        format,
        width,
        height,
        has_stencil,
    })
}
