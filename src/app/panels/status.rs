//! The status bar at the bottom of the window: whether the scene is saved, what the plan
//! shown says, and the outcome of the last other action, each in a slot of its own width.

use egui::Ui;

use super::fixed_line;
use crate::app::ArmvizApp;
use crate::app::status::{Message, Tone};

/// Width of the saved / unsaved slot.
const SAVED_WIDTH: f32 = 64.0;
/// The plan's share of the rest.
const PLAN_SHARE: f32 = 0.55;

pub fn bar(ui: &mut Ui, app: &ArmvizApp) {
    ui.horizontal(|ui| {
        let saved = if app.model.is_dirty() {
            Message::new("unsaved", Tone::Warn)
        } else {
            Message::new("saved", Tone::Plain)
        };
        fixed_line(ui, SAVED_WIDTH, Some(&saved));
        ui.separator();
        // What the separators and the spacing between slots take.
        let gaps = 2.0 * (ui.spacing().item_spacing.x * 2.0 + 1.0);
        let rest = ui.available_width() - gaps;
        fixed_line(ui, rest * PLAN_SHARE, app.plan_status().as_ref());
        ui.separator();
        fixed_line(ui, ui.available_width(), app.notice.as_ref());
    });
}
