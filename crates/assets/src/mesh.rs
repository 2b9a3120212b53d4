//! An indexed triangle mesh with per-vertex normals and texture coordinates, and its OBJ form.

use glam::{Mat3, Mat4, Vec2, Vec3};
use std::fmt::Write;

#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Appends `other` moved by `transform`; normals go through the inverse transpose so that
    /// non-uniform scales (ellipsoids from spheres) keep them perpendicular to the surface.
    pub fn append(&mut self, other: &Mesh, transform: Mat4) {
        let base = self.positions.len() as u32;
        let normal_matrix = Mat3::from_mat4(transform).inverse().transpose();
        self.positions.extend(other.positions.iter().map(|&p| transform.transform_point3(p)));
        self.normals.extend(other.normals.iter().map(|&n| (normal_matrix * n).normalize_or_zero()));
        self.uvs.extend_from_slice(&other.uvs);
        self.indices.extend(other.indices.iter().map(|&i| base + i));
    }

    /// The same surface seen from the other side: normals negated, winding reversed.
    pub fn flipped(mut self) -> Self {
        for n in &mut self.normals {
            *n = -*n;
        }
        for tri in self.indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
        self
    }

    /// Axis-aligned bounds `(min, max)`.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions
            .iter()
            .fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(lo, hi), &p| (lo.min(p), hi.max(p)))
    }

    /// Wavefront OBJ text. Numbers are printed with a fixed precision so the output is the same
    /// on every machine, which is what lets a test compare it with the committed file.
    pub fn to_obj(&self, description: &str) -> String {
        fn num(x: f32) -> String {
            let s = format!("{x:.5}");
            if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { "0.00000".to_owned() } else { s }
        }
        let mut out = String::new();
        writeln!(out, "# shadelab generated mesh: {description}").unwrap();
        writeln!(out, "# {} vertices, {} triangles", self.positions.len(), self.triangle_count()).unwrap();
        for p in &self.positions {
            writeln!(out, "v {} {} {}", num(p.x), num(p.y), num(p.z)).unwrap();
        }
        for n in &self.normals {
            writeln!(out, "vn {} {} {}", num(n.x), num(n.y), num(n.z)).unwrap();
        }
        for t in &self.uvs {
            writeln!(out, "vt {} {}", num(t.x), num(t.y)).unwrap();
        }
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0] + 1, tri[1] + 1, tri[2] + 1];
            writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
        }
        out
    }
}
