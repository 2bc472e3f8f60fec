//! GPU buffers the primitive renderers share: growing instance buffers, a uniform with its
//! bind group, an indexed mesh drawn instanced, and that mesh drawn opaque then blended.

use std::ops::Range;

use bytemuck::Pod;
use wgpu::util::DeviceExt;

/// A vertex/instance buffer that grows (to the next power of two) when a frame needs more.
pub(super) struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    pub buffer: wgpu::Buffer,
}

impl GrowBuffer {
    pub(super) fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = Self::create(device, label, usage, 4096);
        Self {
            label,
            usage,
            buffer,
        }
    }

    fn create(
        device: &wgpu::Device,
        label: &str,
        usage: wgpu::BufferUsages,
        size: u64,
    ) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    }

    /// Makes room for `bytes` bytes; the old contents are discarded (every frame rewrites them).
    fn reserve(&mut self, device: &wgpu::Device, bytes: u64) {
        if bytes > self.buffer.size() {
            let size = bytes.next_power_of_two();
            self.buffer = Self::create(device, self.label, self.usage, size);
        }
    }

    /// Uploads `parts` back to back from offset 0, growing first if needed.
    pub(super) fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, parts: &[&[u8]]) {
        let total: usize = parts.iter().map(|p| p.len()).sum();
        self.reserve(device, total as u64);
        let mut offset = 0;
        for part in parts.iter().filter(|p| !p.is_empty()) {
            queue.write_buffer(&self.buffer, offset, part);
            offset += part.len() as u64;
        }
    }
}

/// A uniform buffer holding one `T`, bound at binding 0 of its own bind group.
pub(super) struct Uniform<T> {
    pub layout: wgpu::BindGroupLayout,
    pub bind_group: wgpu::BindGroup,
    buffer: wgpu::Buffer,
    value: std::marker::PhantomData<T>,
}

impl<T: Pod> Uniform<T> {
    pub(super) fn new(device: &wgpu::Device, label: &str) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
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
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size_of::<T>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        Self {
            layout,
            bind_group,
            buffer,
            value: std::marker::PhantomData,
        }
    }

    pub(super) fn write(&self, queue: &wgpu::Queue, value: &T) {
        queue.write_buffer(&self.buffer, 0, bytemuck::bytes_of(value));
    }
}

/// An indexed triangle mesh (vertex buffer slot 0) drawn once per instance, with the buffer
/// its instances are uploaded to (slot 1).
pub(super) struct InstancedMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    instances: GrowBuffer,
}

impl InstancedMesh {
    /// `label` names the buffers: "`label` vertices", "… indices", "… instances".
    pub(super) fn new<V: Pod>(
        device: &wgpu::Device,
        label: &'static str,
        vertices: &[V],
        indices: &[u16],
    ) -> Self {
        let buffer = |what: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&format!("{label} {what}")),
                contents,
                usage,
            })
        };
        let vertex = wgpu::BufferUsages::VERTEX;
        Self {
            vertices: buffer("vertices", bytemuck::cast_slice(vertices), vertex),
            indices: buffer(
                "indices",
                bytemuck::cast_slice(indices),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: indices.len() as u32,
            instances: GrowBuffer::new(device, label, vertex),
        }
    }

    /// Uploads the instances, `parts` back to back.
    pub(super) fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, parts: &[&[u8]]) {
        self.instances.write(device, queue, parts);
    }

    /// Draws the instances `range` with `pipeline`; nothing when it is empty.
    pub(super) fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        range: Range<u32>,
    ) {
        if range.is_empty() {
            return;
        }
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, self.instances.buffer.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed(0..self.index_count, 0, range);
    }
}

/// Sorts by decreasing `depth`, keeping the order of equals.
pub(super) fn sort_farthest_first<T>(items: &mut [T], depth: impl Fn(&T) -> f32) {
    items.sort_by(|a, b| depth(b).total_cmp(&depth(a)));
}

/// An instanced mesh whose opaque instances are drawn with one pipeline in the opaque pass and
/// whose translucent ones, sorted farthest first, with another after all opaque geometry, so
/// each blends over everything behind it.
pub(super) struct OpaqueThenBlended<T> {
    opaque: wgpu::RenderPipeline,
    blended: wgpu::RenderPipeline,
    mesh: InstancedMesh,
    opaque_count: u32,
    blended_count: u32,
    /// The opaque instances followed by the sorted translucent ones, reused between frames.
    scratch: Vec<T>,
}

impl<T: Pod> OpaqueThenBlended<T> {
    pub(super) fn new(
        opaque: wgpu::RenderPipeline,
        blended: wgpu::RenderPipeline,
        mesh: InstancedMesh,
    ) -> Self {
        Self {
            opaque,
            blended,
            mesh,
            opaque_count: 0,
            blended_count: 0,
            scratch: Vec::new(),
        }
    }

    /// Uploads `opaque` and then `blended`, the latter sorted by decreasing `depth` (any
    /// monotone measure of distance from the eye).
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        opaque: impl IntoIterator<Item = T>,
        blended: impl IntoIterator<Item = T>,
        depth: impl Fn(&T) -> f32,
    ) {
        self.scratch.clear();
        self.scratch.extend(opaque);
        let opaque = self.scratch.len();
        self.scratch.extend(blended);
        sort_farthest_first(&mut self.scratch[opaque..], depth);
        self.mesh
            .write(device, queue, &[bytemuck::cast_slice(&self.scratch)]);
        self.opaque_count = opaque as u32;
        self.blended_count = (self.scratch.len() - opaque) as u32;
    }

    pub(super) fn paint_opaque(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.mesh.draw(pass, &self.opaque, 0..self.opaque_count);
    }

    pub(super) fn paint_transparent(&self, pass: &mut wgpu::RenderPass<'_>) {
        let start = self.opaque_count;
        let blended = start..start + self.blended_count;
        self.mesh.draw(pass, &self.blended, blended);
    }
}
