//! Work is not lost: Open and New ask about unsaved changes, and every scene edit can be
//! undone and redone, a drag or a typed value as one step.

use egui::{Key, Modifiers, Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use super::{harness, seed};
use crate::app::ArmvizApp;

fn obstacle_count(h: &Harness<'_, ArmvizApp>) -> usize {
    h.state().model.scene.obstacles.len()
}

#[test]
fn open_with_unsaved_edits_asks_and_cancel_keeps_the_edits() {
    let mut h = harness(seed());
    h.get_by_label("Add obstacle").click();
    h.run();
    let edited = h.state().model.scene.clone();
    assert!(h.state().model.is_dirty());

    h.get_by_label("Path").set_text_value_accesskit("shelf");
    h.run();
    h.get_by_label("Open").click();
    h.run();
    assert!(
        h.query_by_label("Unsaved changes").is_some(),
        "Open asks first"
    );
    assert_eq!(h.state().model.scene, edited, "nothing opened yet");

    h.get_by_label("Cancel, keep the changes").click();
    h.run();
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert_eq!(h.state().model.scene, edited, "Cancel keeps the edits");
    assert!(h.state().model.is_dirty());

    // Ctrl+O asks too, and discarding opens the file.
    h.key_press_modifiers(Modifiers::COMMAND, Key::O);
    h.run();
    h.get_by_label("Discard changes and open").click();
    h.run();
    assert_eq!(h.state().model.scene.name, "shelf");
    assert!(!h.state().model.is_dirty());
    assert!(!h.state().model.history.can_undo(), "a new document");

    // New asks as well once there are edits.
    h.get_by_label("Add obstacle").click();
    h.run();
    let edited = h.state().model.scene.clone();
    h.get_by_label("New").click();
    h.run();
    h.get_by_label("Cancel, keep the changes").click();
    h.run();
    assert_eq!(h.state().model.scene, edited);
}

/// Where obstacle `k`'s centre is on the screen, and whether a press there picks it.
fn obstacle_on_screen(h: &Harness<'_, ArmvizApp>, k: usize) -> Pos2 {
    let view = h.get_by_label("3D view").rect();
    let c = h.state().model.scene.obstacles[k].center;
    let centre = glam::Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32);
    let size = glam::Vec2::new(view.width(), view.height());
    let p = h
        .state()
        .viewport
        .camera
        .project(centre, size)
        .expect("in front of the camera");
    view.min + Vec2::new(p.x, p.y)
}

/// Drags from `from` by `by` in a few pointer moves, one frame each.
fn drag(h: &mut Harness<'_, ArmvizApp>, from: Pos2, by: Vec2) {
    h.hover_at(from);
    h.drag_at(from);
    h.step();
    for i in 1..=6 {
        h.hover_at(from + by * (i as f32 / 6.0));
        h.step();
    }
    h.drop_at(from + by);
    h.run();
}

#[test]
fn a_ball_drag_is_one_undo_step() {
    let mut h = harness(seed());
    h.run();
    // A sphere that a click at its centre picks (none in front of it).
    let k = (0..obstacle_count(&h))
        .find(|&k| {
            let at = obstacle_on_screen(&h, k);
            h.hover_at(at);
            h.event(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed: true,
                modifiers: Modifiers::NONE,
            });
            h.event(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed: false,
                modifiers: Modifiers::NONE,
            });
            h.run();
            h.state().model.selected == Some(k)
        })
        .expect("a sphere in plain view");
    let before = h.state().model.scene.obstacles[k].center;
    let steps = h.state().model.history.undo_depth();

    let at = obstacle_on_screen(&h, k);
    drag(&mut h, at, Vec2::new(60.0, -30.0));
    let moved = h.state().model.scene.obstacles[k].center;
    assert_ne!(moved, before, "the drag moved the sphere");
    assert_eq!(
        h.state().model.history.undo_depth(),
        steps + 1,
        "six moves, one step"
    );

    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().model.scene.obstacles[k].center, before);
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert_eq!(h.state().model.scene.obstacles[k].center, moved);

    // Delete removes the selected sphere; undo brings it back, selected.
    let count = obstacle_count(&h);
    h.key_press(Key::Delete);
    h.run();
    assert_eq!(obstacle_count(&h), count - 1);
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(obstacle_count(&h), count);
    assert_eq!(h.state().model.selected, Some(k));
    assert_eq!(h.state().model.scene.obstacles[k].center, moved);
}

#[test]
fn a_typed_dh_value_is_one_undo_step() {
    let mut h = harness(seed());
    h.get_by_label("Robot").click();
    h.run();
    let original = h.state().model.scene.robot.clone();
    let cell = || "joint 3 a";

    // Typed key by key: "0", "0.", "0.5" are three edits of the robot, one step.
    h.get_by_label(cell()).focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    for key in ["0", ".", "5"] {
        h.event(egui::Event::Text(key.into()));
    }
    h.run();
    assert_eq!(h.state().model.scene.robot.links[2].a, 0.5);
    // Leaving the cell ends the step.
    h.key_press(Key::Escape);
    h.run();
    assert_eq!(h.state().model.history.undo_depth(), 1);

    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().model.scene.robot, original);
    assert_eq!(
        h.get_by_label(cell()).value().as_deref(),
        Some("0.4318"),
        "the cell shows the robot again"
    );
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().model.scene.robot.links[2].a, 0.5);
    assert_eq!(h.get_by_label(cell()).value().as_deref(), Some("0.5"));
}
