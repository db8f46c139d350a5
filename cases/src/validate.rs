//! Semantic checks of a parsed scene: every reference names an existing object and every value
//! is one the IR can mean. Scenes that pass may still be invalid GL usage; that is the oracle's
//! business (it predicts the GL error), not a refusal.

use crate::ir::*;
use crate::limits::{MAX_DIMENSION, MAX_DRAW_BUFFERS};

/// A semantic problem: the field path (e.g. `commands[3].Draw.vertices`) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    pub path: String,
    pub message: String,
}

fn invalid(path: impl Into<String>, message: impl Into<String>) -> Invalid {
    Invalid {
        path: path.into(),
        message: message.into(),
    }
}

/// Number of mip levels a `width` x `height` image can have.
pub fn max_levels(width: u32, height: u32) -> u32 {
    32 - width.max(height).leading_zeros()
}

/// Checks `scene`; returns the first problem found.
pub fn validate(scene: &Scene) -> Result<(), Invalid> {
    let dfb = scene.default_framebuffer;
    for (name, v) in [("width", dfb.width), ("height", dfb.height)] {
        if v == 0 || v > MAX_DIMENSION {
            return Err(invalid(
                format!("default_framebuffer.{name}"),
                format!("{v} is outside 1..={MAX_DIMENSION}"),
            ));
        }
    }
    for (i, t) in scene.textures.iter().enumerate() {
        let path = format!("textures[{i}]");
        check_size(&path, t.width, t.height)?;
        let max = max_levels(t.width, t.height);
        if t.levels == 0 || t.levels > max {
            return Err(invalid(
                format!("{path}.levels"),
                format!(
                    "{} levels; a {}x{} texture has 1..={max}",
                    t.levels, t.width, t.height
                ),
            ));
        }
    }
    for (i, r) in scene.renderbuffers.iter().enumerate() {
        check_size(&format!("renderbuffers[{i}]"), r.width, r.height)?;
    }
    for (i, fb) in scene.framebuffers.iter().enumerate() {
        check_framebuffer(scene, &format!("framebuffers[{i}]"), fb)?;
    }
    for (i, c) in scene.commands.iter().enumerate() {
        check_command(scene, &format!("commands[{i}]"), c)?;
    }
    Ok(())
}

fn check_size(path: &str, w: u32, h: u32) -> Result<(), Invalid> {
    for (name, v) in [("width", w), ("height", h)] {
        if v == 0 || v > MAX_DIMENSION {
            return Err(invalid(
                format!("{path}.{name}"),
                format!("{v} is outside 1..={MAX_DIMENSION}"),
            ));
        }
    }
    Ok(())
}

