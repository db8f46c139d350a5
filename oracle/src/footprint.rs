//! What predicting and judging a scene may allocate, known before anything runs: the stack's
//! storage for every image the scene declares, and the oracle's texels.
//!
//! The oracle holds an image plane as one texel until something writes it (store.rs), so the
//! bound follows the commands: a plane counts in full when a command may write it, each
//! read-back keeps a dense copy (and the stack's image of it), and the largest temporary (a
//! draw's fragments, a blit's source copy, a judged read-back) counts once. Texels are counted
//! at one alternative each; a texel with several holds up to `MAX_ALTERNATIVES` more on the
//! heap (ties, invariance, unmodelled draws), which the bound leaves out.

use std::collections::HashSet;
use std::fmt;
use std::mem::size_of;

use umbra_cases::ir::{Command, Format, FramebufferRef, Program, Rect, Scene, Vertex};

use crate::draw::Batches;
use crate::framebuffer;
use crate::memory::{level_size, ImageId};
use crate::range::Rgba;
use crate::store::Texel;

/// Bytes of one texel the oracle holds.
const TEXEL_BYTES: u64 = size_of::<Texel>() as u64;
/// Bytes per texel of a read-back as the stack returns it (four 32-bit channels at most).
const RETURNED_BYTES: u64 = 16;
/// Bytes per texel of a read-back while it is judged: the stack's values as f64, and a copy of
/// the expected plane where the read-back is observed through a shader.
const JUDGED_BYTES: u64 = TEXEL_BYTES + 4 * size_of::<f64>() as u64;
/// softpipe's tile cache holds a binary32 colour per texel of a colour image drawn to.
const TILE_CACHE_BYTES: u64 = size_of::<Option<[f32; 4]>>() as u64;

/// The parts of the bound, in bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Footprint {
    /// The stack's storage for every declared image (all levels, the default framebuffer).
    pub storage: u64,
    /// Oracle planes that a command may write, dense, with softpipe's held colours.
    pub written: u64,
    /// Every read-back: the oracle's dense copy and the stack's image.
    pub readbacks: u64,
    /// The largest temporary of one command.
    pub transient: u64,
}

impl Footprint {
    pub fn total(&self) -> u64 {
        self.storage
            .saturating_add(self.written)
            .saturating_add(self.readbacks)
            .saturating_add(self.transient)
    }
}

impl fmt::Display for Footprint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} (stack storage {}, written planes {}, read-backs {}, largest temporary {})",
            gib(self.total()),
            gib(self.storage),
            gib(self.written),
            gib(self.readbacks),
            gib(self.transient)
        )
    }
}

/// `bytes` in GiB, to two decimals.
pub fn gib(bytes: u64) -> String {
    format!("{:.2} GiB", bytes as f64 / (1u64 << 30) as f64)
}

/// The bound on what predicting and judging `scene` may allocate, in bytes.
pub fn worst_case(scene: &Scene) -> u64 {
    of(scene).total()
}

/// The bound on what predicting and judging `scene` may allocate, by part.
pub fn of(scene: &Scene) -> Footprint {
    let mut fp = Footprint {
        storage: declared(scene)
            .iter()
            .map(|(format, w, h)| pixels(*w, *h) * stack_bytes(*format))
            .sum(),
        ..Footprint::default()
    };
    let mut draw_fb = FramebufferRef::Default;
    let mut read_fb = FramebufferRef::Default;
    let d = scene.default_framebuffer;
    let mut viewport = Rect {
        x: 0,
        y: 0,
        width: d.width,
        height: d.height,
    };
    let mut written: HashSet<ImageId> = HashSet::new();
    // A batch of draws holds all its fragments at once: the bytes of the batch being summed.
    let mut batches = Batches::default();
    let mut batch_bytes = 0u64;
    for (i, c) in scene.commands.iter().enumerate() {
        match c {
            Command::BindDrawFramebuffer(fb) => draw_fb = *fb,
            Command::BindReadFramebuffer(fb) => read_fb = *fb,
            Command::BindFramebuffer(fb) => (draw_fb, read_fb) = (*fb, *fb),
            Command::Viewport(r) => viewport = *r,
            Command::Clear(_) | Command::ClearColorBuffer { .. } => {
                written.extend(framebuffer::all_images(scene, draw_fb));
            }
            Command::Draw(draw) => {
                written.extend(framebuffer::all_images(scene, draw_fb));
                let (w, h) = fb_size(scene, draw_fb);
                let per_fragment = crate::draw::CANDIDATE_BYTES as u64
                    + outputs(&draw.program) * size_of::<Rgba>() as u64;
                let fragments: u64 = draw
                    .vertices
                    .chunks_exact(3)
                    .map(|t| covered(t, viewport, (w, h)))
                    .sum();
                // A triangle of unknown facing is rasterized once per face.
                let bytes = fragments.saturating_mul(2 * per_fragment);
                batch_bytes = match batches.at(&scene.commands, i) {
                    Some(_) => bytes,
                    None => batch_bytes.saturating_add(bytes),
                };
                fp.transient = fp.transient.max(batch_bytes);
            }
            Command::Blit(_) => {
                written.extend(framebuffer::all_images(scene, draw_fb));
                let source = largest_plane(scene, read_fb) * TEXEL_BYTES;
                fp.transient = fp.transient.max(source);
            }
            Command::GenerateMipmap(t) => {
                let levels = scene.textures.get(*t as usize).map_or(0, |t| t.levels);
                written.extend((0..levels).map(|level| ImageId::Texture { texture: *t, level }));
            }
            Command::ReadBack(_) => {
                let texels = largest_plane(scene, read_fb);
                fp.readbacks = fp
                    .readbacks
                    .saturating_add(texels * (TEXEL_BYTES + RETURNED_BYTES));
                fp.transient = fp.transient.max(texels * JUDGED_BYTES);
            }
            _ => {}
        }
    }
    for id in written {
        let (format, w, h) = image(scene, id);
        let per_texel = TEXEL_BYTES * planes(format)
            + if format.is_color() {
                TILE_CACHE_BYTES
            } else {
                0
            };
        fp.written = fp.written.saturating_add(pixels(w, h) * per_texel);
    }
    fp
}

