//! The armviz window: eframe with the wgpu renderer. The 3D view is an egui-wgpu paint
//! callback drawing with `crate::render`; planning runs on worker threads; the panels edit the
//! scene, replay the search and the trajectory, and jog the arm.

mod clock;
mod files;
mod history;
mod jog;
mod panels;
mod replay;
mod state;
mod status;
mod viewport;
mod worker;

#[cfg(test)]
mod tests;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use egui::{
    CentralPanel, CollapsingHeader, Key, KeyboardShortcut, Modifiers, Panel, Rect, ScrollArea, Ui,
    ViewportCommand,
};

use panels::planner::{self, Live};
use panels::{
    bench::BenchPanel, cspace::CSpacePanel, film::FilmExport, ik::IkPanel, jog::Pendant,
    plots::Plots, robot::RobotEditor,
};
use replay::{Mode, Replay};
use state::Model;
use status::{Message, Tone};
use viewport::Viewport;
use worker::{Job, Worker};

use crate::render::{Frame, OrbitCamera};
use crate::scene::Scene;
use crate::view::{EndGhosts, SceneView, TreeDisplay, build_frame, default_camera};

/// What `run` prints when there is no display to open a window on.
pub const NO_DISPLAY: &str =
    "no display: set DISPLAY or WAYLAND_DISPLAY, or render headless with `armviz snapshot`";

/// Width of the buttons over the 3D view's top right corner, points.
const VIEW_BUTTONS_WIDTH: f32 = 240.0;

/// How often the window shows a running search's progress.
const PROGRESS_EVERY: Duration = Duration::from_millis(50);

/// How often unsaved changes are written to the autosave file.
const AUTOSAVE_EVERY: Duration = Duration::from_secs(30);

/// The longest frame gap the replay follows, seconds: a longer one (the window was hidden, the
/// machine slept) is a pause, not a jump to the end.
const MAX_REPLAY_STEP: f32 = 1.0;

/// Opens the window on `scene` (read from `path`, if any). Without a path (the built-in seed)
/// the scene is planned at once so the tree grows and the arm moves within seconds.
pub fn run(scene: Scene, path: Option<PathBuf>) -> Result<(), String> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"]
        .iter()
        .any(|key| std::env::var_os(key).is_some_and(|v| !v.is_empty()));
    if !has_display {
        return Err(NO_DISPLAY.to_string());
    }
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_title(format!("armviz — {}", scene.name))
            .with_app_id("armviz")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([960.0, 600.0]),
        ..Default::default()
    };
    let startup = Startup {
        autosave: files::default_autosave_path(),
        plan_now: path.is_none(),
    };
    eframe::run_native(
        "armviz",
        options,
        Box::new(move |cc| Ok(Box::new(ArmvizApp::with_startup(cc, scene, path, startup)))),
    )
    .map_err(|e| {
        let text = e.to_string().replace('\n', " ");
        if text.contains("DISPLAY") {
            NO_DISPLAY.to_string()
        } else {
            format!("cannot open the window: {text}")
        }
    })
}

/// What happens when the window opens besides showing the scene.
struct Startup {
    /// Where unsaved changes are kept; `None` turns autosave (and recovery) off.
    autosave: Option<PathBuf>,
    /// Plan the scene straight away.
    plan_now: bool,
}

/// What is waiting for an answer about unsaved changes.
#[derive(Debug, Clone, PartialEq)]
enum Discard {
    Quit,
    /// Open this file.
    Open(PathBuf),
    /// Start over on the built-in scene.
    New,
}

