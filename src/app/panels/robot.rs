//! The robot: DH table, base and collision cylinders. Cells are edited as text so a bad value
//! can be flagged where it was typed; the scene keeps the last valid robot meanwhile. Validity
//! is the scene file's own: the edited robot is checked by `check_robot`, the rules a saved
//! file is read with, and the field it names is the cell flagged.

use egui::{ComboBox, DragValue, Grid, RichText, TextEdit, Ui};

use super::{ERROR_COLOR, named_button};
use crate::app::state::Model;
use crate::collision::{Uncovered, allowed_pairs, fit_cylinders_to_links, uncovered_links};
use crate::names::fmt_num;
use crate::robot::{Axis, Convention, Link, LinkCylinder, Robot, pose_from_rpy};
use crate::scene::{BaseField, CylinderField, LinkField, RobotField, check_robot};

#[derive(Clone, Copy, PartialEq, Eq)]
enum Unit {
    Metre,
    Degree,
}

/// One number being edited: the text as typed and its value in SI units when it parses.
struct Cell {
    text: String,
    value: Option<f64>,
    unit: Unit,
}

impl Cell {
    fn new(si: f64, unit: Unit) -> Self {
        let shown = match unit {
            // Rounded to fit the cell; the exact value is kept until the cell is edited.
            Unit::Metre => fmt_num(si, 4),
            Unit::Degree => fmt_num(si.to_degrees(), 3),
        };
        Self {
            text: shown,
            value: Some(si),
            unit,
        }
    }

    /// Shows the cell; true when its text changed.
    fn show(&mut self, ui: &mut Ui, name: &str, flagged: bool) -> bool {
        let bad = flagged || self.value.is_none();
        let mut edit = TextEdit::singleline(&mut self.text);
        if bad {
            edit = edit.text_color(ERROR_COLOR);
        }
        // Sized explicitly: a grid cell would otherwise cap it at the column's last width.
        let size = [54.0, ui.spacing().interact_size.y];
        let mut response = ui.add_sized(size, edit);
        if let Some(v) = self.value {
            let unit = match self.unit {
                Unit::Metre => "m",
                Unit::Degree => "rad",
            };
            response = response.on_hover_text(format!("{v} {unit}"));
        }
        let changed = response.accessible_name(name).changed();
        if changed {
            self.value = self
                .text
                .trim()
                .parse::<f64>()
                .ok()
                .map(|v| match self.unit {
                    Unit::Metre => v,
                    Unit::Degree => v.to_radians(),
                });
        }
        changed
    }
}

/// Which cell a problem belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Spot {
    /// x, y, z, roll, pitch, yaw.
    Base(usize),
    Link(usize, LinkField),
    Cylinder(usize, CylinderField),
}

struct Problem {
    spot: Option<Spot>,
    message: String,
}

/// The DH table's columns: field, accessible name, header, unit.
const LINK_FIELDS: [(LinkField, &str, &str, Unit); 6] = [
    (LinkField::Alpha, "alpha", "α°", Unit::Degree),
    (LinkField::A, "a", "a m", Unit::Metre),
    (LinkField::D, "d", "d m", Unit::Metre),
    (LinkField::Offset, "offset", "θ₀°", Unit::Degree),
    (LinkField::LimitLo, "min", "min°", Unit::Degree),
    (LinkField::LimitHi, "max", "max°", Unit::Degree),
];
const CYLINDER_FIELDS: [(CylinderField, &str); 3] = [
    (CylinderField::From, "from"),
    (CylinderField::To, "to"),
    (CylinderField::Radius, "radius"),
];
const BASE_FIELDS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

struct CylinderRow {
    frame: usize,
    axis: Axis,
    cells: [Cell; 3],
}

pub struct RobotEditor {
    /// The model generation the cells were filled from.
    synced: u64,
    name: String,
    convention: Convention,
    base: [Cell; 6],
    links: Vec<[Cell; 6]>,
    cylinders: Vec<CylinderRow>,
    /// The robot file's `allowed_pairs`; `None`: derived from q = 0.
    allowed: Option<Vec<[usize; 2]>>,
    /// The pair typed into the "allow" row.
    new_pair: [usize; 2],
    problem: Option<Problem>,
}

impl RobotEditor {
    pub fn new(model: &Model) -> Self {
        Self::from_robot(&model.scene.robot, model.generation)
    }

