//! The C-space panel: the slice of joints I and J through the shown pose, computed on a
//! background thread whenever the scene or the pose changes, the replay projected over it, and
//! a click that moves the pendant's joints I and J there.

use std::sync::mpsc::{self, Receiver};

use egui::{
    Color32, ColorImage, ComboBox, Pos2, Rect, Sense, Stroke, TextureHandle, TextureOptions, Ui,
    vec2,
};

use super::replay::rgba;
use crate::app::replay::{Mode, Replay};
use crate::app::state::Model;
use crate::collision::CollisionWorld;
use crate::render::{palette, tree_colour};
use crate::view::{CSpaceSlice, SliceOverlay, SlicePlane, UnitPoint, most_moved_joints};

/// Cells per side the panel offers; the first is the default.
const SIZES: [usize; 3] = [64, 32, 128];
const FREE: Color32 = Color32::from_rgb(46, 50, 56);
const COLLIDING: Color32 = Color32::from_rgb(150, 72, 70);

/// What a map was computed for: another scene revision, pair, size or held pose needs another.
#[derive(Debug, Clone, PartialEq)]
struct MapKey {
    revision: u64,
    joints: [usize; 2],
    size: usize,
    /// The pose with joints I and J zeroed: only the held joints shape the slice.
    held: Vec<f64>,
}

impl MapKey {
    fn new(revision: u64, joints: [usize; 2], size: usize, q: &[f64]) -> Self {
        let mut held = q.to_vec();
        for j in joints {
            held[j] = 0.0;
        }
        Self {
            revision,
            joints,
            size,
            held,
        }
    }
}

pub struct CSpacePanel {
    /// The pair the user picked; `None` follows the plan (the two joints its path moves most).
    picked: Option<[usize; 2]>,
    size: usize,
    map: Option<(MapKey, CSpaceSlice, TextureHandle)>,
    /// The map being computed, and where it will arrive.
    pending: Option<(MapKey, Receiver<CSpaceSlice>)>,
}

impl Default for CSpacePanel {
    fn default() -> Self {
        Self {
            picked: None,
            size: SIZES[0],
            map: None,
            pending: None,
        }
    }
}