/// Every image the scene declares: format and size.
fn declared(scene: &Scene) -> Vec<(Format, u32, u32)> {
    let d = scene.default_framebuffer;
    let mut all = vec![
        (Format::Rgba8, d.width, d.height),
        (Format::Depth24Stencil8, d.width, d.height),
    ];
    for t in &scene.textures {
        for l in 0..t.levels {
            let (w, h) = level_size(t.width, t.height, l);
            all.push((t.format, w, h));
        }
    }
    all.extend(
        scene
            .renderbuffers
            .iter()
            .map(|r| (r.format, r.width, r.height)),
    );
    all
}

/// Format and size of image `id` (of a validated scene).
fn image(scene: &Scene, id: ImageId) -> (Format, u32, u32) {
    let d = scene.default_framebuffer;
    match id {
        ImageId::DefaultColor => (Format::Rgba8, d.width, d.height),
        ImageId::DefaultDepthStencil => (Format::Depth24Stencil8, d.width, d.height),
        ImageId::Texture { texture, level } => {
            let t = &scene.textures[texture as usize];
            let (w, h) = level_size(t.width, t.height, level);
            (t.format, w, h)
        }
        ImageId::Renderbuffer(r) => {
            let r = &scene.renderbuffers[r as usize];
            (r.format, r.width, r.height)
        }
    }
}

/// The oracle's planes of a format: colour, depth, stencil.
fn planes(format: Format) -> u64 {
    [format.is_color(), format.has_depth(), format.has_stencil()]
        .into_iter()
        .filter(|p| *p)
        .count() as u64
}

/// Bytes per texel a stack stores for `format` (RGB32F padded to four channels).
pub(crate) fn stack_bytes(format: Format) -> u64 {
    match format {
        Format::R8 | Format::Stencil8 => 1,
        Format::Depth16 => 2,
        Format::Rgba8
        | Format::Rgba8Snorm
        | Format::R32f
        | Format::Depth24Stencil8
        | Format::Depth32f => 4,
        Format::Rgba16f | Format::Depth32fStencil8 => 8,
        Format::Rgba32f | Format::Rgb32f => 16,
    }
}

fn pixels(w: u32, h: u32) -> u64 {
    w as u64 * h as u64
}

/// The texels of the largest image attached to `fb`.
fn largest_plane(scene: &Scene, fb: FramebufferRef) -> u64 {
    framebuffer::all_images(scene, fb)
        .into_iter()
        .map(|id| {
            let (_, w, h) = image(scene, id);
            pixels(w, h)
        })
        .max()
        .unwrap_or(0)
}

/// The size of `fb`: the intersection of its attachments (the default framebuffer's without).
fn fb_size(scene: &Scene, fb: FramebufferRef) -> (u32, u32) {
    let d = scene.default_framebuffer;
    framebuffer::all_images(scene, fb)
        .into_iter()
        .map(|id| {
            let (_, w, h) = image(scene, id);
            (w, h)
        })
        .reduce(|(w, h), (iw, ih)| (w.min(iw), h.min(ih)))
        .unwrap_or((d.width, d.height))
}

/// Shader outputs a fragment of `program` carries.
fn outputs(program: &Program) -> u64 {
    match program {
        Program::Outputs(s) => s.len().max(1) as u64,
        Program::DepthOfField(_) | Program::MotionBlur(_) => 1,
    }
}

/// Pixels a triangle may cover: its window-space bounding box (a pixel of slack on each side)
/// inside the viewport and the framebuffer; none with a vertex at w <= 0 (not rasterized).
pub(crate) fn covered(tri: &[Vertex], vp: Rect, (width, height): (u32, u32)) -> u64 {
    if tri.iter().any(|v| v.position[3] <= 0.0) {
        return 0;
    }
    let axis = |c: usize, origin: i32, extent: u32, limit: u32| -> u64 {
        let lo_limit = (origin as i64).max(0);
        let hi_limit = (origin as i64 + extent as i64).min(limit as i64);
        let window: Vec<f64> = tri
            .iter()
            .map(|v| {
                let ndc = v.position[c] as f64 / v.position[3] as f64;
                origin as f64 + (ndc + 1.0) * extent as f64 / 2.0
            })
            .collect();
        let (mut lo, mut hi) = (lo_limit, hi_limit);
        if window.iter().all(|w| w.is_finite()) {
            let min = window.iter().copied().fold(f64::INFINITY, f64::min);
            let max = window.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            lo = lo.max((min.floor() as i64).saturating_sub(1));
            hi = hi.min((max.ceil() as i64).saturating_add(1));
        }
        (hi - lo).max(0) as u64
    };
    axis(0, vp.x, vp.width, width) * axis(1, vp.y, vp.height, height)
}
