//! The status says what is true now: each message goes with the plan or the action it is
//! about.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use super::{harness, seed, step_until};
use crate::app::ArmvizApp;
use crate::app::replay::Mode;
use crate::collision::Ball;

/// Steps until plan `number` has arrived.
fn wait_for_plan_number(h: &mut Harness<'_, ArmvizApp>, number: u64) {
    step_until(h, &format!("plan #{number}"), |h| {
        h.state().model.plan.as_ref().map(|p| p.number) == Some(number)
    });
    h.step();
}

fn plan_line(h: &Harness<'_, ArmvizApp>) -> String {
    h.state().plan_status().map(|m| m.text).unwrap_or_default()
}

#[test]
fn a_live_replan_replaces_the_failure_it_fixed() {
    // A ball around the target: every way of touching it collides.
    let mut scene = seed();
    let target = scene.obstacles[2];
    scene.obstacles.push(Ball {
        center: target.center,
        radius: 0.2,
    });
    let mut h = harness(scene);
    h.get_by_label("Plan").click();
    wait_for_plan_number(&mut h, 1);
    let failed = plan_line(&h);
    assert!(failed.starts_with("plan #1 failed: "), "{failed}");
    assert!(h.query_by_label_contains("plan #1: no plan").is_some());

    // The user switches live replanning on and drags the ball away.
    h.get_by_label("Live replanning while dragging").click();
    h.run();
    let app = h.state_mut();
    app.model
        .edit(|s| s.obstacles[5].center = [-0.6, -0.6, 0.2]);
    app.live_replan(true);
    wait_for_plan_number(&mut h, 2);

    let fixed = plan_line(&h);
    assert!(
        fixed.starts_with("live replan #2: path found in "),
        "{fixed}"
    );
    assert!(
        h.query_all_by_label_contains("failed").next().is_none()
            && h.query_all_by_label_contains("no plan").next().is_none(),
        "the old failure is gone"
    );
    // The 3D view's header and the replay panel agree on what is shown.
    assert_eq!(h.state().replay.mode, Mode::Trajectory);
    assert!(h.query_by_label_contains("trajectory · t = ").is_some());
    assert!(h.query_by_label_contains("No trajectory").is_none());

    // Opening another scene takes the plan's messages with the plan.
    h.get_by_label("Path").set_text_value_accesskit("shelf");
    let _replay_plays_on = h.try_run();
    h.get_by_label("Open").click();
    let _replay_plays_on = h.try_run();
    h.get_by_label("Discard changes and open").click();
    let _replay_plays_on = h.try_run();
    assert_eq!(h.state().plan_status(), None);
    assert!(h.query_by_label_contains("live replan").is_none());
    assert!(h.query_by_label_contains("opened shelf").is_some());
}
