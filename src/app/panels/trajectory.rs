//! Trajectory settings: the smoothing method, the joint limits and the control period, and
//! the duration of the last plan's trajectory.

use egui::{Grid, Ui};

use super::{Setting, choice_row, drag_row};
use crate::app::state::Model;
use crate::names::fmt_num;
use crate::scene::{JointLimit, MIN_DT, TrajectorySettings};
use crate::traj::Method;

const METHOD_HINT: &str = "How the shortened path becomes a trajectory. min-jerk: quintic \
    pieces, closed form. min-snap: degree-7 pieces, smoother, solved as a QP. b-spline: a \
    cubic spline through the waypoints. time-optimal: the min-jerk curve, retimed as fast as \
    v max and a max allow (each limit is reached); its collision proof is the curve's.";
const V_MAX_HINT: &str = "Every joint's speed limit: the durations are stretched until no \
    joint goes faster.";
const A_MAX_HINT: &str = "Every joint's acceleration limit: the durations are stretched until \
    no joint accelerates harder.";
const J_MAX_HINT: &str = "time-optimal only: every joint's jerk limit, for continuous \
    accelerations. The min-jerk curve then takes the retimed waypoint times and is scaled \
    until no joint's jerk exceeds it (and proven again).";
const DT_HINT: &str = "The control period: the trajectory is sampled (and exported) every dt.";

/// One editor row for a joint limit: a drag value when every joint has the same limit, else
/// the per-joint values (from the file) with a button that makes them one.
fn limit_row(
    ui: &mut Ui,
    setting: Setting<'_>,
    limit: &JointLimit,
    range: std::ops::RangeInclusive<f64>,
) -> Option<JointLimit> {
    match limit.same() {
        Some(value) => drag_row(ui, setting, value, range, |d| d.speed(0.01)).map(JointLimit::Same),
        None => {
            let values = match limit {
                JointLimit::PerJoint(values) => values.as_slice(),
                JointLimit::Same(value) => std::slice::from_ref(value),
            };
            let shown: Vec<String> = values.iter().map(|v| fmt_num(*v, 2)).collect();
            ui.label(setting.label).on_hover_text(setting.hint);
            let mut chosen = None;
            ui.horizontal(|ui| {
                ui.label(format!("per joint: {}", shown.join(", ")));
                if ui
                    .button("one for all")
                    .on_hover_text("Use the largest for every joint")
                    .clicked()
                {
                    chosen = Some(JointLimit::Same(limit.largest()));
                }
            });
            ui.end_row();
            chosen
        }
    }
}

pub fn show(ui: &mut Ui, model: &mut Model) {
    let t: TrajectorySettings = model.scene.trajectory.clone();
    Grid::new("trajectory").num_columns(2).show(ui, |ui| {
        let method = Setting::new("Method", METHOD_HINT);
        if let Some(method) = choice_row(ui, method, t.method, &Method::ALL, Method::name) {
            model.edit(|s| {
                s.trajectory.method = method;
                // A jerk limit belongs to time-optimal; the file rules refuse it elsewhere.
                if method != Method::TimeOptimal {
                    s.trajectory.j_max = None;
                }
            });
        }
        let v_max = Setting::new("v max (rad/s)", V_MAX_HINT);
        if let Some(v) = limit_row(ui, v_max, &t.v_max, 0.01..=20.0) {
            model.edit(|s| s.trajectory.v_max = v);
        }
        let a_max = Setting::new("a max (rad/s²)", A_MAX_HINT);
        if let Some(v) = limit_row(ui, a_max, &t.a_max, 0.01..=100.0) {
            model.edit(|s| s.trajectory.a_max = v);
        }
        let time_optimal = t.method == Method::TimeOptimal;
        let limit_jerk = Setting::new("limit jerk", J_MAX_HINT).applies(time_optimal);
        let mut limited = t.j_max.is_some();
        let label = ui
            .add_enabled(time_optimal, egui::Label::new(limit_jerk.label))
            .on_hover_text(J_MAX_HINT)
            .on_disabled_hover_text(J_MAX_HINT);
        let toggled = ui
            .add_enabled(time_optimal, egui::Checkbox::without_text(&mut limited))
            .labelled_by(label.id)
            .changed();
        ui.end_row();
        if toggled {
            let j_max = limited.then_some(JointLimit::Same(10.0));
            model.edit(|s| s.trajectory.j_max = j_max);
        }
        if let Some(j) = &t.j_max {
            let j_max = Setting::new("j max (rad/s³)", J_MAX_HINT);
            if let Some(v) = limit_row(ui, j_max, j, 0.1..=1000.0) {
                model.edit(|s| s.trajectory.j_max = Some(v));
            }
        }
        let dt = Setting::new("dt (ms)", DT_HINT);
        if let Some(v) = drag_row(ui, dt, t.dt * 1e3, MIN_DT * 1e3..=1000.0, |d| {
            d.speed(0.1).max_decimals(3)
        }) {
            model.edit(|s| s.trajectory.dt = v * 1e-3);
        }
    });
    ui.label("Applies at the next Plan (smoothing is part of planning).");
    if let Some(planned) = model.plan.as_ref().and_then(|p| p.planned()) {
        let smoothed = &planned.smoothed;
        let duration = fmt_num(smoothed.trajectory.duration(), 2);
        ui.label(match &smoothed.retiming {
            Some(r) => format!(
                "Duration {duration} s ({}: {} s before retiming)",
                smoothed.method.name(),
                fmt_num(r.duration_before, 2)
            ),
            None => format!("Duration {duration} s ({})", smoothed.method.name()),
        });
    }
}