pub struct ArmvizApp {
    model: Model,
    worker: Worker,
    replay: Replay,
    viewport: Viewport,
    robot_editor: RobotEditor,
    pendant: Pendant,
    cspace: CSpacePanel,
    ik: IkPanel,
    tree_display: TreeDisplay,
    film: FilmExport,
    bench: BenchPanel,
    plots: Plots,
    live: Live,
    /// The path field of the file bar.
    path_text: String,
    /// The outcome of the last action other than planning.
    notice: Option<Message>,
    /// What became of the last plan request when it brought no plan (cancelled, no thread).
    plan_note: Option<Message>,
    /// Plan requests so far, numbering them.
    plans_requested: u64,
    autosave: Option<PathBuf>,
    autosaved: (Instant, u64),
    /// An autosave newer than the opened file, offered for recovery.
    recover: Option<PathBuf>,
    /// Asking whether to drop unsaved changes, and for what.
    confirm: Option<Discard>,
    /// Asking whether a save or an export may replace the file that is there.
    overwrite: Option<(panels::files::Replacing, PathBuf)>,
    quit_confirmed: bool,
    /// False when eframe gave no wgpu render state (the 3D view then says so).
    has_gpu: bool,
    title: String,
    /// Fit the view in the next frame (its size is known only then).
    fit_pending: bool,
    clock: clock::FrameClock,
    help_open: bool,
}

impl ArmvizApp {
    fn with_startup(
        cc: &eframe::CreationContext,
        scene: Scene,
        path: Option<PathBuf>,
        startup: Startup,
    ) -> Self {
        let has_gpu = match &cc.wgpu_render_state {
            Some(render_state) => {
                viewport::install(render_state);
                true
            }
            None => false,
        };
        let path_text = match &path {
            Some(p) => p.display().to_string(),
            None => format!("{}.toml", scene.name),
        };
        let recover = startup
            .autosave
            .clone()
            .filter(|a| files::autosave_is_newer(a, path.as_deref()));
        // A scene opened from a file is framed, as Open frames it; the seed's own view is
        // the default camera's.
        let fit_pending = path.is_some();
        let model = Model::new(scene, path);
        let mut app = Self {
            worker: Worker::new(cc.egui_ctx.clone()),
            replay: Replay::default(),
            // A little further back than the snapshot camera: the viewport between the panels is
            // narrower than a snapshot's 4:3.
            viewport: Viewport::new(OrbitCamera {
                distance: 2.5,
                ..default_camera()
            }),
            robot_editor: RobotEditor::new(&model),
            pendant: Pendant::default(),
            cspace: CSpacePanel::default(),
            ik: IkPanel::default(),
            tree_display: TreeDisplay::default(),
            film: FilmExport::default(),
            bench: BenchPanel::default(),
            plots: Plots {
                quantity: panels::plots::Quantity::Position,
            },
            live: Live {
                enabled: false,
                last_ms: None,
            },
            path_text,
            notice: None,
            plan_note: None,
            plans_requested: 0,
            autosave: startup.autosave,
            autosaved: (Instant::now(), model.revision),
            recover,
            confirm: None,
            overwrite: None,
            quit_confirmed: false,
            has_gpu,
            title: String::new(),
            fit_pending,
            clock: clock::FrameClock::default(),
            help_open: false,
            model,
        };
        if !has_gpu {
            app.error("no wgpu renderer: the 3D view is off");
        }
        if startup.plan_now {
            app.plan();
        }
        app
    }

    fn info(&mut self, text: impl Into<String>) {
        self.notice = Some(Message::new(text, Tone::Plain));
    }

    fn error(&mut self, text: impl Into<String>) {
        self.notice = Some(Message::new(text, Tone::Bad));
    }

    /// The status bar's line about planning.
    fn plan_status(&self) -> Option<Message> {
        status::plan_line(
            self.worker.busy(),
            self.worker.progress(),
            self.plan_note.as_ref(),
            self.model.plan.as_ref(),
            self.model.plan_outdated(),
        )
    }

    /// Plans a copy of the scene on a worker thread.
    fn plan(&mut self) {
        self.request_plan(false);
    }

    fn request_plan(&mut self, live: bool) {
        self.plans_requested += 1;
        let job = Job {
            scene: self.model.scene.clone(),
            number: self.plans_requested,
            revision: self.model.revision,
            live,
        };
        self.plan_note = self
            .worker
            .request(job)
            .err()
            .map(|e| Message::new(e, Tone::Bad));
    }

    fn cancel_plan(&mut self) {
        self.worker.cancel();
        self.plan_note = Some(Message::new(
            format!(
                "{} cancelled",
                status::plan_name(self.plans_requested, false)
            ),
            Tone::Plain,
        ));
    }

