//! Obstacles: the list, the selected one's centre and radius, and the goal.

use egui::{Grid, RichText, Ui};

use super::{drag_row, fmt_num, named_button};
use crate::app::state::Model;
use crate::scene::Goal;

pub fn show(ui: &mut Ui, model: &mut Model) {
    let mut remove = None;
    let mut target = None;
    let current_target = match model.scene.goal {
        Some(Goal::Target(k)) => Some(k),
        _ => None,
    };
    Grid::new("obstacle list")
        .striped(true)
        .spacing([6.0, 2.0])
        .show(ui, |ui| {
            for (k, ball) in model.scene.obstacles.iter().enumerate() {
                let c = ball.center;
                // Fixed width, so the panel keeps its size while an obstacle is dragged.
                let text = format!(
                    "#{k:<2} {:6.3} {:6.3} {:6.3}  r {:5.3}",
                    c[0], c[1], c[2], ball.radius
                );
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
                    target = Some(k);
                }
                if named_button(ui, "×", &format!("remove obstacle {k}")).clicked() {
                    remove = Some(k);
                }
                ui.end_row();
            }
        });
    if let Some(k) = target {
        model.edit(|s| s.goal = Some(Goal::Target(k)));
    }
    if let Some(k) = remove {
        model.remove_obstacle(k);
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

    if let Some(k) = model.selected
        && let Some(&ball) = model.scene.obstacles.get(k)
    {
        ui.add_space(4.0);
        ui.label(RichText::new(format!("Obstacle #{k}")).strong());
        Grid::new("selected obstacle")
            .num_columns(2)
            .show(ui, |ui| {
                for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                    let edited = drag_row(
                        ui,
                        &format!("centre {name} (m)"),
                        ball.center[axis],
                        -10.0..=10.0,
                        |d| d.speed(0.005).max_decimals(4),
                    );
                    if let Some(v) = edited {
                        model.edit(|s| s.obstacles[k].center[axis] = v);
                    }
                }
                let edited = drag_row(ui, "radius (m)", ball.radius, 0.005..=2.0, |d| {
                    d.speed(0.002).max_decimals(4)
                });
                if let Some(v) = edited {
                    model.edit(|s| s.obstacles[k].radius = v);
                }
            });
    }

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
            format!("pose at ({:.0}, {:.0}, {:.0}) mm", t.x, t.y, t.z)
        }
    };
    ui.label(format!("Goal: {goal}"));
}
