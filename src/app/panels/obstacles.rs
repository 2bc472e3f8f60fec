//! Obstacles: the list, the selected one's centre and radius, and the goal.

use egui::{DragValue, Grid, RichText, ScrollArea, Ui};

use super::{Setting, drag_cell, drag_row, fixed_line, named_button};
use crate::app::state::Model;
use crate::app::status::{Message, Tone};
use crate::collision::Ball;
use crate::names::{fmt_fixed, fmt_num};
use crate::scene::Goal;

/// Rows the obstacle list shows before it scrolls.
const LIST_ROWS: f32 = 6.0;

/// What a click in the list asks for.
enum ListAction {
    Target(usize),
    Remove(usize),
}

pub fn show(ui: &mut Ui, model: &mut Model) {
    // A fixed height, scrolling past it: adding or removing a sphere moves nothing below.
    let row = ui.spacing().interact_size.y + 2.0;
    let action = ScrollArea::vertical()
        .id_salt("obstacle list")
        .min_scrolled_height(LIST_ROWS * row)
        .max_height(LIST_ROWS * row)
        .auto_shrink([false, false])
        .show(ui, |ui| list(ui, model))
        .inner;
    match action {
        Some(ListAction::Target(k)) => model.edit(|s| {
            // A solution picked for the former goal says nothing about this one.
            s.goal = Some(Goal::Target(k));
            s.goal_near = None;
        }),
        Some(ListAction::Remove(k)) => model.remove_obstacle(k),
        None => {}
    }
    ui.horizontal(|ui| {
        if ui.button("Add obstacle").clicked() {
            model.add_obstacle();
        }
        let selected = model.selected;
        if ui
            .add_enabled(selected.is_some(), egui::Button::new("Duplicate"))
            .clicked()
            && let Some(k) = selected
        {
            model.duplicate_obstacle(k);
        }
    });

    selected(ui, model);

    ui.add_space(4.0);
    let goal = match &model.scene.goal {
        None => "none: pick a target above, or set joints from the pendant".to_string(),
        Some(Goal::Target(k)) => format!("touch obstacle #{k}"),
        Some(Goal::Joints(q)) => {
            let deg: Vec<String> = q.iter().map(|v| fmt_num(v.to_degrees(), 1)).collect();
            format!("joints [{}]°", deg.join(", "))
        }
        Some(Goal::Pose(p)) => {
            let t = p.translation.vector * 1e3;
            let [x, y, z] = [t.x, t.y, t.z].map(|v| fmt_fixed(v, 0));
            format!("pose at ({x}, {y}, {z}) mm")
        }
    };
    let goal = Message::new(format!("Goal: {goal}"), Tone::Plain);
    fixed_line(ui, ui.available_width(), Some(&goal));
}

/// The selected obstacle's centre and radius; the same rows, greyed, with none selected, so
/// selecting one moves nothing.
fn selected(ui: &mut Ui, model: &mut Model) {
    let chosen = model
        .selected
        .and_then(|k| Some((k, *model.scene.obstacles.get(k)?)));
    ui.add_space(4.0);
    let heading = match chosen {
        Some((k, _)) => format!("Obstacle #{k}"),
        None => "No obstacle selected: click one in the list or the view".to_string(),
    };
    ui.label(RichText::new(heading).strong());
    let (k, ball) = chosen.unwrap_or((
        0,
        Ball {
            center: [0.0; 3],
            radius: 0.0,
        },
    ));
    let blank = chosen.is_none();
    Grid::new("selected obstacle")
        .num_columns(2)
        .show(ui, |ui| {
            ui.add_enabled(!blank, egui::Label::new("centre (m)"));
            ui.horizontal(|ui| {
                for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                    let (response, edited) =
                        drag_cell(ui, !blank, ball.center[axis], -10.0..=10.0, |d| {
                            style(d, 0.005, blank).prefix(format!("{name} "))
                        });
                    response.accessible_name(format!("centre {name} (m)"));
                    if let Some(v) = edited {
                        model.edit(|s| s.obstacles[k].center[axis] = v);
                    }
                }
            });
            ui.end_row();
            let radius = Setting::new("radius (m)", "").applies(!blank);
            if let Some(v) = drag_row(ui, radius, ball.radius, 0.005..=2.0, |d| {
                style(d, 0.002, blank)
            }) {
                model.edit(|s| s.obstacles[k].radius = v);
            }
        });
}

/// A field of the selected obstacle; with none selected it shows a dash.
fn style(d: DragValue<'_>, speed: f64, blank: bool) -> DragValue<'_> {
    let d = d.speed(speed).max_decimals(4);
    if blank {
        d.custom_formatter(|_, _| "—".into())
    } else {
        d
    }
}

/// The obstacle list: select, make the target, remove.
fn list(ui: &mut Ui, model: &mut Model) -> Option<ListAction> {
    let current_target = match model.scene.goal {
        Some(Goal::Target(k)) => Some(k),
        _ => None,
    };
    let mut action = None;
    Grid::new("obstacle list")
        .striped(true)
        .spacing([6.0, 2.0])
        .show(ui, |ui| {
            for (k, ball) in model.scene.obstacles.iter().enumerate() {
                let c = ball.center;
                // Fixed width, so the panel keeps its size while an obstacle is dragged.
                let [x, y, z, r] = [c[0], c[1], c[2], ball.radius].map(|v| fmt_fixed(v, 3));
                let text = format!("#{k:<2} {x:>6} {y:>6} {z:>6}  r {r:>5}");
                let selected = model.selected == Some(k);
                if ui
                    .selectable_label(selected, RichText::new(text).monospace())
                    .clicked()
                {
                    model.selected = if selected { None } else { Some(k) };
                }
                let is_target = current_target == Some(k);
                if ui
                    .radio(is_target, "")
                    .on_hover_text("goal: touch this obstacle")
                    .accessible_name(format!("target obstacle {k}"))
                    .clicked()
                    && !is_target
                {
                    action = Some(ListAction::Target(k));
                }
                if named_button(ui, "×", &format!("remove obstacle {k}")).clicked() {
                    action = Some(ListAction::Remove(k));
                }
                ui.end_row();
            }
        });
    action
}
