//! glBlitFramebuffer (GL 4.6 §18.3.1), pixel by pixel over the destination rectangle.
//!
//! Mapping: axis.rs, exact. NEAREST reads texel `floor(u)`. GL 4.6 §18.3.1 says only that the
//! source is stretched to fit (and that equal dimensions apply no filtering, so a same-size
//! blit is an exact copy); it fixes no arithmetic for `u`, which is then a floating-point
//! computation accurate to about 1 part in 10^5 (§2.3.4.1). So within `1e-5 |u|` of a texel
//! boundary, and at an integer `u`, either neighbouring texel may be read (Rule::BlitNearestTie);
//! elsewhere the texel is `floor(u)`. A blitter stepping `u` with fewer fraction bits would be
//! less accurate than §2.3.4.1 allows. LINEAR filters at `u - 1/2` as
//! textures do (sampling.rs), `u` on both axes of a scaled blit into a float format accurate to
//! GL's floating point: a weight may be that much off its exact value, and at a texel centre
//! the neighbouring texel may take that small a weight (llvmpipe and zink mix in about 2e-7 of
//! it on an unscaled axis: blit-linear-float-unscaled-axis-in-floating-point; a fixed-point
//! destination's rounding absorbs it). Reads outside the read buffer clamp to its edge, and
//! clamping to
//! the source rectangle is optional (Rule::BlitLinearClamp: both). Colour is converted (decode,
//! then encode as a shader output is); depth and stencil are copied raw (NEAREST only; the
//! caller rejects the rest). The scissor and the draw buffer bound the destination.
//!
//! A destination pixel whose source texel `floor(u)` lies outside the read buffer: GL reads
//! pixels as ReadPixels does (§18.3.1 refers to §18.2), and values read outside the framebuffer
//! are undefined (§18.2.6), so spec mode admits any value (Rule::BlitSourceOutside). Every Mesa driver leaves such pixels untouched (measured, 600 random
//! blits on llvmpipe and softpipe), and so do the profiles.
//!
//! Attachments of different sizes: §18.3.1 limits the region taken from the read framebuffer
//! to "the intersection of the source buffers being transferred" (by `mask`; for colour the
//! read buffer alone), and LINEAR sampling "outside the bounds of a source buffer" is
//! CLAMP_TO_EDGE. §9.2's intersection of all attachments bounds rendering, i.e. the draw side
//! only. So a colour blit reads the read buffer's whole image. Mesa clips the source rectangle
//! to the framebuffer's intersection of all attachments (`fb->Width`), leaving the pixels beyond
//! it untouched (a driver bug, modelled by the profiles), while its LINEAR footprint at the
//! clipped edge reads the image's texels beyond it, as the spec says.
//!
//! Mesa also clips a source rectangle that reaches outside the read buffer by rounding the
//! destination rectangle in binary32 (_mesa_clip_blit), which on a scaled axis leaves some
//! in-range pixels untouched and writes some out-of-range ones (clamped): measured, not modelled
//! bit for bit; the GL profiles admit both for every pixel of such a blit (Rule::Unmodelled).
//!
//! Profiles (measured with /tmp C programs against Mesa 22.3.6; zink, whose blit runs on
//! lavapipe's llvmpipe, measured for LINEAR below and elsewhere assumed to share llvmpipe's):
//! - NEAREST off ties: `floor(u)` on every driver (7200 1D and 12342 2D pixels, 0 mismatches).
//! - NEAREST ties, llvmpipe/zink, on an axis where both rectangles are their whole buffers: the
//!   blitter's quad is interpolated in binary32 from its far vertex, `k = fl(1 / D)`, `a0 =
//!   fl(1 - fl(k * fl(D - 0.5)))`, `s = fl(a0 + fl(k * i))`, texel `floor(fl(s * S))` (16 -> 6
//!   gives 1 3 6 9 12 14; all 376 ties of widths 1..24 x 1..24 match). softpipe on such an axis
//!   takes `floor(u)` (all 376 ties). Other ties are not modelled: both texels, Rule::Unmodelled.
//! - NEAREST, softpipe, a blit scaled on either axis: the LINEAR chain's interpolated
//!   coordinate (below), texel `floor(s * size)` clamped to the texture (sp_tex_sample.c). Seed
//!   1's first 1000 generated cases on gl-softpipe: 5 scenes' profile findings gone (gen-1-486,
//!   -578, -583, -773, -79), none new; seed 4's first 200: none left (gen-4-94 was one).
//! - LINEAR, llvmpipe/zink, from UNORM8: `s = rne(u * 256) - 128` on the exact `u`, then
//!   sampling.rs's 8-bit filter, no rectangle clamp (8510 pixels, 0 mismatches; re-measured with
//!   the chain's C program below: 1200 blits to RGBA8, RGBA32F, RGBA16F and RGB32F, scissored and
//!   reaching outside, 1249284 pixels, 0 mismatches); into a float destination the 8-bit result
//!   reads `fl(r * fl(1/255))` (`fl(r / 255)`: 33749 of 321230 RGBA32F pixels wrong).
//! - LINEAR, llvmpipe/zink, from any other format (RGBA8_SNORM, RGBA16F, RGBA32F), a blit scaled
//!   on either axis: the chain to the sampled coordinate (gallivm.rs). The rectangle as for
//!   softpipe (st_cb_blit.c, u_blitter, draw_pipe_clip.c; rectangle.rs), but draw_llvm.c's
//!   viewport fuses its multiply-add, `fma(c, size / 2, size / 2)` (vertices the clip makes keep
//!   the C pipeline's two roundings). Into an FBO: lp_setup_vbuf.c's fan, triangles (v0, v1, v2)
//!   and (v0, v2, v3); lp_setup_tri.c snaps `fl(fl(x - 0.5) * 256)` to the nearest integer, a
//!   negative fixed-point area swaps v0 and v1, edges `c = dcdx x_i - dcdy y_i` (+1 on a left
//!   edge, or a bottom one: u_blitter's bottom_edge_rule), a pixel covered when every
//!   `c + dcdy Y - dcdx X > 0` (so one triangle each). Into the window-system buffer (B8G8R8A8,
//!   for which lp_state_derived.c permits the linear rasterizer: a guard band, no clip) the fan
//!   is one rectangle (lp_setup_rect.c): the corners reordered as do_rect_ccw does, one plane over
//!   (rv0, rv2, rv1), the pixel box `[(min + 255) >> 8, ((max + 255) >> 8) - 1]` on x, one more
//!   unit on y. lp_state_setup.c's plane, every operation rounded: `ooa = 1 / (dx01 dy20 - dy01
//!   dx20)`, `dadx = da01 dy20 ooa - da20 dy01 ooa`, `dady = da20 dx01 ooa - da01 dx20 ooa`,
//!   `a0 = a_0 - (dadx (x_0 - 0.5) + dady (y_0 - 0.5))`; lp_bld_interp.c `fma(dady, y,
//!   fma(dadx, x, a0))` at the pixel's integer position; lp_bld_sample_soa.c's CLAMP_TO_EDGE
//!   `p = max(min(s * size, size) - 0.5, 0)`, texel `trunc(p)`, weight `p - trunc(p)`, lerps
//!   fused (sampling.rs). Measured with a C program (EGL surfaceless) that fills RGBA8_SNORM,
//!   RGBA16F and RGBA32F sources (up to 48x48) with random texels, blits random rectangles
//!   (scaled up and down on either axis, mirrored) with GL_LINEAR into RGBA8, RGBA32F, RGBA16F
//!   and RGB32F FBO textures (up to 64x64) holding random values, and compares every pixel of
//!   the destination bit for bit with this chain in C: on llvmpipe 8000 blits, 1000 each plain,
//!   scissored, reaching up to 8 pixels beyond the buffer, both, and the same four with half the
//!   blits into the 64x48 pbuffer (RGBA8, top-down), 12584792 pixels, 0 mismatches (the previous
//!   `fl(u)` model: 318628; into the pbuffer the two triangles instead of the rectangle: 30
//!   mismatches in 500 blits); on zink 1200 blits (plain, scissored and outside, and both with
//!   the pbuffer), 1923365 pixels, 0 mismatches (`fl(u)`: 40989; triangles into the pbuffer: 6 in
//!   300).
//! - LINEAR, softpipe, a blit scaled on either axis (u_blitter takes one scaled on neither as
//!   NEAREST): the chain to the sampled coordinate, all binary32 without FMA. st_cb_blit.c
//!   inverts y (`height - y`) for a top-down framebuffer, swaps the ends of both rectangles when
//!   both run backwards on y, then makes the destination box run forwards (the source box keeps
//!   the matching ends). u_blitter: texcoords `s_end / width`; vertices `d / size * 2 - 1`,
//!   mapped by the viewport `p * (size / 2) + size / 2`; a fan, triangles (v0, v1, v2) then
//!   (v0, v2, v3), the later winning a pixel both cover. The draw module clips a triangle with a
//!   vertex beyond the view volume (a destination reaching outside its buffer; no guard band):
//!   draw_pipe_clip.c's polygon clip and fan, the texcoord (LINEAR) at the window-space fraction
//!   (sp_clip_triangle). sp_setup.c: vertices sorted by y, plane
//!   coefficients `a0`, `dadx`, `dady` at pixel offset 0.5, spans `[(int)(sx + r * dxdy), ...)`.
//!   tgsi_exec: the plane at the 2x2 quad's corner plus `dadx`, `dady`. sp_tex_sample.c:
//!   `u = clamp(s * size, 0, size) - 0.5`, floor, weight `u - floor(u)`, texels clamped, two
//!   lerps `p + w * (q - p)`; SNORM8 texels unclamped (raw -128 reads -128/127). Measured with a
//!   C program against softpipe, random rectangles (sources up to 96x96, destinations up to
//!   128x128, scaled up and down, mirrored on either axis) between FBO textures, every
//!   destination pixel compared bit for bit: 4200 blits (1000 each from RGBA8, RGBA8_SNORM,
//!   RGBA16F, RGBA32F and 200 larger RGBA8 ones, to RGBA8), 2114846 pixels, 0 mismatches (the
//!   previous `fl(u)` model: 3437); the same chain in C also matched 2300 blits to RGBA32F.
//!   500 RGBA8 blits each from and to the pbuffer (top-down) and 500 scissored ones (Mesa
//!   scissors the unclipped rectangle): 0 mismatches (`fl(u)`: 923, 887, 102). Destinations
//!   reaching up to 8 pixels beyond the buffer: 500 RGBA8 blits, 0 mismatches (`fl(u)`: 838 of
//!   139341 pixels; this chain without the clip: 618), and 3700 more mixing them with scissors,
//!   the pbuffer and all four source formats, 0 mismatches.
//! - The wgpu stacks (lavapipe, and llvmpipe through wgpu's GL backend): wgpu has no blit; the
//!   backend must emulate it with a textured quad whose
//!   fragment shader computes, in i32 for the pixel at integer position `i` (per axis),
//!   `num = (2*i + 1 - 2*d0) * (s1 - s0) + 2*s0*(d1 - d0)`, `den = 2*(d1 - d0)` (negate both
//!   when `den < 0`). NEAREST: texel `floor(num / den)` (floored division), pixels whose texel
//!   is outside the source texture discarded, then `textureLoad`. LINEAR: `n = num - den/2`,
//!   `i0 = floor(n / den)`, `a = f32(n - i0*den) / f32(den)`, texels `i0`, `i0 + 1` clamped to
//!   the texture (no rectangle clamp) via `textureLoad`, `r = v0 + a * (v1 - v0)` in x then y,
//!   discard as for NEAREST on `floor(num / den)`; scissor as a scissor rect. Texels read as
//!   gallivm decodes them (`convert::unorm_read_reciprocal`). The profile assumes the lerp is not
//!   contracted into an FMA (no generated case tells the two apart).

