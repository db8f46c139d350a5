//! Clipped projected shadows (lecture 31, "Clipped Projected Shadows"): the receiver (the
//! ground) marks the stencil buffer, the occluder (a floating box) is flattened onto the ground
//! by the shadow matrix and drawn dark only where the stencil is set, then the box itself.
//!
//! Two variants: the lecture's (depth EQUAL on the projected occluder, which GL 4.6 Appendix A
//! does not make pass: the oracle leaves those pixels open and lints DepthEqualNotInvariant)
//! and a portable one (depth test off; stencil EQUAL 1 with op ZERO on pass, so each pixel is
//! darkened once even where the projection overlaps itself; a translucent dark colour makes a
//! second darkening visible).

use glam::{Mat4, Vec3, Vec4};

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{rect_z, shadow_matrix, to_clip};

/// Where the light is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// A point light at this position.
    Point(Vec3),
    /// A directional light travelling along this direction.
    Directional(Vec3),
}

impl Light {
    /// The homogeneous light position `shadow_matrix` wants (w = 0: towards the light).
    pub fn homogeneous(self) -> Vec4 {
        match self {
            Light::Point(p) => p.extend(1.0),
            Light::Directional(d) => (-d).extend(0.0),
        }
    }
}

/// The shadow scene's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ShadowScene {
    pub size: u32,
    pub camera: Camera,
    /// The ground rectangle [x0, y0, x1, y1] in the plane z = 0.
    pub ground: [f32; 4],
    pub occluder: Solid,
    pub light: Light,
    pub sky: [f32; 4],
    pub lit: [f32; 4],
    /// The lecture's shadow colour (opaque).
    pub dark: [f32; 4],
    /// The portable variant's translucent shadow colour.
    pub translucent: [f32; 4],
}

impl Default for ShadowScene {
    fn default() -> Self {
        ShadowScene {
            size: 64,
            camera: Camera {
                eye: Vec3::new(0.0, -3.5, 4.0),
                target: Vec3::new(0.0, 0.2, 0.0),
                fov_y: 55f32.to_radians(),
                near: 1.0,
                far: 12.0,
            },
            ground: [-2.0, -1.6, 2.0, 2.0],
            occluder: Solid::new([-0.5, -0.4, 0.7], [0.3, 0.4, 1.2], RED),
            light: Light::Point(Vec3::new(1.2, 1.4, 3.5)),
            sky: BLUE,
            lit: WHITE,
            dark: BLACK,
            translucent: [0.0, 0.0, 0.0, 0.5],
        }
    }
}

impl ShadowScene {
    pub fn view_projection(&self) -> Mat4 {
        self.camera.view_projection()
    }

    /// World to ground: the shadow matrix onto z = 0 from the light.
    pub fn shadow(&self) -> Mat4 {
        shadow_matrix(Vec4::new(0.0, 0.0, 1.0, 0.0), self.light.homogeneous())
    }

    /// Where the occluder's shadow falls on the ground (world points, z = 0).
    pub fn shadow_corners(&self) -> Vec<Vec3> {
        let m = self.shadow();
        self.occluder
            .corners()
            .iter()
            .map(|p| m.project_point3(*p))
            .collect()
    }

    fn ground_vertices(&self) -> Vec<Vertex> {
        let [x0, y0, x1, y1] = self.ground;
        to_clip(&rect_z(x0, y0, x1, y1, 0.0), self.view_projection())
    }

    /// "draw lit receiver on both color and stencil buffers": ALWAYS 1, REPLACE on pass.
    fn receiver(&self) -> Vec<Command> {
        vec![
            clear_all(self.sky),
            depth_test(CompareFunc::Less, true),
            stencil_both(StencilFace {
                func: CompareFunc::Always,
                reference: 1,
                value_mask: 1,
                sfail: StencilOp::Zero,
                dpfail: StencilOp::Zero,
                dppass: StencilOp::Replace,
                ..StencilFace::default()
            }),
            flat(self.ground_vertices(), self.lit),
        ]
    }

    fn projected_occluder(&self, color: [f32; 4]) -> Command {
        flat(
            to_clip(
                &self.occluder.mesh(),
                self.view_projection() * self.shadow(),
            ),
            color,
        )
    }

    /// The occluder itself, depth-tested, stencil off.
    fn occluder(&self) -> Vec<Command> {
        vec![
            no_stencil(),
            blend_off(),
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Ccw),
            self.occluder.draw(self.view_projection()),
        ]
    }

    fn finish(&self, name: &str, mut commands: Vec<Command>) -> Scene {
        commands.push(Command::ReadBack(ReadBuffer::Color));
        commands.push(Command::ReadBack(ReadBuffer::Stencil));
        scene(name, "effect-shadow", self.size, commands)
    }

    /// As the lecture writes it: depth EQUAL, stencil EQUAL 1, the projected occluder in black.
    pub fn depth_equal_scene(&self) -> Scene {
        let mut c = self.receiver();
        c.push(depth_test(CompareFunc::Equal, true));
        c.push(stencil_both(StencilFace {
            func: CompareFunc::Equal,
            reference: 1,
            value_mask: 1,
            ..StencilFace::default()
        }));
        c.push(self.projected_occluder(self.dark));
        c.extend(self.occluder());
        self.finish("effect-shadow-depth-equal", c)
    }

    /// Portable: depth test off, stencil EQUAL 1 then ZERO, a translucent dark colour blended
    /// with SRC_ALPHA, ONE_MINUS_SRC_ALPHA: every shadow pixel is darkened exactly once.
    pub fn portable_scene(&self) -> Scene {
        let mut c = self.receiver();
        c.push(no_depth());
        c.push(stencil_both(StencilFace {
            func: CompareFunc::Equal,
            reference: 1,
            value_mask: 1,
            dppass: StencilOp::Zero,
            ..StencilFace::default()
        }));
        c.push(alpha_blend());
        c.push(self.projected_occluder(self.translucent));
        c.extend(self.occluder());
        self.finish("effect-shadow-portable", c)
    }

    /// The portable variant without the stencil guard (depth off, stencil off): where the
    /// projection overlaps itself the ground is darkened twice or more, which is what the
    /// stencil op prevents.
    pub fn unguarded_scene(&self) -> Scene {
        let mut c = self.receiver();
        c.push(no_depth());
        c.push(no_stencil());
        c.push(alpha_blend());
        c.push(self.projected_occluder(self.translucent));
        c.extend(self.occluder());
        self.finish("effect-shadow-unguarded", c)
    }

    /// Every variant, the portable ones also under a directional light.
    pub fn scenes(&self) -> Vec<Scene> {
        let directional = ShadowScene {
            light: Light::Directional(Vec3::new(-0.5, -0.6, -1.0)),
            ..self.clone()
        };
        let mut d = directional.portable_scene();
        d.name = "effect-shadow-portable-directional".into();
        vec![
            self.depth_equal_scene(),
            self.portable_scene(),
            self.unguarded_scene(),
            d,
        ]
    }
}
