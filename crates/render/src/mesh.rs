//! Meshes from `assets/meshes/*.obj`, uploaded as vertex and index buffers.

use bytemuck::{Pod, Zeroable};
use std::path::Path;
use wgpu::util::DeviceExt;

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
}

impl Vertex {
    /// `@location(0) position`, `@location(1) normal`, `@location(2) uv`.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];

    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &Self::ATTRIBUTES,
        }
    }
}

#[derive(Debug, thiserror::Error)]
#[error("cannot load mesh {path}: {message}")]
pub struct MeshError {
    pub path: String,
    pub message: String,
}

/// Vertices and indices on the CPU.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl MeshData {
    /// Reads an OBJ file (all its models merged). Missing normals are an error rather than a
    /// silent default, since lighting would be meaningless.
    pub fn load_obj(path: &Path) -> Result<Self, MeshError> {
        let err = |message: String| MeshError { path: path.display().to_string(), message };
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _) = tobj::load_obj(path, &options).map_err(|e| err(e.to_string()))?;
        let mut data = MeshData::default();
        for model in models {
            let m = model.mesh;
            let count = m.positions.len() / 3;
            if m.normals.len() != count * 3 {
                return Err(err(format!("model {} has no per-vertex normals", model.name)));
            }
            let base = data.vertices.len() as u32;
            data.vertices.extend((0..count).map(|i| Vertex {
                position: [m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]],
                normal: [m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]],
                uv: if m.texcoords.len() == count * 2 {
                    [m.texcoords[2 * i], m.texcoords[2 * i + 1]]
                } else {
                    [0.0; 2]
                },
            }));
            data.indices.extend(m.indices.iter().map(|i| base + i));
        }
        if data.indices.is_empty() {
            return Err(err("no triangles".to_owned()));
        }
        Ok(data)
    }
}

pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
}

impl GpuMesh {
    pub fn upload(device: &wgpu::Device, label: &str, data: &MeshData) -> Self {
        Self {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&data.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&data.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: data.indices.len() as u32,
        }
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }
}