mod axis;
mod gallivm;
pub mod layout;
mod rectangle;
mod softpipe;

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

pub use axis::{Axis, Ratio};

use smallvec::SmallVec;
use umbra_cases::ir::{ChannelType, Filter, Format, Rect};

use crate::convert::encode_color;
use crate::driver_bug::DriverBug;
use crate::model::{Api, Driver, Model};
use crate::range::{Range, Rgba};
use crate::rule::{Rule, Rules};
use crate::sampling::{
    as_binary32, bilinear, bilinear8, bilinear_f32, decode, decode_profile, f32_cell, gallivm_cell,
    quantum, unknown_block, MIN_SUBTEXEL_BITS,
};
use crate::store::{Aspect, Origin, Plane, Sample, Texel};
use crate::transform::Rows;

/// The framebuffers around one blit's planes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    /// The read framebuffer's size: with attachments of different sizes, the intersection
    /// (GL 4.6 §9.4.2). Mesa clips a blit's source to it (the profiles).
    pub read: (u32, u32),
    /// GL 4.6 §18.3.1: the region taken from the read framebuffer, the intersection of the
    /// source buffers being transferred (for colour the read buffer alone); a source texel
    /// beyond it is outside the read framebuffer (spec mode).
    pub source: (u32, u32),
    /// The draw framebuffer's size, likewise: the blit writes only inside it.
    pub draw: (u32, u32),
    /// Source and destination are the same buffer and the rectangles overlap: how the driver
    /// keeps that buffer.
    pub overlap: Option<Overlap>,
    /// The driver keeps the read and the draw framebuffer's rows top row first (Mesa's
    /// window-system buffers, transform::driver_rows): softpipe's blitter works in those rows.
    pub top_down: (bool, bool),
}

