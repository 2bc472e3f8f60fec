//! The modal dialogs: recovering an autosave at start, unsaved changes on quit, open and
//! new, and a save or export about to replace a file.

use egui::{Id, Modal};

use crate::app::{ArmvizApp, Discard, files};

pub fn show(
    ctx: &egui::Context,
    app: &mut ArmvizApp,
    render_state: Option<&egui_wgpu::RenderState>,
) {
    if let Some(path) = app.recover.clone() {
        Modal::new(Id::unique("recover autosave")).show(ctx, |ui| {
            ui.heading("Recover unsaved changes?");
            ui.label(format!(
                "An autosave from an earlier session is newer than the scene:\n{}",
                path.display()
            ));
            ui.horizontal(|ui| {
                if ui.button("Recover autosave").clicked() {
                    app.recover = None;
                    match files::open_scene(&path) {
                        Ok(scene) => {
                            let original = app.model.path.clone();
                            app.replace_scene(scene, original, true);
                            app.info("recovered the autosave; save to keep it");
                        }
                        Err(e) => app.error(format!("cannot recover: {e}")),
                    }
                }
                if ui.button("Discard it").clicked() {
                    app.recover = None;
                    app.drop_autosave();
                }
            });
        });
    }
    if let Some(discard) = app.confirm.clone() {
        unsaved_changes(ctx, app, discard);
    }
    if let Some((what, path)) = app.overwrite.clone() {
        Modal::new(Id::unique("replace file")).show(ctx, |ui| {
            ui.heading("Replace the file?");
            ui.label(format!("{} exists already.", files::full(&path)));
            ui.horizontal(|ui| {
                if ui.button("Replace").clicked() {
                    app.overwrite = None;
                    super::files::replace(app, what, &path, render_state);
                }
                if ui
                    .button("Cancel")
                    .accessible_name("Cancel, keep the file")
                    .clicked()
                {
                    app.overwrite = None;
                }
            });
        });
    }
}

/// Asks what to do with unsaved changes before quitting, opening another file or starting
/// over; Cancel keeps them and the scene as it is.
fn unsaved_changes(ctx: &egui::Context, app: &mut ArmvizApp, discard: Discard) {
    let (verb, what) = match &discard {
        Discard::Quit => ("quit", "Quitting".to_string()),
        Discard::Open(path) => ("open", format!("Opening {}", path.display())),
        Discard::New => ("start over", "Starting over".to_string()),
    };
    // Saved where the scene came from; for Open, the path field names the file to open.
    let target = app.model.path.clone().or_else(|| {
        (!matches!(discard, Discard::Open(_)))
            .then(|| super::files::scene_path(app).ok())
            .flatten()
    });
    Modal::new(Id::unique("unsaved changes")).show(ctx, |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!(
            "The scene has changes that are not saved. {what} drops them."
        ));
        ui.horizontal(|ui| {
            let save = ui
                .add_enabled(
                    target.is_some(),
                    egui::Button::new(format!("Save and {verb}")),
                )
                .on_disabled_hover_text("the scene has no file yet: Cancel, then Save");
            if save.clicked()
                && let Some(path) = &target
            {
                app.confirm = None;
                if super::files::save_to(app, path) {
                    app.discard(discard.clone(), ctx);
                }
            }
            if ui.button(format!("Discard changes and {verb}")).clicked() {
                app.confirm = None;
                app.discard(discard.clone(), ctx);
            }
            if ui
                .button("Cancel")
                .accessible_name("Cancel, keep the changes")
                .clicked()
            {
                app.confirm = None;
            }
        });
    });
}
