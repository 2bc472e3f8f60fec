//! Bench: the chosen planners on the scene as it is now, over seeds 1..=N on a background
//! thread, as `armviz bench` runs them; box plots of search time (log scale) and path length
//! per planner, with the success rates.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::time::Duration;

use egui::{Color32, DragValue, Grid, ProgressBar, Ui};
use egui_plot::{BoxElem, BoxPlot, BoxSpread, GridMark, Plot};

use super::{ERROR_COLOR, WARN_COLOR};
use crate::app::state::Model;
use crate::names::fmt_num;
use crate::plan::Algorithm;
use crate::scene::Scene;
use crate::scene::bench::{BoxStats, PlannerRuns, percentile, run_query};
use crate::view::planner_colour;

const MAX_QUERIES: usize = 100;
const PLOT_HEIGHT: f32 = 150.0;
/// What a cancelled run leaves in place of its results (a warning, not an error).
const CANCELLED: &str = "bench cancelled";

/// A run in progress.
struct Running {
    /// The scene revision being measured.
    revision: u64,
    done: Arc<AtomicUsize>,
    total: usize,
    cancel: Arc<AtomicBool>,
    result: Receiver<Result<Vec<PlannerRuns>, String>>,
}

/// A finished run and the scene revision it measured.
struct Finished {
    revision: u64,
    runs: Vec<PlannerRuns>,
}

pub struct BenchPanel {
    queries: usize,
    /// Per planner of [`Algorithm::ALL`]: run it or not.
    chosen: [bool; 3],
    running: Option<Running>,
    finished: Option<Finished>,
    error: Option<String>,
}

impl Default for BenchPanel {
    fn default() -> Self {
        Self {
            queries: 10,
            // RRT* runs its whole iteration budget on every query (seconds on the seed).
            chosen: [true, true, false],
            running: None,
            finished: None,
            error: None,
        }
    }
}

