//! Every image a scene creates (GL 4.6 §8.5 textures, §9.2.4 renderbuffers, the default
//! framebuffer), held as planes.

use umbra_cases::ir::{Attachment, Format, Scene};

use crate::outcome::JointTable;
use crate::range::Range;
use crate::rule::{Rule, Rules};
use crate::store::{Aspect, Plane, Texel};

/// One image: its colour, depth and stencil planes (those its format has).
#[derive(Debug, Clone)]
pub struct Image {
    pub format: Format,
    pub width: u32,
    pub height: u32,
    pub color: Option<Plane>,
    pub depth: Option<Plane>,
    pub stencil: Option<Plane>,
    /// Writes other than a draw's fragments so far: a joint record made before one is stale.
    pub writes: u64,
}

/// Names an image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ImageId {
    DefaultColor,
    DefaultDepthStencil,
    Texture { texture: u32, level: u32 },
    Renderbuffer(u32),
}

impl ImageId {
    pub fn of(attachment: Attachment) -> ImageId {
        match attachment {
            Attachment::Texture { texture, level } => ImageId::Texture { texture, level },
            Attachment::Renderbuffer(r) => ImageId::Renderbuffer(r),
        }
    }
}

/// Storage never written: every value allowed (GL 4.6 §8.5, §9.2.4). Uniform: it holds one
/// texel until something writes part of it.
fn undefined_plane(format: Format, aspect: Aspect, width: u32, height: u32) -> Plane {
    let texel = Texel {
        rules: Rules::one(Rule::UndefinedContents),
        ..Texel::exact([Range::ANY; 4])
    };
    Plane::uniform(format, aspect, width, height, texel)
}

impl Image {
    /// New storage with undefined contents (uniform planes: nothing per pixel yet).
    pub fn new(format: Format, width: u32, height: u32) -> Image {
        let plane = |has: bool, aspect| has.then(|| undefined_plane(format, aspect, width, height));
        Image {
            format,
            width,
            height,
            color: plane(format.is_color(), Aspect::Color),
            depth: plane(format.has_depth(), Aspect::Depth),
            stencil: plane(format.has_stencil(), Aspect::Stencil),
            writes: 0,
        }
    }

    /// Every texel that differs from `before`'s (this image before a command) may also hold
    /// what it held then, by `rule`: the command may not have happened. A change other than by
    /// a draw's fragments: the image's joint records are stale (outcome.rs).
    pub fn admit(&mut self, before: &Image, rule: Rule) {
        let planes = [
            (&mut self.color, &before.color),
            (&mut self.depth, &before.depth),
            (&mut self.stencil, &before.stencil),
        ];
        for (now, was) in planes {
            if let (Some(now), Some(was)) = (now.as_mut(), was.as_ref()) {
                now.admit(was, rule);
            }
        }
        self.writes += 1;
    }

    pub fn plane(&self, aspect: Aspect) -> Option<&Plane> {
        match aspect {
            Aspect::Color => self.color.as_ref(),
            Aspect::Depth => self.depth.as_ref(),
            Aspect::Stencil => self.stencil.as_ref(),
        }
    }

    pub fn plane_mut(&mut self, aspect: Aspect) -> Option<&mut Plane> {
        match aspect {
            Aspect::Color => self.color.as_mut(),
            Aspect::Depth => self.depth.as_mut(),
            Aspect::Stencil => self.stencil.as_mut(),
        }
    }
}

/// All images of a scene.
#[derive(Debug, Clone)]
pub struct Memory {
    pub default_color: Image,
    pub default_depth_stencil: Image,
    /// textures[t][level]
    pub textures: Vec<Vec<Image>>,
    pub renderbuffers: Vec<Image>,
    /// The pixels whose outcomes are correlated across aspects (outcome.rs).
    pub joint: JointTable,
}

/// Size of mip level `level` of a `width` x `height` texture (GL 4.6 §8.14.3).
pub fn level_size(width: u32, height: u32, level: u32) -> (u32, u32) {
    ((width >> level).max(1), (height >> level).max(1))
}

impl Memory {
    pub fn new(scene: &Scene) -> Memory {
        let d = scene.default_framebuffer;
        Memory {
            default_color: Image::new(Format::Rgba8, d.width, d.height),
            default_depth_stencil: Image::new(Format::Depth24Stencil8, d.width, d.height),
            textures: scene
                .textures
                .iter()
                .map(|t| {
                    (0..t.levels)
                        .map(|l| {
                            let (w, h) = level_size(t.width, t.height, l);
                            Image::new(t.format, w, h)
                        })
                        .collect()
                })
                .collect(),
            renderbuffers: scene
                .renderbuffers
                .iter()
                .map(|r| Image::new(r.format, r.width, r.height))
                .collect(),
            joint: JointTable::default(),
        }
    }

    /// Texels held by every plane of every image.
    pub fn texels_held(&self) -> usize {
        [&self.default_color, &self.default_depth_stencil]
            .into_iter()
            .chain(self.textures.iter().flatten())
            .chain(&self.renderbuffers)
            .flat_map(|i| [&i.color, &i.depth, &i.stencil])
            .flatten()
            .map(Plane::held)
            .sum()
    }

    /// The image `id`; ids come from validated scenes.
    pub fn image(&self, id: ImageId) -> &Image {
        match id {
            ImageId::DefaultColor => &self.default_color,
            ImageId::DefaultDepthStencil => &self.default_depth_stencil,
            ImageId::Texture { texture, level } => &self.textures[texture as usize][level as usize],
            ImageId::Renderbuffer(r) => &self.renderbuffers[r as usize],
        }
    }

    /// The image `id` for a write other than a draw's fragments: its joint records go stale.
    pub fn image_mut(&mut self, id: ImageId) -> &mut Image {
        let image = self.image_mut_by_draw(id);
        image.writes += 1;
        image
    }

    /// The image `id` for a draw's fragment, which keeps the pixel's joint record itself.
    pub fn image_mut_by_draw(&mut self, id: ImageId) -> &mut Image {
        match id {
            ImageId::DefaultColor => &mut self.default_color,
            ImageId::DefaultDepthStencil => &mut self.default_depth_stencil,
            ImageId::Texture { texture, level } => {
                &mut self.textures[texture as usize][level as usize]
            }
            ImageId::Renderbuffer(r) => &mut self.renderbuffers[r as usize],
        }
    }
}
