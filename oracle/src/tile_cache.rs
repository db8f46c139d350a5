//! softpipe's colour tile cache (sp_tile_cache.c), which its profile models: a UNORM, SNORM or
//! binary16 colour buffer's tiles are held as binary32 values while they are drawn to. A clear fills them with
//! the clear colour as given (not clamped or converted); a fragment written without blending
//! is held as the shader wrote it; blending reads and writes the held values. The buffer gets
//! the converted values when the cache is flushed (a read-back, a blit, a clear that maps a
//! depth/stencil image: [`writes_back`], [`writes_back_after`]; a slot's cache when the slot's
//! image changes at the next draw or clear: [`Executor::set_tile_slots`]), which are the raw
//! values the oracle stores all along. Reading held
//! values, not stored ones, is a softpipe bug for values outside [0, 1] (GL 4.6 §17.3.6: blending
//! reads the framebuffer) and within them a precision the spec allows.

use std::collections::HashMap;

use umbra_cases::ir::{BlendState, Blit, ChannelType, Clear, Command, FramebufferStatus};

use crate::blend::{snorm, softpipe};
use crate::blit::Axis;
use crate::completeness;
use crate::convert::{
    half, snorm_read_reciprocal, snorm_softpipe, unorm_read_reciprocal, unorm_rne,
};
use crate::driver_bug::DriverBug;
use crate::execute::Executor;
use crate::framebuffer;
use crate::memory::{Image, ImageId};
use crate::range::{Range, Rgba};

/// The binary32 values held for the texels drawn to since the last flush.
#[derive(Debug, Clone, Default)]
pub struct TileCache {
    held: HashMap<ImageId, Held>,
    /// softpipe has drawn or cleared since the last flush (its `dirty_render_cache`): only then
    /// does mapping a bound image write the cache back.
    dirty: bool,
    /// The colour image of each slot as softpipe last had its framebuffer set (at the last
    /// draw or clear): `None` before the first.
    slots: Option<Vec<Option<ImageId>>>,
}

/// One image's held values: a slot per texel, row-major.
#[derive(Debug, Clone)]
struct Held {
    width: u32,
    texels: Vec<Option<[f32; 4]>>,
}

impl TileCache {
    /// The value held for texel `(x, y)` of `id`, if the cache holds one.
    pub fn get(&self, id: ImageId, x: u32, y: u32) -> Option<[f32; 4]> {
        let held = self.held.get(&id)?;
        held.texels[(y * held.width + x) as usize]
    }

    /// Holds `value` for texel `(x, y)` of `id`, a `width` x `height` image.
    pub fn set(
        &mut self,
        id: ImageId,
        (width, height): (u32, u32),
        x: u32,
        y: u32,
        value: [f32; 4],
    ) {
        let held = self.held.entry(id).or_insert_with(|| Held {
            width,
            texels: vec![None; (width * height) as usize],
        });
        held.texels[(y * held.width + x) as usize] = Some(value);
    }

    /// Forgets what texel `(x, y)` of `id` holds (its value is no longer known exactly).
    pub fn forget(&mut self, id: ImageId, x: u32, y: u32) {
        if let Some(held) = self.held.get_mut(&id) {
            held.texels[(y * held.width + x) as usize] = None;
        }
    }

    /// Writes every held value back: from now on each texel reads as stored.
    pub fn flush(&mut self) {
        self.held.clear();
        self.dirty = false;
    }

    /// softpipe's framebuffer set to colour images `slots` (sp_set_framebuffer_state): the
    /// cache of each slot whose image changes is written back, the others keep what they hold.
    pub fn set_slots(&mut self, slots: Vec<Option<ImageId>>) {
        if let Some(old) = &self.slots {
            let n = old.len().max(slots.len());
            let at = |v: &[Option<ImageId>], i: usize| v.get(i).copied().flatten();
            for i in 0..n {
                if at(old, i) != at(&slots, i) {
                    if let Some(id) = at(old, i) {
                        self.held.remove(&id);
                    }
                }
            }
        }
        self.slots = Some(slots);
    }

    /// softpipe rendered (a draw, a clear, a blit or mipmap generation, which draw through
    /// its blitter) since the last flush.
    pub fn rendered(&mut self) {
        self.dirty = true;
    }

