//! Planner settings, Plan / Cancel, progress and the last result.

use std::time::Duration;

use egui::{Grid, Ui};

use super::{Setting, choice_row, drag_row, fixed_line};
use crate::app::state::Model;
use crate::app::status::{LIVE_BUDGET_MS, Message, Tone, over_budget, plan_name};
use crate::names::fmt_num;
use crate::plan::{Algorithm, MAX_ITERATIONS, PlannerConfig, ProgressSnapshot, path_length};
use crate::scene::{MIN_RANGE_DEG, MIN_STEP_DEG};

/// The panel's own floor for the clearance, mm: a scene file may give any clearance above 0
/// (one of 0 cannot tell touching from piercing), and a drag needs a lower end.
const MIN_CLEARANCE_MM: f64 = 0.01;

const ALGORITHM_HINT: &str = "The planner. rrt: the seed's RRT, a fixed step steered \
    toward the goal by Kp. rrt-connect: two trees, from the start and the goal, grown toward \
    each other with long proven edges. rrt-star: keeps rewiring toward a shorter path until \
    the iteration budget is spent.";
const STEP_HINT: &str = "rrt only: how far each extension moves in joint space; the goal \
    tolerance is ten steps (times a factor per joint). rrt-connect and rrt-star use Range.";
const KP_HINT: &str = "rrt only: how strongly each extension is pulled toward the goal \
    (0: a plain random tree). rrt-connect and rrt-star sample the goal instead.";
const ITERATIONS_HINT: &str = "All planners: the search budget. rrt and rrt-connect give up \
    after this many iterations; rrt-star stops improving its path.";
const CLEARANCE_HINT: &str = "All planners: how far every link keeps from every obstacle; \
    each edge and the smoothed trajectory are proven to keep it.";
const SEED_HINT: &str = "All planners: the random sequence. The same seed plans the same \
    path again.";
const RANGE_HINT: &str = "rrt-connect and rrt-star: the longest extension in joint space, \
    rrt-connect's with each joint weighted by its lever arm (a degree at the shoulder counts \
    more than one at the wrist); edges are proven, so it can be long. rrt uses Step.";

pub enum Action {
    Plan,
    Cancel,
}

/// Replanning while an obstacle is dragged.
pub struct Live {
    pub enabled: bool,
    /// The last live plan's wall time, ms: it decides whether a drag step replans.
    pub last_ms: Option<f64>,
}