impl CSpacePanel {
    pub fn show(&mut self, ui: &mut Ui, model: &mut Model, replay: &mut Replay) {
        let dof = model.scene.robot.dof();
        if dof < 2 {
            ui.label("A C-space slice needs two joints.");
            return;
        }
        let joints = self.joints(model);
        self.pickers(ui, joints, dof);
        let joints = self.joints(model);

        let timeline = model
            .plan
            .as_ref()
            .map(|p| p.timeline())
            .unwrap_or_default();
        let shown = timeline.show(replay.moment(), &model.q);
        let key = MapKey::new(model.revision, joints, self.size, &shown.q);
        self.receive(ui.ctx());
        self.request(ui.ctx(), key.clone(), &model.world, &shown.q);

        let plane = SlicePlane::new(&model.scene.robot, joints[0], joints[1]);
        let goal = model
            .plan
            .as_ref()
            .and_then(|p| p.planned())
            .map(|p| &p.goal[..]);
        let overlay = SliceOverlay::new(&plane, &timeline, &shown, &model.scene.start, goal);

        let side = ui.available_width().clamp(120.0, 320.0);
        let (rect, response) = ui.allocate_exact_size(vec2(side, side), Sense::click());
        let response = response
            .accessible_name("C-space map")
            .on_hover_text("click: move joints I and J of the pendant here");
        let painter = ui.painter_at(rect);
        match &self.map {
            Some((_, _, texture)) => {
                let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
                painter.image(texture.id(), rect, uv, Color32::WHITE);
            }
            None => {
                painter.rect_filled(rect, 0.0, Color32::from_gray(30));
            }
        }
        draw_overlay(&painter, rect, &overlay);

        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            let u = [
                f64::from((pos.x - rect.left()) / rect.width()),
                f64::from((rect.bottom() - pos.y) / rect.height()),
            ]
            .map(|v| v.clamp(0.0, 1.0));
            let [qi, qj] = plane.values(u);
            let mut q = shown.q.clone();
            q[joints[0]] = qi;
            q[joints[1]] = qj;
            model.set_q(q);
            replay.mode = Mode::Pose;
        }
        ui.label(self.caption(joints, &key));
        legend(ui);
    }

    /// The pair shown: the user's while it fits the robot, else the plan's default.
    fn joints(&self, model: &Model) -> [usize; 2] {
        let dof = model.scene.robot.dof();
        match self.picked {
            Some(pair) if pair.iter().all(|&j| j < dof) => pair,
            _ => match model.plan.as_ref().and_then(|p| p.planned()) {
                Some(planned) => most_moved_joints(&planned.path, dof),
                None => [0, 1],
            },
        }
    }

    fn pickers(&mut self, ui: &mut Ui, joints: [usize; 2], dof: usize) {
        ui.horizontal(|ui| {
            for (axis, name) in ["Joint I (across)", "Joint J (up)"].into_iter().enumerate() {
                let mut chosen = joints[axis];
                ComboBox::from_id_salt(name)
                    .selected_text(format!("q{}", chosen + 1))
                    .show_ui(ui, |ui| {
                        for j in 0..dof {
                            ui.selectable_value(&mut chosen, j, format!("q{}", j + 1));
                        }
                    })
                    .response
                    .accessible_name(name)
                    .on_hover_text(name);
                if chosen != joints[axis] {
                    let mut pair = joints;
                    // Picking the other axis's joint swaps the two.
                    if pair[1 - axis] == chosen {
                        pair[1 - axis] = pair[axis];
                    }
                    pair[axis] = chosen;
                    self.picked = Some(pair);
                }
            }
            ComboBox::from_id_salt("C-space cells")
                .selected_text(format!("{0}x{0}", self.size))
                .show_ui(ui, |ui| {
                    for size in SIZES {
                        ui.selectable_value(&mut self.size, size, format!("{size}x{size}"));
                    }
                })
                .response
                .accessible_name("C-space cells")
                .on_hover_text("cells per side of the map");
        });
    }

    /// Takes a finished map, if one arrived.
    fn receive(&mut self, ctx: &egui::Context) {
        let Some((_, receiver)) = &self.pending else {
            return;
        };
        let slice = match receiver.try_recv() {
            Ok(slice) => slice,
            Err(mpsc::TryRecvError::Empty) => return,
            // The thread died (it cannot, short of a bug): ask again.
            Err(mpsc::TryRecvError::Disconnected) => {
                self.pending = None;
                return;
            }
        };
        let Some((key, _)) = self.pending.take() else {
            return;
        };
        let image = map_image(&slice);
        let texture = match self.map.take() {
            Some((_, _, mut texture)) => {
                texture.set(image, TextureOptions::NEAREST);
                texture
            }
            None => ctx.load_texture("C-space map", image, TextureOptions::NEAREST),
        };
        self.map = Some((key, slice, texture));
    }

    /// Starts computing the map for `key` unless it is shown or one is already being computed
    /// (the next frame asks again once that one arrives).
    fn request(&mut self, ctx: &egui::Context, key: MapKey, world: &CollisionWorld, q: &[f64]) {
        if self.pending.is_some() || self.map.as_ref().is_some_and(|(k, _, _)| *k == key) {
            return;
        }
        let (sender, receiver) = mpsc::channel();
        let world = world.clone();
        let q = q.to_vec();
        let (ctx, [i, j], size) = (ctx.clone(), key.joints, key.size);
        let spawned = std::thread::Builder::new()
            .name("armviz C-space".into())
            .spawn(move || {
                // The window may have closed meanwhile: nobody to tell.
                let _ = sender.send(CSpaceSlice::compute(&world, &q, i, j, size));
                ctx.request_repaint();
            });
        if spawned.is_ok() {
            self.pending = Some((key, receiver));
        }
    }

    fn caption(&self, joints: [usize; 2], key: &MapKey) -> String {
        let axes = format!("q{} across, q{} up", joints[0] + 1, joints[1] + 1);
        match &self.map {
            Some((shown, slice, _)) if shown == key => {
                format!("{axes} · {:.0} % free", 100.0 * slice.free_fraction())
            }
            _ => format!("{axes} · computing"),
        }
    }
}

