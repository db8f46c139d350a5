//! IR internal formats and the wgpu texture formats that hold them.

use umbra_cases::ir::Format;

use super::device::Caps;

/// The wgpu format for `format`, or why this stack has none.
pub fn texture_format(format: Format, caps: &Caps) -> Result<wgpu::TextureFormat, String> {
    use wgpu::TextureFormat as T;
    Ok(match format {
        Format::Rgba8 => T::Rgba8Unorm,
        Format::Rgba8Snorm => T::Rgba8Snorm,
        Format::R8 => T::R8Unorm,
        Format::Rgba16f => T::Rgba16Float,
        Format::Rgba32f => T::Rgba32Float,
        Format::Rgb32f => {
            return Err(
                "RGB32F has no wgpu format (WebGPU has no 3-channel 32-bit float format)".into(),
            )
        }
        Format::R32f => T::R32Float,
        Format::Depth16 => T::Depth16Unorm,
        Format::Depth24Stencil8 => T::Depth24PlusStencil8,
        Format::Depth32f => T::Depth32Float,
        Format::Depth32fStencil8 => {
            if !caps.depth32f_stencil8 {
                return Err(
                    "DEPTH32F_STENCIL8 needs Features::DEPTH32FLOAT_STENCIL8, which the adapter lacks".into(),
                );
            }
            T::Depth32FloatStencil8
        }
        Format::Stencil8 => T::Stencil8,
    })
}
