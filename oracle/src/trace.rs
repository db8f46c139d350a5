//! The explain trace at the traced pixels: every event that reached each, tagged with its pixel,
//! in words (one line per stage, naming the state in effect) and as data (the texels it wrote,
//! by which stage, and where a copied value came from), so that `umbra explain` shows what
//! decided the pixel and a signature can follow a differing value back to the command that
//! produced it. Every trace line is formatted here.

use umbra_cases::ir::{
    BlendComponent, BlendFactor, BlendState, Blit, ChannelType, Clear, ColorBuffer, DepthState,
    Format, ReadBuffer, Rect, StencilFace,
};

use crate::blit::Axis;
use crate::draw::{show, show4};
use crate::driver_bug::DriverBug;
use crate::execute::Executor;
use crate::framebuffer;
use crate::memory::ImageId;
use crate::model::{Api, Model};
use crate::range::{Range, Rgba};
use crate::rule::Rules;
use crate::stage::Tested;
use crate::stencil;
use crate::store::{Aspect, Texel};

/// One event in the life of a traced pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceEvent {
    pub command: usize,
    /// The traced pixel the event reached.
    pub pixel: (u32, u32),
    /// In words: a first line, then one indented line per stage.
    pub text: String,
    /// The texels at the pixel the event wrote or decided (a read-back: the texel it read).
    pub accesses: Vec<Access>,
}

/// The events of `trace` at `pixel`, in order: what tracing that pixel alone gives.
pub fn events_at(trace: &[TraceEvent], pixel: (u32, u32)) -> impl Iterator<Item = &TraceEvent> {
    trace.iter().filter(move |e| e.pixel == pixel)
}

/// The stage that decided what an event left in a texel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The stencil test rejected the fragment (for some stored value), or the stencil write.
    Stencil,
    /// The depth test rejected the fragment, or the depth write.
    Depth,
    /// Blending combined the fragment with the stored colour.
    Blend,
    /// The fragment's colour was converted and written (no blending).
    Output,
    Clear,
    Blit,
    Mipmap,
    /// A read-back read the texel (it writes nothing).
    Read,
}

/// A texel of one image at the traced pixel that an event touched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Access {
    pub image: ImageId,
    pub aspect: Aspect,
    pub format: Format,
    /// The channels the event may have written (colour: the write mask; depth and stencil: the
    /// first; a stencil write mask of 0 or a depth write mask of false: none).
    pub channels: [bool; 4],
    pub stage: Stage,
    /// A blit's source texel (the one NEAREST reads; LINEAR's first cell).
    pub from: Option<Source>,
    /// A fragment the tests rejected for every stored value: the hull of what it would have
    /// written had it passed (colour as blended and masked; depth: the incoming value first).
    /// What it leaves is the stored value, so a stack holding something else that this does
    /// not admit did not write it here.
    pub would_write: Option<Rgba>,
}

/// Where a blit read the value it wrote.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    pub image: ImageId,
    pub format: Format,
    pub x: u32,
    pub y: u32,
    /// Source and destination rectangles have the same size: GL 4.6 §18.3.1 applies no
    /// filtering, the texel is copied (and converted between formats) as it is.
    pub copy: bool,
}

/// An image in words: "default colour", "texture 0 level 1", "renderbuffer 2".
pub fn image_name(id: ImageId) -> String {
    match id {
        ImageId::DefaultColor => "default colour".into(),
        ImageId::DefaultDepthStencil => "default depth/stencil".into(),
        ImageId::Texture { texture, level } => format!("texture {texture} level {level}"),
        ImageId::Renderbuffer(r) => format!("renderbuffer {r}"),
    }
}

/// A colour write mask as the channels it lets through ("rgba", "r-b-", "none").
pub fn mask4(m: [bool; 4]) -> String {
    if m.iter().all(|c| !c) {
        return "none".into();
    }
    (0..4)
        .map(|c| if m[c] { ['r', 'g', 'b', 'a'][c] } else { '-' })
        .collect()
}

/// GL 4.6 §14.9.2: the scissor in effect.
pub fn scissor(s: Option<Rect>) -> String {
    match s {
        None => "scissor off".into(),
        Some(r) => format!("scissor box ({}, {}) {}x{}", r.x, r.y, r.width, r.height),
    }
}

