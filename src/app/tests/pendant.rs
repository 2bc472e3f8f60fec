//! The teach pendant stops at contact: a step into a ball is refused, the slider is not.

use egui_kittest::kittest::Queryable;

use super::{harness, seed};
use crate::collision::{Ball, CollisionWorld, balls};

#[test]
fn a_joint_step_into_a_ball_is_refused_and_names_the_ball() {
    let mut scene = seed();
    let start = scene.start.clone();
    let mut stepped = start.clone();
    stepped[0] += 1f64.to_radians();
    // A ball 10 cm ahead of the tool along the motion of one 1° step of q1, just short of
    // touching the arm at the start: the start stays free, the step collides.
    let from = scene.robot.tool_pose(&start).translation.vector;
    let to = scene.robot.tool_pose(&stepped).translation.vector;
    let ahead = to + (to - from).normalize() * 0.1;
    let center = [ahead.x, ahead.y, ahead.z];
    let probe = Ball {
        center,
        radius: 0.0,
    };
    let world = scene.collision_world();
    let alone = CollisionWorld::new(scene.robot.clone(), balls(&[probe]), &[], 0.0);
    let gap = alone.check(&start).closest.expect("one ball").distance;
    let radius = gap - world.clearance() - 1e-4;
    assert!(radius > 0.0, "{gap}");
    scene.obstacles.push(Ball { center, radius });
    assert!(!scene.collision_world().check(&start).collides());
    assert!(scene.collision_world().check(&stepped).collides());

    let mut h = harness(scene);
    h.run();
    h.get_by_label("q1 plus").click();
    h.run();
    assert_eq!(h.state().model.q, start, "the step was refused");
    assert!(
        h.query_by_label_contains("q1 step refused: it would collide")
            .is_some()
    );
    assert!(h.query_by_label("collision-free").is_some());

    // Away from the ball a step moves the arm and clears the note.
    h.get_by_label("q1 minus").click();
    h.run();
    assert!((h.state().model.q[0] - (start[0] - 1f64.to_radians())).abs() < 1e-12);
    assert!(h.query_by_label_contains("refused").is_none());
}
