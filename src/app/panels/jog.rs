//! The teach pendant: joint sliders and steps, Cartesian steps through IK, the tool pose, and
//! the live collision state of the pose. A step (joint − / +, Cartesian) that would take a
//! collision-free pose into contact with a ball, the floor or the arm itself is refused, as a
//! pendant stops at contact; the sliders and the C-space map place the arm anywhere, contacts
//! shown in red, so collisions can still be looked at.

use egui::{DragValue, Grid, RichText, Slider, Ui};

use super::{fixed_line, named_button};
use crate::app::jog::{Direction, JogFrame, reach, rpy_deg, stepped_pose};
use crate::app::replay::{Mode, Replay};
use crate::app::state::Model;
use crate::app::status::{Message, Tone};
use crate::collision::CheckReport;
use crate::names::{fmt_fixed, fmt_num};
use crate::robot::Robot;
use crate::scene::Goal;

pub struct Pendant {
    pub joint_step_deg: f64,
    pub linear_mm: f64,
    pub angular_deg: f64,
    pub frame: JogFrame,
    /// What the last pendant action has to say: a Cartesian step refused, or what setting
    /// the start or goal changed.
    note: Option<Message>,
}

impl Default for Pendant {
    fn default() -> Self {
        Self {
            joint_step_deg: 1.0,
            linear_mm: 10.0,
            angular_deg: 5.0,
            frame: JogFrame::World,
            note: None,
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
                    moved = Some((j, model.q[j] - step, true));
                }
                let mut deg = model.q[j].to_degrees();
                let slider = Slider::new(&mut deg, lo.to_degrees()..=hi.to_degrees())
                    .text(format!("q{}", j + 1))
                    .suffix("°")
                    .custom_formatter(|v, _| fmt_fixed(v, 1))
                    // Clamping rounds to the shown decimals: only edits may move the arm.
                    .clamping(egui::SliderClamping::Edits);
                if ui.add(slider).changed() {
                    moved = Some((j, deg.to_radians(), false));
                }
                if named_button(ui, "+", &format!("q{} plus", j + 1)).clicked() {
                    moved = Some((j, model.q[j] + step, true));
                }
            });
        }
        if let Some((j, v, stepped)) = moved {
            let mut q = model.q.clone();
            q[j] = v;
            if stepped {
                self.jog(model, &format!("q{} step", j + 1), q);
            } else {
                model.set_q(q);
                self.note = None;
            }
            replay.mode = Mode::Pose;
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

        ui.separator();
        let tool = model.scene.robot.tool_pose(&model.q);
        let p = tool.translation.vector * 1e3;
        let rpy = rpy_deg(&tool);
        let row = |name: &str, v: [f64; 3], unit: &str| {
            let [a, b, c] = v.map(|x| fmt_fixed(x, 1));
            RichText::new(format!("{name} {a:>7} {b:>7} {c:>7} {unit}")).monospace()
        };
        ui.label("Pendant tool pose (world)");
        ui.label(row("XYZ", [p.x, p.y, p.z], "mm"));
        ui.label(row("RPY", rpy, "°"));
        ui.horizontal(|ui| {
            if ui
                .button("Home")
                .on_hover_text("back to the scene's start pose")
                .clicked()
            {
                model.set_q(model.scene.start.clone());
                replay.mode = Mode::Pose;
                self.note = None;
            }
            if ui.button("Set as start").clicked() {
                self.note = set_start(model);
            }
            if ui.button("Set as goal").clicked() {
                self.note = set_goal(model);
            }
        });
        // Fixed lines: what the pendant says never moves its buttons.
        let width = ui.available_width();
        fixed_line(ui, width, self.note.as_ref());
        let report = model.check();
        let state = if report.collides() {
            Message::new(
                format!("colliding: {}", contacts(&report, &model.scene.robot)),
                Tone::Bad,
            )
        } else {
            Message::new("collision-free", Tone::Good)
        };
        fixed_line(ui, width, Some(&state));
        let closest = report.closest.map(|c| {
            Message::new(
                format!(
                    "closest: cylinder {} – obstacle #{}: {} mm",
                    c.cylinder,
                    c.obstacle,
                    fmt_num(c.distance * 1e3, 1)
                ),
                Tone::Plain,
            )
        });
        fixed_line(ui, width, closest.as_ref());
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
            Ok(q) => self.jog(model, &dir.label(), q),
            Err(why) => {
                self.note = Some(Message::new(format!("{}: {why}", dir.label()), Tone::Bad));
            }
        }
    }

    /// Moves the pendant to `q` (clamped into the limits) unless that takes a collision-free
    /// pose into collision; then it stays and the note says what `what` would have touched.
    fn jog(&mut self, model: &mut Model, what: &str, q: Vec<f64>) {
        let before = model.q.clone();
        let was_free = !model.check().collides();
        model.set_q(q);
        let report = model.check();
        if was_free && report.collides() {
            let touched = contacts(&report, &model.scene.robot);
            model.q = before;
            self.note = Some(Message::new(
                format!("{what} refused: it would collide ({touched})"),
                Tone::Bad,
            ));
            return;
        }
        self.note = None;
    }
}

/// What the pose collides with, in one line: the first contact named in full (ball, floor or
/// the arm's own pair), and how many more there are.
pub(super) fn contacts(report: &CheckReport, robot: &Robot) -> String {
    let Some(first) = report.violations.first() else {
        return String::new();
    };
    let first = first.describe(Some(robot), report.clearance);
    match report.violations.len() - 1 {
        0 => first,
        more => format!("{first} (+{more} more)"),
    }
}

/// Makes the pendant's pose the start; says so when the start now collides.
fn set_start(model: &mut Model) -> Option<Message> {
    let q = model.q.clone();
    model.edit(|s| s.start = q);
    let report = model.check();
    report.collides().then(|| {
        Message::new(
            format!(
                "start set, but it collides ({}): plans fail until it is moved",
                contacts(&report, &model.scene.robot)
            ),
            Tone::Warn,
        )
    })
}

/// Makes the pendant's pose the goal. Says so when the goal collides, and when a target
/// sphere stops being the target: it is an obstacle again, which the start may now hit.
fn set_goal(model: &mut Model) -> Option<Message> {
    let former_target = match model.scene.goal {
        Some(Goal::Target(k)) => Some(k),
        _ => None,
    };
    let q = model.q.clone();
    model.edit(|s| {
        s.goal = Some(Goal::Joints(q));
        s.goal_near = None;
    });
    let mut said = Vec::new();
    let mut start_hits = false;
    let goal = model.check();
    if goal.collides() {
        said.push(format!(
            "goal set, but it collides ({})",
            contacts(&goal, &model.scene.robot)
        ));
    }
    if let Some(k) = former_target {
        let start = model.world.check(&model.scene.start);
        let hits = start.colliding.iter().any(|c| c.obstacle == k);
        start_hits |= hits;
        said.push(if hits {
            format!("obstacle #{k}, the former target, is an obstacle now and the start collides with it")
        } else {
            format!("obstacle #{k}, the former target, is an obstacle now")
        });
    }
    let tone = if goal.collides() || start_hits {
        Tone::Bad
    } else {
        Tone::Warn
    };
    (!said.is_empty()).then(|| Message::new(said.join("; "), tone))
}
