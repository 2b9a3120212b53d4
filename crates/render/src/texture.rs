//! Textures a lab samples: loaded from `assets/`, uploaded, given a mip chain only when
//! sampled with mipmaps, and the samplers the scene's filtering settings describe.

use crate::assets::Assets;
use crate::gpu::Gpu;
use crate::scene::{CUBE_FACES, Sampling, TextureSource};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock, PoisonError, Weak};

/// Textures hold display values, like everything else in shadelab (see `FloatImage`), so they
/// are plain `Rgba8Unorm` and mip levels average those values.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

#[derive(Debug, thiserror::Error)]
#[error("texture {path}: {message}")]
pub struct TextureError {
    pub path: String,
    pub message: String,
}

/// Decoded texels of a texture: one image, or six cube faces in WebGPU order.
#[derive(Clone)]
pub struct TextureData {
    pub cube: bool,
    pub size: u32,
    pub layers: Vec<image::RgbaImage>,
}

impl TextureData {
    pub fn load(assets: &(impl Assets + ?Sized), source: &TextureSource) -> Result<Self, TextureError> {
        let read = |path: &Path| {
            let fail = |message: String| TextureError { path: assets.show(path), message };
            let bytes = assets.read(path).map_err(|e| fail(e.to_string()))?;
            image::load_from_memory(&bytes).map(|i| i.to_rgba8()).map_err(|e| fail(e.to_string()))
        };
        let (cube, layers) = match source {
            TextureSource::Image(file) => (false, vec![read(Path::new(file))?]),
            TextureSource::Cube(dir) => {
                let dir = Path::new(dir);
                (true, CUBE_FACES.iter().map(|f| read(&dir.join(format!("{f}.png")))).collect::<Result<_, _>>()?)
            }
        };
        let size = layers[0].width();
        let shown = || match source {
            TextureSource::Image(p) | TextureSource::Cube(p) => p.clone(),
        };
        if layers.iter().any(|l| l.width() != size || l.height() != size) {
            return Err(TextureError { path: shown(), message: "every layer must be square and of one size".into() });
        }
        Ok(Self { cube, size, layers })
    }

    /// A normal map with its bumps `strength` times as steep: each texel's tangent-space
    /// normal (`texel * 2 - 1`) with its x and y scaled, made unit length again, and stored as
    /// a texel. Only what the map changes: 0 flattens it, 1 is the map itself.
    pub fn with_normal_strength(&self, strength: f64) -> Self {
        let tilt = |p: &image::Rgba<u8>| {
            let n = |c: u8| f64::from(c) / 255.0 * 2.0 - 1.0;
            let (x, y, z) = (n(p[0]) * strength, n(p[1]) * strength, n(p[2]));
            let length = (x * x + y * y + z * z).sqrt().max(1e-9);
            let texel = |c: f64| ((c / length * 0.5 + 0.5) * 255.0).round().clamp(0.0, 255.0) as u8;
            image::Rgba([texel(x), texel(y), texel(z), p[3]])
        };
        let layers = self
            .layers
            .iter()
            .map(|layer| image::RgbaImage::from_fn(layer.width(), layer.height(), |x, y| tilt(layer.get_pixel(x, y))))
            .collect();
        Self { cube: self.cube, size: self.size, layers }
    }

    /// Levels of a full chain down to 1 x 1.
    pub fn full_chain(&self) -> u32 {
        u32::BITS - self.size.leading_zeros()
    }
}

/// The textures of one device's renderers, each decoded and uploaded once however many
/// renderers sample it: the renderers of one scene (the workbench's student and reference,
/// the grader's lanes) sample the same texels, and a 1024² cube map is 24 MB a copy, 32 MB
/// with its mips, as much again for its mip-level colours. A texture lives as long as a
/// renderer holds it: a grader that moves on to another lab's scenes lets the last lab's go.
/// Cloning shares the store.
#[derive(Clone)]
pub struct SharedTextures {
    gpu: Gpu,
    by_source: Arc<Mutex<HashMap<TextureSource, Weak<SharedTexture>>>>,
}

impl SharedTextures {
    pub fn new(gpu: &Gpu) -> Self {
        Self { gpu: gpu.clone(), by_source: Arc::default() }
    }

