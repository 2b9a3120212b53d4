//! The wgpu instance, adapter, device and queue, created headlessly.

use std::fmt;
use std::sync::{Arc, Mutex};

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no graphics adapter found ({0}).\n\
         On a machine without a GPU, install Mesa's software Vulkan driver (lavapipe):\n    \
         apt-get install -y mesa-vulkan-drivers\n\
         or pick a backend with WGPU_BACKEND=vulkan|gl"
    )]
    NoAdapter(String),
    #[error("the adapter refused to create a device: {0}")]
    Device(#[from] wgpu::RequestDeviceError),
}

/// What the adapter is, for benchmarks and reports.
#[derive(Clone, Debug)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: wgpu::Backend,
    pub device_type: wgpu::DeviceType,
    pub driver: String,
}

impl AdapterSummary {
    /// Mesa's llvmpipe (lavapipe on Vulkan, llvmpipe on GL): the CPU rasterizer the project's
    /// timing-dependent and driver-specific test bounds were measured on.
    pub fn is_llvmpipe(&self) -> bool {
        self.name.contains("llvmpipe")
    }
}

impl fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({:?}, {:?}", self.name, self.backend, self.device_type)?;
        if !self.driver.is_empty() {
            write!(f, ", {}", self.driver)?;
        }
        write!(f, ")")
    }
}

/// A device with its queue. Cheap to clone (wgpu handles are reference counted), so a GUI and
/// the renderer can share one device.
#[derive(Clone)]
pub struct Gpu {
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// Errors that escaped every error scope. wgpu's default handler panics; shadelab never
    /// wants that, so they are collected here and reported instead.
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// Why the device was lost, once it is: every later call on it fails, and its owner
    /// should make a new one ([`Gpu::recreate`]).
    lost: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Creates a device on any adapter, a CPU one (lavapipe, llvmpipe) included.
    ///
    /// `WGPU_BACKEND=vulkan|gl|...` picks the backend. Without it the primary backends
    /// (Vulkan, Metal, DX12) are tried first and GL only when they offer no adapter, so a
    /// machine with Vulkan never initialises EGL (which logs spurious driver errors).
    pub fn headless() -> Result<Self, GpuError> {
        match wgpu::Backends::from_env() {
            Some(chosen) => Self::on(chosen),
            None => Self::on(wgpu::Backends::PRIMARY).or_else(|_| Self::on(wgpu::Backends::SECONDARY)),
        }
    }

    /// Creates a device on an adapter of `backends`, whatever `WGPU_BACKEND` says.
    pub fn on(backends: wgpu::Backends) -> Result<Self, GpuError> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        descriptor.backends = backends;
        let instance = wgpu::Instance::new(descriptor);
        let request = instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        });
        match pollster::block_on(request) {
            Ok(adapter) => Self::from_adapter(adapter),
            Err(e) => Err(GpuError::NoAdapter(e.to_string())),
        }
    }

    /// Creates the device shadelab needs on `adapter`: default WebGPU limits, and no feature
    /// a shader could depend on, so what renders here renders in a browser too. Timestamp
    /// queries (WebGPU's optional `timestamp-query`) are taken where the adapter has them, for
    /// frame timings; not on GL, whose timer queries wgpu emulates.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, GpuError> {
        let timestamps = match adapter.get_info().backend {
            wgpu::Backend::Gl => wgpu::Features::empty(),
            _ => adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shadelab"),
            required_features: timestamps,
            required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
            ..Default::default()
        }))?;
        Ok(Self::from_parts(adapter, device, queue))
    }

    /// Wraps a device created elsewhere (e.g. by eframe).
    pub fn from_parts(adapter: wgpu::Adapter, device: wgpu::Device, queue: wgpu::Queue) -> Self {
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&uncaptured);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            log::error!("uncaptured wgpu error: {error}");
            if let Ok(mut errors) = sink.lock() {
                errors.push(error.to_string());
            }
        }));
        let lost = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&lost);
        device.set_device_lost_callback(move |reason, message| {
            log::error!("the device was lost ({reason:?}): {message}");
            if let Ok(mut lost) = sink.lock() {
                *lost = Some(format!("{reason:?}: {message}"));
            }
        });
        Self { adapter, device, queue, uncaptured, lost }
    }

    /// Why the device was lost, if it was.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().ok().and_then(|l| l.clone())
    }

    /// A new device on the same backend, for carrying on after this one was lost.
    pub fn recreate(&self) -> Result<Self, GpuError> {
        Self::on(self.adapter.get_info().backend.into())
    }

    pub fn summary(&self) -> AdapterSummary {
        let info = self.adapter.get_info();
        AdapterSummary {
            name: info.name,
            backend: info.backend,
            device_type: info.device_type,
            driver: info.driver_info,
        }
    }

    /// Errors no scope caught since the last call.
    pub fn take_uncaptured_errors(&self) -> Vec<String> {
        self.uncaptured.lock().map(|mut e| std::mem::take(&mut *e)).unwrap_or_default()
    }

    /// Runs `f` inside error scopes and returns its result together with the first error it
    /// caused, if any: a validation error, or an internal one (a backend that fails to compile
    /// a shader the validator accepted, as GL can).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn scoped<T>(&self, f: impl FnOnce(&wgpu::Device) -> T) -> (T, Option<wgpu::Error>) {
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f(&self.device);
        let validation = pollster::block_on(validation.pop());
        let internal = pollster::block_on(internal.pop());
        (value, validation.or(internal))
    }

    /// In a browser an error scope is answered through a promise, which resolves only once
    /// control is back in the event loop: waiting for it here would never end. There, errors
    /// arrive through the uncaptured-error callback instead, and the renderer reads them
    /// ([`Gpu::take_uncaptured_errors`]) after each frame. Shaders reach the device only after
    /// naga has validated them, as it does natively, so what the student sees is the same.
    #[cfg(target_arch = "wasm32")]
    pub fn scoped<T>(&self, f: impl FnOnce(&wgpu::Device) -> T) -> (T, Option<wgpu::Error>) {
        (f(&self.device), None)
    }
}
