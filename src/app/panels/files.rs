//! The file bar: one path field with New / Open / Save, undo and redo, and the exports.
//! Exports go next to the scene path with their own extension (seed.toml → seed.csv). A save
//! to a file other than the scene's own, and every export, ask before they replace a file;
//! the status names files by their full path.

use std::path::{Path, PathBuf};

use egui::{RichText, TextEdit, Ui};

use crate::app::state::PlanView;
use crate::app::{ArmvizApp, Discard, files, viewport};
use crate::scene::{Planned, builtin_scene, plan_json};

/// The built-in scene New starts from.
const NEW_SCENE: &str = "seed";

pub fn bar(ui: &mut Ui, app: &mut ArmvizApp, render_state: Option<&egui_wgpu::RenderState>) {
    ui.horizontal(|ui| {
        ui.label(RichText::new("armviz").strong());
        ui.separator();
        let label = ui.label("Path");
        ui.add(TextEdit::singleline(&mut app.path_text).desired_width(260.0))
            .labelled_by(label.id);
        if ui
            .button("New")
            .on_hover_text("start over on the built-in scene")
            .clicked()
        {
            app.unless_unsaved(Discard::New, ui.ctx());
        }
        if ui
            .button("Open")
            .on_hover_text("open the file in the path field (Ctrl+O)")
            .clicked()
        {
            open(app, ui.ctx());
        }
        if ui
            .button("Save")
            .on_hover_text("save to the path field (Ctrl+S)")
            .clicked()
        {
            save(app);
        }
        ui.separator();
        let history = &app.model.history;
        let (can_undo, can_redo) = (history.can_undo(), history.can_redo());
        let steps = history.undo_depth();
        if ui
            .add_enabled(can_undo, egui::Button::new("Undo"))
            .on_hover_text(format!(
                "take back the last edit (Ctrl+Z); {steps} step(s) to go back"
            ))
            .clicked()
        {
            app.undo();
        }
        if ui
            .add_enabled(can_redo, egui::Button::new("Redo"))
            .on_hover_text("redo the edit taken back (Ctrl+Shift+Z)")
            .clicked()
        {
            app.redo();
        }
        ui.separator();
        ui.label("Export");
        for export in Export::ALL {
            let (text, hint, name) = export.button();
            if ui
                .button(text)
                .on_hover_text(hint)
                .accessible_name(name)
                .clicked()
            {
                ask_or_export(app, export, render_state);
            }
        }
    });
}

/// What the export buttons write, next to the scene path with their own extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Export {
    Csv,
    Json,
    Png,
}

impl Export {
    const ALL: [Export; 3] = [Export::Csv, Export::Json, Export::Png];

    /// The button's text, its tooltip and its accessible name.
    fn button(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Export::Csv => ("CSV", "trajectory: t, q, qd, qdd", "Export CSV"),
            Export::Json => (
                "JSON",
                "the plan, as `armviz plan` writes it",
                "Export JSON",
            ),
            Export::Png => ("PNG", "the 3D view as shown", "Save PNG"),
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Export::Csv => "csv",
            Export::Json => "json",
            Export::Png => "png",
        }
    }
}

/// A write that asks before it replaces a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Replacing {
    /// Saving the scene to a file that is not the one it came from.
    Scene,
    Export(Export),
}

/// Carries out a write the user agreed may replace `path`.
pub fn replace(
    app: &mut ArmvizApp,
    what: Replacing,
    path: &Path,
    render_state: Option<&egui_wgpu::RenderState>,
) {
    match what {
        Replacing::Scene => {
            save_to(app, path);
        }
        Replacing::Export(export) => write_export(app, export, path, render_state),
    }
}

/// Exports now, or asks first when the file exists already.
fn ask_or_export(
    app: &mut ArmvizApp,
    export: Export,
    render_state: Option<&egui_wgpu::RenderState>,
) {
    if export != Export::Png
        && let Err(e) = last_plan(app)
    {
        app.error(e);
        return;
    }
    match export_path(app, export.extension()) {
        Ok(path) if path.exists() => app.overwrite = Some((Replacing::Export(export), path)),
        Ok(path) => write_export(app, export, &path, render_state),
        Err(e) => app.error(e),
    }
}

/// Writes `export` to `path`, replacing what is there.
pub fn write_export(
    app: &mut ArmvizApp,
    export: Export,
    path: &Path,
    render_state: Option<&egui_wgpu::RenderState>,
) {
    match export {
        Export::Csv => export_csv(app, path),
        Export::Json => export_json(app, path),
        Export::Png => save_png(app, path, render_state),
    }
}