/// The face whose stencil state a fragment used: front or back, or both when they are equal.
pub fn face_name(front: &StencilFace, back: &StencilFace, used: &StencilFace) -> &'static str {
    match (used == front, used == back) {
        (true, true) => "front = back",
        (true, false) => "front",
        _ => "back",
    }
}

/// GL 4.6 §17.3.3: one stencil test and op on one stored value, e.g. "stencil: front func Less
/// ref 3 mask 0xff vs stored 2 -> pass; dppass Incr write mask 0xff: 2 -> 3".
#[allow(clippy::too_many_arguments)]
pub fn stencil_line(
    face: &StencilFace,
    which: &str,
    reference: u32,
    stored: (u32, u32),
    pass: bool,
    depth_pass: bool,
    written: (u32, u32),
) -> String {
    let indices = |(lo, hi): (u32, u32)| {
        if lo == hi {
            lo.to_string()
        } else {
            format!("{lo}..={hi}")
        }
    };
    let (stored, written) = (indices(stored), indices(written));
    let (op_name, op) = if !pass {
        ("sfail", face.sfail)
    } else if !depth_pass {
        ("dpfail", face.dpfail)
    } else {
        ("dppass", face.dppass)
    };
    debug_assert_eq!(op, stencil::op_for(face, pass, depth_pass));
    let given = if reference as i64 == face.reference as i64 {
        String::new()
    } else {
        format!(" (given {})", face.reference)
    };
    format!(
        "stencil: {which} func {:?} ref {reference}{given} mask {:#x} vs stored {stored} -> {}; \
         {op_name} {op:?} write mask {:#x}: {stored} -> {written}",
        face.func,
        face.value_mask,
        if pass { "pass" } else { "fail" },
        face.write_mask,
    )
}

/// GL 4.6 §17.3.4: one depth test on one stored value, with the write mask and depth range.
pub fn depth_line(state: &DepthState, incoming: Range, stored: Range, pass: bool) -> String {
    format!(
        "depth: func {:?} write {} range [{}, {}]: incoming {} vs stored {} -> {}",
        state.func,
        if state.write { "on" } else { "off" },
        state.range[0],
        state.range[1],
        show(incoming),
        show(stored),
        if pass { "pass" } else { "fail" }
    )
}

fn component(c: &BlendComponent) -> String {
    format!("{:?}({:?}, {:?})", c.equation, c.src, c.dst)
}

fn uses_constant(f: BlendFactor) -> bool {
    matches!(
        f,
        BlendFactor::ConstantColor
            | BlendFactor::OneMinusConstantColor
            | BlendFactor::ConstantAlpha
            | BlendFactor::OneMinusConstantAlpha
    )
}

/// The blend constant as `model` uses it on a `format` destination: GL 4.6 §17.3.6.5 clamps it
/// to [0, 1] for unsigned normalized destinations only; Vulkan 1.3 clamps none (the factors
/// are clamped). Mesa's GL drivers clamp it on SNORM too (blend/snorm.rs): llvmpipe and zink
/// to [-1, 1], softpipe to [0, 1].
pub fn constant_used(model: Model, format: Format, c: [f32; 4]) -> [f32; 4] {
    let range = match (format.color_type(), model.api, model.driver()) {
        (Some(ChannelType::Unorm(_)), Api::Gl, _) => Some((0.0, 1.0)),
        (Some(ChannelType::Unorm(_)), Api::Vulkan, Some(_)) => Some((0.0, 1.0)),
        (Some(ChannelType::Snorm(_)), Api::Gl, _) if model.has(DriverBug::SoftpipeSnormBlend) => {
            Some((0.0, 1.0))
        }
        (Some(ChannelType::Snorm(_)), Api::Gl, _) if model.has(DriverBug::GallivmSnormBlend) => {
            Some((-1.0, 1.0))
        }
        _ => None,
    };
    match range {
        Some((lo, hi)) => c.map(|v| v.clamp(lo, hi)),
        None => c,
    }
}

