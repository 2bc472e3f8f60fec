//! How much of the search tree the 3D view draws: a big tree hides the arm and the balls.

use egui::Ui;

use crate::view::TreeDisplay;

pub fn show(ui: &mut Ui, display: &mut TreeDisplay) {
    ui.horizontal(|ui| {
        ui.radio_value(display, TreeDisplay::All, "Whole tree");
        ui.radio_value(display, TreeDisplay::Branch, "Branch")
            .on_hover_text("only the edges from the current node back to the start");
        ui.radio_value(display, TreeDisplay::Hidden, "Hidden")
            .on_hover_text("no edges; the replay's marks stay");
    });
    ui.label("Edges are coloured by iteration: violet early, yellow late.");
}