pub fn scene_path(app: &ArmvizApp) -> Result<PathBuf, String> {
    let text = app.path_text.trim();
    if text.is_empty() {
        return Err("type a file path first".into());
    }
    Ok(PathBuf::from(text))
}

/// The path field with `extension` in place of its own.
pub fn export_path(app: &ArmvizApp, extension: &str) -> Result<PathBuf, String> {
    Ok(scene_path(app)?.with_extension(extension))
}

fn report(app: &mut ArmvizApp, result: Result<String, String>) -> bool {
    match result {
        Ok(text) => {
            app.info(text);
            true
        }
        Err(text) => {
            app.error(text);
            false
        }
    }
}

/// Opens the file in the path field, asking first when there are unsaved changes.
pub fn open(app: &mut ArmvizApp, ctx: &egui::Context) {
    match scene_path(app) {
        Ok(path) => app.unless_unsaved(Discard::Open(path), ctx),
        Err(e) => app.error(e),
    }
}

/// Opens `path` (a file, or a built-in scene's name), dropping the scene shown.
pub fn open_now(app: &mut ArmvizApp, path: &Path) {
    let result = files::open_scene(path).map(|scene| {
        let name = scene.name.clone();
        app.replace_scene(scene, path.exists().then(|| path.to_path_buf()), false);
        let shown = if path.exists() {
            files::full(path)
        } else {
            path.display().to_string()
        };
        format!("opened {shown} (scene `{name}`)")
    });
    report(app, result);
}

/// Starts over on the built-in scene, dropping the scene shown.
pub fn new_now(app: &mut ArmvizApp) {
    let scene = builtin_scene(NEW_SCENE).expect("the new scene is built in");
    app.path_text = format!("{}.toml", scene.name);
    app.replace_scene(scene, None, false);
    app.info(format!("new scene from the built-in `{NEW_SCENE}`"));
}

/// Saves to the path field, asking first when that is an existing file other than the
/// scene's own.
pub fn save(app: &mut ArmvizApp) {
    match scene_path(app) {
        Ok(path) if path.exists() && !is_own_file(app, &path) => {
            app.overwrite = Some((Replacing::Scene, path));
        }
        Ok(path) => {
            save_to(app, &path);
        }
        Err(e) => {
            report(app, Err(e));
        }
    }
}

/// Whether `path` is the file the scene came from or was last saved to.
fn is_own_file(app: &ArmvizApp, path: &Path) -> bool {
    app.model.path.as_deref().is_some_and(|own| {
        own == path || matches!((own.canonicalize(), path.canonicalize()), (Ok(a), Ok(b)) if a == b)
    })
}

/// Saves to `path`, which becomes the scene's file; true on success.
pub fn save_to(app: &mut ArmvizApp, path: &Path) -> bool {
    let result = files::save_scene(&app.model.scene, path).map(|()| {
        app.model.mark_saved(path.to_path_buf());
        app.drop_autosave();
        format!("saved {}", files::full(path))
    });
    report(app, result)
}

/// The last plan and its result, or why there is none to export.
fn last_plan(app: &ArmvizApp) -> Result<(&PlanView, &Planned), String> {
    let view = app
        .model
        .plan
        .as_ref()
        .ok_or("plan first: there is no plan")?;
    let planned = view.planned().ok_or("plan first: the last plan failed")?;
    Ok((view, planned))
}

fn export_csv(app: &mut ArmvizApp, path: &Path) {
    let result = last_plan(app).and_then(|(view, planned)| {
        // Like the JSON, the CSV describes the scene as planned.
        let csv = files::trajectory_csv(planned, view.scene.trajectory.dt)?;
        files::write_atomically(path, csv.as_bytes())?;
        Ok(format!("wrote {}", files::full(path)))
    });
    report(app, result);
}

fn export_json(app: &mut ArmvizApp, path: &Path) {
    let result = last_plan(app).and_then(|(view, planned)| {
        let json = plan_json(&view.scene, planned, true).map_err(|e| format!("trajectory: {e}"))?;
        files::write_atomically(path, (json + "\n").as_bytes())?;
        Ok(format!("wrote {}", files::full(path)))
    });
    report(app, result);
}

fn save_png(app: &mut ArmvizApp, path: &Path, render_state: Option<&egui_wgpu::RenderState>) {
    let result = (|| -> Result<String, String> {
        let render_state = render_state.ok_or("no wgpu renderer: nothing to save")?;
        let image = viewport::read_back(render_state)?;
        image
            .save(path)
            .map_err(|e| format!("{}: cannot write: {e}", files::full(path)))?;
        Ok(format!(
            "wrote {} ({}×{})",
            files::full(path),
            image.width(),
            image.height()
        ))
    })();
    report(app, result);
}
