//! The C-space panel: its map arrives from the background thread and a click in it moves the
//! pendant's joints I and J to the clicked values.

use egui::{Modifiers, Pos2};
use egui_kittest::kittest::Queryable;

use super::{harness, seed, step_until};
use crate::app::replay::Mode;

/// Cells per side of the panel's default map.
const CELLS: f64 = 64.0;

#[test]
fn a_click_in_the_cspace_map_moves_joints_i_and_j_there() {
    let mut h = harness(seed());
    h.run();
    h.get_by_label("C-space").click();
    h.run();
    h.get_by_label("C-space map").scroll_to_me();
    h.run();
    // Without a plan the slice is of joints 1 and 2; the map comes from its own thread.
    step_until(&mut h, "map", |h| {
        h.query_by_label_contains("q1 across, q2 up · ").is_some()
            && h.query_by_label_contains("% free").is_some()
    });

    let rect = h.get_by_label("C-space map").rect();
    let before = h.state().model.q.clone();
    let u = [0.3, 0.8];
    let at = Pos2::new(
        rect.left() + u[0] as f32 * rect.width(),
        rect.bottom() - u[1] as f32 * rect.height(),
    );
    h.hover_at(at);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        });
    }
    h.run();

    let model = &h.state().model;
    for (k, j) in [0, 1].into_iter().enumerate() {
        let [lo, hi] = model.scene.robot.links[j].limits;
        let cell = (hi - lo) / CELLS;
        let clicked = lo + u[k] * (hi - lo);
        assert!(
            (model.q[j] - clicked).abs() <= cell,
            "q{} = {} after clicking {clicked} (cell {cell})",
            j + 1,
            model.q[j]
        );
        assert!((model.q[j] - before[j]).abs() > cell, "q{} moved", j + 1);
    }
    assert_eq!(model.q[2..], before[2..], "the held joints stay");
    assert_eq!(
        h.state().replay.mode,
        Mode::Pose,
        "the view shows the new pose"
    );
}
