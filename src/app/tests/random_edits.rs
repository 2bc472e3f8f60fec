//! Three sequences of 300 random edits through the panels' widgets: DH, base and cylinder
//! cells typed with ordinary and absurd text, cylinders added and removed, obstacles added,
//! removed and moved, planner and trajectory settings set through AccessKit (which, unlike a
//! drag, can ask for any number), Plan and Cancel pressed. After every edit the app has not
//! panicked, the scene it holds is one a scene file could hold, the pendant's pose is within
//! the robot's limits and the 3D frame builds (every 25 edits the window is rendered too); a
//! robot edit is either in the robot or shown as an inline error while the last valid robot
//! stays.

use std::ops::RangeInclusive;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::harness;
use crate::app::ArmvizApp;
use crate::robot::{Robot, pose_from_rpy};
use crate::scene::{Scene, scene_toml};

/// Edits per sequence, and the sequences' seeds (each on a fresh window).
const EDITS: usize = 300;
const SEQUENCES: [u64; 3] = [0x5eed_ed17, 0x1234, 0x77];
/// The inline error of the robot editor ends with this.
const ROBOT_KEPT: &str = "the last valid robot is kept";

const ABSURD_TEXT: [&str; 14] = [
    "1e300", "-1e300", "1e4", "-1e4", "1e5", "1e-300", "NaN", "inf", "-inf", "", "abc", "0", "-0",
    "720",
];
const ABSURD_NUMBERS: [f64; 8] = [
    1e300,
    -1e300,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1e-300,
];

/// A text cell of the robot editor.
#[derive(Clone, Copy, Debug)]
enum Cell {
    Base(usize),
    /// Joint index from 0, field as in the table: alpha, a, d, offset, min, max.
    Link(usize, usize),
    /// Cylinder row, field: from, to, radius.
    Cylinder(usize, usize),
}

impl Cell {
    fn label(self) -> String {
        match self {
            Cell::Base(f) => format!("base {}", ["x", "y", "z", "roll", "pitch", "yaw"][f]),
            Cell::Link(j, f) => format!(
                "joint {} {}",
                j + 1,
                ["alpha", "a", "d", "offset", "min", "max"][f]
            ),
            Cell::Cylinder(i, f) => format!("cylinder {i} {}", ["from", "to", "radius"][f]),
        }
    }

    fn degrees(self) -> bool {
        match self {
            Cell::Base(f) => f >= 3,
            Cell::Link(_, f) => f != 1 && f != 2,
            Cell::Cylinder(..) => false,
        }
    }

    /// The robot's value behind the cell, SI units.
    fn read(self, robot: &Robot) -> Option<f64> {
        match self {
            Cell::Base(f) => {
                let t = robot.base.translation.vector;
                let (r, p, y) = robot.base.rotation.euler_angles();
                Some([t.x, t.y, t.z, r, p, y][f])
            }
            Cell::Link(j, f) => robot
                .links
                .get(j)
                .map(|l| [l.alpha, l.a, l.d, l.offset, l.limits[0], l.limits[1]][f]),
            Cell::Cylinder(i, f) => robot.cylinders.get(i).map(|c| [c.from, c.to, c.radius][f]),
        }
    }

    /// What the editor makes of `text`, SI units.
    fn parse(self, text: &str) -> Option<f64> {
        let v: f64 = text.trim().parse().ok()?;
        Some(if self.degrees() { v.to_radians() } else { v })
    }

    /// The robot's value as one would type it back.
    fn text(self, robot: &Robot) -> Option<String> {
        let v = self.read(robot)?;
        Some(format!(
            "{}",
            if self.degrees() { v.to_degrees() } else { v }
        ))
    }
}

/// A drag value of the side panel, read in the units it shows; its range is the widget's own
/// (published through AccessKit).
struct Drag {
    label: &'static str,
    read: fn(&Scene) -> f64,
    /// Stored as an integer (truncated).
    whole: bool,
}

