//! One IR command, one (or a few) GL calls; then the errors it raised and, after a framebuffer
//! bind, the status of what it bound.

use super::tape::Gl;
use umbra_cases::ir::{
    BlendState, Command, Diagnostic, Draw, FramebufferRef, Program, Readback, RunOutput, Scene,
    Source, StencilFace,
};

use super::caps::Capabilities;
use super::conv;
use super::objects::Objects;
use super::programs::{self, Shape};
use super::readback;

/// Long-lived GL objects the commands use.
pub struct Resources {
    pub vao: glow::VertexArray,
    pub vbo: glow::Buffer,
    /// Sampler objects for `Filter::Nearest` and `Filter::Linear`.
    pub samplers: [glow::Sampler; 2],
    pub programs: programs::Cache,
}

/// Runs a scene's commands on objects already created; `Err` only for what makes the run
/// meaningless on this stack (an unknown framebuffer status, a program the compiler refused).
pub fn run(
    gl: &Gl,
    caps: &Capabilities,
    res: &mut Resources,
    objects: &Objects,
    scene: &Scene,
) -> Result<RunOutput, String> {
    let mut out = RunOutput::default();
    for (i, command) in scene.commands.iter().enumerate() {
        let mut errors = Vec::new();
        match command {
            Command::ReadBack(buffer) => {
                let read = readback::read(gl, scene, objects, *buffer);
                errors = read.errors;
                if let Some((format, image)) = read.image {
                    out.readbacks.push(Readback {
                        command: i,
                        buffer: *buffer,
                        format,
                        image,
                        observed: umbra_cases::ir::Observation::Stored,
                    });
                }
            }
            other => {
                execute(gl, caps, res, objects, other).map_err(|e| format!("commands[{i}]: {e}"))?
            }
        }
        errors.extend(conv::drain_errors(gl));
        out.diagnostics
            .extend(errors.into_iter().map(|e| (i, Diagnostic::Error(e))));
        let (draw, read) = match command {
            Command::BindDrawFramebuffer(_) => (true, false),
            Command::BindReadFramebuffer(_) => (false, true),
            Command::BindFramebuffer(_) => (true, true),
            _ => (false, false),
        };
        for (check, target, wrap) in [
            (
                draw,
                glow::DRAW_FRAMEBUFFER,
                Diagnostic::DrawFramebufferStatus as fn(_) -> _,
            ),
            (
                read,
                glow::READ_FRAMEBUFFER,
                Diagnostic::ReadFramebufferStatus,
            ),
        ] {
            if !check {
                continue;
            }
            // SAFETY: a valid target.
            let raw = unsafe { gl.check_framebuffer_status(target) };
            let status = conv::framebuffer_status(raw).map_err(|v| {
                format!("commands[{i}]: glCheckFramebufferStatus gave 0x{v:X}, which the IR cannot name")
            })?;
            if status != umbra_cases::ir::FramebufferStatus::Complete {
                out.diagnostics.push((i, wrap(status)));
            }
        }
    }
    Ok(out)
}

fn fbo(objects: &Objects, f: FramebufferRef) -> Option<glow::Framebuffer> {
    match f {
        FramebufferRef::Default => None,
        FramebufferRef::Fbo(i) => Some(objects.framebuffers[i as usize]),
    }
}

