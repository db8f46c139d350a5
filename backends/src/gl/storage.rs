//! A texture's storage: its levels allocated the way the context allows.

use umbra_cases::ir::Format;

use super::formats;
use super::tape::Gl;

/// Allocates `levels` levels of `name` (glTexStorage2D where available, else glTexImage2D per
/// level, as `texture_storage` says) with GL_TEXTURE_MAX_LEVEL = levels - 1; leaves GL_TEXTURE_2D bound to 0.
///
/// # Safety
/// `name` is a texture of the current context.
pub unsafe fn allocate_texture(
    gl: &Gl,
    texture_storage: bool,
    name: glow::Texture,
    format: Format,
    width: u32,
    height: u32,
    levels: u32,
) {
    gl.bind_texture(glow::TEXTURE_2D, Some(name));
    let internal = formats::internal(format);
    if texture_storage {
        gl.tex_storage_2d(
            glow::TEXTURE_2D,
            levels as i32,
            internal,
            width as i32,
            height as i32,
        );
    } else {
        let (client_format, client_type) = formats::upload(format);
        for l in 0..levels {
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                l as i32,
                internal as i32,
                (width >> l).max(1) as i32,
                (height >> l).max(1) as i32,
                0,
                client_format,
                client_type,
                glow::PixelUnpackData::Slice(None),
            );
        }
    }
    gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MAX_LEVEL, levels as i32 - 1);
    gl.bind_texture(glow::TEXTURE_2D, None);
}