    /// The device the textures are uploaded to.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The texture of `source`, read from `assets` the first time.
    pub fn get(
        &self,
        assets: &(impl Assets + ?Sized),
        source: &TextureSource,
    ) -> Result<Arc<SharedTexture>, TextureError> {
        let mut by_source = self.by_source.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(texture) = by_source.get(source).and_then(Weak::upgrade) {
            return Ok(texture);
        }
        by_source.retain(|_, texture| texture.strong_count() > 0);
        let texture = Arc::new(SharedTexture {
            gpu: self.gpu.clone(),
            data: TextureData::load(assets, source)?,
            sampled: Mutex::new(None),
            mip_colours: OnceLock::new(),
            tilted: Mutex::new(None),
        });
        by_source.insert(source.clone(), Arc::downgrade(&texture));
        Ok(texture)
    }
}

/// One texture of a [`SharedTextures`]: its texels, and its uploads, each made the first time
/// a render asks for it.
pub struct SharedTexture {
    gpu: Gpu,
    pub data: TextureData,
    /// The upload, with its mip chain once a render sampled it with mipmaps (renders without
    /// then sample level 0 alone, the same texels).
    sampled: Mutex<Option<SampledTexture>>,
    mip_colours: OnceLock<SampledTexture>,
    /// The upload of the normal map at another strength (its bits), the last one asked for.
    tilted: Mutex<Option<(u64, SampledTexture)>>,
}

impl SharedTexture {
    /// The texture uploaded; with `mipmaps`, with its mip chain.
    pub fn sampled(&self, mipmaps: bool) -> SampledTexture {
        let mut sampled = self.sampled.lock().unwrap_or_else(PoisonError::into_inner);
        match &*sampled {
            Some(texture) if texture.has_mips() || !mipmaps => texture.clone(),
            _ => sampled.insert(SampledTexture::upload(&self.gpu, &self.data, mipmaps)).clone(),
        }
    }

    /// [`Self::sampled`] of the normal map at `strength` ([`TextureData::with_normal_strength`]);
    /// at 1 the texture itself.
    pub fn sampled_at_strength(&self, strength: f64, mipmaps: bool) -> SampledTexture {
        if strength == 1.0 {
            return self.sampled(mipmaps);
        }
        let mut tilted = self.tilted.lock().unwrap_or_else(PoisonError::into_inner);
        match &*tilted {
            Some((bits, texture)) if *bits == strength.to_bits() && (texture.has_mips() || !mipmaps) => texture.clone(),
            _ => {
                let data = self.data.with_normal_strength(strength);
                let texture = SampledTexture::upload(&self.gpu, &data, mipmaps);
                tilted.insert((strength.to_bits(), texture)).1.clone()
            }
        }
    }

    /// The upload made last, if any.
    pub fn uploaded(&self) -> Option<wgpu::Texture> {
        self.sampled.lock().unwrap_or_else(PoisonError::into_inner).as_ref().map(|s| s.texture.clone())
    }

    /// The texture's mip-level colours ([`SampledTexture::mip_level_colours`]).
    pub fn mip_colours(&self) -> SampledTexture {
        self.mip_colours.get_or_init(|| SampledTexture::mip_level_colours(&self.gpu, &self.data)).clone()
    }
}

#[derive(Clone)]
pub struct SampledTexture {
    pub texture: wgpu::Texture,
    pub cube: bool,
}

impl SampledTexture {
    /// Uploads `data`; with `mipmaps`, the full chain, each level made from the one above by
    /// [`downsample`]. WebGPU has no `generateMipmap`; the levels are computed here rather than
    /// rendered, so that every backend samples the same texels (wgpu's GL backend cannot
    /// render a cube face's level from a view of the face above it).
    pub fn upload(gpu: &Gpu, data: &TextureData, mipmaps: bool) -> Self {
        let levels = if mipmaps { data.full_chain() } else { 1 };
        let texture = create(gpu, data, levels);
        for (layer, image) in data.layers.iter().enumerate() {
            write_level(gpu, &texture, layer as u32, 0, image.as_raw());
            let mut above = std::borrow::Cow::Borrowed(image);
            for level in 1..levels {
                let next = downsample(&above);
                write_level(gpu, &texture, layer as u32, level, next.as_raw());
                above = std::borrow::Cow::Owned(next);
            }
        }
        Self { texture, cube: data.cube }
    }