fn execute(
    gl: &Gl,
    caps: &Capabilities,
    res: &mut Resources,
    objects: &Objects,
    command: &Command,
) -> Result<(), String> {
    // SAFETY: every call below is a GL entry point with arguments of the right types; names come
    // from `objects` (created for this scene) and invalid values are GL's to report as errors.
    unsafe {
        match command {
            Command::BindDrawFramebuffer(f) => {
                gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, fbo(objects, *f))
            }
            Command::BindReadFramebuffer(f) => {
                gl.bind_framebuffer(glow::READ_FRAMEBUFFER, fbo(objects, *f))
            }
            Command::BindFramebuffer(f) => gl.bind_framebuffer(glow::FRAMEBUFFER, fbo(objects, *f)),
            Command::DrawBuffers(b) => {
                let b: Vec<u32> = b.iter().map(|&b| conv::color_buffer(b)).collect();
                gl.draw_buffers(&b);
            }
            Command::ReadBuffer(b) => gl.read_buffer(conv::color_buffer(*b)),
            Command::Viewport(r) => gl.viewport(r.x, r.y, r.width as i32, r.height as i32),
            Command::Scissor(None) => gl.disable(glow::SCISSOR_TEST),
            Command::Scissor(Some(r)) => {
                gl.enable(glow::SCISSOR_TEST);
                gl.scissor(r.x, r.y, r.width as i32, r.height as i32);
            }
            Command::Clear(c) => {
                let mut mask = 0;
                if let Some([r, g, b, a]) = c.color {
                    gl.clear_color(r, g, b, a);
                    mask |= glow::COLOR_BUFFER_BIT;
                }
                if let Some(d) = c.depth {
                    gl.clear_depth_f64(d as f64);
                    mask |= glow::DEPTH_BUFFER_BIT;
                }
                if let Some(s) = c.stencil {
                    gl.clear_stencil(s);
                    mask |= glow::STENCIL_BUFFER_BIT;
                }
                gl.clear(mask);
            }
            Command::ClearColorBuffer { draw_buffer, color } => {
                gl.clear_buffer_f32_slice(glow::COLOR, *draw_buffer as u32, color)
            }
            Command::Stencil(s) => {
                set_enabled(gl, glow::STENCIL_TEST, s.enabled);
                stencil_face(gl, glow::FRONT, &s.front);
                stencil_face(gl, glow::BACK, &s.back);
            }
            Command::Depth(d) => {
                set_enabled(gl, glow::DEPTH_TEST, d.enabled);
                gl.depth_func(conv::compare(d.func));
                gl.depth_mask(d.write);
                gl.depth_range_f64(d.range[0] as f64, d.range[1] as f64);
            }
            Command::Blend { draw_buffer, state } => blend(gl, caps, *draw_buffer, state),
            Command::BlendColor([r, g, b, a]) => gl.blend_color(*r, *g, *b, *a),
            Command::ColorMask { draw_buffer, mask } => {
                let [r, g, b, a] = *mask;
                match draw_buffer {
                    None => gl.color_mask(r, g, b, a),
                    Some(i) => gl.color_mask_draw_buffer(*i as u32, r, g, b, a),
                }
            }
            Command::Raster(r) => {
                match r.cull {
                    None => gl.disable(glow::CULL_FACE),
                    Some(c) => {
                        gl.enable(glow::CULL_FACE);
                        gl.cull_face(conv::cull_face(c));
                    }
                }
                gl.front_face(match r.front_face {
                    umbra_cases::ir::FrontFace::Ccw => glow::CCW,
                    umbra_cases::ir::FrontFace::Cw => glow::CW,
                });
            }
            Command::Draw(d) => draw(gl, res, objects, d)?,
            Command::Blit(b) => {
                let mut mask = 0;
                if b.mask.color {
                    mask |= glow::COLOR_BUFFER_BIT;
                }
                if b.mask.depth {
                    mask |= glow::DEPTH_BUFFER_BIT;
                }
                if b.mask.stencil {
                    mask |= glow::STENCIL_BUFFER_BIT;
                }
                let [s0, s1, s2, s3] = b.src;
                let [d0, d1, d2, d3] = b.dst;
                gl.blit_framebuffer(s0, s1, s2, s3, d0, d1, d2, d3, mask, conv::filter(b.filter));
            }
            Command::GenerateMipmap(t) => {
                gl.active_texture(glow::TEXTURE0);
                gl.bind_texture(glow::TEXTURE_2D, Some(objects.textures[*t as usize]));
                gl.generate_mipmap(glow::TEXTURE_2D);
                gl.bind_texture(glow::TEXTURE_2D, None);
            }
            Command::ReadBack(_) => {}
        }
    }
    Ok(())
}

unsafe fn set_enabled(gl: &Gl, cap: u32, on: bool) {
    if on {
        gl.enable(cap)
    } else {
        gl.disable(cap)
    }
}

unsafe fn stencil_face(gl: &Gl, face: u32, s: &StencilFace) {
    // The reference goes to GL as the GLint it is; GL clamps it to [0, 2^s - 1].
    gl.stencil_func_separate(face, conv::compare(s.func), s.reference, s.value_mask);
    gl.stencil_mask_separate(face, s.write_mask);
    gl.stencil_op_separate(
        face,
        conv::stencil_op(s.sfail),
        conv::stencil_op(s.dpfail),
        conv::stencil_op(s.dppass),
    );
}

/// Without indexed blend functions, a per-buffer command sets every buffer's equation and
/// factors; `Capabilities::check` has refused scenes in which that would differ at a draw.
unsafe fn blend(gl: &Gl, caps: &Capabilities, draw_buffer: Option<u8>, s: &BlendState) {
    let (ce, ae) = (
        conv::blend_equation(s.color.equation),
        conv::blend_equation(s.alpha.equation),
    );
    let (cs, cd) = (
        conv::blend_factor(s.color.src),
        conv::blend_factor(s.color.dst),
    );
    let (a_s, ad) = (
        conv::blend_factor(s.alpha.src),
        conv::blend_factor(s.alpha.dst),
    );
    match draw_buffer {
        Some(i) if caps.draw_buffers_blend => {
            let i = i as u32;
            if s.enabled {
                gl.enable_draw_buffer(glow::BLEND, i)
            } else {
                gl.disable_draw_buffer(glow::BLEND, i)
            }
            gl.blend_equation_separate_draw_buffer(i, ce, ae);
            gl.blend_func_separate_draw_buffer(i, cs, cd, a_s, ad);
        }
        Some(i) => {
            if s.enabled {
                gl.enable_draw_buffer(glow::BLEND, i as u32)
            } else {
                gl.disable_draw_buffer(glow::BLEND, i as u32)
            }
            gl.blend_equation_separate(ce, ae);
            gl.blend_func_separate(cs, cd, a_s, ad);
        }
        None => {
            set_enabled(gl, glow::BLEND, s.enabled);
            gl.blend_equation_separate(ce, ae);
            gl.blend_func_separate(cs, cd, a_s, ad);
        }
    }
}

