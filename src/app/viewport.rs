//! The 3D viewport: an egui-wgpu paint callback drawing with the render module's pipelines,
//! and the mouse: orbit, pan, zoom toward the cursor, fit, picking and dragging obstacles.
//!
//! egui's pass has no depth and one sample, so (see `crate::render`) `prepare` renders the
//! scene into our own MSAA + depth target with egui's encoder and `paint` blits the result.

use egui::{Event, InputState, MouseWheelUnit, PointerButton, Pos2, Rect, Sense, Ui, Vec2};
use glam::{Vec2 as GVec2, Vec3};
use image::RgbaImage;

use super::state::Model;
use crate::render::{
    BlitPipeline, Frame, OrbitCamera, SCENE_COLOR_FORMAT, SceneRenderer, SceneTarget,
    supported_sample_count,
};

/// GPU objects built once from eframe's render state, kept in egui-wgpu's callback resources.
struct Resources {
    renderer: SceneRenderer,
    target: SceneTarget,
    blit: BlitPipeline,
    blit_source: wgpu::BindGroup,
}

/// Creates the viewport's pipelines; call once with eframe's render state.
pub fn install(render_state: &egui_wgpu::RenderState) {
    let device = &render_state.device;
    let samples = supported_sample_count(&render_state.adapter, SCENE_COLOR_FORMAT);
    let renderer = SceneRenderer::new(device, SCENE_COLOR_FORMAT, samples);
    let target = SceneTarget::new(device, &renderer, 1, 1);
    let blit = BlitPipeline::new(device, SCENE_COLOR_FORMAT, render_state.target_format);
    let blit_source = blit.bind_group(device, target.view());
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(Resources {
            renderer,
            target,
            blit,
            blit_source,
        });
}

/// The viewport's last rendered image, as shown (its size in pixels).
pub fn read_back(render_state: &egui_wgpu::RenderState) -> Result<RgbaImage, String> {
    let renderer = render_state.renderer.read();
    let resources = renderer
        .callback_resources
        .get::<Resources>()
        .ok_or("the 3D view has not been set up")?;
    resources
        .target
        .readback(&render_state.device, &render_state.queue)
        .map_err(|e| e.to_string())
}

/// One frame's drawing, handed to egui-wgpu.
struct Paint {
    frame: Frame,
    /// The viewport in points; its pixel size is known only in `prepare`.
    rect: Rect,
}

impl egui_wgpu::CallbackTrait for Paint {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(r) = resources.get_mut::<Resources>() else {
            return Vec::new();
        };
        // Rounded like egui's own viewport for the callback, so the blit is 1:1.
        let ppp = screen.pixels_per_point;
        let px = |a: f32, b: f32| ((b * ppp).round() - (a * ppp).round()).max(1.0) as u32;
        let size = [
            px(self.rect.min.x, self.rect.max.x),
            px(self.rect.min.y, self.rect.max.y),
        ];
        if r.target.resize(device, &r.renderer, size[0], size[1]) {
            r.blit_source = r.blit.bind_group(device, r.target.view());
        }
        r.renderer.prepare(device, queue, &self.frame, size);
        r.target.record(encoder, &r.renderer);
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(r) = resources.get::<Resources>() {
            r.blit.paint(pass, &r.blit_source);
        }
    }
}

/// An obstacle being dragged: where it and the pointer were when the drag began.
struct Grab {
    obstacle: usize,
    center: Vec3,
    press: Pos2,
    /// Shift-drag: the world axis chosen for this drag.
    axis: Option<Vec3>,
}

/// What the mouse did to the scene this frame.
#[derive(Default)]
pub struct Interaction {
    /// An obstacle moved.
    pub moved: bool,
    /// An obstacle drag ended.
    pub released: bool,
    /// A double click asked to fit the view.
    pub fit: bool,
    /// A click that hit no obstacle: its ray (origin, unit direction), for the ghosts.
    pub missed_click: Option<(Vec3, Vec3)>,
}

