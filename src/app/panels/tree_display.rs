//! How much of the search tree the 3D view draws: a big tree hides the arm and the balls.

use egui::{Rect, Sense, Ui, vec2};

use super::replay::rgba;
use crate::render::tree_colour;
use crate::view::{TreeDisplay, TreeEdges};

/// The edge budget of the decimated tree.
const DECIMATED_EDGES: usize = 1500;

/// `iterations`: the shown search's, for the colour legend.
pub fn show(ui: &mut Ui, display: &mut TreeDisplay, iterations: Option<usize>) {
    ui.horizontal(|ui| {
        ui.radio_value(&mut display.edges, TreeEdges::All, "Whole tree");
        ui.radio_value(&mut display.edges, TreeEdges::Branch, "Branch")
            .on_hover_text("only the edges from the current node back to the start");
        ui.radio_value(&mut display.edges, TreeEdges::Hidden, "Hidden")
            .on_hover_text("no edges; the replay's marks stay");
    });
    ui.checkbox(&mut display.fade_by_age, "Fade by age")
        .on_hover_text("older edges grow fainter, so the last iterations' growth stands out");
    let mut decimate = display.max_edges.is_some();
    ui.checkbox(&mut decimate, format!("At most {DECIMATED_EDGES} edges"))
        .on_hover_text("every k-th node's edge, and the branch to the current node whole");
    display.max_edges = decimate.then_some(DECIMATED_EDGES);
    legend(ui, iterations);
}

/// The iteration colours: the map the edges are drawn with, from the first iteration to the
/// last.
fn legend(ui: &mut Ui, iterations: Option<usize>) {
    let (rect, _) =
        ui.allocate_exact_size(vec2(ui.available_width().min(260.0), 10.0), Sense::hover());
    const STEPS: usize = 64;
    let painter = ui.painter_at(rect);
    for k in 0..STEPS {
        let colour = rgba(tree_colour(k as f32 / (STEPS - 1) as f32));
        let x0 = rect.left() + rect.width() * k as f32 / STEPS as f32;
        let x1 = rect.left() + rect.width() * (k + 1) as f32 / STEPS as f32;
        let cell = Rect::from_x_y_ranges(x0..=x1 + 0.5, rect.y_range());
        painter.rect_filled(cell, 0.0, colour);
    }
    let last = iterations.map_or("last".to_string(), |n| n.saturating_sub(1).to_string());
    ui.horizontal(|ui| {
        ui.label("iteration 0");
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            ui.label(format!("iteration {last}"))
        });
    });
}