/// Binds the program of `d` with its uniforms, textures and samplers, uploads the vertices and
/// draws them, then unbinds the textures: a draw's textures are bound only while it runs, so no
/// texture stays bound to a unit while a later draw renders into it (GL 4.6 §9.3.1's feedback
/// loop needs both at once; the oracle's condition is the draw sampling an attached image).
unsafe fn draw(gl: &Gl, res: &mut Resources, objects: &Objects, d: &Draw) -> Result<(), String> {
    let varyings = d.vertices.first().map_or(0, |v| v.varyings.len());
    let shape = Shape::of(&d.program, varyings);
    let samplers = res.samplers;
    let linked = res.programs.get(gl, &shape)?;
    gl.use_program(Some(linked.program));
    let bound = std::cell::Cell::new(0u32);
    let bind = |unit: u32, texture: u32, filter: umbra_cases::ir::Filter, name: &str| {
        bound.set(bound.get() | 1 << unit);
        gl.active_texture(glow::TEXTURE0 + unit);
        gl.bind_texture(glow::TEXTURE_2D, Some(objects.textures[texture as usize]));
        let s = match filter {
            umbra_cases::ir::Filter::Nearest => samplers[0],
            umbra_cases::ir::Filter::Linear => samplers[1],
        };
        gl.bind_sampler(unit, Some(s));
        gl.uniform_1_i32(linked.uniform(name), unit as i32);
    };
    match &d.program {
        Program::Outputs(outputs) => {
            for (k, o) in outputs.iter().enumerate() {
                match *o {
                    Source::Constant([r, g, b, a]) => {
                        gl.uniform_4_f32(linked.uniform(&format!("c{k}")), r, g, b, a)
                    }
                    Source::Varying(_) => {}
                    Source::Texture {
                        texture,
                        level,
                        filter,
                        ..
                    } => {
                        bind(k as u32, texture, filter, &format!("t{k}"));
                        gl.uniform_1_f32(linked.uniform(&format!("lod{k}")), level as f32);
                    }
                }
            }
        }
        Program::DepthOfField(p) => {
            bind(0, p.color, umbra_cases::ir::Filter::Nearest, "color");
            bind(1, p.depth, umbra_cases::ir::Filter::Nearest, "aux");
            gl.uniform_1_f32(linked.uniform("focal_depth"), p.focal_depth);
            gl.uniform_1_f32(linked.uniform("radius_per_depth"), p.radius_per_depth);
            gl.uniform_1_i32(linked.uniform("max_radius"), p.max_radius as i32);
        }
        Program::MotionBlur(p) => {
            bind(0, p.color, umbra_cases::ir::Filter::Nearest, "color");
            bind(1, p.velocity, umbra_cases::ir::Filter::Nearest, "aux");
            gl.uniform_1_i32(linked.uniform("samples"), p.samples as i32);
        }
    }
    gl.active_texture(glow::TEXTURE0);
    let floats = 4 * (1 + varyings);
    let mut data = Vec::with_capacity(d.vertices.len() * floats);
    for v in &d.vertices {
        data.extend_from_slice(&v.position);
        for a in &v.varyings {
            data.extend_from_slice(a);
        }
    }
    let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_ne_bytes()).collect();
    gl.bind_vertex_array(Some(res.vao));
    gl.bind_buffer(glow::ARRAY_BUFFER, Some(res.vbo));
    gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes, glow::STREAM_DRAW);
    let stride = (floats * 4) as i32;
    for a in 0..=crate::gl::MAX_ATTRIBUTES {
        if a <= varyings {
            gl.enable_vertex_attrib_array(a as u32);
            gl.vertex_attrib_pointer_f32(a as u32, 4, glow::FLOAT, false, stride, (a * 16) as i32);
        } else {
            gl.disable_vertex_attrib_array(a as u32);
        }
    }
    gl.draw_arrays(glow::TRIANGLES, 0, d.vertices.len() as i32);
    let units = bound.get();
    if units != 0 {
        for unit in (0..u32::BITS).filter(|u| units & 1 << u != 0) {
            gl.active_texture(glow::TEXTURE0 + unit);
            gl.bind_texture(glow::TEXTURE_2D, None);
            gl.bind_sampler(unit, None);
        }
        gl.active_texture(glow::TEXTURE0);
    }
    Ok(())
}
