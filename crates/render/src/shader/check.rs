//! From source files to a wgpu shader module: parse, validate, check the pass's interface,
//! create. Every failure becomes a [`Diagnostic`] in the student's file.
//!
//! Everything up to [`CheckedModule`] runs on the CPU without a device, so a GUI can do it off
//! the UI thread and tests can cover it without a GPU.

use super::{Composed, Diagnostic, SourceFile, Stage, diagnostic::error_chain};
use crate::gpu::Gpu;
use naga::valid::{Capabilities, ValidationFlags, Validator};
use std::borrow::Cow;
use std::fmt;
use std::sync::Arc;

/// What a pass requires of a module: its entry points and the resources it binds.
#[derive(Clone, Copy, Debug)]
pub struct ModuleSpec {
    pub label: &'static str,
    pub entry_points: &'static [(naga::ShaderStage, &'static str)],
    pub bindings: &'static [Binding],
}

/// One slot a pass binds: where, of what type, and what the renderer puts there. The same
/// table checks the student's declarations, builds the bind group layouts and fills the bind
/// groups, so no binding number is written twice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    pub kind: BindingKind,
    pub resource: Resource,
}

/// What fills a slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Resource {
    Camera,
    Light,
    ShadowParams,
    /// The light's depth map (as a float texture or a depth texture, by the slot's kind).
    ShadowMap,
    /// Nearest filtering, for reading the map's depths.
    ShadowSampler,
    /// Depth comparison, for `textureSampleCompare`.
    ShadowCompare,
    /// The lab's image or cube map (or its mip-level colours in that debug mode).
    Texture,
    /// The lab's texture sampler, as the filtering switches set it.
    TextureSampler,
    TextureParams,
    /// The object drawn: its model and normal matrices and material.
    Object,
    /// The near and far planes and aspect ratio of the depth-map view.
    DepthViewParams,
    /// The pixel inspector's buffer: the pixel asked about, and the values written there.
    Probe,
}

impl fmt::Display for Resource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Resource::Camera => "the camera",
            Resource::Light => "the light",
            Resource::ShadowParams => "the shadow parameters",
            Resource::ShadowMap => "the light's depth map",
            Resource::ShadowSampler => "the shadow map's sampler",
            Resource::ShadowCompare => "the shadow map's comparison sampler",
            Resource::Texture => "the lab's texture",
            Resource::TextureSampler => "the texture's sampler",
            Resource::TextureParams => "the texture parameters",
            Resource::Object => "the object",
            Resource::DepthViewParams => "the depth view's parameters",
            Resource::Probe => "the pixel inspector's buffer",
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// A uniform buffer of this many bytes.
    Uniform { size: u64 },
    /// A `var<storage, read_write>` buffer of this many bytes, written by fragments (so
    /// visible to the fragment stage only).
    Storage { size: u64 },
    /// `texture_depth_2d`.
    DepthTexture,
    /// `texture_2d<f32>` over a depth texture: unfilterable, the depth in `.r`. Unlike a
    /// `texture_depth_2d`, it can be read with `textureSampleLevel` and `textureLoad` on every
    /// backend (the GL backend can only compare with a depth texture).
    DepthAsFloat,
    /// `texture_2d<f32>`, filterable.
    Texture2d,
    /// `texture_cube<f32>`, filterable.
    TextureCube,
    /// `sampler` with nearest filtering (usable with depth textures).
    Sampler,
    /// `sampler` with linear filtering.
    FilteringSampler,
    /// `sampler_comparison`.
    ComparisonSampler,
}

impl fmt::Display for BindingKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BindingKind::Uniform { size } => write!(f, "var<uniform> of {size} bytes"),
            BindingKind::Storage { size } => write!(f, "var<storage, read_write> of {size} bytes"),
            BindingKind::DepthTexture => f.write_str("texture_depth_2d"),
            BindingKind::Texture2d | BindingKind::DepthAsFloat => f.write_str("texture_2d<f32>"),
            BindingKind::TextureCube => f.write_str("texture_cube<f32>"),
            BindingKind::Sampler | BindingKind::FilteringSampler => f.write_str("sampler"),
            BindingKind::ComparisonSampler => f.write_str("sampler_comparison"),
        }
    }
}