pub fn show(
    ui: &mut Ui,
    model: &mut Model,
    busy: Option<(Duration, bool)>,
    progress: Option<ProgressSnapshot>,
    live: &mut Live,
) -> Option<Action> {
    let mut action = None;
    let p = model.scene.planner.clone();
    // Step and Kp steer the seed's RRT only; the range bounds the others' extensions.
    let rrt = p.algorithm == Algorithm::Rrt;
    Grid::new("planner").num_columns(2).show(ui, |ui| {
        let setting = Setting::new("Algorithm", ALGORITHM_HINT);
        if let Some(algorithm) =
            choice_row(ui, setting, p.algorithm, &Algorithm::ALL, Algorithm::name)
        {
            model.edit(|s| s.planner.algorithm = algorithm);
        }
        let setting = Setting::new("Step (°)", STEP_HINT).applies(rrt);
        if let Some(v) = drag_row(ui, setting, p.step.to_degrees(), MIN_STEP_DEG..=20.0, |d| {
            d.speed(0.01).max_decimals(3)
        }) {
            model.edit(|s| s.planner.step = v.to_radians());
        }
        let setting = Setting::new("Kp", KP_HINT).applies(rrt);
        if let Some(v) = drag_row(ui, setting, p.kp, 0.0..=20.0, |d| d.speed(0.01)) {
            model.edit(|s| s.planner.kp = v);
        }
        if let Some(v) = drag_row(
            ui,
            Setting::new("Max iterations", ITERATIONS_HINT),
            p.max_iterations as f64,
            1.0..=MAX_ITERATIONS as f64,
            |d| d.speed(50.0).max_decimals(0),
        ) {
            model.edit(|s| s.planner.max_iterations = v as u64);
        }
        let clearance = model.scene.clearance;
        let setting = Setting::new("Clearance (mm)", CLEARANCE_HINT);
        if let Some(v) = drag_row(
            ui,
            setting,
            clearance * 1e3,
            MIN_CLEARANCE_MM..=200.0,
            |d| d.speed(0.1).max_decimals(2),
        ) {
            model.edit(|s| s.clearance = v * 1e-3);
        }
        let setting = Setting::new("Seed", SEED_HINT);
        if let Some(v) = drag_row(ui, setting, p.seed as f64, 0.0..=1e15, |d| {
            d.speed(1.0).max_decimals(0)
        }) {
            model.edit(|s| s.planner.seed = v as u64);
        }
        let setting = Setting::new("Range (°)", RANGE_HINT).applies(!rrt);
        if let Some(v) = drag_row(
            ui,
            setting,
            p.range.to_degrees(),
            MIN_RANGE_DEG..=180.0,
            |d| d.speed(0.5).max_decimals(1),
        ) {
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
    progress_line(ui, &model.scene.planner, busy, progress);
    ui.checkbox(&mut live.enabled, "Live replanning while dragging")
        .on_hover_text(format!(
            "replans on every drag step while a plan takes under {LIVE_BUDGET_MS} ms"
        ));
    // Always three lines, so what follows stays where it is whatever the plan says.
    let width = ui.available_width();
    for line in result_lines(model) {
        fixed_line(ui, width, line.as_ref());
    }
    action
}

/// The running search against its budget: a bar and the counters, one line always there
/// (empty while nothing plans) so what follows stays where it is.
fn progress_line(
    ui: &mut Ui,
    config: &PlannerConfig,
    busy: Option<(Duration, bool)>,
    progress: Option<ProgressSnapshot>,
) {
    let size = egui::vec2(ui.available_width(), ui.spacing().interact_size.y);
    let (Some((elapsed, _)), Some(p)) = (busy, progress) else {
        ui.allocate_exact_size(size, egui::Sense::hover());
        return;
    };
    let (fraction, text) = progress_text(config, elapsed, p);
    ui.add_sized(size, egui::ProgressBar::new(fraction).text(text));
}

/// How far a search is through its budget (0..=1) and what it has done.
pub fn progress_text(
    config: &PlannerConfig,
    elapsed: Duration,
    p: ProgressSnapshot,
) -> (f32, String) {
    if p.searched {
        return (1.0, "search done: shortening and smoothing…".into());
    }
    let budget = config.max_iterations.max(1);
    let mut fraction = p.iterations as f64 / budget as f64;
    // RRT* with a time budget stops on the clock once it has a path.
    if let (Some(ms), Some(_)) = (config.time_budget_ms, p.best_cost) {
        fraction = fraction.max(elapsed.as_secs_f64() * 1e3 / ms.max(1.0));
    }
    let mut text = format!("{} / {budget} iterations · {} nodes", p.iterations, p.nodes);
    if let Some(cost) = p.best_cost {
        text += &format!(" · best {} rad", fmt_num(cost, 3));
    }
    (fraction.clamp(0.0, 1.0) as f32, text)
}

/// The shown plan's outcome, its timing, and whether it is outdated.
fn result_lines(model: &Model) -> [Option<Message>; 3] {
    let Some(view) = &model.plan else {
        return [
            Some(Message::new("not planned yet", Tone::Plain)),
            None,
            None,
        ];
    };
    let name = plan_name(view.number, view.live);
    let (outcome, timing) = match &view.outcome {
        Ok(planned) => {
            let s = &planned.search.stats;
            let found = format!(
                "{name}: path found: {} iterations, {} nodes, {} waypoints, {} rad",
                s.iterations,
                s.nodes,
                planned.smoothed.waypoints.len(),
                fmt_num(path_length(&planned.shortened), 2)
            );
            let took = format!(
                "took {:.0} ms (search {:.0} ms, smoothing {:.0} ms)",
                view.elapsed_ms, planned.plan_ms, planned.smooth_ms
            );
            (Message::new(found, Tone::Good), took)
        }
        Err(message) => (
            Message::new(format!("{name}: no plan: {message}"), Tone::Bad),
            format!("took {:.0} ms", view.elapsed_ms),
        ),
    };
    let timing = if over_budget(view) {
        Message::new(
            format!("{timing}: over the live budget of {LIVE_BUDGET_MS} ms, replans on release"),
            Tone::Warn,
        )
    } else {
        Message::new(timing, Tone::Plain)
    };
    let outdated = model
        .plan_outdated()
        .then(|| Message::new("outdated: the scene was edited after planning", Tone::Warn));
    [Some(outcome), Some(timing), outdated]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot(iterations: u64, best_cost: Option<f64>) -> ProgressSnapshot {
        ProgressSnapshot {
            iterations,
            nodes: 40,
            best_cost,
            searched: false,
        }
    }

    #[test]
    fn progress_is_measured_against_the_budget() {
        let config = PlannerConfig {
            max_iterations: 2000,
            ..PlannerConfig::default()
        };
        let second = Duration::from_secs(1);
        let (fraction, text) = progress_text(&config, second, snapshot(500, None));
        assert_eq!(fraction, 0.25);
        assert_eq!(text, "500 / 2000 iterations · 40 nodes");

        // RRT* with a time budget and a path: whichever budget is nearer its end.
        let timed = PlannerConfig {
            algorithm: Algorithm::RrtStar,
            time_budget_ms: Some(2000.0),
            ..config
        };
        let (fraction, text) = progress_text(&timed, second, snapshot(100, Some(2.5)));
        assert_eq!(fraction, 0.5);
        assert!(text.ends_with(" · best 2.5 rad"), "{text}");
        let (fraction, _) = progress_text(&timed, second, snapshot(100, None));
        assert_eq!(fraction, 0.05, "no path yet: the clock does not stop it");

        let done = ProgressSnapshot {
            searched: true,
            ..snapshot(2000, None)
        };
        assert_eq!(progress_text(&config, second, done).0, 1.0);
    }
}
