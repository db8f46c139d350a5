//! Test-only backends: the oracle's llvmpipe profile with one injected fault, emulated as a
//! transformation of the scene before it is predicted. Their output is judged against the spec
//! prediction of the original scene, so a fuzz run on them must find the fault.

use umbra_backends::Stack;
use umbra_cases::ir::{
    Attachment, AttachmentPoint, BlendFactor, BlendState, ChannelType, Clear, Command, CompareFunc,
    Filter, FramebufferRef, RunOutput, Scene, StencilFace, StencilOp, StencilState,
};
use umbra_oracle::{predict, predict_within, Driver, Model};

use crate::harness::expectations::{self, Expectations};
use crate::harness::judge::{judge_output, oracle_limits};
use crate::harness::stacks::Judging;
use crate::report::case::{CaseReport, Status};

/// One injected driver bug.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fault {
    /// INCR wraps (acts as INCR_WRAP) instead of saturating.
    IncrWrap,
    /// INVERT writes every bit, ignoring the stencil write mask.
    InvertIgnoresMask,
    /// Front and back stencil state swapped.
    SwappedFaces,
    /// CONSTANT_ALPHA acts as CONSTANT_COLOR (and ONE_MINUS_ likewise).
    ConstantAlphaAsColor,
    /// LINEAR blits filter as NEAREST.
    LinearBlitAsNearest,
    /// The blend colour is clamped to [0, 1] when drawing to float colour buffers (GL 4.6
    /// §17.3.6.5 clamps it for unsigned normalized destinations only).
    FloatBlendColorClamped,
    /// The depth test's EQUAL passes where LEQUAL would.
    DepthEqualAsLequal,
}

impl Fault {
    pub const ALL: [Fault; 7] = [
        Fault::IncrWrap,
        Fault::InvertIgnoresMask,
        Fault::SwappedFaces,
        Fault::ConstantAlphaAsColor,
        Fault::LinearBlitAsNearest,
        Fault::FloatBlendColorClamped,
        Fault::DepthEqualAsLequal,
    ];

