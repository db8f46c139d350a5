//! The scene's images as wgpu textures: scene textures, renderbuffers and the default
//! framebuffer (an RGBA8 colour texture and a Depth24PlusStencil8 texture).

use umbra_cases::ir::{Format, Scene};

use super::device::Gpu;
use super::formats::texture_format;

/// Which image an attachment or a read names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Image {
    Texture(u32),
    Renderbuffer(u32),
    DefaultColor,
    DefaultDepthStencil,
}

/// One mip level of an image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ImageRef {
    pub image: Image,
    pub level: u32,
}

/// A created texture and what it stands for.
pub struct Tex {
    pub texture: wgpu::Texture,
    pub ir_format: Format,
    pub format: wgpu::TextureFormat,
    pub width: u32,
    pub height: u32,
    /// The adapter allows this format as a render attachment.
    pub renderable: bool,
}

/// Every image of one scene.
pub struct Resources {
    textures: Vec<Tex>,
    renderbuffers: Vec<Tex>,
    default_color: Tex,
    default_ds: Tex,
}

impl Resources {
    /// Creates the scene's images; a format the stack lacks is `Err` with the reason.
    pub fn new(gpu: &Gpu, scene: &Scene) -> Result<Resources, String> {
        let mut textures = Vec::new();
        for (i, t) in scene.textures.iter().enumerate() {
            let tex = create(gpu, t.format, t.width, t.height, t.levels)
                .map_err(|e| format!("textures[{i}]: {e}"))?;
            textures.push(tex);
        }
        let mut renderbuffers = Vec::new();
        for (i, r) in scene.renderbuffers.iter().enumerate() {
            let tex = create(gpu, r.format, r.width, r.height, 1)
                .map_err(|e| format!("renderbuffers[{i}]: {e}"))?;
            renderbuffers.push(tex);
        }
        let d = scene.default_framebuffer;
        Ok(Resources {
            textures,
            renderbuffers,
            default_color: create(gpu, Format::Rgba8, d.width, d.height, 1)?,
            default_ds: create(gpu, Format::Depth24Stencil8, d.width, d.height, 1)?,
        })
    }

    pub fn tex(&self, image: Image) -> &Tex {
        match image {
            Image::Texture(i) => &self.textures[i as usize],
            Image::Renderbuffer(i) => &self.renderbuffers[i as usize],
            Image::DefaultColor => &self.default_color,
            Image::DefaultDepthStencil => &self.default_ds,
        }
    }

    /// Width and height of a level (`max(1, w >> l)`).
    pub fn size(&self, r: ImageRef) -> (u32, u32) {
        let t = self.tex(r.image);
        ((t.width >> r.level).max(1), (t.height >> r.level).max(1))
    }

    /// A view of one level with `aspect`.
    pub fn view(&self, r: ImageRef, aspect: wgpu::TextureAspect) -> wgpu::TextureView {
        self.tex(r.image)
            .texture
            .create_view(&wgpu::TextureViewDescriptor {
                base_mip_level: r.level,
                mip_level_count: Some(1),
                aspect,
                ..Default::default()
            })
    }
}

fn create(gpu: &Gpu, ir: Format, width: u32, height: u32, levels: u32) -> Result<Tex, String> {
    let format = texture_format(ir, &gpu.caps)?;
    let allowed = gpu
        .adapter
        .get_texture_format_features(format)
        .allowed_usages;
    let wanted = wgpu::TextureUsages::RENDER_ATTACHMENT
        | wgpu::TextureUsages::TEXTURE_BINDING
        | wgpu::TextureUsages::COPY_SRC
        | wgpu::TextureUsages::COPY_DST;
    let usage = wanted & allowed;
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    });
    Ok(Tex {
        texture,
        ir_format: ir,
        format,
        width,
        height,
        renderable: usage.contains(wgpu::TextureUsages::RENDER_ATTACHMENT),
    })
}