    fn from_robot(robot: &Robot, generation: u64) -> Self {
        let t = robot.base.translation.vector;
        let (r, p, y) = robot.base.rotation.euler_angles();
        Self {
            synced: generation,
            name: robot.name.clone(),
            convention: robot.convention,
            base: {
                let v = [t.x, t.y, t.z, r, p, y];
                std::array::from_fn(|i| {
                    Cell::new(v[i], if i < 3 { Unit::Metre } else { Unit::Degree })
                })
            },
            links: robot
                .links
                .iter()
                .map(|l| {
                    let v = [l.alpha, l.a, l.d, l.offset, l.limits[0], l.limits[1]];
                    std::array::from_fn(|f| Cell::new(v[f], LINK_FIELDS[f].3))
                })
                .collect(),
            cylinders: robot
                .cylinders
                .iter()
                .map(|c| CylinderRow {
                    frame: c.frame,
                    axis: c.axis,
                    cells: [c.from, c.to, c.radius].map(|v| Cell::new(v, Unit::Metre)),
                })
                .collect(),
            allowed: robot.allowed_pairs.clone(),
            new_pair: [0, 1],
            problem: None,
        }
    }

    pub fn show(&mut self, ui: &mut Ui, model: &mut Model) {
        if self.synced != model.generation {
            *self = Self::from_robot(&model.scene.robot, model.generation);
        }
        let flagged = self.problem.as_ref().and_then(|p| p.spot);
        let holes = uncovered_links(&model.scene.robot);
        let mut changed = false;
        // The cell typed into this frame, for a problem between two cells.
        let mut edited = None;

        ui.horizontal(|ui| {
            let label = ui.label("Convention");
            let before = self.convention;
            ComboBox::from_id_salt("convention")
                .selected_text(convention_label(self.convention))
                .show_ui(ui, |ui| {
                    for c in Convention::ALL {
                        ui.selectable_value(&mut self.convention, c, convention_label(c));
                    }
                })
                .response
                .labelled_by(label.id);
            changed |= before != self.convention;
        });

        ui.label(RichText::new("Base: translation (m), roll/pitch/yaw (°)").strong());
        Grid::new("base").spacing([4.0, 2.0]).show(ui, |ui| {
            for name in BASE_FIELDS {
                ui.label(name);
            }
            ui.end_row();
            for (i, cell) in self.base.iter_mut().enumerate() {
                let name = format!("base {}", BASE_FIELDS[i]);
                let spot = Spot::Base(i);
                if cell.show(ui, &name, flagged == Some(spot)) {
                    (changed, edited) = (true, Some(spot));
                }
            }
            ui.end_row();
        });

        ui.label(RichText::new("DH table (degrees, metres)").strong());
        Grid::new("dh table")
            .striped(true)
            .spacing([4.0, 2.0])
            .show(ui, |ui| {
                ui.label("");
                for (_, _, header, _) in LINK_FIELDS {
                    ui.label(RichText::new(header).strong());
                }
                ui.end_row();
                for (i, row) in self.links.iter_mut().enumerate() {
                    match holes.iter().find(|h| h.link == i + 1) {
                        Some(hole) => ui
                            .colored_label(ERROR_COLOR, format!("{}!", i + 1))
                            .on_hover_text(hole.describe()),
                        None => ui.label(format!("{}", i + 1)),
                    };
                    for ((field, label, _, _), cell) in LINK_FIELDS.iter().zip(row.iter_mut()) {
                        let name = format!("joint {} {label}", i + 1);
                        let spot = Spot::Link(i, *field);
                        if cell.show(ui, &name, flagged == Some(spot)) {
                            (changed, edited) = (true, Some(spot));
                        }
                    }
                    ui.end_row();
                }
            });

        ui.add_space(4.0);
        ui.label(RichText::new("Collision cylinders (m)").strong());
        let dof = self.links.len();
        let mut remove = None;
        Grid::new("cylinder table")
            .striped(true)
            .spacing([4.0, 2.0])
            .show(ui, |ui| {
                for header in ["#", "frame", "axis", "from", "to", "radius", ""] {
                    ui.label(RichText::new(header).strong());
                }
                ui.end_row();
                for (i, row) in self.cylinders.iter_mut().enumerate() {
                    ui.label(format!("{i}"));
                    let before = (row.frame, row.axis);
                    ui.add(DragValue::new(&mut row.frame).range(0..=dof.max(1)))
                        .accessible_name(format!("cylinder {i} frame"));
                    ComboBox::from_id_salt(("cylinder axis", i))
                        .width(34.0)
                        .selected_text(row.axis.name())
                        .show_ui(ui, |ui| {
                            for a in Axis::ALL {
                                ui.selectable_value(&mut row.axis, a, a.name());
                            }
                        })
                        .response
                        .accessible_name(format!("cylinder {i} axis"));
                    changed |= before != (row.frame, row.axis);
                    for ((field, label), cell) in CYLINDER_FIELDS.iter().zip(row.cells.iter_mut()) {
                        let name = format!("cylinder {i} {label}");
                        let spot = Spot::Cylinder(i, *field);
                        if cell.show(ui, &name, flagged == Some(spot)) {
                            (changed, edited) = (true, Some(spot));
                        }
                    }
                    if named_button(ui, "×", &format!("remove cylinder {i}")).clicked() {
                        remove = Some(i);
                    }
                    ui.end_row();
                }
            });
        if let Some(i) = remove {
            self.cylinders.remove(i);
            // Listed pairs follow the renumbering; those with the removed cylinder go.
            if let Some(list) = &mut self.allowed {
                list.retain(|p| !p.contains(&i));
                for p in list.iter_mut().flatten() {
                    *p -= usize::from(*p > i);
                }
            }
            changed = true;
        }
        if ui.button("Add cylinder").clicked() {
            self.cylinders.push(CylinderRow {
                frame: dof.max(1),
                axis: Axis::Z,
                cells: [-0.05, 0.05, 0.05].map(|v| Cell::new(v, Unit::Metre)),
            });
            changed = true;
        }

        changed |= self.show_allowed_pairs(ui, model);
        changed |= self.show_coverage(ui, model, &holes);

        if changed {
            self.problem = self.apply(model, edited).err();
        }
        if let Some(problem) = &self.problem {
            ui.colored_label(
                ERROR_COLOR,
                format!("{} (the last valid robot is kept)", problem.message),
            );
        }
    }

