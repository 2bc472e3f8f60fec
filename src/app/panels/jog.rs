//! The teach pendant: joint sliders and steps, Cartesian steps through IK, the tool pose, and
//! the live collision state of the pose.

use egui::{DragValue, Grid, RichText, Slider, Ui};

use super::{ERROR_COLOR, OK_COLOR, fmt_num, named_button};
use crate::app::jog::{Direction, JogFrame, reach, rpy_deg, stepped_pose};
use crate::app::replay::{Mode, Replay};
use crate::app::state::Model;
use crate::scene::Goal;

pub struct Pendant {
    pub joint_step_deg: f64,
    pub linear_mm: f64,
    pub angular_deg: f64,
    pub frame: JogFrame,
    /// The last Cartesian step's refusal.
    refusal: Option<String>,
}

impl Default for Pendant {
    fn default() -> Self {
        Self {
            joint_step_deg: 1.0,
            linear_mm: 10.0,
            angular_deg: 5.0,
            frame: JogFrame::World,
            refusal: None,
        }
    }
}

impl Pendant {
    pub fn show(&mut self, ui: &mut Ui, model: &mut Model, replay: &mut Replay) {
        let mut moved = None;
        let limits = model.scene.robot.limits();
        for (j, [lo, hi]) in limits.iter().enumerate() {
            ui.horizontal(|ui| {
                let step = self.joint_step_deg.to_radians();
                if named_button(ui, "−", &format!("q{} minus", j + 1)).clicked() {
                    moved = Some((j, model.q[j] - step));
                }
                let mut deg = model.q[j].to_degrees();
                let slider = Slider::new(&mut deg, lo.to_degrees()..=hi.to_degrees())
                    .text(format!("q{}", j + 1))
                    .suffix("°")
                    .fixed_decimals(1)
                    // Clamping rounds to the shown decimals: only edits may move the arm.
                    .clamping(egui::SliderClamping::Edits);
                if ui.add(slider).changed() {
                    moved = Some((j, deg.to_radians()));
                }
                if named_button(ui, "+", &format!("q{} plus", j + 1)).clicked() {
                    moved = Some((j, model.q[j] + step));
                }
            });
        }
        if let Some((j, v)) = moved {
            let mut q = model.q.clone();
            q[j] = v;
            model.set_q(q);
            replay.mode = Mode::Pose;
            self.refusal = None;
        }
        ui.horizontal(|ui| {
            let label = ui.label("Joint step");
            ui.add(
                DragValue::new(&mut self.joint_step_deg)
                    .range(0.01..=45.0)
                    .suffix("°"),
            )
            .labelled_by(label.id);
        });

        ui.separator();
        ui.horizontal(|ui| {
            ui.label("Cartesian in");
            ui.radio_value(&mut self.frame, JogFrame::World, "world");
            ui.radio_value(&mut self.frame, JogFrame::Tool, "tool");
        });
        ui.horizontal(|ui| {
            let label = ui.label("Step");
            ui.add(
                DragValue::new(&mut self.linear_mm)
                    .range(0.01..=200.0)
                    .suffix(" mm"),
            )
            .labelled_by(label.id);
            ui.add(
                DragValue::new(&mut self.angular_deg)
                    .range(0.01..=45.0)
                    .suffix("°"),
            )
            .accessible_name("rotation step");
        });
        let mut pressed = None;
        Grid::new("cartesian jog")
            .spacing([4.0, 4.0])
            .show(ui, |ui| {
                for negative in [true, false] {
                    for axis in 0..6 {
                        let dir = Direction { axis, negative };
                        if ui
                            .add_sized([40.0, 22.0], egui::Button::new(dir.label()))
                            .clicked()
                        {
                            pressed = Some(dir);
                        }
                    }
                    ui.end_row();
                }
            });
        if let Some(dir) = pressed {
            self.step(model, dir);
            replay.mode = Mode::Pose;
        }
        if let Some(text) = &self.refusal {
            ui.colored_label(ERROR_COLOR, text);
        }

        ui.separator();
        let tool = model.scene.robot.tool_pose(&model.q);
        let p = tool.translation.vector * 1e3;
        let rpy = rpy_deg(&tool);
        // `+ 0.0` shows -0.0 as 0.0.
        let row = |name: &str, v: [f64; 3], unit: &str| {
            let [a, b, c] = v.map(|x| x + 0.0);
            RichText::new(format!("{name} {a:7.1} {b:7.1} {c:7.1} {unit}")).monospace()
        };
        ui.label("Pendant tool pose (world)");
        ui.label(row("XYZ", [p.x, p.y, p.z], "mm"));
        ui.label(row("RPY", rpy, "°"));
        ui.horizontal(|ui| {
            if ui.button("Set as start").clicked() {
                let q = model.q.clone();
                model.edit(|s| s.start = q);
            }
            if ui.button("Set as goal").clicked() {
                let q = model.q.clone();
                model.edit(|s| s.goal = Some(Goal::Joints(q)));
            }
        });

        let report = model.check();
        if report.collides() {
            let pairs: Vec<String> = report
                .colliding
                .iter()
                .map(|c| format!("cylinder {} – obstacle #{}", c.cylinder, c.obstacle))
                .collect();
            ui.colored_label(ERROR_COLOR, format!("colliding: {}", pairs.join(", ")));
        } else {
            ui.colored_label(OK_COLOR, "collision-free");
        }
        if let Some(c) = report.closest {
            ui.label(format!(
                "closest: cylinder {} – obstacle #{}: {} mm",
                c.cylinder,
                c.obstacle,
                fmt_num(c.distance * 1e3, 1)
            ));
        }
    }

    fn step(&mut self, model: &mut Model, dir: Direction) {
        let robot = &model.scene.robot;
        let tool = robot.tool_pose(&model.q);
        let target = stepped_pose(
            &tool,
            dir,
            self.linear_mm * 1e-3,
            self.angular_deg.to_radians(),
            self.frame,
        );
        match reach(robot, &model.q, &target) {
            Ok(q) => {
                model.q = q;
                self.refusal = None;
            }
            Err(why) => self.refusal = Some(format!("{}: {why}", dir.label())),
        }
    }
}
