//! How Mesa 22.3.6 lays out a buffer's rows in memory, as far as an overlapping copy shows it
//! (cases/corpus/measured-blit-overlap-rows-in-memory-order.ron and its notes in blit.rs): a
//! copy of whole rows is one move when the rows lie end to end, else one move per row.

use umbra_cases::ir::Format;

use crate::model::Driver;

/// Bytes of one texel of `format` as Mesa stores it; `None` where not measured (RGB32F).
fn texel_bytes(format: Format) -> Option<u64> {
    (format != Format::Rgb32f).then(|| crate::footprint::stack_bytes(format))
}

/// Whether `driver` keeps the `width`-texel rows of a `format` buffer end to end; `None` when
/// not known. Row strides: softpipe's textures and renderbuffers are unpadded and its window
/// colour buffer is padded to 64 bytes; llvmpipe's (and so zink's, through lavapipe) are padded
/// to 64 bytes, llvmpipe's window colour buffer to 64 texels. Measured: whole rows of a 16-wide
/// RGBA8 texture move at once on all three, of a 16-wide window buffer on softpipe and zink
/// only, of 64-wide ones on all three; rows of 1-, 4- and 8-wide ones move one by one except
/// in softpipe's textures.
pub fn rows_contiguous(
    driver: Driver,
    format: Format,
    width: u32,
    default_framebuffer: bool,
) -> Option<bool> {
    let bytes = texel_bytes(format)?;
    let row = bytes * width as u64;
    let window_color = default_framebuffer && format.is_color();
    let stride = match (driver, window_color) {
        (Driver::Softpipe, false) => row,
        (Driver::Llvmpipe, true) => (width as u64).next_multiple_of(64) * bytes,
        (Driver::Softpipe | Driver::Llvmpipe | Driver::Zink | Driver::Lavapipe, _) => {
            row.next_multiple_of(64)
        }
    };
    Some(stride == row)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_lie_end_to_end_where_the_stride_needs_no_padding() {
        let rgba8 = |d, w, window| rows_contiguous(d, Format::Rgba8, w, window);
        // The measured cases.
        assert_eq!(rgba8(Driver::Llvmpipe, 16, false), Some(true));
        assert_eq!(rgba8(Driver::Llvmpipe, 8, false), Some(false));
        assert_eq!(rgba8(Driver::Llvmpipe, 16, true), Some(false));
        assert_eq!(rgba8(Driver::Llvmpipe, 64, true), Some(true));
        assert_eq!(rgba8(Driver::Zink, 16, true), Some(true));
        assert_eq!(rgba8(Driver::Softpipe, 1, false), Some(true));
        assert_eq!(rgba8(Driver::Softpipe, 4, true), Some(false));
        assert_eq!(rgba8(Driver::Softpipe, 16, true), Some(true));
        // A window's depth buffer is laid out as a texture.
        let ds = |d, w| rows_contiguous(d, Format::Depth24Stencil8, w, true);
        assert_eq!(ds(Driver::Softpipe, 1), Some(true));
        assert_eq!(ds(Driver::Llvmpipe, 16), Some(true));
        assert_eq!(
            rows_contiguous(Driver::Llvmpipe, Format::R8, 32, false),
            Some(false)
        );
        assert_eq!(
            rows_contiguous(Driver::Llvmpipe, Format::Rgb32f, 64, false),
            None
        );
    }
}