    /// The backend name: `fault:<name>`.
    pub fn name(self) -> &'static str {
        match self {
            Fault::IncrWrap => "fault:incr-wrap",
            Fault::InvertIgnoresMask => "fault:invert-ignores-mask",
            Fault::SwappedFaces => "fault:swapped-faces",
            Fault::ConstantAlphaAsColor => "fault:constant-alpha-as-color",
            Fault::LinearBlitAsNearest => "fault:linear-blit-as-nearest",
            Fault::FloatBlendColorClamped => "fault:float-blend-color-clamped",
            Fault::DepthEqualAsLequal => "fault:depth-equal-as-lequal",
        }
    }

    pub fn from_name(name: &str) -> Option<Fault> {
        Fault::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The scene the faulty implementation effectively runs. A stencil fault affects draws
    /// only: a clear of stencil (which honours the front write mask) runs under the original
    /// state, restored around it by inserted `Stencil` commands. The clamped blend colour is
    /// set around each draw into float colour buffers (and none SNORM, where a clamp to [0, 1]
    /// is another fault), restored after it.
    pub fn inject(self, scene: &Scene) -> Injected {
        let mut s = scene.clone();
        s.commands.clear();
        let mut origin = Vec::new();
        let mut original = StencilState::default();
        let mut faulty = original;
        let mut blend_color = [0.0f32; 4];
        let mut draw_framebuffer = FramebufferRef::Default;
        for (i, c) in scene.commands.iter().enumerate() {
            let mut c = c.clone();
            match (self, &mut c) {
                (_, Command::BindFramebuffer(f) | Command::BindDrawFramebuffer(f)) => {
                    draw_framebuffer = *f
                }
                (_, Command::BlendColor(k)) => blend_color = *k,
                (Fault::FloatBlendColorClamped, Command::Draw(_))
                    if clamps_blend_color(scene, draw_framebuffer)
                        && blend_color.iter().any(|v| !(0.0..=1.0).contains(v)) =>
                {
                    s.commands
                        .push(Command::BlendColor(blend_color.map(|v| v.clamp(0.0, 1.0))));
                    s.commands.push(c);
                    s.commands.push(Command::BlendColor(blend_color));
                    origin.extend([i, i, i]);
                    continue;
                }
                (Fault::DepthEqualAsLequal, Command::Depth(d)) if d.func == CompareFunc::Equal => {
                    d.func = CompareFunc::LessEqual
                }
                (_, Command::Stencil(st)) => {
                    original = *st;
                    self.stencil(st);
                    faulty = *st;
                }
                (
                    _,
                    Command::Clear(Clear {
                        stencil: Some(_), ..
                    }),
                ) if original != faulty => {
                    s.commands.push(Command::Stencil(original));
                    s.commands.push(c);
                    s.commands.push(Command::Stencil(faulty));
                    origin.extend([i, i, i]);
                    continue;
                }
                (Fault::ConstantAlphaAsColor, Command::Blend { state, .. }) => {
                    constant_alpha_as_color(state)
                }
                // Every blit filters as NEAREST (NEAREST ones already did).
                (Fault::LinearBlitAsNearest, Command::Blit(b)) => b.filter = Filter::Nearest,
                _ => {}
            }
            s.commands.push(c);
            origin.push(i);
        }
        Injected { scene: s, origin }
    }

    /// The stencil state the faulty implementation draws with.
    fn stencil(self, st: &mut StencilState) {
        match self {
            Fault::IncrWrap => {
                for face in [&mut st.front, &mut st.back] {
                    for op in ops(face) {
                        if *op == StencilOp::Incr {
                            *op = StencilOp::IncrWrap;
                        }
                    }
                }
            }
            // Exact only where INVERT is the one op the mask matters to: KEEP stores the old
            // value under any mask; a face that mixes INVERT with a writing op keeps its mask.
            Fault::InvertIgnoresMask => {
                for face in [&mut st.front, &mut st.back] {
                    let only_invert =
                        ops(face).all(|op| matches!(*op, StencilOp::Keep | StencilOp::Invert));
                    if only_invert && ops(face).any(|op| *op == StencilOp::Invert) {
                        face.write_mask = u32::MAX;
                    }
                }
            }
            Fault::SwappedFaces => std::mem::swap(&mut st.front, &mut st.back),
            Fault::ConstantAlphaAsColor
            | Fault::LinearBlitAsNearest
            | Fault::FloatBlendColorClamped
            | Fault::DepthEqualAsLequal => {}
        }
    }

    /// Runs `scene` on the faulty llvmpipe profile and judges it against the spec prediction of
    /// `scene` (as GL on llvmpipe is judged). A scene whose profile prediction is not exact
    /// (it reads undefined contents) is Unsupported: no faulty output exists for it.
    pub fn run(self, scene: &Scene) -> CaseReport {
        self.run_with_output(scene).0
    }

    /// [`Fault::run`], with the faulty output.
    pub fn run_with_output(self, scene: &Scene) -> (CaseReport, Option<RunOutput>) {
        let injected = self.inject(scene);
        let faulty = predict(&injected.scene, Model::profile(Driver::Llvmpipe));
        let output = faulty.as_run_output().map(|mut out| {
            // Results name the commands of the original scene.
            for r in &mut out.readbacks {
                r.command = injected.origin[r.command];
            }
            for d in &mut out.diagnostics {
                d.0 = injected.origin[d.0];
            }
            out
        });
        let mut report = match &output {
            Some(out) => {
                let judging = Judging::expected(&Stack::gl_llvmpipe());
                judge_output(scene, &judging, out, &llvmpipe_known())
            }
            None => CaseReport::new(
                scene.name.clone(),
                scene.group.clone(),
                String::new(),
                Status::Unsupported,
                "the llvmpipe profile leaves a value open (undefined contents)".into(),
            ),
        };
        report.column = self.name().into();
        (report, output)
    }
}

/// Every fault is llvmpipe's profile with one more bug, so it is judged with gl-llvmpipe's
/// expectations: the bugs the profile models are known failures there (a file that does not
/// load counts as none), and a fault's failure is a second, different one.
fn llvmpipe_known() -> Expectations {
    expectations::load(&Stack::gl_llvmpipe()).unwrap_or_default()
}

/// The unfaulted llvmpipe profile passes `scene`, but for gl-llvmpipe's known bugs (the failure
/// is the fault's, not one the profile models or a profile finding of the oracle).
pub fn clean_passes(scene: &Scene) -> bool {
    let model = Model::profile(Driver::Llvmpipe);
    let Some(out) = predict_within(scene, model, oracle_limits())
        .ok()
        .and_then(|p| p.as_run_output())
    else {
        return false;
    };
    let judging = Judging::expected(&Stack::gl_llvmpipe());
    matches!(
        judge_output(scene, &judging, &out, &llvmpipe_known()).status,
        Status::Pass | Status::ExpectedFail
    )
}

/// A scene as the faulty implementation runs it.
#[derive(Debug, Clone)]
pub struct Injected {
    pub scene: Scene,
    /// For each command of `scene`, the index of the original command it stands for.
    pub origin: Vec<usize>,
}