/// A buffer a blit overlaps itself in, as a driver's copy of it sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Overlap {
    /// The order the driver keeps its rows in memory (transform.rs).
    pub rows: Rows,
    /// Its rows lie end to end in memory (layout.rs); `None` when not known.
    pub rows_contiguous: Option<bool>,
    /// Mesa may take the blit as a copy (u_surface.c's util_can_blit_via_copy_region): it
    /// needs no clipping to the buffer or the scissor box, and the mask holds every aspect of
    /// the buffer's format.
    pub copyable: bool,
}

/// Whether rectangle `r` (`[x0, y0, x1, y1]`, either order) lies within a `size` buffer and
/// `scissor`.
pub fn inside(r: [i32; 4], (w, h): (u32, u32), scissor: Option<Rect>) -> bool {
    let (x0, x1) = (r[0].min(r[2]) as i64, r[0].max(r[2]) as i64);
    let (y0, y1) = (r[1].min(r[3]) as i64, r[1].max(r[3]) as i64);
    let within = |(lo, hi): (i64, i64), (a, b): (i64, i64)| a >= lo && b <= hi;
    within((0, w as i64), (x0, x1))
        && within((0, h as i64), (y0, y1))
        && scissor.is_none_or(|s| {
            let sx = (s.x as i64, s.x as i64 + s.width as i64);
            let sy = (s.y as i64, s.y as i64 + s.height as i64);
            within(sx, (x0, x1)) && within(sy, (y0, y1))
        })
}

impl Frame {
    /// Planes whose framebuffers are their own size, not overlapping.
    pub fn of(src: &Plane, dst: &Plane) -> Frame {
        Frame {
            read: (src.width, src.height),
            source: (src.width, src.height),
            draw: (dst.width, dst.height),
            overlap: None,
            top_down: (false, false),
        }
    }
}

/// Whether blitting `src_rect` to `dst_rect` of one buffer overlaps itself: the rectangles
/// (`[x0, y0, x1, y1]`, either order) share a pixel.
pub fn rects_overlap(src_rect: [i32; 4], dst_rect: [i32; 4]) -> bool {
    let span = |a: i32, b: i32| (a.min(b) as i64, a.max(b) as i64);
    let meet = |(a0, a1): (i64, i64), (b0, b1): (i64, i64)| a0.max(b0) < a1.min(b1);
    meet(
        span(src_rect[0], src_rect[2]),
        span(dst_rect[0], dst_rect[2]),
    ) && meet(
        span(src_rect[1], src_rect[3]),
        span(dst_rect[1], dst_rect[3]),
    )
}

/// Copies `src_rect` of `src` to `dst_rect` of `dst` (rectangles `[x0, y0, x1, y1]`, reversed
/// allowed) with `filter`, converting formats (colour) and honouring `scissor`. Planes are of the
/// same aspect, each its framebuffer's only size; the caller has already checked the blit is
/// valid (GL errors are predicted elsewhere).
pub fn blit(
    model: Model,
    src: &Plane,
    src_rect: [i32; 4],
    dst: &mut Plane,
    dst_rect: [i32; 4],
    filter: Filter,
    scissor: Option<Rect>,
) -> Rules {
    let frame = Frame::of(src, dst);
    blit_framed(model, src, src_rect, dst, dst_rect, filter, scissor, frame)
}

