//! The file bar: one path field with Open / Save and the exports, and the status line.
//! Exports go next to the scene path with their own extension (seed.toml → seed.csv).

use std::path::PathBuf;

use egui::{RichText, TextEdit, Ui};

use super::{ERROR_COLOR, WARN_COLOR};
use crate::app::state::PlanView;
use crate::app::{ArmvizApp, files, viewport};
use crate::scene::{Planned, plan_json};

pub fn bar(ui: &mut Ui, app: &mut ArmvizApp, render_state: Option<&egui_wgpu::RenderState>) {
    ui.horizontal(|ui| {
        ui.label(RichText::new("armviz").strong());
        ui.separator();
        let label = ui.label("Path");
        ui.add(TextEdit::singleline(&mut app.path_text).desired_width(260.0))
            .labelled_by(label.id);
        if ui.button("Open").clicked() {
            open(app);
        }
        if ui.button("Save").clicked() {
            save(app);
        }
        ui.separator();
        ui.label("Export");
        if ui
            .button("CSV")
            .on_hover_text("trajectory: t, q, qd, qdd")
            .accessible_name("Export CSV")
            .clicked()
        {
            export_csv(app);
        }
        if ui
            .button("JSON")
            .on_hover_text("the plan, as `armviz plan` writes it")
            .accessible_name("Export JSON")
            .clicked()
        {
            export_json(app);
        }
        if ui
            .button("PNG")
            .on_hover_text("the 3D view as shown")
            .accessible_name("Save PNG")
            .clicked()
        {
            save_png(app, render_state);
        }
        ui.separator();
        if app.model.is_dirty() {
            ui.colored_label(WARN_COLOR, "unsaved");
        }
        if let Some(status) = &app.status {
            let text = RichText::new(&status.text);
            if status.error {
                ui.colored_label(ERROR_COLOR, text);
            } else {
                ui.label(text);
            }
        }
    });
}

fn scene_path(app: &ArmvizApp) -> Result<PathBuf, String> {
    let text = app.path_text.trim();
    if text.is_empty() {
        return Err("type a file path first".into());
    }
    Ok(PathBuf::from(text))
}

/// The path field with `extension` in place of its own.
fn export_path(app: &ArmvizApp, extension: &str) -> Result<PathBuf, String> {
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

pub fn open(app: &mut ArmvizApp) -> bool {
    let result = scene_path(app).and_then(|path| {
        let scene = files::open_scene(&path)?;
        let name = scene.name.clone();
        app.replace_scene(scene, path.exists().then_some(path.clone()), false);
        Ok(format!("opened {} (scene `{name}`)", path.display()))
    });
    report(app, result)
}

/// Saves to the path field; true on success.
pub fn save(app: &mut ArmvizApp) -> bool {
    let result = scene_path(app).and_then(|path| {
        files::save_scene(&app.model.scene, &path)?;
        app.model.mark_saved(path.clone());
        app.drop_autosave();
        Ok(format!("saved {}", path.display()))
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

fn export_csv(app: &mut ArmvizApp) {
    let result = export_path(app, "csv").and_then(|path| {
        let (view, planned) = last_plan(app)?;
        // Like the JSON, the CSV describes the scene as planned.
        let csv = files::trajectory_csv(planned, view.scene.trajectory.dt)?;
        files::write_atomically(&path, csv.as_bytes())?;
        Ok(format!("wrote {}", path.display()))
    });
    report(app, result);
}

fn export_json(app: &mut ArmvizApp) {
    let result = export_path(app, "json").and_then(|path| {
        let (view, planned) = last_plan(app)?;
        let json = plan_json(&view.scene, planned, true).map_err(|e| format!("trajectory: {e}"))?;
        files::write_atomically(&path, (json + "\n").as_bytes())?;
        Ok(format!("wrote {}", path.display()))
    });
    report(app, result);
}

fn save_png(app: &mut ArmvizApp, render_state: Option<&egui_wgpu::RenderState>) {
    let result = export_path(app, "png").and_then(|path| {
        let render_state = render_state.ok_or("no wgpu renderer: nothing to save")?;
        let image = viewport::read_back(render_state)?;
        image
            .save(&path)
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        Ok(format!(
            "wrote {} ({}×{})",
            path.display(),
            image.width(),
            image.height()
        ))
    });
    report(app, result);
}
