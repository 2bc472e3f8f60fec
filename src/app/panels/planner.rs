//! Planner settings, Plan / Cancel, progress and the last result.

use std::time::Duration;

use egui::{Grid, Ui};

use super::{ERROR_COLOR, OK_COLOR, WARN_COLOR, choice_row, drag_row};
use crate::app::state::Model;
use crate::plan::{Algorithm, MAX_ITERATIONS, path_length};

pub enum Action {
    Plan,
    Cancel,
}

/// Replanning while an obstacle is dragged.
pub struct Live {
    pub enabled: bool,
    /// The last live plan's wall time, ms.
    pub last_ms: Option<f64>,
}

/// A live replan is requested while dragging only when the last one took less than this.
pub const LIVE_BUDGET_MS: f64 = 100.0;

pub fn show(
    ui: &mut Ui,
    model: &mut Model,
    busy: Option<(Duration, bool)>,
    live: &mut Live,
) -> Option<Action> {
    let mut action = None;
    let p = model.scene.planner.clone();
    Grid::new("planner").num_columns(2).show(ui, |ui| {
        if let Some(algorithm) = choice_row(
            ui,
            "Algorithm",
            p.algorithm,
            &Algorithm::ALL,
            Algorithm::name,
        ) {
            model.edit(|s| s.planner.algorithm = algorithm);
        }
        if let Some(v) = drag_row(ui, "Step (°)", p.step.to_degrees(), 0.01..=20.0, |d| {
            d.speed(0.01).max_decimals(3)
        }) {
            model.edit(|s| s.planner.step = v.to_radians());
        }
        if let Some(v) = drag_row(ui, "Kp", p.kp, 0.0..=20.0, |d| d.speed(0.01)) {
            model.edit(|s| s.planner.kp = v);
        }
        if let Some(v) = drag_row(
            ui,
            "Max iterations",
            p.max_iterations as f64,
            1.0..=MAX_ITERATIONS as f64,
            |d| d.speed(50.0).max_decimals(0),
        ) {
            model.edit(|s| s.planner.max_iterations = v as u64);
        }
        let clearance = model.scene.clearance;
        if let Some(v) = drag_row(ui, "Clearance (mm)", clearance * 1e3, 0.0..=200.0, |d| {
            d.speed(0.1).max_decimals(2)
        }) {
            model.edit(|s| s.clearance = v * 1e-3);
        }
        if let Some(v) = drag_row(ui, "Seed", p.seed as f64, 0.0..=1e15, |d| {
            d.speed(1.0).max_decimals(0)
        }) {
            model.edit(|s| s.planner.seed = v as u64);
        }
        if let Some(v) = drag_row(ui, "Range (°)", p.range.to_degrees(), 0.5..=180.0, |d| {
            d.speed(0.5).max_decimals(1)
        }) {
            model.edit(|s| s.planner.range = v.to_radians());
        }
    });

    ui.horizontal(|ui| {
        let planning = busy.is_some_and(|(_, is_live)| !is_live);
        if ui
            .add_enabled(!planning, egui::Button::new("Plan"))
            .clicked()
        {
            action = Some(Action::Plan);
        }
        if ui
            .add_enabled(busy.is_some(), egui::Button::new("Cancel"))
            .clicked()
        {
            action = Some(Action::Cancel);
        }
        if let Some((elapsed, is_live)) = busy {
            ui.spinner();
            let what = if is_live { "replanning" } else { "planning" };
            ui.label(format!("{what}… {:.1} s", elapsed.as_secs_f64()));
        }
    });
    ui.checkbox(&mut live.enabled, "Live replanning while dragging")
        .on_hover_text(format!(
            "replans on every drag step while a plan takes under {LIVE_BUDGET_MS} ms"
        ));
    if live.enabled
        && let Some(ms) = live.last_ms
    {
        let (color, note) = if ms <= LIVE_BUDGET_MS {
            (OK_COLOR, "")
        } else {
            (WARN_COLOR, ": over budget, replans on release")
        };
        ui.colored_label(color, format!("last live replan {ms:.0} ms{note}"));
    }

    if let Some(view) = &model.plan {
        match &view.outcome {
            Ok(planned) => {
                let s = &planned.search.stats;
                ui.colored_label(
                    OK_COLOR,
                    format!(
                        "path found: {} iterations, {} nodes, {} waypoints, {:.2} rad",
                        s.iterations,
                        s.nodes,
                        planned.smoothed.waypoints.len(),
                        path_length(&planned.shortened)
                    ),
                );
                ui.label(format!(
                    "took {:.0} ms (search {:.0} ms, smoothing {:.0} ms)",
                    view.elapsed_ms, planned.plan_ms, planned.smooth_ms
                ));
            }
            Err(message) => {
                ui.colored_label(ERROR_COLOR, format!("no plan: {message}"));
            }
        }
        if model.plan_outdated() {
            ui.colored_label(WARN_COLOR, "outdated: the scene was edited after planning");
        }
    }
    action
}
