//! Renderer for armviz scenes: draws a CPU-side [`Frame`] (cylinders, spheres, lines, axes,
//! markers, a ground grid) with wgpu.
//!
//! The module knows nothing about robots, planners or the UI. The application fills a
//! [`Frame`] each frame; [`SceneRenderer::prepare`] uploads it and [`SceneRenderer::paint`]
//! records the draws into a pass that has the renderer's colour format, sample count and
//! [`DEPTH_FORMAT`] depth. [`SceneTarget`] owns such a pass's textures (MSAA colour, depth and a
//! single-sample resolve texture) and reads images back; [`BlitPipeline`] draws the resolved
//! image into a pass without depth (e.g. egui's), and [`Headless`] renders PNGs without a window.
//!
//! In an egui-wgpu paint callback (whose pass has no depth and one sample): in `prepare`, call
//! [`SceneRenderer::prepare`], [`SceneTarget::resize`] and [`SceneTarget::record`] with egui's
//! encoder; in `paint`, [`BlitPipeline::paint`] with a bind group of [`SceneTarget::view`].

pub mod blit;
pub mod camera;
pub mod frame;
pub mod headless;
pub mod image_diff;
pub mod target;

mod buffers;
mod cylinders;
mod grid;
mod pipeline;
mod quads;
mod spheres;

pub use blit::BlitPipeline;
pub use camera::OrbitCamera;
pub use frame::{
    AxesInstance, CylinderInstance, Frame, Grid, LineSegment, Marker, Rgba, SphereInstance,
    palette, tree_colour, tree_segments,
};
pub use headless::{Headless, render_png};
pub use image_diff::{DiffReport, ImageSizeMismatch, diff_images};
pub use target::SceneTarget;

use buffers::Uniform;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use pipeline::PipelineContext;
use quads::QuadRenderer;

/// Depth format of every scene pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Recommended colour format of the scene target: sRGB, so blending happens in linear light
/// and the stored bytes are what a PNG shows.
pub const SCENE_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Everything that can go wrong when rendering without a window.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found ({0}); install Mesa (llvmpipe/lavapipe) or set WGPU_BACKEND"
    )]
    NoAdapter(String),
    #[error("could not create a graphics device: {0}")]
    NoDevice(String),
    #[error("invalid image size {width}x{height}: each side must be between 1 and {max}")]
    InvalidSize { width: u32, height: u32, max: u32 },
    #[error("cannot read back texture format {0:?}; use an 8-bit RGBA or BGRA format")]
    UnsupportedReadbackFormat(wgpu::TextureFormat),
    #[error("reading the image back from the GPU failed: {0}")]
    Readback(String),
    #[error("the GPU reported an error while rendering: {0}")]
    Gpu(String),
}

/// The highest MSAA sample count (4 or 1) that the adapter supports for both `color_format`
/// and [`DEPTH_FORMAT`]; 4 is the only count other than 1 that every MSAA-capable backend offers.
pub fn supported_sample_count(adapter: &wgpu::Adapter, color_format: wgpu::TextureFormat) -> u32 {
    let ok = |format| {
        adapter
            .get_texture_format_features(format)
            .flags
            .sample_count_supported(4)
    };
    if ok(color_format) && ok(DEPTH_FORMAT) {
        4
    } else {
        1
    }
}

/// Per-frame values every scene shader reads (group 0, binding 0); layout matches
/// `Globals` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    /// xyz: camera position.
    eye: [f32; 4],
    /// xyz: unit direction towards the key light.
    light_dir: [f32; 4],
    /// x, y: viewport size in pixels; z: line width in pixels.
    viewport: [f32; 4],
}

/// Draws a whole [`Frame`]: create once, then per frame [`prepare`](Self::prepare) (uploads)
/// and [`paint`](Self::paint) (records draws). `paint` only needs `&self`, so it works in an
/// egui-wgpu paint callback's `RenderPass<'static>` as well as in [`SceneTarget::render`].
pub struct SceneRenderer {
    color_format: wgpu::TextureFormat,
    sample_count: u32,
    globals: Uniform<Globals>,
    cylinders: cylinders::CylinderRenderer,
    spheres: spheres::SphereRenderer,
    lines: QuadRenderer<LineSegment>,
    grid: grid::GridRenderer,
    markers: QuadRenderer<Marker>,
    background: wgpu::Color,
}

