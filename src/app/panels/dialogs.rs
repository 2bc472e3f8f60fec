//! The modal dialogs: recovering an autosave at start, and unsaved changes on quit.

use egui::{Id, Modal, ViewportCommand};

use crate::app::{ArmvizApp, files};

pub fn show(ctx: &egui::Context, app: &mut ArmvizApp) {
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
    if app.confirm_quit {
        Modal::new(Id::unique("confirm quit")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label("The scene has changes that are not saved.");
            ui.horizontal(|ui| {
                if ui.button("Save and quit").clicked() {
                    app.confirm_quit = false;
                    if super::files::save(app) {
                        app.quit_confirmed = true;
                        ctx.send_viewport_cmd(ViewportCommand::Close);
                    }
                }
                if ui.button("Quit without saving").clicked() {
                    app.confirm_quit = false;
                    app.quit_confirmed = true;
                    app.drop_autosave();
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
                if ui.button("Cancel").clicked() {
                    app.confirm_quit = false;
                }
            });
        });
    }
}