/// [`blit`] between planes of the framebuffers `frame` describes.
#[allow(clippy::too_many_arguments)]
pub fn blit_framed(
    model: Model,
    src: &Plane,
    src_rect: [i32; 4],
    dst: &mut Plane,
    dst_rect: [i32; 4],
    filter: Filter,
    scissor: Option<Rect>,
    frame: Frame,
) -> Rules {
    let ax = Axis::new(src_rect[0], src_rect[2], dst_rect[0], dst_rect[2]);
    let ay = Axis::new(src_rect[1], src_rect[3], dst_rect[1], dst_rect[3]);
    // The source texels a blit may read, and the destination it may write: umbra's wgpu backend
    // blits from and to the attachments' own textures; the spec reads the source buffers'
    // intersection (§18.3.1); Mesa reads and writes within the framebuffers' areas (§9.4.2).
    let (read, draw) = if wgpu_emulated(model) {
        ((src.width, src.height), (dst.width, dst.height))
    } else if !model.has(DriverBug::MesaBlitReadClip) {
        (frame.source, frame.draw)
    } else {
        (frame.read, frame.draw)
    };
    let read = (read.0.min(src.width), read.1.min(src.height));
    if ax.is_empty() || ay.is_empty() || read.0 == 0 || read.1 == 0 {
        return Rules::NONE;
    }
    let (xs, ys) = (
        bounds(
            ax.dst_span(),
            dst.width.min(draw.0),
            scissor.map(|s| (s.x, s.width)),
        ),
        bounds(
            ay.dst_span(),
            dst.height.min(draw.1),
            scissor.map(|s| (s.y, s.height)),
        ),
    );
    let overlap = frame
        .overlap
        .map(|o| overlap_read(model, o, ax, ay, filter, dst.width));
    if overlap == Some(OverlapRead::Undefined) {
        return undefined_overlap(dst, xs, ys);
    }
    let mesa_clip = is_mesa(model)
        && ((ax.is_scaled() && ax.src_outside(read.0))
            || (ay.is_scaled() && ay.src_outside(read.1)));
    let job = Job {
        model,
        src,
        read,
        dst_size: (dst.width, dst.height),
        ax,
        ay,
        filter,
        mesa_clip,
        top_down: frame.top_down,
        drawn: &Drawn::Not,
    };
    let drawn = Drawn::of(&job);
    let job = Job {
        drawn: &drawn,
        ..job
    };
    if let Some(o) = frame
        .overlap
        .filter(|_| overlap == Some(OverlapRead::RowsInMemoryOrder))
    {
        return copy_rows_in_order(&job, dst, xs, ys, o.rows);
    }
    let mut rules = Rules::NONE;
    for y in ys.0..ys.1 {
        if crate::limits::out_of_time() {
            break;
        }
        for x in xs.0..xs.1 {
            let old = dst.texel(x as u32, y as u32).clone();
            let t = job.pixel(x, y, &old, dst.format);
            rules = rules.union(t.rules);
            *dst.texel_mut(x as u32, y as u32) = t;
        }
    }
    rules
}

/// [`OverlapRead::RowsInMemoryOrder`]: `job.src` is the buffer before the blit; each row of
/// the destination is read from it as the rows written so far left it.
fn copy_rows_in_order(
    job: &Job,
    dst: &mut Plane,
    xs: (i64, i64),
    ys: (i64, i64),
    rows: Rows,
) -> Rules {
    let mut live = job.src.clone();
    let mut rules = Rules::NONE;
    let order: Vec<i64> = match rows {
        Rows::BottomUp => (ys.0..ys.1).collect(),
        Rows::TopDown { .. } => (ys.0..ys.1).rev().collect(),
    };
    for y in order {
        let row: Vec<Texel> = {
            let job = Job { src: &live, ..*job };
            (xs.0..xs.1)
                .map(|x| job.pixel(x, y, dst.texel(x as u32, y as u32), dst.format))
                .collect()
        };
        for (x, t) in (xs.0..xs.1).zip(row) {
            rules = rules.union(t.rules);
            *live.texel_mut(x as u32, y as u32) = t.clone();
            *dst.texel_mut(x as u32, y as u32) = t;
        }
    }
    rules
}

/// How a model reads a blit whose source and destination rectangles overlap in one buffer
/// (GL 4.6 §18.3.1: the result is undefined).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OverlapRead {
    /// Every pixel written may hold any value (spec mode, Rule::BlitOverlap).
    Undefined,
    /// Row by row in the order the rows lie in memory, each row read whole before it is
    /// written: a row read after it was written reads the blit's own output.
    RowsInMemoryOrder,
    /// The source as it was before the blit.
    Snapshot,
    /// A driver's draw that reads texels it has already written, in an order not modelled:
    /// predicted as [`OverlapRead::Snapshot`], which the driver need not give (a profile
    /// must be exact; where it differs, a known profile finding in the stack's expectations).
    NotModelled,
}

impl OverlapRead {
    /// How the read goes, for a trace: `rows` is the buffer's row order.
    pub fn describe(self, rows: Rows) -> &'static str {
        match (self, rows) {
            (OverlapRead::Undefined, _) => "undefined (GL 4.6 §18.3.1)",
            (OverlapRead::NotModelled, _) => {
                "drawn by the driver, which reads texels it has written in an order not \
                 modelled; predicted as the buffer was before the blit"
            }
            (OverlapRead::RowsInMemoryOrder, Rows::BottomUp) => {
                "copied row by row from the bottom row, each read whole before it is written"
            }
            (OverlapRead::RowsInMemoryOrder, Rows::TopDown { .. }) => {
                "copied row by row from the top row, each read whole before it is written"
            }
            (OverlapRead::Snapshot, _) => "read as the buffer was before the blit",
        }
    }
}

