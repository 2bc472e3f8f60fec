//! Export GIF: the plan's replay filmed on a background thread (its own headless renderer),
//! its progress shown, written to the path field's name with `.gif`.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::time::Duration;

use egui::{DragValue, ProgressBar, Ui};

use crate::app::files::write_atomically;
use crate::app::state::PlanView;
use crate::render::Headless;
use crate::view::{EndGhosts, Film, Play, Timeline};

/// The window's films: the size of `armviz film`'s default, at its frame rate.
const WIDTH: u32 = 480;
const HEIGHT: u32 = 360;
const FPS: f64 = 12.0;
const MAX_FRAMES: usize = 240;

/// A film being made.
struct Running {
    path: PathBuf,
    frames: Arc<AtomicUsize>,
    total: usize,
    result: Receiver<Result<Vec<u8>, String>>,
}

pub struct FilmExport {
    play: Play,
    frames: usize,
    running: Option<Running>,
}

impl Default for FilmExport {
    fn default() -> Self {
        Self {
            play: Play::Trajectory,
            frames: 48,
            running: None,
        }
    }
}

impl FilmExport {
    /// The panel; returns what became of a finished export (`Err`: why it failed), for the
    /// status bar. `path` is where the film goes, or why there is nowhere; `ghosts`: with the
    /// start and goal ghosts, as the replay shows them.
    pub fn show(
        &mut self,
        ui: &mut Ui,
        plan: Option<&PlanView>,
        path: Result<PathBuf, String>,
        ghosts: bool,
    ) -> Option<Result<String, String>> {
        ui.horizontal(|ui| {
            ui.radio_value(&mut self.play, Play::Trajectory, "Trajectory");
            ui.radio_value(&mut self.play, Play::Tree, "Tree growth");
        });
        ui.horizontal(|ui| {
            let label = ui.label("Frames");
            ui.add(DragValue::new(&mut self.frames).range(2..=MAX_FRAMES))
                .labelled_by(label.id);
            ui.label(format!("{WIDTH}x{HEIGHT}, {FPS} fps"));
        });
        let finished = self.poll();
        match &self.running {
            Some(running) => {
                let done = running.frames.load(Ordering::Relaxed);
                ui.add(
                    ProgressBar::new(done as f32 / running.total as f32)
                        .text(format!("frame {done} of {}", running.total)),
                );
                // The thread wakes the window per frame; this covers a lost wake-up.
                ui.ctx().request_repaint_after(Duration::from_millis(200));
            }
            None => {
                let planned = plan.filter(|p| p.planned().is_some());
                let button = ui.add_enabled(planned.is_some(), egui::Button::new("Export GIF"));
                let button = button
                    .on_hover_text("film the replay to the path field's name with .gif")
                    .on_disabled_hover_text("plan first: a film replays a plan");
                if button.clicked()
                    && let Some(plan) = planned
                {
                    match path {
                        Ok(path) => self.start(ui.ctx(), plan, path, ghosts),
                        Err(e) => return Some(Err(e)),
                    }
                }
            }
        }
        finished
    }

    fn start(&mut self, ctx: &egui::Context, plan: &PlanView, path: PathBuf, ghosts: bool) {
        let Some(planned) = plan.planned() else {
            return;
        };
        let (scene, planned, traces) = (plan.scene.clone(), planned.clone(), plan.traces.clone());
        let film = Film {
            play: self.play,
            frames: self.frames,
            width: WIDTH,
            height: HEIGHT,
            fps: FPS,
        };
        let frames = Arc::new(AtomicUsize::new(0));
        let (sender, result) = mpsc::channel();
        let (ctx, counter) = (ctx.clone(), frames.clone());
        let spawned = std::thread::Builder::new()
            .name("armviz film".into())
            .spawn(move || {
                let timeline =
                    Timeline::new(Some(&planned.search.log), Some(&planned.smoothed), &traces);
                let gif = Headless::new()
                    .map_err(|e| e.to_string())
                    .and_then(|mut headless| {
                        let ends = ghosts.then_some(EndGhosts {
                            start: &scene.start,
                            goal: Some(&planned.goal),
                        });
                        film.gif(&mut headless, &scene, &timeline, ends, |done, _| {
                            counter.store(done, Ordering::Relaxed);
                            ctx.request_repaint();
                        })
                        .map_err(|e| e.to_string())
                    });
                // The window may have closed meanwhile: nobody to tell.
                let _ = sender.send(gif);
                ctx.request_repaint();
            });
        if spawned.is_ok() {
            self.running = Some(Running {
                path,
                frames,
                total: self.frames,
                result,
            });
        }
    }

    /// Writes a finished film; what became of it.
    fn poll(&mut self) -> Option<Result<String, String>> {
        let running = self.running.as_ref()?;
        let gif = match running.result.try_recv() {
            Ok(gif) => gif,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => Err("the film thread stopped".to_string()),
        };
        let running = self.running.take()?;
        let shown = running.path.display();
        Some(
            gif.and_then(|bytes| write_atomically(&running.path, &bytes))
                .map(|()| format!("wrote {shown} ({} frames)", running.total))
                .map_err(|e| format!("film {shown}: {e}")),
        )
    }
}