/// How much one wheel notch zooms: the distance times this (in) or divided by it (out).
pub const ZOOM_STEP: f32 = 0.9;
/// The camera comes no nearer its target than this, metres: closer, it sits inside the arm.
pub const MIN_DISTANCE: f32 = 0.4;
/// Points of a wheel "line", as egui counts them on native windows.
const POINTS_PER_NOTCH: f32 = 40.0;
/// Margin around the framed scene, as a factor on its bounding sphere.
const FIT_MARGIN: f32 = 1.05;

/// Wheel notches this frame, positive away from the user (zoom in). A wheel that reports
/// points instead of lines (some mice send 120 a notch) counts at most one notch an event, so
/// no wheel zooms in large jumps; trackpads' small steps count in proportion.
fn wheel_notches(input: &InputState) -> f32 {
    input
        .events
        .iter()
        .map(|event| match event {
            Event::MouseWheel { unit, delta, .. } => match unit {
                MouseWheelUnit::Line => delta.y.clamp(-3.0, 3.0),
                MouseWheelUnit::Page => delta.y.clamp(-1.0, 1.0) * 3.0,
                MouseWheelUnit::Point => (delta.y / POINTS_PER_NOTCH).clamp(-1.0, 1.0),
            },
            _ => 0.0,
        })
        .sum()
}

/// Pinch zoom this frame (touch screens, trackpads), as a distance factor.
fn pinch_factor(input: &InputState) -> f32 {
    input
        .events
        .iter()
        .filter_map(|event| match event {
            Event::Zoom(z) if *z > 0.0 && z.is_finite() => Some(1.0 / z),
            _ => None,
        })
        .product()
}

pub struct Viewport {
    pub camera: OrbitCamera,
    grab: Option<Grab>,
}

fn gvec(v: Vec2) -> GVec2 {
    GVec2::new(v.x, v.y)
}

