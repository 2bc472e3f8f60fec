//! Ground grid and floor at z = 0, blended over the background after opaque geometry.

use bytemuck::{Pod, Zeroable};

use super::PipelineContext;
use super::frame::Grid;

/// Layout matches `GridParams` in `shaders/grid.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GridParams {
    shape: [f32; 4],
    major: [f32; 4],
    minor_color: [f32; 4],
    major_color: [f32; 4],
    floor_color: [f32; 4],
}

pub(super) struct GridRenderer {
    pipeline: wgpu::RenderPipeline,
    params: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    visible: bool,
}

impl GridRenderer {
    pub(super) fn new(ctx: &PipelineContext) -> Self {
        let device = ctx.device;
        let params_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("grid params layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("grid params"),
            size: size_of::<GridParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("grid params"),
            layout: &params_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: params.as_entire_binding(),
            }],
        });
        let shader = ctx.shader("grid.wgsl", include_str!("../../shaders/grid.wgsl"));
        let constants = ctx.constants();
        let layout = ctx.layout(Some(&params_layout));
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("grid"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                buffers: &[],
            },
            // Visible from below too, when the camera dips under the table.
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(ctx.depth(false, wgpu::CompareFunction::Less)),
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
            params,
            bind_group,
            visible: false,
        }
    }

    pub(super) fn prepare(&mut self, queue: &wgpu::Queue, grid: Option<&Grid>) {
        self.visible = grid.is_some_and(|g| g.half_extent > 0.0 && g.spacing > 0.0);
        if let Some(g) = grid.filter(|_| self.visible) {
            let params = GridParams {
                shape: [g.center.x, g.center.y, g.half_extent, g.spacing],
                major: [g.spacing * g.major_every.max(1) as f32, 0.0, 0.0, 0.0],
                minor_color: g.minor_color,
                major_color: g.major_color,
                floor_color: g.floor_color,
            };
            queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        }
    }

    pub(super) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.visible {
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(1, &self.bind_group, &[]);
            pass.draw(0..6, 0..1);
        }
    }
}