fn settings() -> Vec<Drag> {
    let drag = |label, read, whole| Drag { label, read, whole };
    vec![
        drag("Step (°)", |s: &Scene| s.planner.step.to_degrees(), false),
        drag("Kp", |s: &Scene| s.planner.kp, false),
        drag(
            "Max iterations",
            |s: &Scene| s.planner.max_iterations as f64,
            true,
        ),
        drag("Clearance (mm)", |s: &Scene| s.clearance * 1e3, false),
        drag("Seed", |s: &Scene| s.planner.seed as f64, true),
        drag("Range (°)", |s: &Scene| s.planner.range.to_degrees(), false),
        drag(
            "v max (rad/s)",
            |s: &Scene| s.trajectory.v_max.largest(),
            false,
        ),
        drag(
            "a max (rad/s²)",
            |s: &Scene| s.trajectory.a_max.largest(),
            false,
        ),
        drag("dt (ms)", |s: &Scene| s.trajectory.dt * 1e3, false),
    ]
}

/// Frames until the app is idle, or a few if it animates (a replay after a plan).
fn settle(h: &mut Harness<'_, ArmvizApp>) {
    let _still_animating = h.try_run();
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// The promises that hold after any edit.
fn assert_sound(h: &Harness<'_, ArmvizApp>, what: &str) {
    let app = h.state();
    let model = &app.model;
    let text = scene_toml(&model.scene).unwrap_or_else(|e| panic!("{what}: cannot save: {e}"));
    let mut back = Scene::parse(&text, "edited.toml", None)
        .unwrap_or_else(|e| panic!("{what}: the scene is no longer a valid file: {e}"));
    // The base is saved as roll/pitch/yaw, which may round its matrix by an ulp.
    let saved_base = back.robot.base.to_homogeneous();
    let base_error = (saved_base - model.scene.robot.base.to_homogeneous()).norm();
    assert!(
        base_error < 1e-12,
        "{what}: the saved base reads back {base_error} off"
    );
    back.robot.base = model.scene.robot.base;
    assert_eq!(
        back, model.scene,
        "{what}: the saved scene reads back differently"
    );
    let robot = &model.scene.robot;
    assert!(
        robot.within_limits(&model.q),
        "{what}: pendant outside the limits"
    );
    let tool = robot.tool_pose(&model.q);
    assert!(
        tool.to_homogeneous().iter().all(|v| v.is_finite()),
        "{what}: tool pose not finite"
    );
    let frame = app.scene_frame();
    assert_eq!(frame.spheres.len(), model.scene.obstacles.len(), "{what}");
}

struct Editor {
    rng: ChaCha8Rng,
    drags: Vec<Drag>,
    /// Cells a rejected edit left wrong, with the text that puts them right.
    repairs: Vec<(Cell, String)>,
    accepted_robot_edits: usize,
    rejected_robot_edits: usize,
}

impl Editor {
    fn cell_text(&mut self, cell: Cell, robot: &Robot) -> String {
        if self.rng.random_bool(0.2) {
            return ABSURD_TEXT[self.rng.random_range(0..ABSURD_TEXT.len())].to_string();
        }
        let current = cell.read(robot).unwrap_or(0.0);
        let (current, spread) = if cell.degrees() {
            (current.to_degrees(), 30.0)
        } else {
            (current, 0.2)
        };
        format!("{:.4}", current + self.rng.random_range(-spread..spread))
    }

    fn random_cell(&mut self, h: &Harness<'_, ArmvizApp>) -> Cell {
        let robot = &h.state().model.scene.robot;
        let rows = (0..)
            .take_while(|i| h.query_by_label(&format!("cylinder {i} from")).is_some())
            .count();
        match self.rng.random_range(0..10) {
            0 => Cell::Base(self.rng.random_range(0..6)),
            1..=3 if rows > 0 => {
                Cell::Cylinder(self.rng.random_range(0..rows), self.rng.random_range(0..3))
            }
            _ => Cell::Link(
                self.rng.random_range(0..robot.dof()),
                self.rng.random_range(0..6),
            ),
        }
    }

    /// Types into a robot cell and checks the robot took it or the error shows.
    fn type_cell(&mut self, h: &mut Harness<'_, ArmvizApp>, cell: Cell, text: &str) -> String {
        let what = format!("`{text}` into {}", cell.label());
        let before = h.state().model.scene.robot.clone();
        h.get_by_label(&cell.label()).set_text_value_accesskit(text);
        settle(h);
        let robot = &h.state().model.scene.robot;
        if h.query_by_label_contains(ROBOT_KEPT).is_some() {
            assert_eq!(robot, &before, "{what}: rejected, yet the robot changed");
            self.rejected_robot_edits += 1;
            if let Some(repair) = cell.text(&before) {
                self.repairs.push((cell, repair));
            }
        } else {
            let typed = cell.parse(text);
            assert!(
                typed.is_some_and(f64::is_finite),
                "{what}: accepted without an error"
            );
            if let Cell::Base(_) = cell {
                // Angles read back from the pose wrap; the pose itself must be the cells'.
                let v: Vec<f64> = (0..6)
                    .map(|f| {
                        let text = h.get_by_label(&Cell::Base(f).label()).value();
                        Cell::Base(f)
                            .parse(&text.unwrap_or_default())
                            .expect("accepted cells parse")
                    })
                    .collect();
                let expected = pose_from_rpy([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
                let error = (expected.to_homogeneous() - robot.base.to_homogeneous()).norm();
                assert!(error < 1e-9, "{what}: the base is {error} off the cells");
            } else {
                let read = cell.read(robot).expect("the cell's value is in the robot");
                assert!(
                    close(read, typed.unwrap()),
                    "{what}: the robot holds {read}"
                );
            }
            self.accepted_robot_edits += 1;
            self.repairs.clear();
        }
        what
    }

    fn robot_edit(&mut self, h: &mut Harness<'_, ArmvizApp>) -> String {
        if !self.repairs.is_empty() && self.rng.random_bool(0.7) {
            let (cell, text) = self
                .repairs
                .swap_remove(self.rng.random_range(0..self.repairs.len()));
            if h.query_by_label(&cell.label()).is_some() {
                return self.type_cell(h, cell, &text);
            }
        }
        match self.rng.random_range(0..20) {
            0 => {
                h.get_by_label("Add cylinder").click_accesskit();
                settle(h);
                "add a cylinder".into()
            }
            1 => {
                let rows = (0..)
                    .take_while(|i| h.query_by_label(&format!("remove cylinder {i}")).is_some())
                    .count();
                if rows == 0 {
                    return "no cylinder to remove".into();
                }
                let i = self.rng.random_range(0..rows);
                h.get_by_label(&format!("remove cylinder {i}"))
                    .click_accesskit();
                settle(h);
                // The rows below move up; a repair of the removed row is not needed.
                self.repairs.retain_mut(|(cell, _)| match cell {
                    Cell::Cylinder(row, _) if *row == i => false,
                    Cell::Cylinder(row, _) if *row > i => {
                        *row -= 1;
                        true
                    }
                    _ => true,
                });
                format!("remove cylinder {i}")
            }
            _ => {
                let cell = self.random_cell(h);
                let text = self.cell_text(cell, &h.state().model.scene.robot);
                self.type_cell(h, cell, &text)
            }
        }
    }

    fn random_number(&mut self, current: f64, range: &RangeInclusive<f64>) -> f64 {
        if self.rng.random_bool(0.25) {
            return ABSURD_NUMBERS[self.rng.random_range(0..ABSURD_NUMBERS.len())];
        }
        let span = (range.end() - range.start()).min(1e4);
        current + self.rng.random_range(-0.1..0.1) * span
    }

    /// Sets a drag value through AccessKit and checks the stored value is the clamped one.
    fn set_drag(
        &mut self,
        h: &mut Harness<'_, ArmvizApp>,
        label: &str,
        read: impl Fn(&Scene) -> f64,
        whole: bool,
    ) -> String {
        let before = read(&h.state().model.scene);
        let widget = h.get_by_label(label);
        let range = {
            let node = widget.accesskit_node();
            let bound = |b: Option<f64>| b.unwrap_or_else(|| panic!("{label} has no range"));
            bound(node.min_numeric_value())..=bound(node.max_numeric_value())
        };
        let v = self.random_number(before, &range);
        widget.set_value_accesskit(v);
        settle(h);
        let after = read(&h.state().model.scene);
        let what = format!("{label} set to {v}");
        let expected = if v.is_nan() || v == before {
            before
        } else {
            let c = v.clamp(*range.start(), *range.end());
            if whole { c.trunc() } else { c }
        };
        assert!(
            close(after, expected),
            "{what}: holds {after}, not {expected}"
        );
        what
    }

    fn obstacle_edit(&mut self, h: &mut Harness<'_, ArmvizApp>) -> String {
        let count = h.state().model.scene.obstacles.len();
        match self.rng.random_range(0..6) {
            0 => {
                h.get_by_label("Add obstacle").click_accesskit();
                settle(h);
                assert_eq!(h.state().model.scene.obstacles.len(), count + 1);
                "add an obstacle".into()
            }
            1 if count > 0 => {
                let k = self.rng.random_range(0..count);
                h.get_by_label(&format!("remove obstacle {k}"))
                    .click_accesskit();
                settle(h);
                assert_eq!(h.state().model.scene.obstacles.len(), count - 1);
                format!("remove obstacle {k}")
            }
            _ if count > 0 => {
                let k = self.rng.random_range(0..count);
                if h.state().model.selected != Some(k) {
                    h.get_by_label_contains(&format!("#{k:<2} "))
                        .click_accesskit();
                    settle(h);
                }
                assert_eq!(h.state().model.selected, Some(k));
                let field = self.rng.random_range(0..4);
                let label = ["centre x (m)", "centre y (m)", "centre z (m)", "radius (m)"][field];
                let read = move |s: &Scene| {
                    let ball = s.obstacles[k];
                    if field == 3 {
                        ball.radius
                    } else {
                        ball.center[field]
                    }
                };
                format!("obstacle {k}: {}", self.set_drag(h, label, read, false))
            }
            _ => "no obstacle to edit".into(),
        }
    }

    fn setting_edit(&mut self, h: &mut Harness<'_, ArmvizApp>) -> String {
        let drag = &self.drags[self.rng.random_range(0..self.drags.len())];
        let (label, read, whole) = (drag.label, drag.read, drag.whole);
        self.set_drag(h, label, read, whole)
    }

    fn press(&mut self, h: &mut Harness<'_, ArmvizApp>, button: &str) -> String {
        // Plan is disabled while planning and Cancel while not: such a press does nothing.
        h.get_by_label(button).click_accesskit();
        settle(h);
        format!("press {button}")
    }
}

#[test]
fn hundreds_of_random_edits_keep_the_app_sound() {
    for seed in SEQUENCES {
        edit_at_random(seed);
    }
}

/// `EDITS` random edits on a fresh window, drawn from `seed`.
fn edit_at_random(seed: u64) {
    let mut h = harness(super::seed());
    settle(&mut h);
    h.get_by_label("Robot").click_accesskit();
    settle(&mut h);
    let mut editor = Editor {
        rng: ChaCha8Rng::seed_from_u64(seed),
        drags: settings(),
        repairs: Vec::new(),
        accepted_robot_edits: 0,
        rejected_robot_edits: 0,
    };
    for step in 0..EDITS {
        let what = match editor.rng.random_range(0..100) {
            0..=44 => editor.robot_edit(&mut h),
            45..=69 => editor.obstacle_edit(&mut h),
            70..=94 => editor.setting_edit(&mut h),
            95..=97 => editor.press(&mut h, "Plan"),
            _ => editor.press(&mut h, "Cancel"),
        };
        let what = format!("sequence {seed:#x}, edit {step}: {what}");
        assert_sound(&h, &what);
        // The window's picture, the 3D view's paint callback included, now and then.
        if step % 25 == 0
            && let Err(e) = h.render()
        {
            panic!("{what}: the window does not render: {e}");
        }
    }
    // Both outcomes of a robot edit were exercised.
    let (accepted, rejected) = (editor.accepted_robot_edits, editor.rejected_robot_edits);
    assert!(
        accepted > 20 && rejected > 20,
        "sequence {seed:#x}: {accepted} robot edits accepted, {rejected} rejected"
    );

    // A plan still running is cancelled (the worker drops its result at once).
    editor.press(&mut h, "Cancel");
    assert!(
        h.state().worker.busy().is_none(),
        "sequence {seed:#x}: still planning"
    );
    assert_sound(&h, &format!("sequence {seed:#x}, after the last edit"));
}
