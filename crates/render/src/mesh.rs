//! Meshes from `assets/meshes/*.obj`, uploaded as vertex and index buffers.

use crate::assets::Assets;
use bytemuck::{Pod, Zeroable};
use std::path::Path;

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
    /// Reads the OBJ file `meshes/<name>` of `assets` (all its models merged). Missing normals
    /// are an error rather than a silent default, since lighting would be meaningless.
    pub fn load(assets: &(impl Assets + ?Sized), name: &str) -> Result<Self, MeshError> {
        let path = Path::new("meshes").join(name);
        let bytes = assets.read(&path).map_err(|e| MeshError { path: assets.show(&path), message: e.to_string() })?;
        Self::from_obj(&assets.show(&path), &bytes)
    }

    /// Parses the OBJ text `bytes` (all its models merged), named `shown` in errors. Materials
    /// are not read: the labs shade every surface themselves.
    fn from_obj(shown: &str, bytes: &[u8]) -> Result<Self, MeshError> {
        let err = |message: String| MeshError { path: shown.to_owned(), message };
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let no_materials = |_: &Path| Err(tobj::LoadError::OpenFileFailed);
        let (models, _) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, no_materials)
            .map_err(|e| err(e.to_string()))?;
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
    /// Uploads `data` through the queue rather than into buffers mapped at creation: a
    /// browser may refuse a mapping of a few hundred kilobytes (Chromium on SwiftShader
    /// refuses the figure's 193 KB of vertices), while a queue write of any size goes.
    pub fn upload(device: &wgpu::Device, queue: &wgpu::Queue, label: &str, data: &MeshData) -> Self {
        let buffer = |bytes: &[u8], usage: wgpu::BufferUsages| {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                // Queue writes go in multiples of 4 bytes.
                size: (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT),
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut padded = bytes.to_vec();
            padded.resize(buffer.size() as usize, 0);
            queue.write_buffer(&buffer, 0, &padded);
            buffer
        };
        Self {
            vertices: buffer(bytemuck::cast_slice(&data.vertices), wgpu::BufferUsages::VERTEX),
            indices: buffer(bytemuck::cast_slice(&data.indices), wgpu::BufferUsages::INDEX),
            index_count: data.indices.len() as u32,
        }
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }
}