fn check_framebuffer(scene: &Scene, path: &str, fb: &Framebuffer) -> Result<(), Invalid> {
    for (j, (point, attachment)) in fb.attachments.iter().enumerate() {
        let p = format!("{path}.attachments[{j}]");
        if let AttachmentPoint::Color(c) = point {
            if *c as usize >= MAX_DRAW_BUFFERS {
                return Err(invalid(
                    p,
                    format!("COLOR{c} is not an attachment point (COLOR0..COLOR7)"),
                ));
            }
        }
        if fb.attachments[..j].iter().any(|(q, _)| q == point) {
            return Err(invalid(p, format!("{point:?} is attached twice")));
        }
        match *attachment {
            Attachment::Texture { texture, level } => {
                let t = texture_ref(scene, &p, texture)?;
                if level >= t.levels {
                    return Err(invalid(
                        format!("{p}.level"),
                        format!(
                            "level {level} of texture {texture}, which has {} levels",
                            t.levels
                        ),
                    ));
                }
            }
            Attachment::Renderbuffer(r) => {
                if r as usize >= scene.renderbuffers.len() {
                    return Err(invalid(
                        p,
                        format!(
                            "renderbuffer {r} does not exist (the scene has {})",
                            scene.renderbuffers.len()
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn texture_ref<'a>(scene: &'a Scene, path: &str, t: u32) -> Result<&'a Texture, Invalid> {
    scene.textures.get(t as usize).ok_or_else(|| {
        invalid(
            path,
            format!(
                "texture {t} does not exist (the scene has {})",
                scene.textures.len()
            ),
        )
    })
}

fn framebuffer_ref(scene: &Scene, path: &str, f: FramebufferRef) -> Result<(), Invalid> {
    match f {
        FramebufferRef::Fbo(i) if i as usize >= scene.framebuffers.len() => Err(invalid(
            path,
            format!(
                "framebuffer {i} does not exist (the scene has {})",
                scene.framebuffers.len()
            ),
        )),
        _ => Ok(()),
    }
}

fn check_color_buffer(path: &str, b: ColorBuffer) -> Result<(), Invalid> {
    match b {
        ColorBuffer::Attachment(i) if i as usize >= MAX_DRAW_BUFFERS => Err(invalid(
            path,
            format!("COLOR_ATTACHMENT{i} is beyond GL_MAX_DRAW_BUFFERS ({MAX_DRAW_BUFFERS})"),
        )),
        _ => Ok(()),
    }
}

fn check_draw_buffer_index(path: &str, i: Option<u8>) -> Result<(), Invalid> {
    match i {
        Some(i) if i as usize >= MAX_DRAW_BUFFERS => Err(invalid(
            path,
            format!("draw buffer {i} is beyond GL_MAX_DRAW_BUFFERS ({MAX_DRAW_BUFFERS})"),
        )),
        _ => Ok(()),
    }
}

fn check_finite(path: &str, values: &[f32]) -> Result<(), Invalid> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(invalid(path, format!("{v} is not a finite number"))),
        None => Ok(()),
    }
}

fn check_rect(path: &str, r: &Rect) -> Result<(), Invalid> {
    let limit = 2 * MAX_DIMENSION as i64;
    if (r.x as i64).abs() > limit
        || (r.y as i64).abs() > limit
        || r.width > 2 * MAX_DIMENSION
        || r.height > 2 * MAX_DIMENSION
    {
        return Err(invalid(path, format!("{r:?} is beyond ±{limit}")));
    }
    Ok(())
}

fn check_command(scene: &Scene, path: &str, c: &Command) -> Result<(), Invalid> {
    match c {
        Command::BindDrawFramebuffer(f)
        | Command::BindReadFramebuffer(f)
        | Command::BindFramebuffer(f) => framebuffer_ref(scene, path, *f),
        Command::DrawBuffers(bufs) => {
            if bufs.len() > MAX_DRAW_BUFFERS {
                return Err(invalid(
                    format!("{path}.DrawBuffers"),
                    format!("{} draw buffers, at most {MAX_DRAW_BUFFERS}", bufs.len()),
                ));
            }
            for (j, b) in bufs.iter().enumerate() {
                check_color_buffer(&format!("{path}.DrawBuffers[{j}]"), *b)?;
            }
            Ok(())
        }
        Command::ReadBuffer(b) => check_color_buffer(&format!("{path}.ReadBuffer"), *b),
        Command::Viewport(r) => check_rect(&format!("{path}.Viewport"), r),
        Command::Scissor(Some(r)) => check_rect(&format!("{path}.Scissor"), r),
        Command::Scissor(None) => Ok(()),
        Command::Clear(clear) => {
            check_finite(
                &format!("{path}.Clear.color"),
                &clear.color.unwrap_or_default(),
            )?;
            check_finite(
                &format!("{path}.Clear.depth"),
                &[clear.depth.unwrap_or_default()],
            )
        }
        Command::ClearColorBuffer { draw_buffer, color } => {
            check_draw_buffer_index(&format!("{path}.draw_buffer"), Some(*draw_buffer))?;
            check_finite(&format!("{path}.color"), color)
        }
        Command::Depth(d) => check_finite(&format!("{path}.Depth.range"), &d.range),
        Command::Blend { draw_buffer, .. } | Command::ColorMask { draw_buffer, .. } => {
            check_draw_buffer_index(&format!("{path}.draw_buffer"), *draw_buffer)
        }
        Command::BlendColor(c) => check_finite(&format!("{path}.BlendColor"), c),
        Command::Stencil(_) | Command::Raster(_) | Command::ReadBack(_) => Ok(()),
        Command::Draw(draw) => check_draw(scene, &format!("{path}.Draw"), draw),
        Command::Blit(b) => {
            let limit = 2 * MAX_DIMENSION;
            for (name, r) in [("src", b.src), ("dst", b.dst)] {
                if r.iter().any(|v| v.unsigned_abs() > limit) {
                    return Err(invalid(
                        format!("{path}.Blit.{name}"),
                        format!("{r:?} is beyond ±{limit}"),
                    ));
                }
            }
            Ok(())
        }
        Command::GenerateMipmap(t) => {
            texture_ref(scene, &format!("{path}.GenerateMipmap"), *t).map(|_| ())
        }
    }
}

fn check_draw(scene: &Scene, path: &str, draw: &Draw) -> Result<(), Invalid> {
    if !draw.vertices.len().is_multiple_of(3) {
        return Err(invalid(
            format!("{path}.vertices"),
            format!(
                "{} vertices is not a whole number of triangles",
                draw.vertices.len()
            ),
        ));
    }
    let varyings = draw.vertices.first().map_or(0, |v| v.varyings.len());
    for (j, v) in draw.vertices.iter().enumerate() {
        let p = format!("{path}.vertices[{j}]");
        check_finite(&format!("{p}.position"), &v.position)?;
        if v.varyings.len() != varyings {
            return Err(invalid(
                format!("{p}.varyings"),
                format!(
                    "{} varyings where vertex 0 has {varyings}; every vertex of a draw has the same",
                    v.varyings.len()
                ),
            ));
        }
        for (k, a) in v.varyings.iter().enumerate() {
            check_finite(&format!("{p}.varyings[{k}]"), a)?;
        }
    }
    let p = format!("{path}.program");
    match &draw.program {
        Program::Outputs(outputs) => {
            if outputs.len() > MAX_DRAW_BUFFERS {
                return Err(invalid(
                    p,
                    format!("{} outputs, at most {MAX_DRAW_BUFFERS}", outputs.len()),
                ));
            }
            for (k, s) in outputs.iter().enumerate() {
                let sp = format!("{p}.Outputs[{k}]");
                match *s {
                    Source::Constant(c) => check_finite(&sp, &c)?,
                    Source::Varying(i) => check_varying(&sp, i, varyings)?,
                    Source::Texture {
                        texture,
                        level,
                        coord,
                        ..
                    } => {
                        let t = program_input(scene, &sp, texture, &SAMPLED)?;
                        if level >= t.levels {
                            return Err(invalid(
                                format!("{sp}.level"),
                                format!("level {level} of a texture with {} levels", t.levels),
                            ));
                        }
                        check_varying(&format!("{sp}.coord"), coord, varyings)?;
                    }
                }
            }
            Ok(())
        }
        Program::DepthOfField(d) => {
            program_input(scene, &format!("{p}.color"), d.color, &UNORM8_COLOR)?;
            program_input(scene, &format!("{p}.depth"), d.depth, &WINDOW_DEPTH)?;
            check_finite(&p, &[d.focal_depth, d.radius_per_depth])?;
            if d.radius_per_depth < 0.0 {
                return Err(invalid(
                    format!("{p}.radius_per_depth"),
                    format!(
                        "{} is negative (the radius grows with distance from the focal depth)",
                        d.radius_per_depth
                    ),
                ));
            }
            if d.max_radius > 16 {
                return Err(invalid(
                    format!("{p}.max_radius"),
                    format!("{} is above 16", d.max_radius),
                ));
            }
            Ok(())
        }
        Program::MotionBlur(m) => {
            program_input(scene, &format!("{p}.color"), m.color, &UNORM8_COLOR)?;
            program_input(scene, &format!("{p}.velocity"), m.velocity, &VELOCITY)?;
            if !(2..=32).contains(&m.samples) {
                return Err(invalid(
                    format!("{p}.samples"),
                    format!("{} is outside 2..=32", m.samples),
                ));
            }
            Ok(())
        }
    }
}

/// The formats a program's texture input may have, and what it reads them as.
struct Input {
    reads: &'static str,
    accepts: fn(Format) -> bool,
}

/// A texture lookup: colour, or the depth component of a depth format.
const SAMPLED: Input = Input {
    reads: "a colour or depth texture",
    accepts: |f| f.is_color() || f.has_depth(),
};

/// The colour input of `DepthOfField` and `MotionBlur`: `round(255 * c)` is the stored integer.
const UNORM8_COLOR: Input = Input {
    reads: "a UNORM8 colour texture",
    accepts: |f| f.color_type() == Some(ChannelType::Unorm(8)),
};

/// The depth input of `DepthOfField`: window depth in the red channel.
const WINDOW_DEPTH: Input = Input {
    reads: "a depth or R32F texture",
    accepts: |f| f.has_depth() || f == Format::R32f,
};

/// The velocity input of `MotionBlur`: pixels per frame in float red and green channels.
const VELOCITY: Input = Input {
    reads: "a float colour texture with red and green channels",
    accepts: |f| f.is_float_color() && f.color_channels() >= 2,
};

/// Texture `t`, refused unless its format is one `input` accepts.
fn program_input<'a>(
    scene: &'a Scene,
    path: &str,
    t: u32,
    input: &Input,
) -> Result<&'a Texture, Invalid> {
    let texture = texture_ref(scene, path, t)?;
    if !(input.accepts)(texture.format) {
        let accepted: Vec<String> = Format::ALL
            .into_iter()
            .filter(|f| (input.accepts)(*f))
            .map(|f| format!("{f:?}"))
            .collect();
        return Err(invalid(
            path,
            format!(
                "texture {t} is {:?}; this input reads {} ({})",
                texture.format,
                input.reads,
                accepted.join(", ")
            ),
        ));
    }
    Ok(texture)
}

fn check_varying(path: &str, i: u8, count: usize) -> Result<(), Invalid> {
    if i as usize >= count {
        return Err(invalid(
            path,
            format!("varying {i} does not exist (the vertices have {count})"),
        ));
    }
    Ok(())
}