    /// While an obstacle is dragged: replan if the last live plan fitted the budget, and
    /// always once the drag ends.
    fn live_replan(&mut self, released: bool) {
        let fits = self
            .live
            .last_ms
            .is_none_or(|ms| ms <= status::LIVE_BUDGET_MS);
        if self.live.enabled && (released || fits) {
            self.request_plan(true);
        }
    }

    fn receive_plan(&mut self) {
        let Some(view) = self.worker.poll() else {
            return;
        };
        self.plan_note = None;
        if view.live {
            self.live.last_ms = Some(view.elapsed_ms);
            if view.planned().is_some() && self.replay.mode != Mode::Trajectory {
                self.replay.start_trajectory();
            }
        } else {
            let iterations = view.log().map_or(0, |l| l.iterations());
            if iterations > 0 {
                self.replay.start_tree(iterations);
            } else {
                // Nothing to replay: show the arm where the pendant has it.
                self.replay = Replay::default();
            }
        }
        self.model.plan = Some(view);
    }

    /// Moves the replay on by the time since the last frame, so its speed holds at any frame
    /// rate (egui's `stable_dt` is that time while frames are requested back to back).
    fn animate(&mut self, ctx: &egui::Context) {
        let dt = f64::from(ctx.input(|i| i.stable_dt).min(MAX_REPLAY_STEP));
        let plan = self.model.plan.as_ref();
        let iterations = plan.and_then(|p| p.log()).map_or(0, |l| l.iterations());
        let duration = plan.and_then(|p| p.duration());
        if self.replay.advance(dt, iterations, duration) {
            ctx.request_repaint();
        }
    }

    fn autosave_tick(&mut self, ctx: &egui::Context) {
        let Some(path) = &self.autosave else {
            return;
        };
        if !self.model.is_dirty() || self.autosaved.1 == self.model.revision {
            return;
        }
        let due = self.autosaved.0.elapsed();
        if due < AUTOSAVE_EVERY {
            ctx.request_repaint_after(AUTOSAVE_EVERY - due);
            return;
        }
        let result = files::save_scene(&self.model.scene, path);
        self.autosaved = (Instant::now(), self.model.revision);
        if let Err(e) = result {
            self.error(format!("autosave failed: {e}"));
        }
    }

    /// Puts another scene in the window (open, recover): a plan still running is for the old
    /// one, and so is the replay.
    fn replace_scene(&mut self, scene: Scene, path: Option<PathBuf>, dirty: bool) {
        self.worker.cancel();
        self.model.replace(scene, path, dirty);
        self.replay = Default::default();
        self.live.last_ms = None;
        self.plan_note = None;
        self.fit_pending = true;
    }

    /// Carries out `discard` now, or asks first when the scene has unsaved changes.
    fn unless_unsaved(&mut self, discard: Discard, ctx: &egui::Context) {
        if self.model.is_dirty() && !(discard == Discard::Quit && self.quit_confirmed) {
            self.confirm = Some(discard);
        } else {
            self.discard(discard, ctx);
        }
    }

    /// Drops the scene's unsaved changes for `discard`.
    fn discard(&mut self, discard: Discard, ctx: &egui::Context) {
        match discard {
            Discard::Quit => {
                self.quit_confirmed = true;
                self.drop_autosave();
                ctx.send_viewport_cmd(ViewportCommand::Close);
            }
            Discard::Open(path) => panels::files::open_now(self, &path),
            Discard::New => panels::files::new_now(self),
        }
    }

    /// A modal dialog is up: the keys of the window wait.
    fn modal_open(&self) -> bool {
        self.confirm.is_some() || self.recover.is_some() || self.overwrite.is_some()
    }

    fn undo(&mut self) {
        if !self.model.undo() {
            self.info("nothing to undo");
        }
    }

    fn redo(&mut self) {
        if !self.model.redo() {
            self.info("nothing to redo");
        }
    }