/// Whether the float-clamping fault shows on draws into `fb` exactly as a clamped blend colour:
/// some colour attachment is float and none SNORM (UNORM clamps the constant anyway).
fn clamps_blend_color(scene: &Scene, fb: FramebufferRef) -> bool {
    let FramebufferRef::Fbo(i) = fb else {
        return false;
    };
    let Some(fbo) = scene.framebuffers.get(i as usize) else {
        return false;
    };
    let formats: Vec<_> = fbo
        .attachments
        .iter()
        .filter(|(p, _)| matches!(p, AttachmentPoint::Color(_)))
        .filter_map(|(_, a)| match *a {
            Attachment::Texture { texture, .. } => {
                scene.textures.get(texture as usize).map(|t| t.format)
            }
            Attachment::Renderbuffer(r) => scene.renderbuffers.get(r as usize).map(|r| r.format),
        })
        .collect();
    formats.iter().any(|f| f.is_float_color())
        && !formats
            .iter()
            .any(|f| matches!(f.color_type(), Some(ChannelType::Snorm(_))))
}

fn ops(face: &mut StencilFace) -> impl Iterator<Item = &mut StencilOp> {
    [&mut face.sfail, &mut face.dpfail, &mut face.dppass].into_iter()
}

fn constant_alpha_as_color(state: &mut BlendState) {
    for f in [
        &mut state.color.src,
        &mut state.color.dst,
        &mut state.alpha.src,
        &mut state.alpha.dst,
    ] {
        *f = match *f {
            BlendFactor::ConstantAlpha => BlendFactor::ConstantColor,
            BlendFactor::OneMinusConstantAlpha => BlendFactor::OneMinusConstantColor,
            other => other,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_cases::conformance::kit::{depth_test, flat, test_scene, vertex};
    use umbra_cases::ir::{Format, Framebuffer, Texture};

    fn triangle() -> Command {
        flat(
            vec![
                vertex(4, 4, 0.0, 0.0, 0.5, vec![]),
                vertex(4, 4, 4.0, 0.0, 0.5, vec![]),
                vertex(4, 4, 0.0, 4.0, 0.5, vec![]),
            ],
            [1.0; 4],
        )
    }

    /// A scene drawing into an FBO whose one colour attachment is `format`, with blend colour
    /// (2, 0.5, -1, 1).
    fn blend_color_scene(format: Format) -> Scene {
        let mut s = test_scene(
            4,
            4,
            vec![
                Command::BindFramebuffer(FramebufferRef::Fbo(0)),
                Command::BlendColor([2.0, 0.5, -1.0, 1.0]),
                triangle(),
            ],
        );
        s.textures.push(Texture {
            format,
            width: 4,
            height: 4,
            levels: 1,
        });
        s.framebuffers.push(Framebuffer {
            attachments: vec![(
                AttachmentPoint::Color(0),
                Attachment::Texture {
                    texture: 0,
                    level: 0,
                },
            )],
        });
        s
    }

    #[test]
    fn the_float_clamp_sets_the_clamped_colour_around_draws_into_float_buffers_only() {
        let injected = Fault::FloatBlendColorClamped.inject(&blend_color_scene(Format::Rgba32f));
        let colors: Vec<[f32; 4]> = injected
            .scene
            .commands
            .iter()
            .filter_map(|c| match c {
                Command::BlendColor(k) => Some(*k),
                _ => None,
            })
            .collect();
        assert_eq!(
            colors,
            [
                [2.0, 0.5, -1.0, 1.0],
                [1.0, 0.5, 0.0, 1.0],
                [2.0, 0.5, -1.0, 1.0]
            ]
        );
        assert_eq!(injected.origin, [0, 1, 2, 2, 2]);
        let unorm = blend_color_scene(Format::Rgba8);
        let untouched = Fault::FloatBlendColorClamped.inject(&unorm);
        assert_eq!(untouched.scene.commands, unorm.commands);
    }

    #[test]
    fn depth_equal_becomes_lequal_and_nothing_else_changes() {
        let scene = test_scene(
            4,
            4,
            vec![
                depth_test(CompareFunc::Equal, true),
                triangle(),
                depth_test(CompareFunc::Less, true),
            ],
        );
        let injected = Fault::DepthEqualAsLequal.inject(&scene);
        let mut want = scene.commands.clone();
        want[0] = depth_test(CompareFunc::LessEqual, true);
        assert_eq!(injected.scene.commands, want);
    }
}
