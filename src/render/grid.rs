//! Ground grid and floor at z = 0, blended over the background after opaque geometry.

use bytemuck::{Pod, Zeroable};

use super::buffers::Uniform;
use super::frame::Grid;
use super::pipeline::{Depth, PipelineContext, PipelineSpec};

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
    params: Uniform<GridParams>,
    visible: bool,
}

impl GridRenderer {
    pub(super) fn new(ctx: &PipelineContext) -> Self {
        let params = Uniform::new(ctx.device, "grid params");
        let shader = ctx.shader("grid.wgsl", include_str!("../../shaders/grid.wgsl"));
        let [globals] = ctx.globals;
        // No culling: visible from below too, when the camera dips under the table.
        let pipeline = PipelineSpec {
            bind_groups: &[globals, Some(&params.layout)],
            depth: Some(Depth {
                write: false,
                compare: wgpu::CompareFunction::Less,
            }),
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            ..ctx.spec("grid", &shader)
        }
        .build(ctx.device);
        Self {
            pipeline,
            params,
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
            self.params.write(queue, &params);
        }
    }

    pub(super) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.visible {
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(1, &self.params.bind_group, &[]);
            pass.draw(0..6, 0..1);
        }
    }
}