    /// The pairs never checked for self-collision, removable, and a row to allow one more;
    /// an edit turns a derived list into a listed one. True when the list changed.
    fn show_allowed_pairs(&mut self, ui: &mut Ui, model: &Model) -> bool {
        let before = self.allowed.clone();
        ui.add_space(4.0);
        ui.label(RichText::new("Self-collision: pairs never checked").strong());
        if !model.scene.world.self_collision {
            ui.label("Self-collision is off in this scene ([world] self_collision = false).");
        }
        let derived = self.allowed.is_none();
        let shown = match &self.allowed {
            Some(list) => list.clone(),
            None => allowed_pairs(&model.scene.robot, model.scene.clearance),
        };
        ui.label(if derived {
            "Derived: the pairs closer than the clearance at q = 0."
        } else {
            "Listed in the robot file (allowed_pairs)."
        });
        let frame_of = |c: usize| self.cylinders.get(c).map(|row| row.frame);
        let mut list = None;
        ui.horizontal_wrapped(|ui| {
            for (k, &[a, b]) in shown.iter().enumerate() {
                let tip = match (frame_of(a), frame_of(b)) {
                    (Some(fa), Some(fb)) => {
                        format!("cylinder {a} (frame {fa}), cylinder {b} (frame {fb})")
                    }
                    _ => "a cylinder that no longer exists".to_string(),
                };
                ui.label(format!("{a}–{b}")).on_hover_text(tip);
                if named_button(ui, "×", &format!("check pair {a} {b}")).clicked() {
                    let mut rest = shown.clone();
                    rest.remove(k);
                    list = Some(rest);
                }
            }
        });
        let count = self.cylinders.len();
        ui.horizontal(|ui| {
            for (k, name) in ["first", "second"].into_iter().enumerate() {
                ui.add(DragValue::new(&mut self.new_pair[k]).range(0..=count.saturating_sub(1)))
                    .accessible_name(format!("allowed pair {name} cylinder"));
            }
            let [a, b] = self.new_pair;
            let known = shown.iter().any(|p| p == &[a, b] || p == &[b, a]);
            if ui
                .add_enabled(a != b && !known, egui::Button::new("Allow pair"))
                .on_hover_text("Never check these two cylinders against each other")
                .clicked()
            {
                let mut more = shown.clone();
                more.push([a.min(b), a.max(b)]);
                more.sort_unstable();
                list = Some(more);
            }
            if !derived && ui.button("Derive from q = 0").clicked() {
                self.allowed = None;
            }
        });
        if let Some(list) = list {
            self.allowed = Some(list);
        }
        self.allowed != before
    }