/// How `model` reads a blit on axes `ax`, `ay` with `filter` that overlaps itself in `o`, a
/// buffer `width` texels wide (measured on Mesa 22.3.6: seed 4's generated cases and
/// cases/corpus/measured-blit-overlap-rows-in-memory-order.ron). An unscaled, unmirrored
/// NEAREST blit Mesa may copy is a copy: of whole rows lying end to end, one move, which reads
/// the source as it was; else row by row in memory order. Any other blit is a draw: llvmpipe's
/// and zink's read texels the draw has already written, in an order not modelled (and so does
/// a copy of whole rows in a layout not known); softpipe's reads the source as it was
/// (blit-overlapping-itself-scaled-2x-linear).
pub fn overlap_read(
    model: Model,
    o: Overlap,
    ax: Axis,
    ay: Axis,
    filter: Filter,
    width: u32,
) -> OverlapRead {
    let copy = o.copyable
        && filter == Filter::Nearest
        && !(ax.is_scaled() || ay.is_scaled() || ax.is_reversed() || ay.is_reversed());
    // Whole rows: the same columns on both sides, every column of the buffer.
    let whole_rows = ax.s0 == ax.d0 && ax.d0 <= 0 && ax.d1 >= width as i64;
    match model.driver() {
        None => OverlapRead::Undefined,
        // The wgpu stacks run no blit within one image.
        Some(_) if !is_mesa(model) => OverlapRead::Snapshot,
        Some(_) if copy && whole_rows => match o.rows_contiguous {
            Some(true) => OverlapRead::Snapshot,
            Some(false) => OverlapRead::RowsInMemoryOrder,
            None => OverlapRead::NotModelled,
        },
        Some(_) if copy => OverlapRead::RowsInMemoryOrder,
        Some(Driver::Softpipe) => OverlapRead::Snapshot,
        Some(_) => OverlapRead::NotModelled,
    }
}

/// Every pixel of `[xs) x [ys)` may hold any value (GL 4.6 §18.3.1).
fn undefined_overlap(dst: &mut Plane, xs: (i64, i64), ys: (i64, i64)) -> Rules {
    let rule = Rule::BlitOverlap;
    let rect = [xs.0, ys.0, xs.1, ys.1].map(|v| v.max(0) as u32);
    dst.for_each_in(rect, |t| {
        t.push(Sample {
            value: [Range::ANY; 4],
            origin: Origin::default(),
        });
        t.rules = t.rules.with(rule);
    });
    if xs.0 < xs.1 && ys.0 < ys.1 {
        Rules::one(rule)
    } else {
        Rules::NONE
    }
}

/// `[lo, hi)` of the destination span inside the buffer and the scissor.
fn bounds(span: (i64, i64), extent: u32, scissor: Option<(i32, u32)>) -> (i64, i64) {
    let (mut lo, mut hi) = (span.0.max(0), span.1.min(extent as i64));
    if let Some((o, len)) = scissor {
        lo = lo.max(o as i64);
        hi = hi.min(o as i64 + len as i64);
    }
    (lo, hi.max(lo))
}

/// The wgpu stacks, where umbra's wgpu backend emulates the blit with a fragment shader.
fn wgpu_emulated(model: Model) -> bool {
    model.api == Api::Vulkan && model.driver().is_some()
}

/// The GL Mesa drivers, which share Mesa's blit clipping.
fn is_mesa(model: Model) -> bool {
    model.api == Api::Gl && model.driver().is_some()
}

/// One blit's fixed inputs.
#[derive(Clone, Copy)]
struct Job<'a> {
    model: Model,
    src: &'a Plane,
    /// The lower-left texels of `src` the blit reads; a texel beyond them is outside.
    read: (u32, u32),
    dst_size: (u32, u32),
    ax: Axis,
    ay: Axis,
    filter: Filter,
    mesa_clip: bool,
    /// Frame::top_down.
    top_down: (bool, bool),
    /// The driver's drawn rectangle, set up once per blit (softpipe.rs, gallivm.rs).
    drawn: &'a Drawn,
}

/// What a driver draws for a blit it takes as a textured rectangle.
enum Drawn {
    /// Not a drawn blit (or not set up yet).
    Not,
    Softpipe(softpipe::SpDraw),
    Gallivm(gallivm::LpDraw),
}

impl Drawn {
    fn of(job: &Job) -> Drawn {
        if job.softpipe_blitter() {
            Drawn::Softpipe(softpipe::SpDraw::of(job))
        } else if job.filter == Filter::Linear && job.gallivm_blitter() {
            Drawn::Gallivm(gallivm::LpDraw::of(job))
        } else {
            Drawn::Not
        }
    }
}

/// What one read of the source gives a destination pixel.
enum Read {
    /// The source texel lies outside the read buffer.
    Outside,
    /// Raw values to store, with the rules that widened them.
    Value(Sample, Rules),
    /// A raw copy of a source texel, every alternative kept.
    Copy(Texel),
}

impl Read {
    /// The read as stored at destination pixel `to` from source texel `from`. GL 4.6 Appendix A
    /// guarantees equal depths only for the same pixel under the same state (Rule 1), so a
    /// copied depth that moved is another geometry's: it gets an origin of its own, which no
    /// draw matches (a later EQUAL is decided on the values, Rule::DepthNotInvariant where
    /// they may be equal). A copy to the same pixel keeps its origin.
    fn at(self, from: (i64, i64), to: (i64, i64)) -> Read {
        match self {
            Read::Copy(mut t) if from != to => {
                for s in t.alternatives.iter_mut() {
                    s.origin = moved_origin(s.origin, from, to);
                }
                Read::Copy(t)
            }
            r => r,
        }
    }
}

/// The origin of a depth sample copied from `from` to `to`; no origin stays no origin.
fn moved_origin(origin: Origin, from: (i64, i64), to: (i64, i64)) -> Origin {
    if origin == Origin::default() {
        return origin;
    }
    let mut h = DefaultHasher::new();
    (origin.0, from, to).hash(&mut h);
    Origin(h.finish() | 1)
}

