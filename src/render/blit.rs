//! Draws a resolved scene texture into a pass of any colour format with 1 sample and no depth
//! (e.g. egui's render pass), so it looks the same as the PNG read back from the texture.

use super::pipeline::{PipelineSpec, Shader};

/// What the fragment shader does to the sampled colour; see `MODE` in `shaders/blit.wgsl`.
fn mode(source: wgpu::TextureFormat, target: wgpu::TextureFormat) -> f64 {
    match (source.is_srgb(), target.is_srgb()) {
        // Sampling an sRGB texture decodes; a linear target stores what it gets: re-encode.
        (true, false) => 1.0,
        // A linear source holds encoded bytes; an sRGB target would encode again: decode.
        (false, true) => 2.0,
        _ => 0.0,
    }
}

pub struct BlitPipeline {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

impl BlitPipeline {
    /// `source_format` is the scene target's colour format ([`super::SceneRenderer::color_format`]),
    /// `target_format` the format of the pass it is drawn into.
    pub fn new(
        device: &wgpu::Device,
        source_format: wgpu::TextureFormat,
        target_format: wgpu::TextureFormat,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("armviz blit layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let shader = Shader::new(
            device,
            "blit.wgsl",
            &[
                include_str!("../../shaders/color.wgsl"),
                include_str!("../../shaders/blit.wgsl"),
            ],
            vec![("MODE", mode(source_format, target_format))],
        );
        let pipeline = PipelineSpec {
            label: "armviz blit",
            shader: &shader,
            bind_groups: &[Some(&layout)],
            buffers: &[],
            fragment_entry: "fs_main",
            cull_mode: None,
            depth: None,
            blend: None,
            format: target_format,
            sample_count: 1,
        }
        .build(device);
        // Linear filtering only matters when the viewport is not 1:1 with the texture
        // (fractional egui scale factors); at 1:1 it samples texel centres exactly.
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("armviz blit"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            pipeline,
            layout,
            sampler,
        }
    }

    /// Binds a source view (e.g. [`super::SceneTarget::view`]); make a new one after the
    /// target is resized.
    pub fn bind_group(&self, device: &wgpu::Device, source: &wgpu::TextureView) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("armviz blit source"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(source),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }

    /// Covers the pass's current viewport with the bound source texture.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, source: &wgpu::BindGroup) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, source, &[]);
        pass.draw(0..3, 0..1);
    }
}
