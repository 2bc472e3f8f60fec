//! Start and goal change only with a word: setting a colliding pose says so, a former target
//! is named as an obstacle, and new spheres appear clear of the arm.

use egui_kittest::kittest::Queryable;

use super::{harness, seed};
use crate::collision::Ball;
use crate::scene::Goal;

#[test]
fn new_spheres_appear_clear_of_the_arm_and_of_each_other() {
    let mut h = harness(seed());
    h.run();
    for _ in 0..3 {
        h.get_by_label("Add obstacle").click();
        h.run();
    }
    let model = &h.state().model;
    let balls = &model.scene.obstacles;
    assert_eq!(balls.len(), 8);
    for (k, ball) in balls.iter().enumerate().skip(5) {
        for (j, other) in balls.iter().enumerate().filter(|&(j, _)| j != k) {
            let d = nalgebra::distance(&ball.center.into(), &other.center.into());
            assert!(
                d > ball.radius + other.radius,
                "sphere {k} overlaps sphere {j}"
            );
        }
        for q in [&model.scene.start, &model.q] {
            let report = model.world.check(q);
            assert!(
                report.colliding.iter().all(|c| c.obstacle != k),
                "sphere {k} is in the arm"
            );
        }
    }
}

#[test]
fn setting_the_goal_says_what_it_changed() {
    let mut h = harness(seed());
    h.run();
    assert_eq!(h.state().model.scene.goal, Some(Goal::Target(2)));
    // A free pose as the goal: the former target becomes an obstacle, and the pendant says so.
    h.state_mut()
        .model
        .set_q(vec![0.3, -0.5, 0.4, 0.0, 0.3, 0.0]);
    h.run();
    assert!(!h.state().model.check().collides());
    h.get_by_label("Set as goal").click();
    h.run();
    assert!(matches!(h.state().model.scene.goal, Some(Goal::Joints(_))));
    assert!(
        h.query_by_label_contains("obstacle #2, the former target, is an obstacle now")
            .is_some()
    );

    // A colliding pose: set, and said to collide where it was set.
    let app = h.state_mut();
    let tool = app
        .model
        .scene
        .robot
        .tool_pose(&app.model.q)
        .translation
        .vector;
    app.model.edit(|s| {
        s.obstacles.push(Ball {
            center: [tool.x, tool.y, tool.z],
            radius: 0.05,
        })
    });
    h.run();
    h.get_by_label("Set as goal").click();
    h.run();
    assert!(
        h.query_by_label_contains("goal set, but it collides")
            .is_some()
    );
}