/// A module that parsed, validated and fits its pass.
#[derive(Clone, Debug)]
pub struct CheckedModule {
    pub composed: Composed,
    pub module: naga::Module,
    pub info: naga::valid::ModuleInfo,
}

/// Parses and validates `files` joined in order, then checks them against `spec`.
pub fn check(files: &[Arc<SourceFile>], spec: &ModuleSpec) -> Result<CheckedModule, Vec<Diagnostic>> {
    let too_long: Vec<Diagnostic> =
        files.iter().filter_map(|f| super::limits::check_statement_sizes(f).err()).collect();
    if !too_long.is_empty() {
        return Err(too_long);
    }
    let composed = Composed::new(files);
    let module = naga::front::wgsl::parse_str(&composed.source).map_err(|e| {
        let labels: Vec<_> =
            e.labels().filter_map(|(span, text)| span.to_range().map(|r| (r, text.to_owned()))).collect();
        let notes = e.notes().map(str::to_owned).collect();
        vec![composed.diagnostic(Stage::Parse, e.message().to_owned(), &labels, None, notes)]
    })?;

    // Entry points first: a missing `@fragment` otherwise surfaces as a vaguer validation
    // error about attributes on a plain function's return type.
    let missing = missing_entry_points(&composed, &module, spec);
    if !missing.is_empty() {
        return Err(missing);
    }

    let info = Validator::new(ValidationFlags::all(), Capabilities::default()).validate(&module).map_err(|e| {
        let labels: Vec<_> = e.spans().filter_map(|(span, text)| span.to_range().map(|r| (r, text.clone()))).collect();
        // Some validation errors carry no span (a fragment output without @location):
        // point at the function they name instead.
        let fallback = match e.as_inner() {
            naga::valid::ValidationError::Function { name, .. }
            | naga::valid::ValidationError::EntryPoint { name, .. } => composed.find_function(name),
            _ => None,
        };
        vec![composed.diagnostic(Stage::Validate, error_chain(e.as_inner()), &labels, fallback, Vec::new())]
    })?;

    let too_big = memory_limits(&composed, &module);
    if !too_big.is_empty() {
        return Err(too_big);
    }
    let checked = CheckedModule { composed, module, info };
    let errors = checked.binding_mismatches(spec);
    if errors.is_empty() { Ok(checked) } else { Err(errors) }
}

/// WGSL's limits on the memory an invocation holds, which browsers enforce and naga does not:
/// at most [`MAX_INVOCATION_BYTES`] in `var<private>` and in each function's `var`s. Past them
/// lavapipe compiles for minutes, or exhausts memory, rather than refusing.
pub const MAX_INVOCATION_BYTES: u64 = 8192;

fn memory_limits(composed: &Composed, module: &naga::Module) -> Vec<Diagnostic> {
    let size = |ty: naga::Handle<naga::Type>| u64::from(module.types[ty].inner.size(module.to_ctx()));
    let mut errors = Vec::new();
    let mut too_big = |what: String, total: u64, span: naga::Span| {
        let message = format!(
            "{what} hold {total} bytes; WGSL allows at most {MAX_INVOCATION_BYTES} per invocation (browsers refuse more)"
        );
        let labels: Vec<_> = span.to_range().into_iter().map(|r| (r, String::new())).collect();
        errors.push(composed.diagnostic(Stage::Validate, message, &labels, None, Vec::new()));
    };
    let private: Vec<_> =
        module.global_variables.iter().filter(|(_, v)| v.space == naga::AddressSpace::Private).collect();
    let total: u64 = private.iter().map(|(_, v)| size(v.ty)).sum();
    if total > MAX_INVOCATION_BYTES {
        let (largest, _) = private.iter().max_by_key(|(_, v)| size(v.ty)).expect("the total is not zero");
        too_big("the module's `var<private>` variables".into(), total, module.global_variables.get_span(*largest));
    }
    let functions = module.functions.iter().map(|(_, f)| f).chain(module.entry_points.iter().map(|ep| &ep.function));
    for function in functions {
        let total: u64 = function.local_variables.iter().map(|(_, v)| size(v.ty)).sum();
        if total > MAX_INVOCATION_BYTES {
            let (largest, _) =
                function.local_variables.iter().max_by_key(|(_, v)| size(v.ty)).expect("the total is not zero");
            let name = function.name.as_deref().unwrap_or("?");
            too_big(format!("the `var`s of `fn {name}`"), total, function.local_variables.get_span(largest));
        }
    }
    errors
}

