//! Instanced screen-space line segments (trees, paths, trails).

use super::frame::LineSegment;
use super::{GrowBuffer, PipelineContext};

pub(super) struct LineRenderer {
    pipeline: wgpu::RenderPipeline,
    instances: GrowBuffer,
    count: u32,
}

impl LineRenderer {
    pub(super) fn new(ctx: &PipelineContext) -> Self {
        let shader = ctx.shader("lines.wgsl", include_str!("../../shaders/lines.wgsl"));
        let constants = ctx.constants();
        let layout = ctx.layout(None);
        let pipeline = ctx.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("lines"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<LineSegment>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4],
                })],
            },
            // Quads may face either way depending on the segment's screen direction.
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(ctx.depth(true, wgpu::CompareFunction::LessEqual)),
            multisample: ctx.multisample(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                targets: &ctx.target(Some(wgpu::BlendState::ALPHA_BLENDING)),
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            pipeline,
            instances: GrowBuffer::new(ctx.device, "line instances", wgpu::BufferUsages::VERTEX),
            count: 0,
        }
    }

    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lines: &[LineSegment],
    ) {
        self.instances
            .write(device, queue, &[bytemuck::cast_slice(lines)]);
        self.count = lines.len() as u32;
    }

    pub(super) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.count > 0 {
            pass.set_pipeline(&self.pipeline);
            pass.set_vertex_buffer(0, self.instances.buffer.slice(..));
            pass.draw(0..6, 0..self.count);
        }
    }
}
