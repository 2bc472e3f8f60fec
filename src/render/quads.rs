//! Instances drawn as screen-space quads (six vertices the shader places around each): line
//! segments (trees, paths, trails) and marker discs. One renderer, parametrised by the
//! instance type; [`Quad`] says what differs.

use std::marker::PhantomData;

use bytemuck::Pod;

use super::buffers::GrowBuffer;
use super::frame::{LineSegment, Marker};
use super::pipeline::{Depth, PipelineContext, PipelineSpec, buffer_layout};

/// An instance type drawn by a [`QuadRenderer`].
pub(super) trait Quad: Pod {
    const LABEL: &'static str;
    const SHADER: &'static str;
    const ATTRIBUTES: &'static [wgpu::VertexAttribute];
    const DEPTH: Depth;
}

impl Quad for LineSegment {
    const LABEL: &'static str = "lines";
    const SHADER: &'static str = include_str!("../../shaders/lines.wgsl");
    const ATTRIBUTES: &'static [wgpu::VertexAttribute] =
        &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
    /// Hidden behind what is in front, like any other geometry.
    const DEPTH: Depth = Depth {
        write: true,
        compare: wgpu::CompareFunction::LessEqual,
    };
}

impl Quad for Marker {
    const LABEL: &'static str = "markers";
    const SHADER: &'static str = include_str!("../../shaders/markers.wgsl");
    const ATTRIBUTES: &'static [wgpu::VertexAttribute] =
        &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x4];
    /// Never hidden: drawn last, over everything.
    const DEPTH: Depth = Depth {
        write: false,
        compare: wgpu::CompareFunction::Always,
    };
}

pub(super) struct QuadRenderer<T> {
    pipeline: wgpu::RenderPipeline,
    instances: GrowBuffer,
    count: u32,
    instance: PhantomData<T>,
}

impl<T: Quad> QuadRenderer<T> {
    pub(super) fn new(ctx: &PipelineContext) -> Self {
        let shader = ctx.shader(T::LABEL, T::SHADER);
        let buffers = [buffer_layout::<T>(
            wgpu::VertexStepMode::Instance,
            T::ATTRIBUTES,
        )];
        // No culling: a quad faces either way depending on its screen direction.
        let pipeline = PipelineSpec {
            buffers: &buffers,
            depth: Some(T::DEPTH),
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            ..ctx.spec(T::LABEL, &shader)
        }
        .build(ctx.device);
        Self {
            pipeline,
            instances: GrowBuffer::new(ctx.device, T::LABEL, wgpu::BufferUsages::VERTEX),
            count: 0,
            instance: PhantomData,
        }
    }

    pub(super) fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, instances: &[T]) {
        self.instances
            .write(device, queue, &[bytemuck::cast_slice(instances)]);
        self.count = instances.len() as u32;
    }

    pub(super) fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.count > 0 {
            pass.set_pipeline(&self.pipeline);
            pass.set_vertex_buffer(0, self.instances.buffer.slice(..));
            pass.draw(0..6, 0..self.count);
        }
    }
}