impl Job<'_> {
    /// The new texel of destination pixel `(x, y)`, which held `old`.
    fn pixel(&self, x: i64, y: i64, old: &Texel, dst_format: Format) -> Texel {
        let mut reads = Vec::new();
        let mut rules = Rules::NONE;
        match self.filter {
            Filter::Nearest if self.softpipe_blitter() => match self.softpipe_nearest(x, y) {
                Some((i, j)) => reads.push(self.nearest_read(i, j, dst_format).at((i, j), (x, y))),
                // No triangle of the rectangle covers the pixel: it keeps its value.
                None => reads.push(Read::Outside),
            },
            Filter::Nearest => {
                let (cx, rx) = self.nearest_axis(self.ax, x, self.read.0, self.dst_size.0);
                let (cy, ry) = self.nearest_axis(self.ay, y, self.read.1, self.dst_size.1);
                rules = rules.union(rx).union(ry);
                for &j in &cy {
                    for &i in &cx {
                        reads.push(self.nearest_read(i, j, dst_format).at((i, j), (x, y)));
                    }
                }
            }
            Filter::Linear => {
                let ux = self.ax.coord(x).floor();
                let uy = self.ay.coord(y).floor();
                if !self.inside(ux, uy) {
                    reads.push(Read::Outside);
                } else {
                    reads.extend(self.linear_reads(x, y, dst_format));
                }
            }
        }
        let mut out = Texel {
            alternatives: Default::default(),
            rules,
        };
        let mut keep_old = self.mesa_clip;
        for r in reads {
            match r {
                Read::Outside if self.model.is_spec() => {
                    out.rules = out.rules.with(Rule::BlitSourceOutside);
                    out.push(Sample {
                        value: [Range::ANY; 4],
                        origin: Origin::default(),
                    });
                }
                Read::Outside => keep_old = true,
                Read::Value(s, r) => {
                    out.rules = out.rules.union(r);
                    out.push(s);
                }
                Read::Copy(t) => {
                    out.rules = out.rules.union(t.rules);
                    for s in t.alternatives {
                        out.push(s);
                    }
                }
            }
        }
        if self.mesa_clip {
            out.rules = out.rules.with(Rule::Unmodelled);
        }
        if keep_old {
            out.rules = out.rules.union(old.rules);
            for s in &old.alternatives {
                out.push(*s);
            }
        }
        out
    }

    fn inside(&self, i: i64, j: i64) -> bool {
        (0..self.read.0 as i64).contains(&i) && (0..self.read.1 as i64).contains(&j)
    }

    /// NEAREST texels on one axis for destination pixel `i`, with the rules of a tie.
    fn nearest_axis(&self, a: Axis, i: i64, src_extent: u32, dst_extent: u32) -> (Vec<i64>, Rules) {
        let u = a.coord(i);
        let k = u.floor();
        if !u.is_integer() {
            // Spec: within GL's float accuracy of a boundary either texel (module docs).
            let f = u.fract();
            let magnitude = (u.num as f64 / u.den as f64).abs();
            let near = f.min(1.0 - f) <= crate::interpolate::FLOAT_ACCURACY * magnitude;
            if self.model.is_spec() && a.is_scaled() && near {
                let pair = if f < 0.5 {
                    vec![k - 1, k]
                } else {
                    vec![k, k + 1]
                };
                return (pair, Rules::one(Rule::BlitNearestTie));
            }
            return (vec![k], Rules::NONE);
        }
        let both = (vec![k - 1, k], Rules::one(Rule::BlitNearestTie));
        let whole = a.is_whole(src_extent, dst_extent);
        match self.model.driver() {
            None => both,
            Some(_) if wgpu_emulated(self.model) => (vec![k], Rules::NONE),
            Some(Driver::Softpipe) if whole => (vec![k], Rules::NONE),
            Some(Driver::Llvmpipe | Driver::Zink) if whole => (
                vec![gallivm_whole_axis(i, src_extent, a.d1 as u32)],
                Rules::NONE,
            ),
            // Not measured off whole axes: floor(u), the exact mapping's choice. A driver that
            // differs shows up as a profile finding.
            Some(_) => (vec![k], Rules::NONE),
        }
    }

    /// A NEAREST read of source texel `(i, j)`.
    fn nearest_read(&self, i: i64, j: i64, dst_format: Format) -> Read {
        if !self.inside(i, j) {
            return Read::Outside;
        }
        let t = self.src.texel(i as u32, j as u32);
        // llvmpipe and zink blit scaled or flipped D24 depth with a shader, and umbra's wgpu
        // backend blits all depth with one (a `textureLoad` written to `frag_depth`): the value
        // is read as a float (convert.rs gallivm_d24_read) and converted back (measured: raw
        // 15728639 comes out as 15728640 in a reversed blit on gl-llvmpipe, gl-zink, wgpu-gl
        // and wgpu-vulkan, cases/corpus/measured-blit-d24-reversed.ron).
        let scaled_or_flipped = self.ax.is_scaled()
            || self.ay.is_scaled()
            || self.ax.is_reversed()
            || self.ay.is_reversed();
        let through_shader = wgpu_emulated(self.model)
            || (scaled_or_flipped
                && matches!(self.model.driver(), Some(Driver::Llvmpipe | Driver::Zink)));
        if self.src.aspect == Aspect::Depth
            && self.src.format.depth_type() == Some(umbra_cases::ir::ChannelType::Unorm(24))
            && through_shader
        {
            if let Some(raw) = t.hull()[0].value() {
                let z = crate::convert::gallivm_d24_read(raw);
                let (v, _) =
                    crate::convert::encode_depth(self.model, self.src.format, Range::exact(z));
                return Read::Value(
                    Sample {
                        value: [v, Range::exact(0.0), Range::exact(0.0), Range::exact(1.0)],
                        origin: Origin::default(),
                    },
                    Rules::NONE,
                );
            }
        }
        if self.src.aspect != Aspect::Color || self.src.format == dst_format {
            return Read::Copy(t.clone());
        }
        let (read, conversion) = match self.model.driver() {
            Some(d) => (decode_profile(d, self.src, t.hull()), Rules::NONE),
            // GL 4.6 §2.3.5.1 converts a normalized texel by a floating-point division,
            // accurate to about 1 part in 10^5 (§2.3.4.1), as a sampled one is; a float
            // destination keeps that value.
            None if dst_format.is_float_color() => {
                as_binary32(self.src, decode(self.src, t.hull()), false)
            }
            None => (decode(self.src, t.hull()), Rules::NONE),
        };
        let (v, r) = encode_color(self.model, dst_format, read);
        let r = r.union(conversion);
        Read::Value(
            Sample {
                value: v,
                origin: Origin::default(),
            },
            r.union(t.rules),
        )
    }

    /// LINEAR reads of destination pixel `(x, y)`: without and (spec only) with the rectangle
    /// clamp. GL 4.6 §18.3.1: a footprint beyond the source buffer reads as CLAMP_TO_EDGE, at
    /// the read buffer's own edges (not the framebuffer's intersection); Mesa reads there too.
    fn linear_reads(&self, x: i64, y: i64, dst_format: Format) -> Vec<Read> {
        let w = self.src.width;
        let h = self.src.height;
        let tx = self.ax.linear_coord(x);
        let ty = self.ay.linear_coord(y);
        let clamps: &[bool] = if self.model.is_spec() {
            &[false, true]
        } else {
            &[false]
        };
        let mut out = Vec::new();
        for &rect in clamps {
            let cx = if rect {
                self.ax.src_clamp(w)
            } else {
                (0, w as i64 - 1)
            };
            let cy = if rect {
                self.ay.src_clamp(h)
            } else {
                (0, h as i64 - 1)
            };
            // No other alternative for the drawn blits: profiles never clamp to the rectangle.
            let drawn = if self.softpipe_blitter() {
                Some(self.softpipe_linear(x, y))
            } else if self.gallivm_blitter() {
                Some(self.gallivm_linear(x, y))
            } else {
                None
            };
            let (v, mut r, raw) = if let Some(drawn) = drawn {
                match drawn {
                    Some((v, r)) => (v, r, false),
                    None => return vec![Read::Outside],
                }
            } else {
                self.filter_linear(tx, ty, cx, cy, dst_format.is_float_color())
            };
            if rect {
                r = r.with(Rule::BlitLinearClamp);
            }
            // Raw values of the same format are stored as they are; anything else converts.
            let (enc, er) = if raw && self.src.format == dst_format {
                (v, Rules::NONE)
            } else {
                let to_float = self.model.is_spec() && dst_format.is_float_color();
                let (v, conversion) = match (raw, to_float) {
                    // GL 4.6 §2.3.4.1: the conversion (and the filtering) in floating point.
                    (true, true) => as_binary32(self.src, decode(self.src, v), true),
                    (true, false) => (decode(self.src, v), Rules::NONE),
                    (false, _) => (v, Rules::NONE),
                };
                let (enc, er) = encode_color(self.model, dst_format, v);
                (enc, er.union(conversion))
            };
            out.push(Read::Value(
                Sample {
                    value: enc,
                    origin: Origin::default(),
                },
                r.union(er),
            ));
        }
        // The rectangle clamp changes nothing when it reads the same texels: one alternative.
        if let [Read::Value(a, _), Read::Value(b, _)] = out.as_slice() {
            if a.value == b.value {
                out.truncate(1);
            }
        }
        out
    }

    /// The filtered value at cell coordinates `tx`, `ty` with texel indices clamped to `cx`,
    /// `cy`: raw values of the source format when the flag is set, else reals. `to_float`: the
    /// destination is a float format (spec mode keeps the filter's floating-point accuracy).
    fn filter_linear(
        &self,
        tx: Ratio,
        ty: Ratio,
        cx: (i64, i64),
        cy: (i64, i64),
        to_float: bool,
    ) -> (Rgba, Rules, bool) {
        let src = ClampedPlane {
            plane: self.src,
            cx,
            cy,
        };
        match self.model.driver() {
            None => {
                // GL 4.6 §2.3.4.1: a scaled blit computes u in floating point, to about 1 part
                // in 10^5 of |u|, on both axes (it filters as a whole; an unscaled blit copies).
                // A fixed-point destination's conversion, either way (§2.3.5.2), absorbs what
                // that moves the value; a float destination keeps it.
                let scaled = (self.ax.is_scaled() || self.ay.is_scaled()) && to_float;
                let (xs, ys) = (spec_cells(tx, scaled), spec_cells(ty, scaled));
                // Fixed-point formats filter their raw integers (decoding is linear).
                let raw = quantum(self.src).is_some();
                let mut v: Option<Rgba> = None;
                let mut rules = Rules::NONE;
                let mut taps_differ = false;
                for &(j0, wy) in &ys {
                    for &(i0, wx) in &xs {
                        let t = [
                            [src.get(i0, j0, raw), src.get(i0 + 1, j0, raw)],
                            [src.get(i0, j0 + 1, raw), src.get(i0 + 1, j0 + 1, raw)],
                        ];
                        taps_differ |= t.iter().flatten().any(|tap| *tap != t[0][0]);
                        let b = bilinear(t, wx, wy, raw);
                        v = Some(v.map_or(b, |h| [0, 1, 2, 3].map(|c| h[c].hull(b[c]))));
                        rules = rules.union(src.rules(i0, j0));
                    }
                }
                let v = v.expect("a coordinate has a cell");
                if !v.iter().all(|r| r.is_exact()) {
                    rules = rules.with(Rule::TexelSelection);
                }
                // The floating-point u moved a weight or a cell.
                if scaled && (spec_cells(tx, false) != xs || spec_cells(ty, false) != ys) {
                    rules = rules.with(Rule::FloatPrecision);
                }
                // GL 4.6 §2.3.4.1: a float format's taps mixed by a fractional weight are mixed
                // in floating point, accurate to about 1 part in 10^5, even where the real
                // result is exact (as a sampled one is, sampling::as_binary32).
                let fractional = xs.iter().chain(&ys).any(|(_, w)| w.hi > 0.0);
                let v = if !raw && to_float && fractional && taps_differ {
                    rules = rules.with(Rule::FloatPrecision);
                    v.map(|r| {
                        r.widen(crate::interpolate::FLOAT_ACCURACY * r.lo.abs().max(r.hi.abs()))
                    })
                } else {
                    v
                };
                (v, rules, raw)
            }
            Some(d) => {
                // Profiles never clamp to the rectangle: `cx`, `cy` are the whole buffer.
                let plane = self.src;
                let unorm8 = plane.aspect == Aspect::Color
                    && plane.format.color_type() == Some(ChannelType::Unorm(8));
                let emulated = wgpu_emulated(self.model);
                let gallivm8 = matches!(d, Driver::Llvmpipe | Driver::Zink) && unorm8 && !emulated;
                let v = if gallivm8 {
                    let cell = |t: Ratio| gallivm_cell(u_of(t).round_even_scaled(256));
                    let (cx, cy) = (cell(tx), cell(ty));
                    if let Some((v, rules)) = unknown_block(plane, cx.0, cy.0) {
                        return (v, rules, false);
                    }
                    // The 8-bit result reads as `fl(r * fl(1/255))` (into a float destination:
                    // module docs).
                    let raw = bilinear8(plane, cx, cy);
                    decode_profile(d, plane, raw.map(|v| Range::exact(v as f64)))
                } else {
                    let (cx, cy) = if emulated {
                        let cell = |t: Ratio| (t.floor(), t.fract() as f32);
                        (cell(tx), cell(ty))
                    } else {
                        // Mesa's drivers reach here only with a blit scaled on neither axis
                        // (texel centres, read exactly): a scaled one is drawn (softpipe.rs,
                        // gallivm.rs).
                        let cell = |t: Ratio| f32_cell(u_of(t).to_f32());
                        (cell(tx), cell(ty))
                    };
                    if let Some((v, rules)) = unknown_block(plane, cx.0, cy.0) {
                        return (v, rules, false);
                    }
                    bilinear_f32(d, plane, cx, cy, d.is_gallivm() && !emulated)
                };
                (v, Rules::NONE, false)
            }
        }
    }
}