impl BenchPanel {
    pub fn show(&mut self, ui: &mut Ui, model: &Model) {
        ui.horizontal(|ui| {
            for (chosen, algorithm) in self.chosen.iter_mut().zip(Algorithm::ALL) {
                let [r, g, b] = planner_colour(algorithm);
                let text = egui::RichText::new(algorithm.name()).color(Color32::from_rgb(r, g, b));
                ui.checkbox(chosen, text)
                    .on_hover_text(format!("run {}", algorithm.name()))
                    .accessible_name(format!("bench {}", algorithm.name()));
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("Queries");
            ui.add(DragValue::new(&mut self.queries).range(1..=MAX_QUERIES))
                .labelled_by(label.id)
                .on_hover_text("seeds 1..=N for each planner, one query at a time");
        });
        self.poll();
        match &self.running {
            Some(running) => {
                let done = running.done.load(Ordering::Relaxed);
                ui.horizontal(|ui| {
                    ui.add(
                        ProgressBar::new(done as f32 / running.total as f32)
                            .desired_width(200.0)
                            .text(format!("query {done} of {}", running.total)),
                    );
                    if ui.button("Cancel bench").clicked() {
                        running.cancel.store(true, Ordering::Relaxed);
                    }
                });
                // The thread wakes the window per query; this covers a lost wake-up.
                ui.ctx().request_repaint_after(Duration::from_millis(200));
            }
            None => {
                let any = self.chosen.iter().any(|&c| c);
                let run = ui
                    .add_enabled(any, egui::Button::new("Run bench"))
                    .on_hover_text("plan the scene as it is now with each chosen planner")
                    .on_disabled_hover_text("choose a planner");
                if run.clicked() {
                    self.start(ui.ctx(), model);
                }
            }
        }
        if let Some(error) = &self.error {
            let colour = if error == CANCELLED {
                WARN_COLOR
            } else {
                ERROR_COLOR
            };
            ui.colored_label(colour, error);
        }
        if let Some(finished) = &self.finished {
            if finished.revision != model.revision {
                ui.colored_label(WARN_COLOR, "the scene has changed since this run");
            }
            results(ui, &finished.runs);
        }
    }

    fn start(&mut self, ctx: &egui::Context, model: &Model) {
        let algorithms: Vec<Algorithm> = Algorithm::ALL
            .into_iter()
            .zip(self.chosen)
            .filter_map(|(a, chosen)| chosen.then_some(a))
            .collect();
        let (scene, revision, queries) = (model.scene.clone(), model.revision, self.queries);
        let done = Arc::new(AtomicUsize::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let (sender, result) = mpsc::channel();
        let (counter, stop, ctx) = (done.clone(), cancel.clone(), ctx.clone());
        let spawned = std::thread::Builder::new()
            .name("armviz bench".into())
            .spawn(move || {
                let runs = measure(&scene, &algorithms, queries, &stop, || {
                    counter.fetch_add(1, Ordering::Relaxed);
                    ctx.request_repaint();
                });
                // The window may have closed meanwhile: nobody to tell.
                let _ = sender.send(runs);
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => {
                self.error = None;
                self.running = Some(Running {
                    revision,
                    done,
                    total: queries * self.chosen.iter().filter(|&&c| c).count(),
                    cancel,
                    result,
                });
                self.finished = None;
            }
            Err(e) => self.error = Some(format!("cannot start the bench thread: {e}")),
        }
    }

    /// Takes a finished run's results.
    fn poll(&mut self) {
        let Some(running) = &self.running else {
            return;
        };
        let outcome = match running.result.try_recv() {
            Ok(outcome) => outcome,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => Err("the bench thread stopped".to_string()),
        };
        let revision = running.revision;
        self.running = None;
        match outcome {
            Ok(runs) => self.finished = Some(Finished { revision, runs }),
            Err(e) => self.error = Some(e),
        }
    }
}

/// Each planner's queries, seeds 1..=`queries`, one at a time; `tick` after each. Stops between
/// queries when `cancel` is set.
fn measure(
    scene: &Scene,
    algorithms: &[Algorithm],
    queries: usize,
    cancel: &AtomicBool,
    mut tick: impl FnMut(),
) -> Result<Vec<PlannerRuns>, String> {
    let goal = scene.goal_configuration().map_err(|f| f.describe(scene))?;
    let world = scene.collision_world();
    let mut runs = Vec::new();
    for &algorithm in algorithms {
        let mut outcomes = Vec::with_capacity(queries);
        for seed in 1..=queries as u64 {
            if cancel.load(Ordering::Relaxed) {
                return Err(CANCELLED.to_string());
            }
            outcomes.push(run_query(scene, &world, &goal, algorithm, seed));
            tick();
        }
        runs.push(PlannerRuns {
            scene: scene.name.clone(),
            planner: algorithm,
            queries: outcomes,
        });
    }
    Ok(runs)
}

/// The summary table and the two box plots.
fn results(ui: &mut Ui, runs: &[PlannerRuns]) {
    Grid::new("bench results").striped(true).show(ui, |ui| {
        for heading in ["planner", "solved", "median ms", "median path"] {
            ui.strong(heading);
        }
        ui.end_row();
        for run in runs {
            let [r, g, b] = planner_colour(run.planner);
            ui.colored_label(Color32::from_rgb(r, g, b), run.planner.name());
            ui.label(format!("{}/{}", run.solved(), run.queries.len()));
            ui.label(fmt_num(percentile(&mut run.times_ms(), 0.5), 3));
            let length = percentile(&mut run.path_lengths(), 0.5);
            ui.label(if length.is_nan() {
                "–".to_string()
            } else {
                format!("{} rad", fmt_num(length, 3))
            });
            ui.end_row();
        }
    });
    let names: Vec<&'static str> = runs.iter().map(|r| r.planner.name()).collect();
    box_plot(
        ui,
        "bench times",
        "search time, ms (log scale)",
        runs,
        &names,
        true,
    );
    box_plot(ui, "bench lengths", "path length, rad", runs, &names, false);
}

/// Ticks of a log10 axis at 1, 2 and 5 times each power of ten (the decades stronger).
fn log_marks(input: egui_plot::GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    for decade in lo.floor() as i64..=hi.ceil() as i64 {
        for (factor, step_size) in [(1.0f64, 1.0), (2.0, 0.3), (5.0, 0.3)] {
            let value = decade as f64 + factor.log10();
            if (lo..=hi).contains(&value) {
                marks.push(GridMark { value, step_size });
            }
        }
    }
    marks
}

/// One box per planner, at x = its place in `runs`; with `log`, of log10 of the values.
fn box_plot(
    ui: &mut Ui,
    id: &str,
    title: &str,
    runs: &[PlannerRuns],
    names: &[&'static str],
    log: bool,
) {
    let scale = |v: f64| if log { v.max(1e-6).log10() } else { v };
    ui.label(title);
    let names = names.to_vec();
    let y_ticks = move |v: f64| {
        if log {
            fmt_num(10f64.powf(v), 3)
        } else {
            fmt_num(v, 2)
        }
    };
    let mut plot = Plot::new(id)
        .height(PLOT_HEIGHT)
        .include_x(-0.6)
        .include_x(runs.len() as f64 - 0.4)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_zoom(false)
        .show_x(false)
        .x_grid_spacer(|input| {
            let (lo, hi) = input.bounds;
            (lo.ceil() as i64..=hi.floor() as i64)
                .map(|k| GridMark {
                    value: k as f64,
                    step_size: 1.0,
                })
                .collect()
        })
        .x_axis_formatter(move |mark, _| {
            let k = mark.value.round();
            if (mark.value - k).abs() < 1e-9 && k >= 0.0 {
                names
                    .get(k as usize)
                    .map_or(String::new(), |n| n.to_string())
            } else {
                String::new()
            }
        })
        .y_axis_formatter(move |mark, _| y_ticks(mark.value));
    if log {
        plot = plot.y_grid_spacer(log_marks);
    }
    plot.show(ui, |plot| {
        for (i, run) in runs.iter().enumerate() {
            let values = if log {
                run.times_ms()
            } else {
                run.path_lengths()
            };
            let Some(stats) = BoxStats::of(&values) else {
                continue;
            };
            let [r, g, b] = planner_colour(run.planner);
            let colour = Color32::from_rgb(r, g, b);
            let spread = BoxSpread::new(
                scale(stats.low_whisker),
                scale(stats.q1),
                scale(stats.median),
                scale(stats.q3),
                scale(stats.high_whisker),
            );
            let element = BoxElem::new(i as f64, spread)
                .name(run.planner.name())
                .box_width(0.5)
                .whisker_width(0.25);
            plot.add(BoxPlot::new(run.planner.name(), vec![element]).color(colour));
        }
    });
}