fn missing_entry_points(composed: &Composed, module: &naga::Module, spec: &ModuleSpec) -> Vec<Diagnostic> {
    spec.entry_points
        .iter()
        .filter(|(stage, name)| !module.entry_points.iter().any(|ep| ep.stage == *stage && ep.name == *name))
        .map(|(stage, name)| {
            let attribute = stage_attribute(*stage);
            let function = composed.find_function(name);
            let message = match function {
                Some(_) => format!("`fn {name}` must be marked `{attribute}`: the {} pass calls it", spec.label),
                None => format!("missing entry point `{attribute} fn {name}`: the {} pass calls it", spec.label),
            };
            composed.diagnostic(Stage::Interface, message, &[], function, Vec::new())
        })
        .collect()
}

impl CheckedModule {
    /// Resources the entry points use that the pass does not bind, or binds as another kind.
    /// Checked here because wgpu would only say the pipeline layout is incompatible.
    fn binding_mismatches(&self, spec: &ModuleSpec) -> Vec<Diagnostic> {
        let mut errors = Vec::new();
        for (index, ep) in self.module.entry_points.iter().enumerate() {
            if !spec.entry_points.iter().any(|(s, n)| *s == ep.stage && *n == ep.name) {
                continue;
            }
            let uses = self.info.get_entry_point(index);
            for (handle, var) in self.module.global_variables.iter() {
                let Some(rb) = &var.binding else { continue };
                if uses[handle].is_empty() {
                    continue;
                }
                let declared = self.binding_kind(var);
                let expected = spec.bindings.iter().find(|b| b.group == rb.group && b.binding == rb.binding);
                let problem = match expected {
                    None => Some(format!(
                        "`{}` is declared at @group({}) @binding({}), but the {} pass binds nothing there; it binds {}",
                        var.name.as_deref().unwrap_or("?"),
                        rb.group,
                        rb.binding,
                        spec.label,
                        describe(spec.bindings),
                    )),
                    Some(b) if !kind_fits(b.kind, declared) => Some(format!(
                        "`{}` at @group({}) @binding({}) is {} and must be a {}, not a {}",
                        var.name.as_deref().unwrap_or("?"),
                        rb.group,
                        rb.binding,
                        b.resource,
                        b.kind,
                        declared.map_or_else(|| "resource of another kind".to_owned(), |k| k.to_string()),
                    )),
                    Some(_) => None,
                };
                if let Some(message) = problem {
                    let span = self.module.global_variables.get_span(handle).to_range();
                    let diagnostic = self.diagnostic(Stage::Interface, message, span, None);
                    if !errors.contains(&diagnostic) {
                        errors.push(diagnostic);
                    }
                }
            }
        }
        errors
    }