    /// Flags links whose bone leaves every cylinder, with the action that stretches the
    /// cylinders along them. True when the cylinders changed.
    fn show_coverage(&mut self, ui: &mut Ui, model: &Model, holes: &[Uncovered]) -> bool {
        if holes.is_empty() {
            return false;
        }
        for hole in holes {
            ui.colored_label(
                ERROR_COLOR,
                format!("{}: not in the collision model", hole.describe()),
            );
        }
        if !ui
            .button("Fit cylinders to links")
            .on_hover_text(
                "Stretch each cylinder that runs along an uncovered link to the link's ends",
            )
            .clicked()
        {
            return false;
        }
        let mut robot = model.scene.robot.clone();
        fit_cylinders_to_links(&mut robot);
        for (row, c) in self.cylinders.iter_mut().zip(&robot.cylinders) {
            row.cells = [c.from, c.to, c.radius].map(|v| Cell::new(v, Unit::Metre));
        }
        true
    }

    /// Builds the robot from the cells and installs it if the scene file rules accept it.
    fn apply(&self, model: &mut Model, edited: Option<Spot>) -> Result<(), Problem> {
        let value = |cell: &Cell, spot: Spot| {
            cell.value.ok_or_else(|| Problem {
                spot: Some(spot),
                message: format!("`{}` is not a number", cell.text.trim()),
            })
        };
        let mut base = [0.0; 6];
        for (i, cell) in self.base.iter().enumerate() {
            base[i] = value(cell, Spot::Base(i))?;
        }
        let mut links = Vec::with_capacity(self.links.len());
        for (i, row) in self.links.iter().enumerate() {
            let mut v = [0.0; 6];
            for (f, cell) in row.iter().enumerate() {
                v[f] = value(cell, Spot::Link(i, LINK_FIELDS[f].0))?;
            }
            links.push(Link {
                alpha: v[0],
                a: v[1],
                d: v[2],
                offset: v[3],
                limits: [v[4], v[5]],
            });
        }
        let mut cylinders = Vec::with_capacity(self.cylinders.len());
        for (i, row) in self.cylinders.iter().enumerate() {
            let mut v = [0.0; 3];
            for (f, cell) in row.cells.iter().enumerate() {
                v[f] = value(cell, Spot::Cylinder(i, CYLINDER_FIELDS[f].0))?;
            }
            cylinders.push(LinkCylinder {
                frame: row.frame,
                axis: row.axis,
                from: v[0],
                to: v[1],
                radius: v[2],
            });
        }
        let robot = Robot {
            name: self.name.clone(),
            convention: self.convention,
            base: pose_from_rpy([base[0], base[1], base[2]], [base[3], base[4], base[5]]),
            links,
            cylinders,
            allowed_pairs: self.allowed.clone(),
        };
        check_robot(&robot).map_err(|e| Problem {
            spot: self.spot_of(e.field, edited),
            message: e.to_string(),
        })?;
        model.set_robot(robot).map_err(|message| Problem {
            spot: None,
            message,
        })
    }

    /// The cell a robot problem belongs to; of two cells out of order, the one just edited.
    fn spot_of(&self, field: RobotField, edited: Option<Spot>) -> Option<Spot> {
        let either = |pair: [Spot; 2]| edited.filter(|e| pair.contains(e)).unwrap_or(pair[1]);
        match field {
            RobotField::Base(BaseField::Translation(k)) => Some(Spot::Base(k)),
            // The pose has no angles to name: the angle cell that made it not finite.
            RobotField::Base(BaseField::Rotation) => (3..6)
                .find(|&k| !self.base[k].value.is_some_and(f64::is_finite))
                .map(Spot::Base),
            // Neither is typed: the table keeps its rows and frames are picked within the chain.
            RobotField::Links
            | RobotField::Cylinder(_, CylinderField::Frame)
            | RobotField::AllowedPair(_) => None,
            RobotField::Link(i, LinkField::Limits) => Some(either([
                Spot::Link(i, LinkField::LimitLo),
                Spot::Link(i, LinkField::LimitHi),
            ])),
            RobotField::Link(i, field) => Some(Spot::Link(i, field)),
            RobotField::Cylinder(i, CylinderField::FromTo) => Some(either([
                Spot::Cylinder(i, CylinderField::From),
                Spot::Cylinder(i, CylinderField::To),
            ])),
            RobotField::Cylinder(i, field) => Some(Spot::Cylinder(i, field)),
        }
    }
}

