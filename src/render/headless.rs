//! Rendering without a window or surface: for snapshots, the CLI and tests.

use image::RgbaImage;

use super::{
    Frame, RenderError, SCENE_COLOR_FORMAT, SceneRenderer, SceneTarget, supported_sample_count,
};

/// A device, a [`SceneRenderer`] and a reusable [`SceneTarget`].
pub struct Headless {
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: SceneRenderer,
    target: Option<SceneTarget>,
}

impl Headless {
    /// Picks an adapter without a surface. `WGPU_BACKEND` (e.g. `vulkan`, `gl`) restricts the
    /// backends and `WGPU_POWER_PREF` the preference, as elsewhere in wgpu.
    pub fn new() -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("armviz headless"),
            // The adapter's own limits, so large snapshots work wherever the hardware allows.
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoDevice(e.to_string()))?;
        let sample_count = supported_sample_count(&adapter, SCENE_COLOR_FORMAT);
        let renderer = SceneRenderer::new(&device, SCENE_COLOR_FORMAT, sample_count);
        Ok(Self {
            adapter,
            device,
            queue,
            renderer,
            target: None,
        })
    }

    /// One line describing what renders, e.g. `llvmpipe (LLVM 15.0.6, 256 bits), Vulkan, Cpu,
    /// 4x MSAA`.
    pub fn adapter_summary(&self) -> String {
        let info = self.adapter.get_info();
        format!(
            "{}, {:?}, {:?}, {}x MSAA",
            info.name,
            info.backend,
            info.device_type,
            self.renderer.sample_count()
        )
    }

    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.adapter
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    pub fn renderer(&self) -> &SceneRenderer {
        &self.renderer
    }

    /// Largest image side this device can render.
    pub fn max_size(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Renders `frame` at `width` x `height` and reads it back. GPU validation or
    /// out-of-memory errors come back as [`RenderError::Gpu`] instead of a panic.
    pub fn render_png(
        &mut self,
        frame: &Frame,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        let max = self.max_size();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::InvalidSize { width, height, max });
        }
        let out_of_memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let target = self
            .target
            .get_or_insert_with(|| SceneTarget::new(&self.device, &self.renderer, width, height));
        target.resize(&self.device, &self.renderer, width, height);
        target.render(&self.device, &self.queue, &mut self.renderer, frame);
        let image = target.readback(&self.device, &self.queue);
        // Scopes pop innermost first.
        let errors = [
            pollster::block_on(validation.pop()),
            pollster::block_on(out_of_memory.pop()),
        ];
        if let Some(error) = errors.into_iter().flatten().next() {
            // wgpu's report runs over lines ("Caused by: …"); a message is one.
            let report = error.to_string();
            let words: Vec<&str> = report.split_whitespace().collect();
            return Err(RenderError::Gpu(words.join(" ")));
        }
        image
    }
}

/// Renders one image on a fresh headless device; prefer a kept [`Headless`] for many.
pub fn render_png(frame: &Frame, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
    Headless::new()?.render_png(frame, width, height)
}
