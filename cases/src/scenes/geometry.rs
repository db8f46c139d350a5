//! Geometry for scene builders: shapes in object space, transformed on the CPU with glam into the
//! clip-space vertices the IR carries.

use glam::{Mat4, Vec3, Vec4};

use crate::ir::Vertex;

/// Triangles (three corners each) in object space.
pub type Mesh = Vec<[Vec3; 3]>;

/// A quad with corners `a, b, c, d` in counter-clockwise order, as two triangles.
pub fn quad(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Mesh {
    vec![[a, b, c], [a, c, d]]
}

/// The rectangle `[x0, x1] x [y0, y1]` in the plane z = `z`, facing +z.
pub fn rect_z(x0: f32, y0: f32, x1: f32, y1: f32, z: f32) -> Mesh {
    quad(
        Vec3::new(x0, y0, z),
        Vec3::new(x1, y0, z),
        Vec3::new(x1, y1, z),
        Vec3::new(x0, y1, z),
    )
}

/// An axis-aligned box from `min` to `max`, every face counter-clockwise seen from outside.
pub fn cuboid(min: Vec3, max: Vec3) -> Mesh {
    let p = |x: bool, y: bool, z: bool| {
        Vec3::new(
            if x { max.x } else { min.x },
            if y { max.y } else { min.y },
            if z { max.z } else { min.z },
        )
    };
    let mut m = Vec::new();
    // -z, +z, -y, +y, -x, +x
    m.extend(quad(
        p(false, false, false),
        p(false, true, false),
        p(true, true, false),
        p(true, false, false),
    ));
    m.extend(quad(
        p(false, false, true),
        p(true, false, true),
        p(true, true, true),
        p(false, true, true),
    ));
    m.extend(quad(
        p(false, false, false),
        p(true, false, false),
        p(true, false, true),
        p(false, false, true),
    ));
    m.extend(quad(
        p(false, true, false),
        p(false, true, true),
        p(true, true, true),
        p(true, true, false),
    ));
    m.extend(quad(
        p(false, false, false),
        p(false, false, true),
        p(false, true, true),
        p(false, true, false),
    ));
    m.extend(quad(
        p(true, false, false),
        p(true, true, false),
        p(true, true, true),
        p(true, false, true),
    ));
    m
}

/// Transforms a mesh by `m` (model-view-projection) into IR vertices with no varyings.
pub fn to_clip(mesh: &Mesh, m: Mat4) -> Vec<Vertex> {
    mesh.iter()
        .flat_map(|t| t.iter())
        .map(|p| Vertex {
            position: (m * p.extend(1.0)).to_array(),
            varyings: vec![],
        })
        .collect()
}

/// Like [`to_clip`], with one varying per vertex computed from its object-space position.
pub fn to_clip_with(mesh: &Mesh, m: Mat4, varying: impl Fn(Vec3) -> Vec4) -> Vec<Vertex> {
    mesh.iter()
        .flat_map(|t| t.iter())
        .map(|p| Vertex {
            position: (m * p.extend(1.0)).to_array(),
            varyings: vec![varying(*p).to_array()],
        })
        .collect()
}

/// The planar shadow matrix (Blinn 1988): projects onto `plane` (a, b, c, d with ax + by + cz +
/// d = 0) from the homogeneous light position `light` (w = 0 for a directional light):
/// `M = (plane . light) I - light plane^T`.
pub fn shadow_matrix(plane: Vec4, light: Vec4) -> Mat4 {
    let d = plane.dot(light);
    let outer = Mat4::from_cols(
        light * plane.x,
        light * plane.y,
        light * plane.z,
        light * plane.w,
    );
    Mat4::from_diagonal(Vec4::splat(d)) - outer
}

/// The mirror matrix for the plane z = 0: glScalef(1, 1, -1).
pub fn mirror_z() -> Mat4 {
    Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0))
}