impl SceneRenderer {
    /// `color_format` and `sample_count` must match the pass that [`paint`](Self::paint) draws
    /// into (that pass also needs a [`DEPTH_FORMAT`] depth attachment). Prefer an sRGB format
    /// such as [`SCENE_COLOR_FORMAT`]; use [`supported_sample_count`] to pick the sample count.
    pub fn new(
        device: &wgpu::Device,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let globals = Uniform::new(device, "armviz globals");
        let ctx = PipelineContext {
            device,
            globals: [Some(&globals.layout)],
            color_format,
            sample_count,
        };
        Self {
            color_format,
            sample_count,
            cylinders: cylinders::CylinderRenderer::new(&ctx),
            spheres: spheres::SphereRenderer::new(&ctx),
            lines: QuadRenderer::new(&ctx),
            grid: grid::GridRenderer::new(&ctx),
            markers: QuadRenderer::new(&ctx),
            globals,
            background: wgpu::Color::BLACK,
        }
    }

    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// The clear colour for the frame last prepared, in the colour target's encoding.
    pub fn clear_color(&self) -> wgpu::Color {
        self.background
    }

    /// Uploads everything `frame` needs for a viewport of `viewport` pixels (width, height).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &Frame,
        viewport: [u32; 2],
    ) {
        let size = glam::Vec2::new(viewport[0].max(1) as f32, viewport[1].max(1) as f32);
        let camera = &frame.camera;
        let eye = camera.eye();
        let globals = Globals {
            view_proj: camera.view_proj(size.x / size.y).to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            light_dir: key_light(camera).extend(0.0).to_array(),
            viewport: [size.x, size.y, frame.line_width_px.max(0.5), 0.0],
        };
        self.globals.write(queue, &globals);

        self.cylinders
            .prepare(device, queue, &frame.cylinders, &frame.axes, eye);
        self.spheres.prepare(device, queue, &frame.spheres, eye);
        self.lines.prepare(device, queue, &frame.lines);
        self.grid.prepare(queue, frame.grid.as_ref());
        self.markers.prepare(device, queue, &frame.markers);

        let [r, g, b, a] = frame.background;
        let c = if self.color_format.is_srgb() {
            [r, g, b].map(frame::srgb_to_linear)
        } else {
            [r, g, b]
        };
        self.background = wgpu::Color {
            r: c[0] as f64,
            g: c[1] as f64,
            b: c[2] as f64,
            a: a as f64,
        };
    }

    /// Records the draws of the frame last prepared. Order matters: opaque geometry first
    /// (depth writes on), then the blended floor/grid, translucent cylinders and transparent
    /// spheres, each back to front (depth test only), then markers on top of everything.
    /// Translucent cylinders go before the balls: a colliding ghost arm reaches inside a ball,
    /// whose front shell must then blend over it.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.globals.bind_group, &[]);
        self.cylinders.paint_opaque(pass);
        self.spheres.paint_opaque(pass);
        self.lines.paint(pass);
        self.grid.paint(pass);
        self.cylinders.paint_transparent(pass);
        self.spheres.paint_transparent(pass);
        self.markers.paint(pass);
    }
}

/// Key light direction: from above and over the viewer's left shoulder, so whatever the camera
/// looks at is lit from the front and shaded consistently while orbiting.
fn key_light(camera: &OrbitCamera) -> Vec3 {
    let to_eye = (camera.eye() - camera.target).normalize_or(Vec3::X);
    let left = to_eye.cross(Vec3::Z).normalize_or(Vec3::Y);
    (to_eye * 0.8 + left * 0.55 + Vec3::Z * 1.1).normalize()
}

#[cfg(test)]
mod tests;
