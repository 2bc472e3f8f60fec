//! `Scene::parse` on arbitrary text (robot files resolve against the built-in assets, so no
//! file is read): no panic; an error is one line; a scene that validates keeps its promises
//! (start of the robot's length and within its limits, the documented limits) and can be
//! checked and its goal resolved.

#![no_main]

#[path = "common.rs"]
mod common;

use armviz::plan::MAX_ITERATIONS;
use armviz::robot::ik::puma_closed_form_applies;
use armviz::scene::{Goal, MAX_JOINTS, MAX_LENGTH, MAX_OBSTACLES, MIN_DT, Scene};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let scene = match Scene::parse(text, "fuzz.toml", None) {
        Ok(scene) => scene,
        Err(e) => return common::assert_one_line(&e.to_string()),
    };
    let dof = scene.robot.dof();
    assert!((1..=MAX_JOINTS).contains(&dof));
    assert_eq!(scene.start.len(), dof);
    assert!(scene.robot.within_limits(&scene.start));
    assert!(scene.obstacles.len() <= MAX_OBSTACLES);
    assert!(
        scene
            .obstacles
            .iter()
            .all(|b| b.radius > 0.0 && b.radius <= MAX_LENGTH)
    );
    assert!(scene.clearance >= 0.0 && scene.clearance.is_finite());
    assert!((1..=MAX_ITERATIONS).contains(&scene.planner.max_iterations));
    assert!(scene.trajectory.dt >= MIN_DT && scene.trajectory.dt.is_finite());
    for c in &scene.robot.cylinders {
        assert!((1..=dof).contains(&c.frame) && c.from < c.to && c.radius > 0.0);
    }
    let world = scene.collision_world();
    let report = world.check(&scene.start);
    if let Some(d) = report.min_distance() {
        assert!(d.is_finite() && d >= 0.0, "min_distance {d}");
    }
    assert_eq!(report.collides(), !report.colliding.is_empty());
    // Goal resolution runs IK; the numeric solver (non-Puma arms) costs milliseconds per
    // call, so it is left to the robot target, which runs it with a small budget.
    let cheap = match &scene.goal {
        Some(Goal::Joints(q)) => {
            assert_eq!(q.len(), dof);
            assert!(scene.robot.within_limits(q));
            true
        }
        Some(Goal::Target(k)) => {
            assert!(*k < scene.obstacles.len());
            puma_closed_form_applies(&scene.robot)
        }
        Some(Goal::Pose(_)) => puma_closed_form_applies(&scene.robot),
        None => true,
    };
    if cheap {
        match scene.goal_configuration() {
            Ok(goal) => assert!(scene.robot.within_limits(&goal)),
            Err(e) => common::assert_one_line(&e.describe(&scene)),
        }
    }
});
