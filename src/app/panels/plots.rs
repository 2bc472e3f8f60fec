//! Joint curves of the planned trajectory against time, with the replay time as a cursor and
//! the speed and acceleration limits drawn. Clicking or dragging in the plot scrubs the
//! trajectory replay.

use std::ops::RangeInclusive;

use egui::{Color32, ComboBox, Sense, Ui};
use egui_plot::{GridInput, GridMark, HLine, Line, LineStyle, Plot, VLine};

use super::replay::rgba;
use crate::app::replay::Replay;
use crate::app::state::Model;
use crate::names::fmt_fixed;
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

/// Grid lines come no closer than this, points.
const GRID_MIN_POINTS: f32 = 8.0;
/// Labelled ticks are at least this far apart, points: egui_plot fades labels in between 20
/// and 30 points on the y axis, so every label step is readable.
const LABEL_POINTS: f64 = 32.0;
/// The x axis's labels are wider: egui_plot shows them from 60 points apart.
const X_LABEL_POINTS: f64 = 80.0;

/// The smallest of 1, 2, 5 × 10^k at least `v` (v > 0).
fn nice_step(v: f64) -> f64 {
    let power = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|s| *s >= v * (1.0 - 1e-9))
        .unwrap_or(10.0 * power)
}

/// Grid marks in 1-2-5 steps: the middle step is labelled at least `label_points` apart, so
/// every range shows a few labels (egui_plot's default powers of ten can leave one, "0").
fn grid_marks(input: GridInput, label_points: f64) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if input.base_step_size <= 0.0 || !input.base_step_size.is_finite() || hi <= lo {
        return Vec::new();
    }
    let per_point = input.base_step_size / f64::from(GRID_MIN_POINTS);
    let label = nice_step(per_point * label_points);
    // Each step divides the next, so a fine mark never sits beside a labelled one: the 2s
    // split in four (2 → 0.5) and grow by five, the 1s and 5s split in five.
    let two = is_multiple(label / 10f64.powf(label.log10().floor()), 2.0);
    let (fine, coarse) = if two {
        (label / 4.0, label * 5.0)
    } else {
        (label / 5.0, nice_step(label * 1.5))
    };
    let mut marks = Vec::new();
    for step in [fine, label, coarse] {
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        for k in first..=last.min(first + 10_000) {
            let value = k as f64 * step;
            // A value on a coarser step is that step's mark.
            if step < coarse && is_multiple(value, coarse)
                || step < label && is_multiple(value, label)
            {
                continue;
            }
            marks.push(GridMark {
                value,
                step_size: step,
            });
        }
    }
    marks.sort_by(|a, b| a.value.total_cmp(&b.value));
    marks
}

fn is_multiple(value: f64, step: f64) -> bool {
    let k = value / step;
    (k - k.round()).abs() < 1e-6
}

/// A tick label with as many decimals as its step needs (0.5 → one, 0.02 → two), never "-0".
fn tick_label(mark: GridMark, _range: &RangeInclusive<f64>) -> String {
    let decimals = (-mark.step_size.log10() - 1e-9).ceil().max(0.0) as usize;
    fmt_fixed(mark.value, decimals)
}

impl Plots {
    pub fn show(&mut self, ui: &mut Ui, model: &Model, replay: &mut Replay) {
        let limit = match self.quantity {
            Quantity::Velocity => Some(model.scene.trajectory.v_max.largest()),
            Quantity::Acceleration => Some(model.scene.trajectory.a_max.largest()),
            _ => None,
        };
        // Everything below is at most this wide: the panel never grows with its content.
        let width = ui.available_width();
        let row = egui::vec2(width, ui.spacing().interact_size.y);
        ui.allocate_ui_with_layout(
            row,
            egui::Layout::left_to_right(egui::Align::Center),
            |ui| {
                ui.set_max_width(width);
                ui.set_clip_rect(ui.max_rect().intersect(ui.clip_rect()));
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
                if model.plan_outdated() {
                    ui.colored_label(super::WARN_COLOR, "outdated plan");
                }
                if let Some(limit) = limit {
                    ui.weak(format!("dashed: ±{limit} limit"));
                }
                // The joints' colours, in place of a legend that would cover the curves.
                let dof = model.scene.robot.dof();
                for j in 0..dof {
                    ui.colored_label(
                        JOINT_COLORS[j % JOINT_COLORS.len()],
                        format!("— q{}", j + 1),
                    );
                }
            },
        );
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
        let duration = curves.last().map_or(0.0, |s| s.t);
        let response = Plot::new("joint curves")
            .width(width)
            .height(ui.available_height().max(40.0))
            .x_axis_label("t (s)")
            .allow_scroll(false)
            // A drag scrubs the replay instead of panning; the box zoom (right drag) and
            // the double-click reset stay.
            .allow_drag(false)
            .sense(Sense::click_and_drag())
            .grid_spacing(GRID_MIN_POINTS..=300.0)
            .x_grid_spacer(|input| grid_marks(input, X_LABEL_POINTS))
            .y_grid_spacer(|input| grid_marks(input, LABEL_POINTS))
            .x_axis_formatter(tick_label)
            .y_axis_formatter(tick_label)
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
        let plot = response.response.accessible_name("joint curves");
        // The left button only: a right drag is the plot's box zoom.
        let primary = ui.input(|i| i.pointer.primary_down());
        let pressed = plot.is_pointer_button_down_on() && primary || plot.clicked();
        if pressed && let Some(pointer) = plot.interact_pointer_pos() {
            let t = response.transform.value_from_position(pointer).x;
            replay.scrub(t.clamp(0.0, duration));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The labels egui_plot shows on an axis spanning `bounds` over `points`.
    fn labels(bounds: (f64, f64), points: f64, label_points: f64) -> Vec<String> {
        let per_point = (bounds.1 - bounds.0) / points;
        let input = GridInput {
            bounds,
            base_step_size: per_point * f64::from(GRID_MIN_POINTS),
        };
        let range = bounds.0..=bounds.1;
        grid_marks(input, label_points)
            .into_iter()
            // egui_plot's rule: a label shows when its step is more than 20 points apart.
            .filter(|m| m.step_size / per_point > 20.0)
            .map(|m| tick_label(m, &range))
            .collect()
    }

    #[test]
    fn every_range_has_several_distinct_tick_labels() {
        // The bug: qd and qdd of a min-snap plan (v_max 0.5) showed only "0".
        for (bounds, points) in [
            ((-0.55, 0.55), 150.0),
            ((-0.06, 0.48), 150.0),
            ((-2.3, 1.7), 120.0),
            ((-0.004, 0.003), 160.0),
            ((-40.0, 90.0), 140.0),
            ((0.0, 7.5), 700.0),
        ] {
            let shown = labels(bounds, points, LABEL_POINTS);
            assert!(shown.len() >= 2, "{bounds:?}: {shown:?}");
            let mut distinct = shown.clone();
            distinct.dedup();
            assert_eq!(distinct.len(), shown.len(), "{bounds:?}: {shown:?}");
            let signed_zero = |l: &String| l.starts_with('-') && l.parse::<f64>() == Ok(0.0);
            assert!(!shown.iter().any(signed_zero), "{shown:?}");
        }
        assert_eq!(
            labels((-0.55, 0.55), 150.0, LABEL_POINTS),
            ["-0.5", "0", "0.5"]
        );
    }

    #[test]
    fn steps_are_one_two_five() {
        assert_eq!(nice_step(0.13), 0.2);
        assert_eq!(nice_step(0.2), 0.2);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(7.0), 10.0);
        assert_eq!(nice_step(0.0009), 0.001);
    }
}