    /// Whether softpipe has rendered since the last flush.
    pub fn is_dirty(&self) -> bool {
        self.dirty
    }
}

/// Whether a clear maps the depth/stencil image to keep the aspect it does not clear: a clear
/// of one aspect, unless that aspect is stencil under a write mask that keeps some of its 8
/// bits (`stencil_write_mask`, the front one), which Mesa clears by drawing a quad (measured
/// with a mask of 0x4, a stencil-only clear and a colour-and-stencil clear both leave the held
/// colour, with 0xff neither does; gen-3-535 of seed 3).
fn maps_depth_stencil(clear: &Clear, stencil_write_mask: u32) -> bool {
    let masked_stencil = clear.stencil.is_some() && stencil_write_mask & 0xff != 0xff;
    clear.depth.is_some() != clear.stencil.is_some() && !masked_stencil
}

/// Whether softpipe writes its whole cache back before command `c` (sp_tile_cache.c): before a
/// blit (one Mesa refuses or clips to nothing never reaches softpipe:
/// [`Executor::blit_clipped_away`]) or mipmap generation reads images, before a read-back, and
/// when a clear maps the depth/stencil image
/// ([`maps_depth_stencil`]; measured: a stencil-only clear between a colour clear and a blend
/// makes the blend read the stored colour). Such a clear also writes back after it: it clears
/// colour first ([`writes_back_after`]).
pub fn writes_back(c: &Command, stencil_write_mask: u32) -> bool {
    match c {
        Command::Blit(_) | Command::GenerateMipmap(_) | Command::ReadBack(_) => true,
        Command::Clear(clear) => maps_depth_stencil(clear, stencil_write_mask),
        _ => false,
    }
}

/// Whether command `c` sets softpipe's framebuffer (Mesa validates it lazily, at the next draw
/// or clear; binds and glDrawBuffers only mark it changed): [`Executor::set_tile_slots`].
pub fn sets_framebuffer(c: &Command) -> bool {
    match c {
        Command::Draw(_) => true,
        Command::Clear(clear) => {
            clear.color.is_some() || clear.depth.is_some() || clear.stencil.is_some()
        }
        _ => false,
    }
}

/// Whether softpipe writes its cache back after command `c` when it had rendered since the last
/// flush ([`TileCache::is_dirty`] before `c`): a clear of colour and one aspect of a
/// depth/stencil image clears the colour into the cache, then maps the depth/stencil image to
/// keep the other aspect, which writes the cache back only while rendering is pending (measured:
/// colour and stencil cleared in one glClear right after a full clear, a blend into RGBA16F reads
/// the stored, truncated colour, gen-1-386; as the first command, or after a read-back, the held
/// one: seed 3's gen-3-535 by hand, cases/corpus/measured-softpipe-masked-stencil-clear.ron).
pub fn writes_back_after(c: &Command, stencil_write_mask: u32) -> bool {
    matches!(c, Command::Clear(clear)
        if clear.color.is_some() && maps_depth_stencil(clear, stencil_write_mask))
}

