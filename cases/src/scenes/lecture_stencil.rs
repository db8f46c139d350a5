//! The lecture's two stencil snippets (EECS 487 lecture 31, "Stencil Test Example"), as scenes:
//! the receiver marks the stencil buffer with REPLACE, then the projected occluder is drawn
//! black with depth EQUAL only where the stencil is 1.

use glam::{Mat4, Vec3, Vec4};

use super::geometry::{rect_z, shadow_matrix, to_clip};
use crate::ir::*;

/// Geometry shared by the snippets: an orthographic camera looking straight down at the ground
/// plane z = 0, the receiver a rectangle on it, the occluder a square floating above it and a
/// directional light.
pub struct StencilScene {
    pub size: u32,
    /// The receiver rectangle in world units (the view spans [-1, 1]).
    pub receiver: [f32; 4],
    /// The occluder square [x0, y0, x1, y1] at height `occluder_height`.
    pub occluder: [f32; 4],
    pub occluder_height: f32,
    /// Direction the light travels (towards -z).
    pub light: Vec3,
    pub clear: [f32; 4],
    pub lit: [f32; 4],
}

impl Default for StencilScene {
    fn default() -> Self {
        StencilScene {
            size: 32,
            receiver: [-0.75, -0.5, 0.5, 0.75],
            occluder: [-0.5, -0.25, 0.0, 0.25],
            occluder_height: 0.5,
            light: Vec3::new(0.5, 0.25, -1.0),
            clear: [0.25, 0.25, 0.25, 1.0],
            lit: [1.0, 0.75, 0.5, 1.0],
        }
    }
}

impl StencilScene {
    /// Camera: orthographic, looking down -z from z = 2, depth in [0, 1] (ZERO_TO_ONE).
    pub fn view_projection(&self) -> Mat4 {
        Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 1.0, 3.0)
            * Mat4::look_at_rh(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, Vec3::Y)
    }

    fn preamble(&self) -> Vec<Command> {
        vec![
            Command::Clear(Clear {
                color: Some(self.clear),
                depth: Some(1.0),
                stencil: Some(0),
            }),
            Command::Depth(DepthState {
                enabled: true,
                ..DepthState::default()
            }),
        ]
    }

    /// Snippet 1: "draw lit receiver on both color and stencil buffers":
    /// glStencilFunc(GL_ALWAYS, 1, 1); glStencilOp(GL_ZERO, GL_ZERO, GL_REPLACE).
    fn receiver_commands(&self) -> Vec<Command> {
        let face = StencilFace {
            func: CompareFunc::Always,
            reference: 1,
            value_mask: 1,
            sfail: StencilOp::Zero,
            dpfail: StencilOp::Zero,
            dppass: StencilOp::Replace,
            ..StencilFace::default()
        };
        let [x0, y0, x1, y1] = self.receiver;
        vec![
            Command::Stencil(StencilState {
                enabled: true,
                front: face,
                back: face,
            }),
            Command::Draw(Draw {
                vertices: to_clip(&rect_z(x0, y0, x1, y1, 0.0), self.view_projection()),
                program: Program::Outputs(vec![Source::Constant(self.lit)]),
            }),
        ]
    }

    /// Snippet 2: glDepthFunc(GL_EQUAL); glStencilFunc(GL_EQUAL, 1, 1); black; the occluder
    /// through the shadow matrix; glDepthFunc(GL_LESS).
    fn shadow_commands(&self) -> Vec<Command> {
        let face = StencilFace {
            func: CompareFunc::Equal,
            reference: 1,
            value_mask: 1,
            ..StencilFace::default()
        };
        let [x0, y0, x1, y1] = self.occluder;
        // The shadow matrix wants the homogeneous position of the light: towards it, w = 0.
        let shadow = shadow_matrix(Vec4::new(0.0, 0.0, 1.0, 0.0), (-self.light).extend(0.0));
        vec![
            Command::Depth(DepthState {
                enabled: true,
                func: CompareFunc::Equal,
                ..DepthState::default()
            }),
            Command::Stencil(StencilState {
                enabled: true,
                front: face,
                back: face,
            }),
            Command::Draw(Draw {
                vertices: to_clip(
                    &rect_z(x0, y0, x1, y1, self.occluder_height),
                    self.view_projection() * shadow,
                ),
                program: Program::Outputs(vec![Source::Constant([0.0, 0.0, 0.0, 1.0])]),
            }),
            Command::Depth(DepthState {
                enabled: true,
                ..DepthState::default()
            }),
        ]
    }

    fn scene(&self, name: &str, commands: Vec<Command>) -> Scene {
        let mut commands = commands;
        commands.push(Command::ReadBack(ReadBuffer::Color));
        commands.push(Command::ReadBack(ReadBuffer::Stencil));
        Scene {
            name: name.into(),
            group: "stencil".into(),
            default_framebuffer: DefaultFramebuffer {
                width: self.size,
                height: self.size,
            },
            textures: vec![],
            renderbuffers: vec![],
            framebuffers: vec![],
            commands,
        }
    }

    /// The first snippet alone.
    pub fn receiver_scene(&self) -> Scene {
        let mut c = self.preamble();
        c.extend(self.receiver_commands());
        self.scene("lecture-stencil-receiver", c)
    }

    /// Both snippets, as the lecture writes them (depth EQUAL on the projected occluder).
    pub fn shadow_scene(&self) -> Scene {
        let mut c = self.preamble();
        c.extend(self.receiver_commands());
        c.extend(self.shadow_commands());
        self.scene("lecture-stencil-shadow-depth-equal", c)
    }
}