    /// The window's keys. Those a text field uses itself (undo, Delete) wait while one is
    /// being typed into.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        if self.modal_open() {
            return;
        }
        let shortcut = |modifiers, key| {
            ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(modifiers, key)))
        };
        if shortcut(Modifiers::COMMAND, Key::S) {
            panels::files::save(self);
        }
        if shortcut(Modifiers::COMMAND, Key::O) {
            panels::files::open(self, ctx);
        }
        if shortcut(Modifiers::NONE, Key::F1) {
            self.help_open = !self.help_open;
        }
        if ctx.text_edit_focused() {
            return;
        }
        // Ctrl+Shift+Z first: Ctrl+Z alone would match it too (shift is ignored).
        if shortcut(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
            || shortcut(Modifiers::COMMAND, Key::Y)
        {
            self.redo();
        } else if shortcut(Modifiers::COMMAND, Key::Z) {
            self.undo();
        }
        if shortcut(Modifiers::NONE, Key::Delete) {
            self.model.remove_selected();
        }
        if shortcut(Modifiers::NONE, Key::F) || shortcut(Modifiers::NONE, Key::Home) {
            self.fit_pending = true;
        }
    }

    /// Removes the autosave: the session ended cleanly or the user discarded it.
    fn drop_autosave(&self) {
        if let Some(path) = &self.autosave {
            // Absent already is fine; anything else only means a stale recovery offer later.
            let _ = std::fs::remove_file(path);
        }
    }

    fn update_title(&mut self, ctx: &egui::Context) {
        let name = match &self.model.path {
            Some(p) => p.display().to_string(),
            None => self.model.scene.name.clone(),
        };
        let dirty = if self.model.is_dirty() { " •" } else { "" };
        let title = format!("armviz — {name}{dirty}");
        if title != self.title {
            ctx.send_viewport_cmd(ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// The frame the viewport shows for the current replay moment.
    fn scene_frame(&self) -> Frame {
        let timeline = self
            .model
            .plan
            .as_ref()
            .map(|p| p.timeline())
            .unwrap_or_default();
        let shown = timeline.show(self.replay.moment(), &self.model.q);
        let mut frame = build_frame(&SceneView {
            selected_obstacle: self.model.selected,
            tree_display: self.tree_display,
            ..shown.in_scene(&self.model.scene, &self.model.world, self.viewport.camera)
        });
        frame.cylinders.extend(self.ik.ghosts(&self.model));
        if let Some(plan) = &self.model.plan
            && self.ik.replay_ghosts
            && self.replay.mode != Mode::Pose
        {
            let ends = EndGhosts {
                start: &plan.scene.start,
                goal: plan.goal.as_deref(),
            };
            frame.cylinders.extend(ends.cylinders(&self.model.world));
        }
        frame
    }

    /// Frames the arm (at the pendant's pose, the start and the pose shown) and the obstacles
    /// in a viewport of `size` points.
    fn fit_view(&mut self, size: egui::Vec2) {
        let timeline = self
            .model
            .plan
            .as_ref()
            .map(|p| p.timeline())
            .unwrap_or_default();
        let shown = timeline.show(self.replay.moment(), &self.model.q).q;
        let poses: [&[f64]; 3] = [&shown, &self.model.q, &self.model.scene.start];
        let (center, balls) = viewport::framed(&self.model, &poses);
        self.viewport.fit(center, &balls, size);
    }

    fn viewport_ui(&mut self, ui: &mut Ui) {
        let (rect, interaction) = self.viewport.interact(ui, &mut self.model);
        if interaction.moved || interaction.released {
            self.live_replan(interaction.released);
        }
        if let Some(ray) = interaction.missed_click
            && self.ik.draws_ghosts()
        {
            self.ik.refresh(&self.model);
            if let Some(k) = self.ik.ghost_under(&self.model, ray)
                && let Some(message) = self.ik.click_ghost(&mut self.model, k)
            {
                self.notice = Some(message);
            }
        }
        if std::mem::take(&mut self.fit_pending) || interaction.fit {
            self.fit_view(rect.size());
        }
        if self.has_gpu {
            // Edits made in the panels this frame show in the ghosts at once.
            if self.ik.draws_ghosts() {
                self.ik.refresh(&self.model);
            }
            let frame = self.scene_frame();
            self.viewport.paint(ui, rect, frame);
        }
        let caption = panels::replay::caption(&self.replay, self.model.plan.as_ref());
        let caption = if self.has_gpu {
            caption
        } else {
            format!("{caption} · no 3D view (no wgpu renderer)")
        };
        // The view's buttons take the top right corner; the caption the rest of the line.
        let buttons = Rect::from_min_max(
            egui::pos2(rect.right() - VIEW_BUTTONS_WIDTH - 10.0, rect.top() + 6.0),
            egui::pos2(rect.right() - 10.0, rect.top() + 30.0),
        );
        let header = Rect::from_min_max(
            rect.left_top() + egui::vec2(10.0, 8.0),
            egui::pos2(buttons.left() - 8.0, rect.top() + 28.0),
        );
        // A label rather than painted text, so assistive technology (and tests) read it.
        let text = egui::RichText::new(caption)
            .size(14.0)
            .color(egui::Color32::from_gray(220));
        let place = egui::UiBuilder::new()
            .max_rect(header)
            .layout(egui::Layout::left_to_right(egui::Align::Min));
        ui.scope_builder(place, |ui| {
            ui.add(egui::Label::new(text).selectable(false).truncate())
        });
        let place = egui::UiBuilder::new()
            .max_rect(buttons)
            .layout(egui::Layout::right_to_left(egui::Align::Center));
        ui.scope_builder(place, |ui| self.view_buttons(ui));
        if self.clock.shown {
            let line = Rect::from_min_size(
                egui::pos2(buttons.left(), buttons.bottom() + 2.0),
                egui::vec2(VIEW_BUTTONS_WIDTH, 18.0),
            );
            let text = egui::RichText::new(self.clock.readout())
                .size(12.0)
                .monospace()
                .color(egui::Color32::from_gray(200));
            let place = egui::UiBuilder::new()
                .max_rect(line)
                .layout(egui::Layout::right_to_left(egui::Align::Min));
            ui.scope_builder(place, |ui| {
                ui.add(egui::Label::new(text).selectable(false).truncate())
                    .on_hover_text("the mean time between the last 30 frames")
            });
        }
    }

    /// Fit, the frame-time readout and help, over the 3D view's top right corner.
    fn view_buttons(&mut self, ui: &mut Ui) {
        if ui
            .button("Help")
            .on_hover_text("mouse and keys (F1)")
            .clicked()
        {
            self.help_open = !self.help_open;
        }
        ui.toggle_value(&mut self.clock.shown, "Frame time")
            .on_hover_text("show milliseconds per frame and frames per second");
        if ui
            .button("Fit")
            .on_hover_text("frame the arm and the obstacles (F, Home, double-click)")
            .accessible_name("Fit view")
            .clicked()
        {
            self.fit_pending = true;
        }
    }

    fn scene_panel(&mut self, ui: &mut Ui) {
        ScrollArea::vertical().show(ui, |ui| {
            CollapsingHeader::new("Robot")
                .default_open(false)
                .show(ui, |ui| {
                    self.robot_editor.show(ui, &mut self.model);
                });
            CollapsingHeader::new("Obstacles")
                .default_open(true)
                .show(ui, |ui| {
                    panels::obstacles::show(ui, &mut self.model);
                });
            self.ik.forget_hover();
            CollapsingHeader::new("IK solutions")
                .default_open(false)
                .show(ui, |ui| {
                    self.ik.show(ui, &mut self.model);
                });
            CollapsingHeader::new("Planner")
                .default_open(true)
                .show(ui, |ui| {
                    let (busy, progress) = (self.worker.busy(), self.worker.progress());
                    match planner::show(ui, &mut self.model, busy, progress, &mut self.live) {
                        Some(planner::Action::Plan) => self.plan(),
                        Some(planner::Action::Cancel) => self.cancel_plan(),
                        None => {}
                    }
                });
            CollapsingHeader::new("Trajectory")
                .default_open(true)
                .show(ui, |ui| {
                    panels::trajectory::show(ui, &mut self.model);
                });
            CollapsingHeader::new("Bench")
                .default_open(false)
                .show(ui, |ui| self.bench.show(ui, &self.model));
        });
    }

    fn motion_panel(&mut self, ui: &mut Ui) {
        ScrollArea::vertical().show(ui, |ui| {
            CollapsingHeader::new("Replay")
                .default_open(true)
                .show(ui, |ui| {
                    panels::replay::show(ui, &mut self.replay, self.model.plan.as_ref());
                    ui.checkbox(&mut self.ik.replay_ghosts, "Start and goal ghosts")
                        .on_hover_text(
                            "while the tree or the trajectory replays, draw the plan's start \
                             (green) and goal (pink) as faint arms",
                        );
                });
            CollapsingHeader::new("Jog")
                .default_open(true)
                .show(ui, |ui| {
                    self.pendant.show(ui, &mut self.model, &mut self.replay);
                });
            CollapsingHeader::new("Tree display")
                .default_open(false)
                .show(ui, |ui| {
                    let iterations = self
                        .model
                        .plan
                        .as_ref()
                        .and_then(|p| p.log())
                        .map(|log| log.iterations());
                    panels::tree_display::show(ui, &mut self.tree_display, iterations)
                });
            CollapsingHeader::new("C-space")
                .default_open(false)
                .show(ui, |ui| {
                    self.cspace.show(ui, &mut self.model, &mut self.replay);
                });
            CollapsingHeader::new("Film")
                .default_open(false)
                .show(ui, |ui| {
                    let path = panels::files::export_path(self, "gif");
                    let ghosts = self.ik.replay_ghosts;
                    match self.film.show(ui, self.model.plan.as_ref(), path, ghosts) {
                        Some(Ok(text)) => self.info(text),
                        Some(Err(text)) => self.error(text),
                        None => {}
                    }
                });
        });
    }
}

/// The widget whose edits are one undo step: the one being dragged, or the text field being
/// typed into.
fn gesture(ctx: &egui::Context) -> Option<history::Gesture> {
    let id = ctx.dragged_id().or_else(|| {
        ctx.text_edit_focused()
            .then(|| ctx.memory(|m| m.focused()))
            .flatten()
    })?;
    Some(id.value())
}

impl eframe::App for ArmvizApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.clock
            .tick(ctx.input(|i| i.unstable_dt), frame.info().cpu_usage);
        if self.clock.shown {
            ctx.request_repaint();
        }
        self.receive_plan();
        if self.worker.busy().is_some() {
            // The search's counters move on without input events.
            ctx.request_repaint_after(PROGRESS_EVERY);
        }
        self.animate(&ctx);
        self.autosave_tick(&ctx);
        if ctx.input(|i| i.viewport().close_requested())
            && self.model.is_dirty()
            && !self.quit_confirmed
        {
            ctx.send_viewport_cmd(ViewportCommand::CancelClose);
            self.confirm = Some(Discard::Quit);
        }
        self.update_title(&ctx);
        self.shortcuts(&ctx);
        self.model.history.set_gesture(gesture(&ctx));

        Panel::top("file bar").show(ui, |ui| {
            panels::files::bar(ui, self, frame.wgpu_render_state())
        });
        Panel::bottom("status bar")
            .resizable(false)
            .exact_size(ui.spacing().interact_size.y + 8.0)
            .show(ui, |ui| panels::status::bar(ui, self));
        Panel::left("scene panel")
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| self.scene_panel(ui));
        Panel::right("motion panel")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| self.motion_panel(ui));
        Panel::bottom("plots")
            .resizable(true)
            .default_size(210.0)
            .show(ui, |ui| self.plots.show(ui, &self.model, &mut self.replay));
        CentralPanel::no_frame().show(ui, |ui| self.viewport_ui(ui));
        panels::help::show(&ctx, &mut self.help_open);
        panels::dialogs::show(&ctx, self, frame.wgpu_render_state());
        if self.fit_pending {
            // Asked for after the 3D view was laid out (its button, a dialog's Open): the
            // next frame fits, and nothing else may come to start it.
            ctx.request_repaint();
        }
    }

    fn on_exit(&mut self) {
        if !self.model.is_dirty() {
            self.drop_autosave();
        }
    }
}
