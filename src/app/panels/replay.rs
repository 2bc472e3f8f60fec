//! Replay controls: the tree's growth by iteration, or the trajectory in time.

use egui::{DragValue, RichText, Slider, Ui};

use super::named_button;
use crate::app::replay::{Mode, Replay};
use crate::app::state::PlanView;
use crate::names::{fmt_fixed, fmt_num};
use crate::plan::Outcome;
use crate::render::{Rgba, palette};

pub fn show(ui: &mut Ui, replay: &mut Replay, plan: Option<&PlanView>) {
    ui.horizontal(|ui| {
        ui.selectable_value(&mut replay.mode, Mode::Pose, "Pose");
        ui.selectable_value(&mut replay.mode, Mode::Tree, "Tree growth");
        ui.selectable_value(&mut replay.mode, Mode::Trajectory, "Trajectory");
    });
    let Some(plan) = plan else {
        ui.label("Plan to replay the search and the trajectory.");
        return;
    };
    match replay.mode {
        Mode::Pose => {
            ui.label("Showing the pendant's pose.");
        }
        Mode::Tree => tree(ui, replay, plan),
        Mode::Trajectory => trajectory(ui, replay, plan),
    }
}

/// Why `plan` has no tree to replay, if it has none.
fn no_tree(plan: &PlanView) -> Option<&'static str> {
    match plan.log() {
        None => Some("The planner did not search (see the Planner section)."),
        Some(log) if log.iterations() == 0 => Some("The search ended before its first iteration."),
        Some(_) => None,
    }
}

const NO_TRAJECTORY: &str = "No trajectory: planning failed.";

/// What the 3D view shows, in the replay panel's words, so the two always agree.
pub fn caption(replay: &Replay, plan: Option<&PlanView>) -> String {
    let pose = "pendant pose".to_string();
    let Some(plan) = plan else {
        return pose;
    };
    match replay.mode {
        Mode::Pose => pose,
        Mode::Tree => match (no_tree(plan), plan.log()) {
            (None, Some(log)) => {
                let iterations = log.iterations();
                let shown = replay.iteration.min(iterations - 1) + 1;
                format!("tree growth · iteration {shown} / {iterations}")
            }
            (why, _) => format!("{} Showing the {pose}.", why.unwrap_or_default()),
        },
        Mode::Trajectory => match plan.duration() {
            Some(duration) => format!(
                "trajectory · t = {} / {} s",
                fmt_fixed(replay.t.min(duration), 2),
                fmt_fixed(duration, 2)
            ),
            None => format!("{NO_TRAJECTORY} Showing the {pose}."),
        },
    }
}

fn tree(ui: &mut Ui, replay: &mut Replay, plan: &PlanView) {
    if let Some(why) = no_tree(plan) {
        ui.label(why);
        return;
    }
    let Some(log) = plan.log() else {
        return;
    };
    let iterations = log.iterations();
    let last = iterations - 1;
    replay.iteration = replay.iteration.min(last);
    // Counted from 1, as the planner counts its iterations.
    let mut shown = replay.iteration + 1;
    let slider = Slider::new(&mut shown, 1..=iterations).text("Iteration");
    if ui.add(slider).changed() {
        replay.iteration = shown - 1;
        replay.tree_playing = false;
        replay.then_trajectory = false;
    }
    ui.horizontal(|ui| {
        // Tight enough to fit the panel's default width: a row wider than the panel would
        // widen it, and the 3D view would shrink, when a plan arrives.
        ui.spacing_mut().item_spacing.x = 4.0;
        for step in [-100i64, -10, -1] {
            if named_button(ui, &step.to_string(), &format!("step {step}")).clicked() {
                replay.step_tree(step, iterations);
            }
        }
        let (text, name) = if replay.tree_playing {
            ("Pause", "Pause tree")
        } else {
            ("Play", "Play tree")
        };
        if named_button(ui, text, name).clicked() {
            if !replay.tree_playing && replay.iteration >= last {
                replay.iteration = 0;
            }
            replay.tree_playing = !replay.tree_playing;
            replay.then_trajectory = false;
        }
        for step in [1i64, 10, 100] {
            if named_button(ui, &format!("+{step}"), &format!("step +{step}")).clicked() {
                replay.step_tree(step, iterations);
            }
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("Speed");
        ui.add(
            DragValue::new(&mut replay.rate)
                .range(1.0..=100_000.0)
                .suffix(" it/s"),
        )
        .labelled_by(label.id);
    });
    let event = log.events[replay.iteration];
    let what = match event.outcome {
        Outcome::Added => "added a node".to_string(),
        Outcome::Reached => "reached the goal".to_string(),
        Outcome::Blocked => format!(
            "blocked: cylinder {} hit obstacle #{}",
            event.cylinder, event.obstacle
        ),
        Outcome::Unproven => "edge not provable (grazing)".to_string(),
        Outcome::OutOfLimits => "left the joint limits".to_string(),
        Outcome::Degenerate => "sample too close to the tree".to_string(),
    };
    ui.label(format!(
        "{} nodes · extended node {} · {what}",
        event.nodes_after, event.near
    ));
    ui.horizontal(|ui| {
        for (name, color) in [
            ("sample", palette::ACCENT),
            ("nearest", palette::START),
            ("new node", palette::PATH),
        ] {
            ui.label(
                RichText::new(format!("• {name}"))
                    .small()
                    .color(rgba(color)),
            );
        }
    });
}

/// A palette colour (sRGB floats) for egui.
pub fn rgba(c: Rgba) -> egui::Color32 {
    let [r, g, b, _] = c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    egui::Color32::from_rgb(r, g, b)
}

fn trajectory(ui: &mut Ui, replay: &mut Replay, plan: &PlanView) {
    let Some(duration) = plan.duration() else {
        ui.label(NO_TRAJECTORY);
        return;
    };
    replay.t = replay.t.clamp(0.0, duration);
    if ui
        .add(Slider::new(&mut replay.t, 0.0..=duration).text("t (s)"))
        .dragged()
    {
        replay.traj_playing = false;
    }
    ui.horizontal(|ui| {
        let (text, name) = if replay.traj_playing {
            ("Pause", "Pause trajectory")
        } else {
            ("Play", "Play trajectory")
        };
        if ui.button(text).accessible_name(name).clicked() {
            if !replay.traj_playing && replay.t >= duration {
                replay.t = 0.0;
            }
            replay.traj_playing = !replay.traj_playing;
        }
        ui.checkbox(&mut replay.looping, "Loop");
        let label = ui.label("Speed");
        ui.add(
            DragValue::new(&mut replay.speed)
                .range(0.05..=10.0)
                .speed(0.01)
                .suffix("×"),
        )
        .labelled_by(label.id);
    });
    ui.label(format!("duration {} s", fmt_num(duration, 3)));
}