/// The softpipe profile's use of the cache.
impl Executor<'_> {
    /// Whether blit `b` never reaches softpipe, so that it writes nothing back: Mesa refuses it
    /// on an incomplete framebuffer (INVALID_FRAMEBUFFER_OPERATION; measured: blits from a
    /// framebuffer with no attachment in seed 1's gen-1-123 and gen-1-361 leave the held
    /// clear) or as an INVALID_OPERATION (measured: LINEAR with the depth or the stencil bit,
    /// and depth formats that differ, each between a clear and a blend:
    /// cases/corpus/measured-softpipe-refused-blit-keeps-held-clear.ron), or clips it to
    /// nothing, a rectangle with no pixel inside its framebuffer (measured: such a blit between
    /// a clear and a blend of a 1x1 default framebuffer leaves the held clear, gen-1-403 of
    /// seed 1).
    pub(crate) fn blit_clipped_away(&self, b: &Blit) -> bool {
        let (read, draw) = (self.ctx.read_framebuffer, self.ctx.draw_framebuffer);
        let complete = |fb| {
            completeness::status(self.model, self.scene, fb)
                .iter()
                .all(|s| *s == FramebufferStatus::Complete)
        };
        if !complete(read) || !complete(draw) || self.blit_invalid_operation(b) {
            return true;
        }
        let ax = Axis::new(b.src[0], b.src[2], b.dst[0], b.dst[2]);
        let ay = Axis::new(b.src[1], b.src[3], b.dst[1], b.dst[3]);
        let misses = |(lo, hi): (i64, i64), extent: u32| hi <= 0 || lo >= extent as i64;
        let (dw, dh) = framebuffer::size(self.scene, &self.memory, draw);
        let (rw, rh) = framebuffer::size(self.scene, &self.memory, read);
        ax.is_empty()
            || ay.is_empty()
            || misses(ax.dst_span(), dw)
            || misses(ay.dst_span(), dh)
            || misses(ax.src_span(), rw)
            || misses(ay.src_span(), rh)
    }

    /// Before a draw or clear on a complete framebuffer (`c`, [`sets_framebuffer`]): softpipe's
    /// framebuffer set to the draw framebuffer's colour images, slot by slot, writing back the
    /// cache of each slot whose image changed (measured: a bind of another framebuffer and back,
    /// or glDrawBuffers that leaves the slots as they were, between a clear and a blend leaves
    /// the held clear; cases/corpus/measured-softpipe-lazy-framebuffer-keeps-held-clear.ron).
    pub(crate) fn set_tile_slots(&mut self, c: &Command) {
        let draw = self.ctx.draw_framebuffer;
        let complete = completeness::status(self.model, self.scene, draw)
            .iter()
            .all(|s| *s == FramebufferStatus::Complete);
        if !self.model.has(DriverBug::SoftpipeTileCache) || !sets_framebuffer(c) || !complete {
            return;
        }
        let slots = self
            .ctx
            .draw_buffers_of(draw)
            .into_iter()
            .map(|b| framebuffer::color_image(self.scene, draw, b))
            .collect();
        self.tile_cache.set_slots(slots);
    }

    /// True when softpipe's tile cache holds image `id`: the softpipe profile, UNORM, SNORM or
    /// binary16 colour (a binary32 buffer holds what it stores).
    pub(crate) fn tile_cached(&self, id: ImageId) -> bool {
        self.model.has(DriverBug::SoftpipeTileCache) && cached(self.memory.image(id)).is_some()
    }

    /// The value softpipe blends with at texel `(x, y)` of `id`: the held one, or the stored
    /// one as the cache loads it (util_format's ubyte_to_float, `max(fl(raw * fl(1/127)), -1)`
    /// for SNORM, a binary16 value as is; missing channels 0, alpha 1). `None` when the stored
    /// value is not known exactly.
    pub(crate) fn held(&self, id: ImageId, x: u32, y: u32) -> Option<[f32; 4]> {
        if let Some(v) = self.tile_cache.get(id, x, y) {
            return Some(v);
        }
        let image = self.memory.image(id);
        let ty = cached(image)?;
        let t = image.color.as_ref()?.texel(x, y);
        if !t.is_exact() {
            return None;
        }
        let raw = t.alternatives[0].value;
        let n = image.format.color_channels();
        let load = |v: f64| match ty {
            ChannelType::Unorm(bits) => unorm_read_reciprocal(v, bits) as f32,
            ChannelType::Snorm(bits) => snorm_read_reciprocal(v, bits) as f32,
            _ => v as f32,
        };
        Some(std::array::from_fn(|c| match c {
            _ if c < n => load(raw[c].lo),
            3 => 1.0,
            _ => 0.0,
        }))
    }

    fn size(&self, id: ImageId) -> (u32, u32) {
        let image = self.memory.image(id);
        (image.width, image.height)
    }

    /// A clear of `[x0, x1) x [y0, y1)` with `color` through `mask`, after the stored texels took
    /// it: the cache holds the colour as given.
    pub(crate) fn hold_clear(
        &mut self,
        id: ImageId,
        rect: [u32; 4],
        color: [f32; 4],
        mask: [bool; 4],
    ) {
        let [x0, y0, x1, y1] = rect;
        let size = self.size(id);
        for y in y0..y1 {
            for x in x0..x1 {
                match self.held(id, x, y) {
                    Some(old) => {
                        let v = std::array::from_fn(|c| if mask[c] { color[c] } else { old[c] });
                        self.tile_cache.set(id, size, x, y, v);
                    }
                    // The texel was stored first, so it is unknown only where the mask kept
                    // channels nothing wrote: the cache knows no whole colour either.
                    None => self.tile_cache.forget(id, x, y),
                }
            }
        }
    }

    /// A fragment of colour `src` written to texel `(x, y)` of `id` through `mask` with blend
    /// `state`: the raw value stored from what the cache then holds (`stored`, already converted
    /// by the caller, with the masked and missing channels it keeps). On a normalized buffer an
    /// inexact source is blended at its two ends (clamped, so finite) and the stored results
    /// joined, as a profile's blend of an interval is (blend.rs); the cache then no longer
    /// knows the texel's value. `None` when the held value is not known, or the source of a
    /// binary16 buffer is inexact (the caller's prediction stands).
    pub(crate) fn hold_fragment(
        &mut self,
        id: ImageId,
        (x, y): (u32, u32),
        state: &BlendState,
        mask: [bool; 4],
        src: Rgba,
        stored: Rgba,
    ) -> Option<Rgba> {
        let exact = src.iter().all(|r| r.is_exact());
        let ty = cached(self.memory.image(id))
            .filter(|ty| exact || matches!(ty, ChannelType::Unorm(_) | ChannelType::Snorm(_)));
        let (Some(old), Some(ty)) = (self.held(id, x, y), ty) else {
            self.tile_cache.forget(id, x, y);
            return None;
        };
        let n = self.memory.image(id).format.color_channels();
        let held = |src: [f64; 4]| -> [f32; 4] {
            let new = self.held_blend(state, ty, n, src, old);
            std::array::from_fn(|c| if mask[c] { new[c] } else { old[c] })
        };
        let store = |v: f32| match ty {
            ChannelType::Unorm(bits) => unorm_rne(v as f64, bits),
            ChannelType::Snorm(bits) => snorm_softpipe(v as f64, bits),
            // Measured: binary32 to binary16 truncates (convert.rs).
            _ => half::round_toward_zero(v as f64),
        };
        let lo = held(src.map(|r| r.lo));
        let hi = if exact { lo } else { held(src.map(|r| r.hi)) };
        if exact {
            let size = self.size(id);
            self.tile_cache.set(id, size, x, y, lo);
        } else {
            self.tile_cache.forget(id, x, y);
        }
        Some(std::array::from_fn(|c| {
            if c < n && mask[c] {
                Range::new(store(lo[c]), store(hi[c]))
            } else {
                stored[c]
            }
        }))
    }

    /// What softpipe's blend of `src` with the held `old` leaves in the cache, every channel.
    fn held_blend(
        &self,
        state: &BlendState,
        ty: ChannelType,
        n: usize,
        src: [f64; 4],
        old: [f32; 4],
    ) -> [f32; 4] {
        let k = self.ctx.blend_color;
        match (state.enabled, ty) {
            (false, _) => src.map(|v| v as f32),
            (true, ChannelType::Unorm(_)) => softpipe::unorm8_held(state, src, old, k),
            (true, ChannelType::Snorm(_)) if self.model.fixes(DriverBug::SoftpipeSnormBlend) => {
                snorm::conforming_held(state, src, old, k)
            }
            (true, ChannelType::Snorm(_)) => snorm::softpipe_held(state, src, old, k),
            // binary16: blended in binary32 from the held values, held unrounded.
            (true, _) => {
                let dst = old.map(|v| v as f64);
                softpipe::float(state, ChannelType::Float32, n, src, dst, k).map(|v| v as f32)
            }
        }
    }
}

/// The channel type of a colour image the cache holds apart from what it stores: normalized
/// or binary16 (a colour format's image always has its colour plane).
fn cached(image: &Image) -> Option<ChannelType> {
    match image.format.color_type()? {
        ty @ (ChannelType::Unorm(_) | ChannelType::Snorm(_) | ChannelType::Float16) => Some(ty),
        _ => None,
    }
}