/// The convention as the combo box shows it: its file name, and whose it is.
fn convention_label(convention: Convention) -> String {
    match convention {
        Convention::Modified => format!("{convention} (Craig)"),
        Convention::Standard => convention.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin_scene;

    fn model() -> Model {
        Model::new(builtin_scene("seed").expect("built in"), None)
    }

    /// Types `text` into a cell, as the cell's own editing would, and applies the table.
    fn typed(editor: &mut RobotEditor, spot: Spot, text: &str, model: &mut Model) -> Option<Spot> {
        let cell = match spot {
            Spot::Base(k) => &mut editor.base[k],
            Spot::Link(i, field) => {
                let f = LINK_FIELDS
                    .iter()
                    .position(|c| c.0 == field)
                    .expect("a column");
                &mut editor.links[i][f]
            }
            Spot::Cylinder(i, field) => {
                let f = CYLINDER_FIELDS
                    .iter()
                    .position(|c| c.0 == field)
                    .expect("a column");
                &mut editor.cylinders[i].cells[f]
            }
        };
        cell.text = text.to_string();
        cell.value = text.parse::<f64>().ok().map(|v| match cell.unit {
            Unit::Metre => v,
            Unit::Degree => v.to_radians(),
        });
        editor.apply(model, Some(spot)).err().and_then(|p| p.spot)
    }

    #[test]
    fn a_problem_flags_the_cell_it_is_in() {
        let mut model = model();
        let mut editor = RobotEditor::new(&model);
        let lo = Spot::Link(2, LinkField::LimitLo);
        let hi = Spot::Link(2, LinkField::LimitHi);
        // Limits out of order: the one just typed, whichever it is; the upper one when the
        // cell typed into is elsewhere.
        assert_eq!(typed(&mut editor, lo, "200", &mut model), Some(lo));
        assert_eq!(typed(&mut editor, hi, "190", &mut model), Some(hi));
        let a = Spot::Link(0, LinkField::A);
        assert_eq!(typed(&mut editor, a, "0.01", &mut model), Some(hi));
        assert_eq!(typed(&mut editor, lo, "-180", &mut model), None);
        assert_eq!(typed(&mut editor, a, "0", &mut model), None);

        let from = Spot::Cylinder(2, CylinderField::From);
        let to = Spot::Cylinder(2, CylinderField::To);
        assert_eq!(typed(&mut editor, from, "0.5", &mut model), Some(from));
        assert_eq!(typed(&mut editor, to, "0.6", &mut model), None);

        // Base errors reach their cell: a translation by its axis, an angle by its own.
        assert_eq!(
            typed(&mut editor, Spot::Base(1), "1e5", &mut model),
            Some(Spot::Base(1))
        );
        assert_eq!(typed(&mut editor, Spot::Base(1), "0", &mut model), None);
        assert_eq!(
            typed(&mut editor, Spot::Base(4), "inf", &mut model),
            Some(Spot::Base(4))
        );
        assert_eq!(typed(&mut editor, Spot::Base(4), "0", &mut model), None);

        assert_eq!(typed(&mut editor, a, "-2e4", &mut model), Some(a));
        assert_eq!(typed(&mut editor, a, "abc", &mut model), Some(a));
        assert_eq!(typed(&mut editor, a, "0", &mut model), None);
        // Only the accepted edits reached the robot.
        let mut expected = builtin_scene("seed").expect("built in").robot;
        expected.links[2].limits = [(-180.0_f64).to_radians(), 190.0_f64.to_radians()];
        expected.cylinders[2].from = 0.5;
        expected.cylinders[2].to = 0.6;
        assert_eq!(model.scene.robot, expected);
    }
}
