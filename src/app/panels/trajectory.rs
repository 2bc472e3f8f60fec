//! Trajectory settings: the smoothing method, the joint limits and the control period.

use egui::{Grid, Ui};

use super::{choice_row, drag_row};
use crate::app::state::Model;
use crate::scene::MIN_DT;
use crate::traj::Method;

pub fn show(ui: &mut Ui, model: &mut Model) {
    let t = model.scene.trajectory.clone();
    Grid::new("trajectory").num_columns(2).show(ui, |ui| {
        if let Some(method) = choice_row(ui, "Method", t.method, &Method::ALL, Method::name) {
            model.edit(|s| s.trajectory.method = method);
        }
        if let Some(v) = drag_row(ui, "v max (rad/s)", t.v_max, 0.01..=20.0, |d| d.speed(0.01)) {
            model.edit(|s| s.trajectory.v_max = v);
        }
        if let Some(v) = drag_row(ui, "a max (rad/s²)", t.a_max, 0.01..=100.0, |d| {
            d.speed(0.01)
        }) {
            model.edit(|s| s.trajectory.a_max = v);
        }
        if let Some(v) = drag_row(ui, "dt (ms)", t.dt * 1e3, MIN_DT * 1e3..=1000.0, |d| {
            d.speed(0.1).max_decimals(3)
        }) {
            model.edit(|s| s.trajectory.dt = v * 1e-3);
        }
    });
    ui.label("Applies at the next Plan (smoothing is part of planning).");
}
