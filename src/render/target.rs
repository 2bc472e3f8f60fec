//! Offscreen scene targets: MSAA colour + depth, a single-sample resolve texture that can be
//! sampled (by [`super::BlitPipeline`]) or read back into an image.

use image::RgbaImage;

use super::{DEPTH_FORMAT, Frame, RenderError, SceneRenderer};

/// The textures one [`SceneRenderer`] draws into. The resolve texture is the result:
/// `TEXTURE_BINDING` for blitting, `COPY_SRC` for [`readback`](Self::readback).
pub struct SceneTarget {
    size: [u32; 2],
    color_format: wgpu::TextureFormat,
    sample_count: u32,
    /// Multisampled colour; `None` at 1 sample, where the pass draws into `resolve` directly.
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
}

impl SceneTarget {
    /// Textures matching `renderer`'s colour format and sample count. Each side is clamped to
    /// at least 1 pixel (an egui rect can be empty); [`super::Headless`] rejects bad sizes
    /// before getting here.
    pub fn new(device: &wgpu::Device, renderer: &SceneRenderer, width: u32, height: u32) -> Self {
        let color_format = renderer.color_format();
        let sample_count = renderer.sample_count();
        let size = [width.max(1), height.max(1)];
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: size[0],
                    height: size[1],
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let msaa = (sample_count > 1).then(|| {
            texture("scene msaa colour", color_format, sample_count, attachment)
                .create_view(&Default::default())
        });
        let depth = texture("scene depth", DEPTH_FORMAT, sample_count, attachment)
            .create_view(&Default::default());
        let resolve = texture(
            "scene colour",
            color_format,
            1,
            attachment | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
        );
        let resolve_view = resolve.create_view(&Default::default());
        Self {
            size,
            color_format,
            sample_count,
            msaa,
            depth,
            resolve,
            resolve_view,
        }
    }

    /// Recreates the textures if the size (or the renderer's format / sample count) changed.
    /// Views obtained earlier (e.g. in a blit bind group) then refer to the old textures.
    /// Returns whether anything was recreated.
    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        renderer: &SceneRenderer,
        width: u32,
        height: u32,
    ) -> bool {
        let same = self.size == [width.max(1), height.max(1)]
            && self.color_format == renderer.color_format()
            && self.sample_count == renderer.sample_count();
        if !same {
            *self = Self::new(device, renderer, width, height);
        }
        !same
    }

    /// Width and height in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The resolved single-sample colour texture.
    pub fn texture(&self) -> &wgpu::Texture {
        &self.resolve
    }

    pub fn view(&self) -> &wgpu::TextureView {
        &self.resolve_view
    }

    /// Records a pass that clears to the prepared frame's background, paints `renderer` and
    /// resolves. Call after [`SceneRenderer::prepare`]; in an egui-wgpu callback this goes in
    /// `prepare` with egui's encoder.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, renderer: &SceneRenderer) {
        let (view, resolve_target) = match &self.msaa {
            Some(msaa) => (msaa, Some(&self.resolve_view)),
            None => (&self.resolve_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("armviz scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(renderer.clear_color()),
                    // The resolve texture keeps the result; the MSAA samples are not needed.
                    store: if self.msaa.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        renderer.paint(&mut pass);
    }

    /// Prepares `frame` for this target's size, records the pass and submits it.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &mut SceneRenderer,
        frame: &Frame,
    ) {
        renderer.prepare(device, queue, frame, self.size);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("armviz scene"),
        });
        self.record(&mut encoder, renderer);
        queue.submit([encoder.finish()]);
    }

    /// Copies the resolved image back to the CPU (waits for the GPU).
    pub fn readback(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RgbaImage, RenderError> {
        read_texture(device, queue, &self.resolve)
    }
}

/// Reads a single-sample 8-bit RGBA/BGRA texture (usage `COPY_SRC`) into an image; sRGB
/// formats come back as their stored (encoded) bytes, which is what PNG expects.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<RgbaImage, RenderError> {
    use wgpu::TextureFormat as F;
    let format = texture.format();
    let swap_red_blue = match format {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => return Err(RenderError::UnsupportedReadbackFormat(other)),
    };
    let (width, height) = (texture.width(), texture.height());
    // Buffer rows must be padded to COPY_BYTES_PER_ROW_ALIGNMENT (256).
    let row_bytes = width * 4;
    let padded_row =
        row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("armviz readback"),
        size: padded_row as u64 * height as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("armviz readback"),
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(height),
            },
        },
        texture.size(),
    );
    queue.submit([encoder.finish()]);

    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        // The receiver only goes away if this function already returned an error.
        let _ = sender.send(result);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;

    let mut pixels = Vec::with_capacity((row_bytes * height) as usize);
    {
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        for row in mapped.chunks_exact(padded_row as usize) {
            pixels.extend_from_slice(&row[..row_bytes as usize]);
        }
    }
    buffer.unmap();
    if swap_red_blue {
        pixels.chunks_exact_mut(4).for_each(|px| px.swap(0, 2));
    }
    RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("pixel buffer has the wrong length".into()))
}
