//! Device creation, natively headless or in the browser.

use thiserror::Error;

/// A device and its queue, with a description of the adapter behind them.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter_info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
    /// MSAA sample count for the camera pass: 4 where the adapter supports
    /// it for both colour and depth (WebGPU guarantees it), else 1.
    pub msaa_samples: u32,
}

impl GpuContext {
    /// Whether the device can write GPU timestamps in passes.
    pub fn has_timestamps(&self) -> bool {
        self.device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
    }
}

#[derive(Debug, Error)]
pub enum GpuError {
    #[error("no GPU adapter found: {0}. Install a Vulkan driver; without a GPU, Mesa's lavapipe works (Debian/Ubuntu: apt-get install mesa-vulkan-drivers libvulkan1)")]
    NoAdapter(String),
    #[error("the GPU adapter refused a device: {0}")]
    Device(String),
    #[error(
        "{what} needs {needed} bytes in one buffer, but this adapter allows {limit}; {remedy}"
    )]
    TooLarge {
        what: &'static str,
        needed: u64,
        limit: u64,
        remedy: &'static str,
    },
    /// The scene's characters cannot share one set of GPU buffers.
    #[error("{0}")]
    Scene(String),
    #[error(transparent)]
    Plan(#[from] crate::lod::PlanError),
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
}

impl GpuContext {
    /// Picks an adapter without a surface: the high-performance one, else any.
    /// `HAIRMESH_ADAPTER=cpu` forces a CPU (fallback) adapter such as lavapipe.
    pub async fn headless() -> Result<Self, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let force_cpu =
            std::env::var("HAIRMESH_ADAPTER").is_ok_and(|v| v.eq_ignore_ascii_case("cpu"));
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: force_cpu,
                compatible_surface: None,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        Self::from_adapter(adapter).await
    }

    /// Opens a device on `adapter` with WebGPU's default limits raised to
    /// what the adapter offers for storage buffers (big strand buffers).
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, GpuError> {
        let adapter_info = adapter.get_info();
        let supported = adapter.limits();
        // WebGPU's defaults, so that what runs here runs in a browser, except
        // for buffer sizes: strand buffers may use all the adapter allows.
        let limits = wgpu::Limits {
            max_storage_buffer_binding_size: supported.max_storage_buffer_binding_size,
            max_buffer_size: supported.max_buffer_size,
            ..wgpu::Limits::default()
        };
        let features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("hairmesh"),
                required_features: features,
                required_limits: limits.clone(),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device(e.to_string()))?;
        let supports_4x = |format| {
            adapter
                .get_texture_format_features(format)
                .flags
                .sample_count_supported(4)
        };
        // The hair's blend targets are multisampled too (WebGPU guarantees
        // 4x for both formats).
        let msaa_samples = if supports_4x(super::renderer::COLOR_FORMAT)
            && supports_4x(wgpu::TextureFormat::Depth32Float)
            && supports_4x(wgpu::TextureFormat::Rgba16Float)
            && supports_4x(wgpu::TextureFormat::R16Float)
        {
            4
        } else {
            1
        };
        Ok(GpuContext {
            device,
            queue,
            adapter_info,
            limits,
            msaa_samples,
        })
    }

    /// Whether the adapter is a software (CPU) implementation.
    pub fn is_cpu(&self) -> bool {
        self.adapter_info.device_type == wgpu::DeviceType::Cpu
    }

    /// Whether the adapter draws in software: a CPU adapter (lavapipe; a
    /// browser's fallback adapter) or SwiftShader, which Chromium may not
    /// mark as a fallback.
    pub fn is_software(&self) -> bool {
        self.is_cpu()
            || self
                .adapter_info
                .name
                .to_lowercase()
                .contains("swiftshader")
    }

    /// "name (backend, device type)".
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter_info.name, self.adapter_info.backend, self.adapter_info.device_type
        )
    }
}
