//! Joint curves of the planned trajectory against time, with the replay time as a cursor and
//! the speed and acceleration limits drawn.

use egui::{Color32, ComboBox, Ui};
use egui_plot::{HLine, Line, LineStyle, Plot, VLine};

use super::replay::rgba;
use crate::app::replay::Replay;
use crate::app::state::Model;
use crate::render::palette;
use crate::traj::Sample;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
    Jerk,
}

impl Quantity {
    const ALL: [Quantity; 4] = [
        Self::Position,
        Self::Velocity,
        Self::Acceleration,
        Self::Jerk,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Position => "q (rad)",
            Self::Velocity => "qd (rad/s)",
            Self::Acceleration => "qdd (rad/s²)",
            Self::Jerk => "jerk (rad/s³)",
        }
    }

    fn of(self, s: &Sample) -> &[f64] {
        match self {
            Self::Position => &s.q,
            Self::Velocity => &s.qd,
            Self::Acceleration => &s.qdd,
            Self::Jerk => &s.jerk,
        }
    }
}

/// Joint colours, distinct on the dark theme.
const JOINT_COLORS: [Color32; 6] = [
    Color32::from_rgb(240, 110, 90),
    Color32::from_rgb(250, 190, 70),
    Color32::from_rgb(120, 210, 110),
    Color32::from_rgb(80, 190, 230),
    Color32::from_rgb(150, 130, 250),
    Color32::from_rgb(230, 120, 200),
];

pub struct Plots {
    pub quantity: Quantity,
}

impl Plots {
    pub fn show(&mut self, ui: &mut Ui, model: &Model, replay: &Replay) {
        let limit = match self.quantity {
            Quantity::Velocity => Some(model.scene.trajectory.v_max.largest()),
            Quantity::Acceleration => Some(model.scene.trajectory.a_max.largest()),
            _ => None,
        };
        ui.horizontal(|ui| {
            let label = ui.label("Plot");
            ComboBox::from_id_salt("plot quantity")
                .selected_text(self.quantity.name())
                .show_ui(ui, |ui| {
                    for q in Quantity::ALL {
                        ui.selectable_value(&mut self.quantity, q, q.name());
                    }
                })
                .response
                .labelled_by(label.id);
            // The joints' colours, in place of a legend that would cover the curves.
            let dof = model.scene.robot.dof();
            for j in 0..dof {
                ui.colored_label(
                    JOINT_COLORS[j % JOINT_COLORS.len()],
                    format!("— q{}", j + 1),
                );
            }
            if let Some(limit) = limit {
                ui.weak(format!("dashed: ±{limit} limit"));
            }
            if model.plan_outdated() {
                ui.colored_label(super::WARN_COLOR, "outdated plan");
            }
        });
        let curves = model
            .plan
            .as_ref()
            .map(|p| p.curves.as_slice())
            .unwrap_or_default();
        if curves.is_empty() {
            // Fill the panel: it keeps the size its content takes.
            ui.centered_and_justified(|ui| {
                ui.label("Plan to see the joint curves of the trajectory.")
            });
            return;
        }
        let quantity = self.quantity;
        let dof = curves.first().map_or(0, |s| s.q.len());
        Plot::new("joint curves")
            .x_axis_label("t (s)")
            .allow_scroll(false)
            .show(ui, |plot| {
                for j in 0..dof {
                    let points: Vec<[f64; 2]> =
                        curves.iter().map(|s| [s.t, quantity.of(s)[j]]).collect();
                    plot.line(
                        Line::new(format!("joint {}", j + 1), points)
                            .color(JOINT_COLORS[j % JOINT_COLORS.len()]),
                    );
                }
                if let Some(limit) = limit {
                    for y in [limit, -limit] {
                        plot.hline(
                            HLine::new("", y)
                                .color(Color32::GRAY)
                                .style(LineStyle::dashed_loose()),
                        );
                    }
                }
                plot.vline(
                    VLine::new("", replay.t)
                        .color(rgba(palette::ACCENT))
                        .width(1.5),
                );
            });
    }
}
