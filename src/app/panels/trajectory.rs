//! Trajectory settings: the smoothing method, the joint limits and the control period.

use egui::{Grid, Ui};

use super::{Setting, choice_row, drag_row};
use crate::app::state::Model;
use crate::scene::MIN_DT;
use crate::traj::Method;

const METHOD_HINT: &str = "How the shortened path becomes a trajectory. min-jerk: quintic \
    pieces, closed form. min-snap: degree-7 pieces, smoother, solved as a QP. b-spline: a \
    cubic spline through the waypoints.";
const V_MAX_HINT: &str = "Every joint's speed limit: the durations are stretched until no \
    joint goes faster.";
const A_MAX_HINT: &str = "Every joint's acceleration limit: the durations are stretched until \
    no joint accelerates harder.";
const DT_HINT: &str = "The control period: the trajectory is sampled (and exported) every dt.";

pub fn show(ui: &mut Ui, model: &mut Model) {
    let t = model.scene.trajectory.clone();
    Grid::new("trajectory").num_columns(2).show(ui, |ui| {
        let method = Setting::new("Method", METHOD_HINT);
        if let Some(method) = choice_row(ui, method, t.method, &Method::ALL, Method::name) {
            model.edit(|s| s.trajectory.method = method);
        }
        let v_max = Setting::new("v max (rad/s)", V_MAX_HINT);
        if let Some(v) = drag_row(ui, v_max, t.v_max, 0.01..=20.0, |d| d.speed(0.01)) {
            model.edit(|s| s.trajectory.v_max = v);
        }
        let a_max = Setting::new("a max (rad/s²)", A_MAX_HINT);
        if let Some(v) = drag_row(ui, a_max, t.a_max, 0.01..=100.0, |d| d.speed(0.01)) {
            model.edit(|s| s.trajectory.a_max = v);
        }
        let dt = Setting::new("dt (ms)", DT_HINT);
        if let Some(v) = drag_row(ui, dt, t.dt * 1e3, MIN_DT * 1e3..=1000.0, |d| {
            d.speed(0.1).max_decimals(3)
        }) {
            model.edit(|s| s.trajectory.dt = v * 1e-3);
        }
    });
    ui.label("Applies at the next Plan (smoothing is part of planning).");
}