    /// A texture whose every level is one solid colour (level 0 red, 1 orange, 2 yellow, ...):
    /// sampled in place of the real one, it shows which level the sampler reads.
    pub fn mip_level_colours(gpu: &Gpu, data: &TextureData) -> Self {
        let levels = data.full_chain();
        let texture = create(gpu, data, levels);
        for level in 0..levels {
            let size = (data.size >> level).max(1);
            let [r, g, b] = MIP_COLOURS[level as usize % MIP_COLOURS.len()];
            let texels: Vec<u8> = (0..size * size).flat_map(|_| [r, g, b, 255]).collect();
            for layer in 0..data.layers.len() as u32 {
                write_level(gpu, &texture, layer, level, &texels);
            }
        }
        Self { texture, cube: data.cube }
    }

    pub fn has_mips(&self) -> bool {
        self.texture.mip_level_count() > 1
    }

    /// A view for sampling from level `base` (the texture as drawn at a smaller size, see
    /// `Texturing::size`): the chain below it too with mipmaps, `base` alone without.
    pub fn view(&self, base: u32, mipmaps: bool) -> wgpu::TextureView {
        self.texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("sampled texture"),
            dimension: Some(if self.cube { wgpu::TextureViewDimension::Cube } else { wgpu::TextureViewDimension::D2 }),
            base_mip_level: base,
            mip_level_count: Some(if mipmaps { self.texture.mip_level_count() - base } else { 1 }),
            ..Default::default()
        })
    }

    /// The sampler for `sampling`. Cube maps clamp (their faces meet at the edges); images
    /// repeat.
    pub fn sampler(&self, device: &wgpu::Device, sampling: Sampling) -> wgpu::Sampler {
        let address_mode = if self.cube { wgpu::AddressMode::ClampToEdge } else { wgpu::AddressMode::Repeat };
        device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("sampled texture"),
            address_mode_u: address_mode,
            address_mode_v: address_mode,
            address_mode_w: address_mode,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: if sampling.mipmaps {
                wgpu::MipmapFilterMode::Linear
            } else {
                wgpu::MipmapFilterMode::Nearest
            },
            anisotropy_clamp: sampling.anisotropy,
            ..Default::default()
        })
    }
}

/// The mip level below `image`: half its size (at least 1), each texel the box average of the
/// 2 x 2 texels it covers, rounded to the nearest value; a last odd column or row repeats.
pub fn downsample(image: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = image.dimensions();
    image::RgbaImage::from_fn((w / 2).max(1), (h / 2).max(1), |x, y| {
        let (x0, y0) = ((2 * x).min(w - 1), (2 * y).min(h - 1));
        let (x1, y1) = ((2 * x + 1).min(w - 1), (2 * y + 1).min(h - 1));
        let texels =
            [image.get_pixel(x0, y0), image.get_pixel(x1, y0), image.get_pixel(x0, y1), image.get_pixel(x1, y1)];
        image::Rgba(std::array::from_fn(|c| {
            let sum: u32 = texels.iter().map(|t| u32::from(t[c])).sum();
            ((sum + 2) / 4) as u8
        }))
    })
}

/// Level colours of the mip debug view.
pub const MIP_COLOURS: [[u8; 3]; 10] = [
    [230, 25, 25],
    [245, 130, 30],
    [250, 230, 40],
    [60, 180, 75],
    [70, 240, 240],
    [0, 90, 230],
    [145, 30, 180],
    [240, 50, 230],
    [255, 255, 255],
    [128, 128, 128],
];

fn create(gpu: &Gpu, data: &TextureData, levels: u32) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(if data.cube { "cube map" } else { "texture" }),
        size: wgpu::Extent3d { width: data.size, height: data.size, depth_or_array_layers: data.layers.len() as u32 },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

fn write_level(gpu: &Gpu, texture: &wgpu::Texture, layer: u32, level: u32, texels: &[u8]) {
    let size = (texture.width() >> level).max(1);
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level,
            origin: wgpu::Origin3d { x: 0, y: 0, z: layer },
            aspect: wgpu::TextureAspect::All,
        },
        texels,
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * size), rows_per_image: Some(size) },
        wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
    );
}