/// GL 4.6 §17.3.6: the blend state of one draw buffer, with the constant where a factor uses
/// it (as set, and as used when that differs).
pub fn blend_text(model: Model, format: Format, state: &BlendState, constant: [f32; 4]) -> String {
    if !state.enabled {
        return "blend off".into();
    }
    let mut text = format!(
        "blend on: rgb {}, alpha {}",
        component(&state.color),
        component(&state.alpha)
    );
    let factors = [
        state.color.src,
        state.color.dst,
        state.alpha.src,
        state.alpha.dst,
    ];
    if factors.into_iter().any(uses_constant) {
        let used = constant_used(model, format, constant);
        let set = show_f32(constant);
        if used == constant {
            text.push_str(&format!(", constant {set}"));
        } else {
            text.push_str(&format!(", constant {set} used as {}", show_f32(used)));
        }
    }
    text
}

fn show_f32(c: [f32; 4]) -> String {
    format!("({})", c.map(|v| v.to_string()).join(", "))
}

/// What a texel may hold: colour as four channels, depth and stencil as their one value.
fn alternatives(aspect: Aspect, t: &Texel) -> String {
    let v: Vec<String> = t
        .alternatives
        .iter()
        .map(|s| match aspect {
            Aspect::Color => show4(s.value),
            _ => show(s.value[0]),
        })
        .collect();
    v.join(" or ")
}

/// The channels of a depth or stencil write: the one value, when written.
fn first(written: bool) -> [bool; 4] {
    [written, false, false, false]
}

