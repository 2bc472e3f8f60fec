//! The help window: every mouse and key binding of the window, in one list.

use egui::{Grid, Window};

/// (what, does) for the 3D view's mouse and the window's keys.
const BINDINGS: [(&str, &str); 15] = [
    ("Drag", "orbit the camera about its centre"),
    ("Right or middle drag", "pan"),
    ("Wheel", "zoom toward the cursor, 10 % a notch"),
    (
        "Double-click, F, Home",
        "fit: frame the arm and the obstacles",
    ),
    ("Click a sphere", "select it (click empty space: none)"),
    ("Drag a sphere", "move it in the plane facing you"),
    (
        "Shift + drag a sphere",
        "move it along the world axis nearest the drag",
    ),
    (
        "Click or drag in the plot",
        "scrub the trajectory replay to that time",
    ),
    (
        "Right drag in the plot",
        "zoom to the box (double-click: back)",
    ),
    ("Delete", "remove the selected sphere"),
    ("Ctrl+Z", "undo"),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
    ("Ctrl+S", "save to the path field"),
    (
        "Ctrl+O",
        "open the path field's file (asks about unsaved changes)",
    ),
    ("F1", "this help"),
];

pub fn show(ctx: &egui::Context, open: &mut bool) {
    Window::new("Help")
        .open(open)
        .resizable(false)
        .collapsible(false)
        .show(ctx, |ui| {
            ui.label("Mouse and keys. Keys wait while a text field is being typed into.");
            Grid::new("help bindings")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    for (what, does) in BINDINGS {
                        ui.strong(what);
                        ui.label(does);
                        ui.end_row();
                    }
                });
        });
}
