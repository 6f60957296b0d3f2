//! Adapter and device selection.

use crate::error::{RenderError, Result};

/// The GPU handles every renderer shares: instance, adapter, device and queue.
#[derive(Clone, Debug)]
pub struct RenderContext {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The chosen adapter.
    pub adapter: wgpu::Adapter,
    /// The logical device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
}

/// The backends a headless context searches by default: all primary ones natively; tests
/// narrow this to Vulkan so that Mesa's lavapipe answers identically everywhere.
pub fn default_backends() -> wgpu::Backends {
    wgpu::Backends::PRIMARY
}

/// The features and limits the renderer asks of `adapter`'s device; a UI opening the device
/// it shares with the renderer asks for the same.
pub fn device_descriptor(adapter: &wgpu::Adapter) -> wgpu::DeviceDescriptor<'static> {
    let info = adapter.get_info();
    // Ask for the adapter's limits (large textures matter for big renders).
    let mut limits = adapter.limits();
    if info.backend == wgpu::Backend::BrowserWebGpu {
        // Browsers lose devices asked for every maximum; the defaults plus the large
        // textures are what the renderer needs.
        limits = wgpu::Limits::default().using_resolution(adapter.limits());
    }
    // Early depth rejection for impostors where the platform has it (never on the web).
    // Timestamps serve pass and frame timing; taken where offered.
    // Blending 32-bit float targets lets dual depth peeling run (else it falls back).
    let features = adapter.features()
        & (wgpu::Features::SHADER_EARLY_DEPTH_TEST
            | wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::FLOAT32_BLENDABLE);
    wgpu::DeviceDescriptor {
        label: Some("ferromol-render"),
        required_features: features,
        required_limits: limits,
        ..Default::default()
    }
}

impl RenderContext {
    /// A headless context on the best adapter of the primary backends (a real GPU first,
    /// then a software one such as lavapipe/llvmpipe).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new_headless() -> Result<RenderContext> {
        pollster::block_on(Self::new_async(default_backends()))
    }

    /// A headless context restricted to `backends` (e.g. `wgpu::Backends::VULKAN`).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new_headless_with(backends: wgpu::Backends) -> Result<RenderContext> {
        pollster::block_on(Self::new_async(backends))
    }

    /// The Vulkan context GPU tests run on (lavapipe in CI). Under `CI` a missing adapter
    /// panics, so no GPU test is skipped silently there; elsewhere `what` is skipped with a
    /// loud message and `None` is returned.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn for_tests(what: &str) -> Option<RenderContext> {
        match Self::new_headless_with(wgpu::Backends::VULKAN) {
            Ok(c) => Some(c),
            Err(e) => {
                if std::env::var_os("CI").is_some() {
                    panic!("CI is set but no GPU adapter is available: {e}");
                }
                eprintln!("\n!!!!!!!! SKIPPING GPU TEST {what}: {e} !!!!!!!!\n");
                None
            }
        }
    }

    /// Creates a context asynchronously (the only way on the web).
    pub async fn new_async(backends: wgpu::Backends) -> Result<RenderContext> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let adapter = Self::pick_adapter(&instance, backends).await?;
        Self::from_adapter(instance, adapter).await
    }

    /// Opens the device of an adapter already chosen (e.g. one compatible with a canvas).
    pub async fn from_adapter(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
    ) -> Result<RenderContext> {
        let info = adapter.get_info();
        tracing::info!(adapter = %info.name, backend = ?info.backend, "render adapter");
        let (device, queue) = adapter
            .request_device(&device_descriptor(&adapter))
            .await
            .map_err(|e| RenderError::Device {
                adapter: info.name.clone(),
                message: e.to_string(),
            })?;
        Ok(RenderContext {
            instance,
            adapter,
            device,
            queue,
            info,
        })
    }

    /// A context over a device opened elsewhere (a UI's egui-wgpu device, opened with
    /// [`device_descriptor`]), so the renderer's textures can be shown without a copy
    /// through the CPU. Its instance is an empty one: the adapter is already chosen.
    pub fn from_device(
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> RenderContext {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::empty(),
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let info = adapter.get_info();
        RenderContext {
            instance,
            adapter,
            device,
            queue,
            info,
        }
    }

    async fn pick_adapter(
        instance: &wgpu::Instance,
        backends: wgpu::Backends,
    ) -> Result<wgpu::Adapter> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            // Rank explicitly: discrete > integrated > virtual > software (CPU) adapters.
            let mut adapters = instance.enumerate_adapters(backends).await;
            adapters.sort_by_key(|a| match a.get_info().device_type {
                wgpu::DeviceType::DiscreteGpu => 0,
                wgpu::DeviceType::IntegratedGpu => 1,
                wgpu::DeviceType::VirtualGpu => 2,
                wgpu::DeviceType::Other => 3,
                wgpu::DeviceType::Cpu => 4,
            });
            if let Some(a) = adapters.into_iter().next() {
                return Ok(a);
            }
        }
        instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
            })
            .await
            .map_err(|_| RenderError::NoAdapter {
                backends: format!("{backends:?}"),
            })
    }

    /// The adapter's name (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    pub fn adapter_name(&self) -> &str {
        &self.info.name
    }

    /// Full adapter information.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// The largest 2D texture edge the device accepts.
    pub fn max_texture_dimension(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}