impl Executor<'_> {
    fn push_event(
        &mut self,
        command: usize,
        pixel: (u32, u32),
        lines: Vec<String>,
        accesses: Vec<Access>,
    ) {
        self.prediction.trace.push(TraceEvent {
            command,
            pixel,
            text: lines.join("\n  "),
            accesses,
        });
    }

    fn format_of(&self, id: ImageId) -> Format {
        self.memory.image(id).format
    }

    fn texel_at(&self, id: ImageId, aspect: Aspect, x: u32, y: u32) -> Option<&Texel> {
        let plane = self.memory.image(id).plane(aspect)?;
        (x < plane.width && y < plane.height).then(|| plane.texel(x, y))
    }

    /// The line of one draw buffer's colour write (GL 4.6 §17.3.6, §17.4.2).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn color_line(
        &self,
        buffer: usize,
        id: ImageId,
        state: &BlendState,
        mask: [bool; 4],
        src: Rgba,
        stored: Rgba,
        written: &[Rgba],
    ) -> String {
        let format = self.format_of(id);
        let values: Vec<String> = written.iter().map(|v| show4(*v)).collect();
        format!(
            "draw buffer {buffer} = {} ({format:?}): {}; write mask {}: source {}, stored {} -> {}",
            image_name(id),
            blend_text(self.model, format, state, self.blend_constant()),
            mask4(mask),
            show4(src),
            show4(stored),
            values.join(" or ")
        )
    }

    /// Records one fragment at the traced pixel: its coverage and face, the scissor, the
    /// stencil and depth lines in `notes` (and the colour lines `write_color` added), and the
    /// texels it decided, with what the tests decided (`tested`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn trace_fragment(
        &mut self,
        command: usize,
        triangle: usize,
        (x, y): (u32, u32),
        maybe: Rules,
        face: &StencilFace,
        color: &[Option<ImageId>],
        (depth, stencil): (Option<ImageId>, Option<ImageId>),
        notes: Vec<String>,
        tested: Tested,
    ) {
        let Tested {
            stencil_fails,
            depth_fails,
            writes_color,
            ..
        } = tested;
        let coverage = if maybe.is_empty() {
            "covered".to_string()
        } else {
            let rules: Vec<String> = maybe.iter().map(|r| format!("{r:?}")).collect();
            format!("maybe covered ({})", rules.join(", "))
        };
        let st = self.ctx.stencil;
        let which = face_name(&st.front, &st.back, face);
        let mut lines = vec![
            format!("triangle {triangle} at ({x},{y}): {coverage}, {which} face"),
            format!("{}: passed", scissor(self.ctx.scissor)),
        ];
        let mut accesses = Vec::new();
        let stencil_target = stencil.filter(|_| st.enabled);
        match stencil_target {
            None if !st.enabled => lines.push("stencil: test off".into()),
            None => lines.push("stencil: no stencil buffer (the test passes)".into()),
            Some(id) => {
                let bits = self.format_of(id).stencil_bits();
                let written = face.write_mask & ((1u32 << bits) - 1) != 0;
                accesses.push(Access {
                    image: id,
                    aspect: Aspect::Stencil,
                    format: self.format_of(id),
                    channels: first(written),
                    stage: Stage::Stencil,
                    from: None,
                    would_write: None,
                });
            }
        }
        let (stencil_notes, depth_notes): (Vec<String>, Vec<String>) =
            notes.into_iter().partition(|n| n.starts_with("stencil"));
        lines.extend(stencil_notes);
        let depth_state = self.ctx.depth;
        match depth.filter(|_| depth_state.enabled) {
            None if !depth_state.enabled => lines.push(format!(
                "depth: test off, range [{}, {}]",
                depth_state.range[0], depth_state.range[1]
            )),
            None => lines.push("depth: no depth buffer (the test passes)".into()),
            Some(id) => accesses.push(Access {
                image: id,
                aspect: Aspect::Depth,
                format: self.format_of(id),
                channels: first(depth_state.write),
                stage: if stencil_fails {
                    Stage::Stencil
                } else {
                    Stage::Depth
                },
                from: None,
                would_write: (!writes_color).then_some([
                    tested.incoming,
                    Range::ANY,
                    Range::ANY,
                    Range::ANY,
                ]),
            }),
        }
        let (depth_notes, color_notes): (Vec<String>, Vec<String>) = depth_notes
            .into_iter()
            .partition(|n| n.starts_with("depth"));
        lines.extend(depth_notes);
        if !writes_color {
            lines.push("colour: not written (the fragment fails a test)".into());
        }
        lines.extend(color_notes);
        for (i, id) in color.iter().enumerate() {
            let Some(id) = *id else {
                if writes_color {
                    lines.push(format!("draw buffer {i}: none"));
                }
                continue;
            };
            let state = self.ctx.blend[i];
            accesses.push(Access {
                image: id,
                aspect: Aspect::Color,
                format: self.format_of(id),
                channels: self.ctx.color_mask[i],
                stage: if stencil_fails {
                    Stage::Stencil
                } else if depth_fails {
                    Stage::Depth
                } else if state.enabled {
                    Stage::Blend
                } else {
                    Stage::Output
                },
                from: None,
                would_write: tested.would_write[i].filter(|_| !writes_color),
            });
        }
        self.push_event(command, (x, y), lines, accesses);
    }

    /// Records a clear at the traced pixel (GL 4.6 §17.4.3): the values, the masks and scissor
    /// that apply, and what each buffer holds after it. `only`: the one draw buffer of a
    /// glClearBuffer. Called after the clear.
    pub(crate) fn trace_clear(
        &mut self,
        command: usize,
        clear: &Clear,
        only: Option<usize>,
        rect: [u32; 4],
    ) {
        for i in 0..self.trace_pixels.len() {
            self.trace_clear_at(command, clear, only, rect, self.trace_pixels[i]);
        }
    }

    fn trace_clear_at(
        &mut self,
        command: usize,
        clear: &Clear,
        only: Option<usize>,
        [x0, y0, x1, y1]: [u32; 4],
        (x, y): (u32, u32),
    ) {
        if !((x0..x1).contains(&x) && (y0..y1).contains(&y)) {
            return;
        }
        let scene = self.scene;
        let fb = self.ctx.draw_framebuffer;
        let mut lines = vec![format!(
            "clear at ({x},{y}), {}: inside",
            scissor(self.ctx.scissor)
        )];
        let mut accesses = Vec::new();
        let mut access = |id: ImageId, aspect, format, channels, stored: Option<&Texel>| {
            accesses.push(Access {
                image: id,
                aspect,
                format,
                channels,
                stage: Stage::Clear,
                from: None,
                would_write: None,
            });
            stored.map(|t| alternatives(aspect, t)).unwrap_or_default()
        };
        if let Some(color) = clear.color {
            for (k, b) in self.ctx.draw_buffers_of(fb).iter().enumerate() {
                if only.is_some_and(|o| o != k) {
                    continue;
                }
                let Some(id) = framebuffer::color_image(scene, fb, *b) else {
                    lines.push(format!("colour {}: draw buffer {k} none", show_f32(color)));
                    continue;
                };
                let mask = self.ctx.color_mask[k];
                let format = self.format_of(id);
                let stored = self.texel_at(id, Aspect::Color, x, y);
                let held = access(id, Aspect::Color, format, mask, stored);
                lines.push(format!(
                    "colour {} into draw buffer {k} = {} ({format:?}), write mask {} -> {held}",
                    show_f32(color),
                    image_name(id),
                    mask4(mask)
                ));
            }
        }
        if let Some(d) = clear.depth {
            match framebuffer::depth_image(scene, fb) {
                None => lines.push(format!("depth {d}: no depth buffer")),
                Some(id) => {
                    let format = self.format_of(id);
                    let write = self.ctx.depth.write;
                    let stored = self.texel_at(id, Aspect::Depth, x, y);
                    let held = access(id, Aspect::Depth, format, first(write), stored);
                    lines.push(format!(
                        "depth {d} (clamped to [0, 1]) into {} ({format:?}), depth write {} -> {held}",
                        image_name(id),
                        if write { "on" } else { "off: not written" }
                    ));
                }
            }
        }
        if let Some(s) = clear.stencil {
            match framebuffer::stencil_image(scene, fb) {
                None => lines.push(format!("stencil {s}: no stencil buffer")),
                Some(id) => {
                    let format = self.format_of(id);
                    let mask = self.ctx.stencil.front.write_mask;
                    let written = mask & ((1u32 << format.stencil_bits()) - 1) != 0;
                    let stored = self.texel_at(id, Aspect::Stencil, x, y);
                    let held = access(id, Aspect::Stencil, format, first(written), stored);
                    lines.push(format!(
                        "stencil {s} into {} ({format:?}), front write mask {mask:#x} -> {held}",
                        image_name(id)
                    ));
                }
            }
        }
        self.push_event(command, (x, y), lines, accesses);
    }

    /// Records one buffer of a blit that wrote the traced pixel (GL 4.6 §18.3.1): the filter,
    /// the rectangles, the formats, the source texel and what the destination holds after it.
    /// Called after the blit.
    pub(crate) fn trace_blit(
        &mut self,
        command: usize,
        b: &Blit,
        (src, dst): (ImageId, ImageId),
        aspect: Aspect,
        overlap: Option<crate::blit::Overlap>,
    ) {
        for i in 0..self.trace_pixels.len() {
            let at = self.trace_pixels[i];
            self.trace_blit_at(command, b, (src, dst), aspect, overlap, at);
        }
    }

    fn trace_blit_at(
        &mut self,
        command: usize,
        b: &Blit,
        (src, dst): (ImageId, ImageId),
        aspect: Aspect,
        overlap: Option<crate::blit::Overlap>,
        (x, y): (u32, u32),
    ) {
        let ax = Axis::new(b.src[0], b.src[2], b.dst[0], b.dst[2]);
        let ay = Axis::new(b.src[1], b.src[3], b.dst[1], b.dst[3]);
        if ax.is_empty() || ay.is_empty() {
            return;
        }
        let inside = |(lo, hi): (i64, i64), v: u32| (lo..hi).contains(&(v as i64));
        let scissored = crate::scissor::passes(self.ctx.scissor, x as i64, y as i64);
        let Some(stored) = self.texel_at(dst, aspect, x, y) else {
            return;
        };
        if !inside(ax.dst_span(), x) || !inside(ay.dst_span(), y) || !scissored {
            return;
        }
        let held = alternatives(aspect, stored);
        let (sx, sy) = (ax.coord(x as i64).floor(), ay.coord(y as i64).floor());
        let source = self.memory.image(src).plane(aspect);
        let in_source = source
            .filter(|p| (0..p.width as i64).contains(&sx) && (0..p.height as i64).contains(&sy));
        let read = match in_source {
            Some(p) => format!(
                "source texel ({sx},{sy}) holds {}",
                alternatives(aspect, p.texel(sx as u32, sy as u32))
            ),
            None => format!("source texel ({sx},{sy}) is outside the read buffer"),
        };
        let (sf, df) = (self.format_of(src), self.format_of(dst));
        let copy = !ax.is_scaled() && !ay.is_scaled();
        let overlap = overlap.map(|o| {
            let width = self.memory.image(dst).width;
            let read = crate::blit::overlap_read(self.model, o, ax, ay, b.filter, width);
            let what = if src == dst {
                "overlapping itself"
            } else {
                "overlapping itself in another buffer"
            };
            format!("; {what}: {}", read.describe(o.rows))
        });
        let lines = vec![
            format!(
                "blit {:?} {:?} from {} ({sf:?}) {:?} to {} ({df:?}) {:?}, {}{}{}",
                b.filter,
                aspect,
                image_name(src),
                b.src,
                image_name(dst),
                b.dst,
                scissor(self.ctx.scissor),
                if copy {
                    ", same size (copied)"
                } else {
                    ", scaled"
                },
                overlap.unwrap_or_default()
            ),
            format!("{read} -> ({x},{y}) holds {held}"),
        ];
        let from = in_source.map(|_| Source {
            image: src,
            format: sf,
            x: sx as u32,
            y: sy as u32,
            copy,
        });
        let channels = match aspect {
            Aspect::Color => [true; 4],
            _ => [true, false, false, false],
        };
        let access = Access {
            image: dst,
            aspect,
            format: df,
            channels,
            stage: Stage::Blit,
            from,
            would_write: None,
        };
        self.push_event(command, (x, y), lines, vec![access]);
    }

    /// Records the levels of texture `t` that glGenerateMipmap rewrote at the traced pixel
    /// (GL 4.6 §8.14.4). Called after it.
    pub(crate) fn trace_mipmap(&mut self, command: usize, t: u32) {
        for i in 0..self.trace_pixels.len() {
            self.trace_mipmap_at(command, t, self.trace_pixels[i]);
        }
    }

    fn trace_mipmap_at(&mut self, command: usize, t: u32, (x, y): (u32, u32)) {
        let levels = self.memory.textures[t as usize].len() as u32;
        for level in 1..levels {
            let id = ImageId::Texture { texture: t, level };
            let Some(held) = self
                .texel_at(id, Aspect::Color, x, y)
                .map(|t| alternatives(Aspect::Color, t))
            else {
                continue;
            };
            let format = self.format_of(id);
            let line = format!(
                "generate mipmap: texture {t} level {level} ({format:?}) at ({x},{y}) from level {} -> {held}",
                level - 1
            );
            let access = Access {
                image: id,
                aspect: Aspect::Color,
                format,
                channels: [true; 4],
                stage: Stage::Mipmap,
                from: None,
                would_write: None,
            };
            self.push_event(command, (x, y), vec![line], vec![access]);
        }
    }

    /// Records a read-back of the traced pixel (GL 4.6 §18.2): the image it read.
    pub(crate) fn trace_read(&mut self, command: usize, buffer: ReadBuffer, id: ImageId) {
        for i in 0..self.trace_pixels.len() {
            self.trace_read_at(command, buffer, id, self.trace_pixels[i]);
        }
    }

    fn trace_read_at(
        &mut self,
        command: usize,
        buffer: ReadBuffer,
        id: ImageId,
        (x, y): (u32, u32),
    ) {
        let aspect = match buffer {
            ReadBuffer::Color => Aspect::Color,
            ReadBuffer::Depth => Aspect::Depth,
            ReadBuffer::Stencil => Aspect::Stencil,
        };
        let Some(held) = self
            .texel_at(id, aspect, x, y)
            .map(|t| alternatives(aspect, t))
        else {
            return;
        };
        let format = self.format_of(id);
        let fb = self.ctx.read_framebuffer;
        let read_buffer = match (buffer, self.ctx.read_buffer_of(fb)) {
            (ReadBuffer::Color, ColorBuffer::Attachment(a)) => format!(" (colour attachment {a})"),
            _ => String::new(),
        };
        let line = format!(
            "read back {buffer:?}{read_buffer} of {fb:?}: {} ({format:?}) at ({x},{y}) holds {held}",
            image_name(id)
        );
        let access = Access {
            image: id,
            aspect,
            format,
            channels: [false; 4],
            stage: Stage::Read,
            from: None,
            would_write: None,
        };
        self.push_event(command, (x, y), vec![line], vec![access]);
    }
}