fn center(model: &Model, k: usize) -> Option<Vec3> {
    let c = model.scene.obstacles.get(k)?.center;
    Some(Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
}

impl Viewport {
    pub fn new(camera: OrbitCamera) -> Self {
        Self { camera, grab: None }
    }

    /// Takes the whole remaining space, handles the mouse and returns the rect to paint.
    pub fn interact(&mut self, ui: &mut Ui, model: &mut Model) -> (Rect, Interaction) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        let response = response.accessible_name("3D view");
        let size = gvec(rect.size());
        let local = |p: Pos2| gvec(p - rect.min);
        let mut out = Interaction::default();

        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            model.selected = self.pick(model, local(p), size);
            if model.selected.is_none() {
                out.missed_click = Some(self.camera.ray(local(p), size));
            }
        }
        if response.drag_started_by(PointerButton::Primary)
            && let Some(press) = ui.input(|i| i.pointer.press_origin())
            && let Some(k) = self.pick(model, local(press), size)
            && let Some(c) = center(model, k)
        {
            model.selected = Some(k);
            self.grab = Some(Grab {
                obstacle: k,
                center: c,
                press,
                axis: None,
            });
        }
        let shift = ui.input(|i| i.modifiers.shift);
        if let Some(grab) = &mut self.grab {
            if response.dragged_by(PointerButton::Primary)
                && let Some(now) = response.interact_pointer_pos()
                && let Some(c) = drag_target(
                    &self.camera,
                    grab,
                    local(grab.press),
                    local(now),
                    size,
                    shift,
                )
                && c.is_finite()
            {
                let k = grab.obstacle;
                if center(model, k).is_some_and(|old| old != c) {
                    // Picking works in f32; snapping to 0.1 mm keeps saved files readable.
                    let moved = [c.x, c.y, c.z].map(|v| (f64::from(v) * 1e4).round() / 1e4);
                    model.edit(|s| s.obstacles[k].center = moved);
                    out.moved = true;
                }
            }
            if response.drag_stopped() {
                self.grab = None;
                out.released = true;
            }
        } else if response.dragged_by(PointerButton::Primary) {
            let d = response.drag_delta();
            self.camera.orbit(-d.x * 0.008, d.y * 0.008);
        }
        if response.dragged_by(PointerButton::Secondary)
            || response.dragged_by(PointerButton::Middle)
        {
            let d = response.drag_delta();
            self.camera.pan(d.x, d.y, size);
        }
        if response.double_clicked() {
            out.fit = true;
        }
        if response.hovered()
            && let Some(pointer) = response.hover_pos()
        {
            let (notches, pinch) = ui.input(|i| (wheel_notches(i), pinch_factor(i)));
            let factor = ZOOM_STEP.powf(notches) * pinch;
            if factor != 1.0 {
                // Zooming in stops at the nearest distance; zooming out is free.
                let factor = factor.max((MIN_DISTANCE / self.camera.distance).min(1.0));
                self.camera.zoom_at(factor, local(pointer), size);
            }
        }
        (rect, out)
    }

    /// Frames `balls` (centre, radius), the orbit centre at `center`, in a viewport of `size`.
    pub fn fit(&mut self, center: Vec3, balls: &[(Vec3, f32)], size: Vec2) {
        let radius = balls
            .iter()
            .map(|(c, r)| c.distance(center) + r)
            .fold(0.1_f32, f32::max);
        let aspect = size.x / size.y.max(1.0);
        self.camera
            .frame_sphere(center, radius * FIT_MARGIN, aspect);
    }

    /// Queues the frame for drawing in `rect`, with the main mouse and keys in a corner (Help
    /// lists them all).
    pub fn paint(&self, ui: &mut Ui, rect: Rect, frame: Frame) {
        let painter = ui.painter_at(rect);
        painter.add(egui_wgpu::Callback::new_paint_callback(
            rect,
            Paint { frame, rect },
        ));
        painter.text(
            rect.left_bottom() + egui::vec2(10.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            "drag: orbit · right drag: pan · wheel: zoom · drag a sphere to move it · F: fit · F1: help",
            egui::FontId::proportional(12.0),
            egui::Color32::from_gray(150),
        );
    }

    /// The nearest obstacle under `pixel` (viewport-local points).
    fn pick(&self, model: &Model, pixel: GVec2, size: GVec2) -> Option<usize> {
        let (origin, dir) = self.camera.ray(pixel, size);
        model
            .scene
            .obstacles
            .iter()
            .enumerate()
            .filter_map(|(k, ball)| {
                let c = center(model, k)?;
                ray_sphere(origin, dir, c, ball.radius as f32).map(|t| (k, t))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| k)
    }
}

/// Distance along the ray to its closest approach to the segment `a`–`b`, when that approach
/// is within `radius` and in front of the origin: a capsule around a link, close enough to a
/// cylinder for picking with the pointer.
pub fn ray_capsule(origin: Vec3, dir: Vec3, a: Vec3, b: Vec3, radius: f32) -> Option<f32> {
    let axis = b - a;
    let w = origin - a;
    let (aa, ad, aw, dw) = (axis.dot(axis), axis.dot(dir), axis.dot(w), dir.dot(w));
    // The ray at t and the segment at s are closest where both differences are orthogonal.
    let denominator = aa - ad * ad;
    let s = if denominator > 1e-12 {
        ((aw - ad * dw) / denominator).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let t = (a + axis * s - origin).dot(dir);
    let gap = (origin + dir * t - (a + axis * s)).length();
    (t > 0.0 && gap <= radius).then_some(t)
}

/// Distance along the ray to its first hit with the sphere, if any in front of the origin.
fn ray_sphere(origin: Vec3, dir: Vec3, center: Vec3, radius: f32) -> Option<f32> {
    let oc = origin - center;
    let b = oc.dot(dir);
    let disc = b * b - (oc.length_squared() - radius * radius);
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    [-b - root, -b + root].into_iter().find(|t| *t > 0.0)
}

/// Where the grabbed obstacle's centre goes for a pointer at `now` (it was at `press`).
/// Plain drags move it in the camera-facing plane through its centre; Shift moves it along the
/// world axis whose on-screen direction is nearest the drag.
fn drag_target(
    camera: &OrbitCamera,
    grab: &mut Grab,
    press: GVec2,
    now: GVec2,
    size: GVec2,
    shift: bool,
) -> Option<Vec3> {
    let (o0, d0) = camera.ray(press, size);
    let (o1, d1) = camera.ray(now, size);
    if !shift {
        grab.axis = None;
        let normal = camera.basis().2;
        let hit = |o: Vec3, d: Vec3| {
            let denom = d.dot(normal);
            (denom.abs() > 1e-6).then(|| o + d * ((grab.center - o).dot(normal) / denom))
        };
        return Some(grab.center + hit(o1, d1)? - hit(o0, d0)?);
    }
    let drag = now - press;
    if grab.axis.is_none() {
        if drag.length() < 3.0 {
            return None;
        }
        let from = camera.project(grab.center, size)?;
        grab.axis = [Vec3::X, Vec3::Y, Vec3::Z]
            .into_iter()
            .filter_map(|a| {
                let on_screen = camera.project(grab.center + a * 0.1, size)? - from;
                Some((a, on_screen.normalize_or_zero().dot(drag.normalize()).abs()))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(a, _)| a);
    }
    let axis = grab.axis?;
    // Parameter along the axis line of its point closest to a pointer ray.
    let along = |o: Vec3, d: Vec3| {
        let w = grab.center - o;
        let ad = axis.dot(d);
        let denom = 1.0 - ad * ad;
        (denom > 1e-4).then(|| (ad * w.dot(d) - w.dot(axis)) / denom)
    };
    Some(grab.center + axis * (along(o1, d1)? - along(o0, d0)?))
}

/// What the fit view frames, as balls (centre, radius): the arm at `poses` (each cylinder by
/// its two end balls, which bound it for a distance measure), the tool point and the obstacles;
/// and the orbit centre, the middle of the arm at the first pose, so orbiting turns about the
/// robot.
pub fn framed(model: &Model, poses: &[&[f64]]) -> (Vec3, Vec<(Vec3, f32)>) {
    let robot = &model.scene.robot;
    let point = |p: nalgebra::Point3<f64>| Vec3::new(p.x as f32, p.y as f32, p.z as f32);
    let arm = |q: &[f64]| -> Vec<(Vec3, f32)> {
        let frames = robot.fk(q);
        let mut balls: Vec<(Vec3, f32)> = robot
            .cylinders
            .iter()
            .flat_map(|c| {
                let pose = robot.frame_pose(&frames, c.frame);
                let end = |at: f64| {
                    let mut local = nalgebra::Point3::origin();
                    local[c.axis.index()] = at;
                    (point(pose * local), c.radius as f32)
                };
                [end(c.from), end(c.to)]
            })
            .collect();
        balls.push((crate::view::tool_point(robot, q), 0.02));
        balls
    };
    let first = poses.first().map_or_else(Vec::new, |q| arm(q));
    let (lo, hi) = first.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), (c, r)| (lo.min(*c - *r), hi.max(*c + *r)),
    );
    let center = if lo.is_finite() && hi.is_finite() {
        (lo + hi) / 2.0
    } else {
        Vec3::ZERO
    };
    let mut balls = first;
    for q in poses.iter().skip(1) {
        balls.extend(arm(q));
    }
    balls.extend(
        model
            .scene
            .obstacles
            .iter()
            .map(|o| (Vec3::from(o.center.map(|v| v as f32)), o.radius as f32)),
    );
    (center, balls)
}