/// `u` from the cell coordinate `t = u - 1/2`.
fn u_of(t: Ratio) -> Ratio {
    Ratio {
        num: t.num + t.den / 2,
        den: t.den,
    }
}

/// Spec LINEAR cells on one axis at cell coordinate `t = u - 1/2`: each cell's left texel and
/// the right texel's weight. The weight is the exact fraction rounded either way to the
/// `2^-MIN_SUBTEXEL_BITS` grid (GL 4.6 §8.14.2), or, `scaled`, the fraction of a `u` computed
/// in floating point, within `FLOAT_ACCURACY |u|` of the exact one (§2.3.4.1): next to a texel
/// centre the cell may then be the neighbouring one, at a weight that small. (A blitter that
/// both computes `u` with that error and truncates it to the grid is not admitted.)
fn spec_cells(t: Ratio, scaled: bool) -> SmallVec<[(i64, Range); 2]> {
    const FINE: f64 = (1u64 << 24) as f64;
    let grid = (1u32 << MIN_SUBTEXEL_BITS) as f64;
    let (k, f) = (t.floor(), t.fract());
    let rounded = Range::new((f * grid).floor() / grid, (f * grid).ceil() / grid);
    let u = u_of(t);
    let delta = if scaled {
        crate::interpolate::FLOAT_ACCURACY * (u.num as f64 / u.den as f64).abs()
    } else {
        0.0
    };
    let (lo, hi) = (f - delta, f + delta);
    (lo.floor() as i64..=hi.floor() as i64)
        .map(|c| {
            // Outward to a fine dyadic grid, so that a lerp of equal texels stays exact.
            let fine = |v: f64, round: fn(f64) -> f64| round(v * FINE) / FINE;
            let computed = Range::new(
                fine((lo - c as f64).max(0.0), f64::floor),
                fine((hi - c as f64).min(1.0), f64::ceil),
            );
            let a = if c == 0 {
                computed.hull(rounded)
            } else {
                computed
            };
            (k + c, a)
        })
        .collect()
}

