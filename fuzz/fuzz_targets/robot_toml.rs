//! `parse_robot` on arbitrary text: no panic; an error is one line; a robot that validates
//! has finite FK and Jacobian, IK solutions that reproduce the pose within the limits, and a
//! collision world whose checks and edge proofs terminate.

#![no_main]

#[path = "common.rs"]
mod common;

use armviz::collision::{Ball, CollisionWorld, EdgeScratch, balls};
use armviz::robot::ik::{NumericIkOptions, pose_error, puma_closed_form_applies, solve_numeric};
use armviz::robot::solve_ik;
use armviz::scene::parse_robot;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let robot = match parse_robot(text, "robot.toml") {
        Ok(robot) => robot,
        Err(e) => return common::assert_one_line(&e.to_string()),
    };
    let limits = robot.limits();
    let mid: Vec<f64> = limits.iter().map(|[lo, hi]| 0.5 * (lo + hi)).collect();
    let low: Vec<f64> = limits.iter().map(|[lo, _]| *lo).collect();
    let frames = robot.fk(&mid);
    assert_eq!(frames.len(), robot.dof());
    let jacobian = robot.jacobian_from_frames(&frames);
    assert!(jacobian.iter().all(|v| v.is_finite()));
    let tool = robot.tool_pose(&mid);
    assert!(tool.translation.vector.iter().all(|v| v.is_finite()));
    // The numeric solver on a small budget (its default costs milliseconds per call).
    let solutions = if puma_closed_form_applies(&robot) {
        solve_ik(&robot, &tool, &mid)
    } else {
        let options = NumericIkOptions {
            restarts: 2,
            max_iterations: 30,
            ..NumericIkOptions::default()
        };
        solve_numeric(&robot, &tool, &mid, &options)
    };
    let scale = 1.0 + tool.translation.vector.norm();
    for s in &solutions {
        assert!(robot.within_limits(s), "solution outside the limits: {s:?}");
        let (p, r) = pose_error(&robot, s, &tool);
        assert!(
            p.norm() <= 1e-9 * scale && r.norm() <= 1e-9,
            "residual {p} {r}"
        );
    }
    let ball = Ball {
        center: tool.translation.vector.into(),
        radius: 0.05,
    };
    let world = CollisionWorld::new(robot, balls(&[ball]), &[], 0.01);
    let report = world.check(&low);
    assert!(
        report
            .min_distance()
            .is_none_or(|d| d.is_finite() && d >= 0.0)
    );
    let edge = world.prove_edge(&low, &mid, &mut EdgeScratch::default());
    assert!(edge.checks <= (1 << 16) + 2, "{} checks", edge.checks);
});
