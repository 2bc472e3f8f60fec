//! The robot: DH table, base and collision cylinders. Cells are edited as text so a bad value
//! can be flagged where it was typed; the scene keeps the last valid robot meanwhile. Validity
//! is the scene file's own: the table is checked by `parse_robot`, as a saved file would be.

use egui::{ComboBox, DragValue, Grid, RichText, TextEdit, Ui};

use super::{ERROR_COLOR, fmt_num, named_button};
use crate::app::files::robot_table;
use crate::app::state::Model;
use crate::robot::{Axis, Convention, Link, LinkCylinder, Robot, pose_from_rpy};
use crate::scene::parse_robot;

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
#[derive(Clone, Copy, PartialEq, Eq)]
enum Spot {
    Base(usize),
    Link(usize, usize),
    Cylinder(usize, usize),
}

struct Problem {
    spot: Option<Spot>,
    message: String,
}

const LINK_FIELDS: [(&str, &str, Unit); 6] = [
    ("alpha", "α°", Unit::Degree),
    ("a", "a m", Unit::Metre),
    ("d", "d m", Unit::Metre),
    ("offset", "θ₀°", Unit::Degree),
    ("min", "min°", Unit::Degree),
    ("max", "max°", Unit::Degree),
];
const CYLINDER_FIELDS: [&str; 3] = ["from", "to", "radius"];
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
                    std::array::from_fn(|f| Cell::new(v[f], LINK_FIELDS[f].2))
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
            problem: None,
        }
    }

    pub fn show(&mut self, ui: &mut Ui, model: &mut Model) {
        if self.synced != model.generation {
            *self = Self::from_robot(&model.scene.robot, model.generation);
        }
        let flagged = self.problem.as_ref().and_then(|p| p.spot);
        let mut changed = false;

        ui.horizontal(|ui| {
            let label = ui.label("Convention");
            let before = self.convention;
            ComboBox::from_id_salt("convention")
                .selected_text(convention_name(self.convention))
                .show_ui(ui, |ui| {
                    for c in [Convention::Modified, Convention::Standard] {
                        ui.selectable_value(&mut self.convention, c, convention_name(c));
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
                changed |= cell.show(ui, &name, flagged == Some(Spot::Base(i)));
            }
            ui.end_row();
        });

        ui.label(RichText::new("DH table (degrees, metres)").strong());
        Grid::new("dh table")
            .striped(true)
            .spacing([4.0, 2.0])
            .show(ui, |ui| {
                ui.label("");
                for (_, header, _) in LINK_FIELDS {
                    ui.label(RichText::new(header).strong());
                }
                ui.end_row();
                for (i, row) in self.links.iter_mut().enumerate() {
                    ui.label(format!("{}", i + 1));
                    for (f, cell) in row.iter_mut().enumerate() {
                        let name = format!("joint {} {}", i + 1, LINK_FIELDS[f].0);
                        changed |= cell.show(ui, &name, flagged == Some(Spot::Link(i, f)));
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
                    ui.add(DragValue::new(&mut row.frame).range(1..=dof.max(1)))
                        .accessible_name(format!("cylinder {i} frame"));
                    ComboBox::from_id_salt(("cylinder axis", i))
                        .width(34.0)
                        .selected_text(axis_name(row.axis))
                        .show_ui(ui, |ui| {
                            for a in [Axis::X, Axis::Y, Axis::Z] {
                                ui.selectable_value(&mut row.axis, a, axis_name(a));
                            }
                        })
                        .response
                        .accessible_name(format!("cylinder {i} axis"));
                    changed |= before != (row.frame, row.axis);
                    for (f, cell) in row.cells.iter_mut().enumerate() {
                        let name = format!("cylinder {i} {}", CYLINDER_FIELDS[f]);
                        changed |= cell.show(ui, &name, flagged == Some(Spot::Cylinder(i, f)));
                    }
                    if named_button(ui, "×", &format!("remove cylinder {i}")).clicked() {
                        remove = Some(i);
                    }
                    ui.end_row();
                }
            });
        if let Some(i) = remove {
            self.cylinders.remove(i);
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

        if changed {
            self.problem = self.apply(model).err();
        }
        if let Some(problem) = &self.problem {
            ui.colored_label(
                ERROR_COLOR,
                format!("{} (the last valid robot is kept)", problem.message),
            );
        }
    }

    /// Builds the robot from the cells and installs it if the scene file rules accept it.
    fn apply(&self, model: &mut Model) -> Result<(), Problem> {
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
                v[f] = value(cell, Spot::Link(i, f))?;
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
                v[f] = value(cell, Spot::Cylinder(i, f))?;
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
            allowed_pairs: None,
        };
        let text = toml::to_string(&robot_table(&robot)).map_err(|e| Problem {
            spot: None,
            message: e.to_string(),
        })?;
        parse_robot(&text, "robot").map_err(|e| Problem {
            spot: spot_of(&e.key),
            message: format!("{}: {}", e.key, e.message),
        })?;
        model.set_robot(robot).map_err(|message| Problem {
            spot: None,
            message,
        })
    }
}

/// The cell a validation key such as `links[2].limits (joint 3)` names.
fn spot_of(key: &str) -> Option<Spot> {
    let (list, rest) = key.split_once('[')?;
    let (index, rest) = rest.split_once("].")?;
    let index: usize = index.parse().ok()?;
    let field = rest.split_whitespace().next()?;
    match list {
        "links" => {
            let f = match field {
                "limits" => 4,
                other => LINK_FIELDS.iter().position(|(n, _, _)| *n == other)?,
            };
            Some(Spot::Link(index, f))
        }
        "cylinders" => Some(Spot::Cylinder(
            index,
            CYLINDER_FIELDS.iter().position(|n| *n == field)?,
        )),
        _ => None,
    }
}

fn convention_name(c: Convention) -> &'static str {
    match c {
        Convention::Modified => "modified (Craig)",
        Convention::Standard => "standard",
    }
}

fn axis_name(a: Axis) -> &'static str {
    ["x", "y", "z"][a.index()]
}