/// llvmpipe/zink NEAREST at a tie on a whole-buffer axis of `d` destination and `s` source
/// pixels (module docs).
fn gallivm_whole_axis(i: i64, s: u32, d: u32) -> i64 {
    let k = 1.0f32 / d as f32;
    let a0 = 1.0f32 - k * (d as f32 - 0.5);
    let t = a0 + k * i as f32;
    ((t * s as f32).floor() as i64).clamp(0, s as i64 - 1)
}

/// A source plane read with texel indices clamped to `[cx.0, cx.1] x [cy.0, cy.1]`.
struct ClampedPlane<'a> {
    plane: &'a Plane,
    cx: (i64, i64),
    cy: (i64, i64),
}

impl ClampedPlane<'_> {
    fn texel(&self, i: i64, j: i64) -> &Texel {
        let i = i.clamp(self.cx.0, self.cx.1) as u32;
        let j = j.clamp(self.cy.0, self.cy.1) as u32;
        self.plane.texel(i, j)
    }

    fn get(&self, i: i64, j: i64, raw: bool) -> Rgba {
        let v = self.texel(i, j).hull();
        if raw {
            v
        } else {
            decode(self.plane, v)
        }
    }

    fn rules(&self, i0: i64, j0: i64) -> Rules {
        let mut r = Rules::NONE;
        for (i, j) in [(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)] {
            r = r.union(self.texel(i, j).rules);
        }
        r
    }
}