/// The slice as an image, row 0 (joint J at its lower limit) at the bottom.
fn map_image(slice: &CSpaceSlice) -> ColorImage {
    let n = slice.size;
    let pixels = (0..n * n)
        .map(|k| {
            let (y, column) = (k / n, k % n);
            if slice.is_free(n - 1 - y, column) {
                FREE
            } else {
                COLLIDING
            }
        })
        .collect();
    ColorImage::new([n, n], pixels)
}

fn draw_overlay(painter: &egui::Painter, rect: Rect, overlay: &SliceOverlay) {
    let at = |u: UnitPoint| {
        Pos2::new(
            rect.left() + u[0] as f32 * rect.width(),
            rect.bottom() - u[1] as f32 * rect.height(),
        )
    };
    for edge in &overlay.tree {
        let colour = rgba(tree_colour(edge.age));
        painter.line_segment([at(edge.from), at(edge.to)], Stroke::new(1.0, colour));
    }
    let polyline = |points: &[UnitPoint], width: f32, colour| {
        let points: Vec<Pos2> = points.iter().map(|&u| at(u)).collect();
        painter.add(egui::Shape::line(points, Stroke::new(width, colour)));
    };
    polyline(&overlay.path, 2.5, rgba(palette::PATH));
    polyline(&overlay.trajectory, 1.5, rgba(palette::START));
    if let Some(marks) = &overlay.marks {
        match (marks.reached, marks.hit) {
            // A blocked extension: solid up to where it hit, a cross there, faint beyond.
            (Some(reached), Some(hit)) => {
                let red = rgba(palette::COLLISION);
                painter.line_segment([at(marks.near), at(hit)], Stroke::new(2.0, red));
                painter.line_segment(
                    [at(hit), at(reached)],
                    Stroke::new(1.0, red.gamma_multiply(0.4)),
                );
                let (centre, arm) = (at(hit), 4.0);
                for d in [vec2(arm, arm), vec2(arm, -arm)] {
                    painter.line_segment([centre - d, centre + d], Stroke::new(2.0, red));
                }
            }
            (Some(reached), None) => {
                let stroke = Stroke::new(2.0, rgba(palette::PATH));
                painter.line_segment([at(marks.near), at(reached)], stroke);
            }
            _ => {}
        }
        painter.circle_filled(at(marks.sample), 3.5, rgba(palette::ACCENT));
        painter.circle_filled(at(marks.near), 3.5, rgba(palette::START));
    }
    if let Some(start) = overlay.start {
        painter.circle_filled(at(start), 4.0, rgba(palette::START));
    }
    if let Some(goal) = overlay.goal {
        painter.circle_filled(at(goal), 4.0, rgba(palette::GOAL));
    }
    if let Some(pose) = overlay.pose {
        painter.circle_stroke(at(pose), 5.0, Stroke::new(2.0, Color32::WHITE));
    }
}

fn legend(ui: &mut Ui) {
    ui.horizontal_wrapped(|ui| {
        let swatch = |ui: &mut Ui, colour: Color32, text: &str| {
            let (rect, _) = ui.allocate_exact_size(vec2(10.0, 10.0), Sense::hover());
            ui.painter().rect_filled(rect, 2.0, colour);
            ui.label(text);
        };
        swatch(ui, FREE, "free");
        swatch(ui, COLLIDING, "colliding");
        swatch(ui, rgba(palette::PATH), "path");
        swatch(ui, rgba(palette::START), "trajectory, start");
        swatch(ui, rgba(palette::GOAL), "goal");
        swatch(ui, Color32::WHITE, "pose");
    });
}