    fn binding_kind(&self, var: &naga::GlobalVariable) -> Option<BindingKind> {
        let inner = &self.module.types[var.ty].inner;
        match (var.space, inner) {
            (naga::AddressSpace::Uniform, _) => {
                Some(BindingKind::Uniform { size: inner.size(self.module.to_ctx()) as u64 })
            }
            (naga::AddressSpace::Storage { access }, _) if access.contains(naga::StorageAccess::STORE) => {
                Some(BindingKind::Storage { size: inner.size(self.module.to_ctx()) as u64 })
            }
            (
                naga::AddressSpace::Handle,
                naga::TypeInner::Image {
                    dim: naga::ImageDimension::D2,
                    arrayed: false,
                    class: naga::ImageClass::Depth { multi: false },
                },
            ) => Some(BindingKind::DepthTexture),
            (
                naga::AddressSpace::Handle,
                naga::TypeInner::Image {
                    dim,
                    arrayed: false,
                    class: naga::ImageClass::Sampled { kind: naga::ScalarKind::Float, multi: false },
                },
            ) => match dim {
                naga::ImageDimension::D2 => Some(BindingKind::Texture2d),
                naga::ImageDimension::Cube => Some(BindingKind::TextureCube),
                _ => None,
            },
            (naga::AddressSpace::Handle, naga::TypeInner::Sampler { comparison: false }) => Some(BindingKind::Sampler),
            (naga::AddressSpace::Handle, naga::TypeInner::Sampler { comparison: true }) => {
                Some(BindingKind::ComparisonSampler)
            }
            _ => None,
        }
    }

    fn diagnostic(
        &self,
        stage: Stage,
        message: String,
        span: Option<std::ops::Range<usize>>,
        fallback: Option<(&Arc<SourceFile>, std::ops::Range<usize>)>,
    ) -> Diagnostic {
        let labels: Vec<_> = span.into_iter().map(|r| (r, String::new())).collect();
        self.composed.diagnostic(stage, message, &labels, fallback, Vec::new())
    }

    /// Creates the wgpu module from the validated IR (no second parse), inside an error scope.
    pub fn create(&self, gpu: &Gpu, label: &str) -> Result<wgpu::ShaderModule, Diagnostic> {
        let (module, error) = gpu.scoped(|device| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Naga(Cow::Owned(self.module.clone())),
            })
        });
        match error {
            None => Ok(module),
            Some(e) => Err(self.diagnostic(Stage::Pipeline, error_chain(&e), None, None)),
        }
    }

    /// A diagnostic for a failed pipeline creation, placed at the entry point it names.
    pub fn pipeline_error(&self, error: &wgpu::Error, entry_point: &str) -> Diagnostic {
        self.diagnostic(Stage::Pipeline, error_chain(error), None, self.composed.find_function(entry_point))
    }
}

/// A uniform is compatible when the shader's struct fits in the buffer the pass binds; WGSL
/// has one `sampler` type for filtering and non-filtering samplers, and one `texture_2d<f32>`
/// for filterable and unfilterable textures.
fn kind_fits(expected: BindingKind, declared: Option<BindingKind>) -> bool {
    match (expected, declared) {
        (BindingKind::Uniform { size: buffer }, Some(BindingKind::Uniform { size }))
        | (BindingKind::Storage { size: buffer }, Some(BindingKind::Storage { size })) => size <= buffer,
        (BindingKind::FilteringSampler, Some(BindingKind::Sampler)) => true,
        (BindingKind::DepthAsFloat, Some(BindingKind::Texture2d)) => true,
        (e, Some(d)) => e == d,
        (_, None) => false,
    }
}

fn describe(bindings: &[Binding]) -> String {
    bindings
        .iter()
        .map(|b| format!("@group({}) @binding({}) ({}, {})", b.group, b.binding, b.kind, b.resource))
        .collect::<Vec<_>>()
        .join(", ")
}

fn stage_attribute(stage: naga::ShaderStage) -> &'static str {
    match stage {
        naga::ShaderStage::Vertex => "@vertex",
        naga::ShaderStage::Fragment => "@fragment",
        naga::ShaderStage::Compute => "@compute",
        _ => "@(unsupported stage)",
    }
}
