//! The IK solutions section: every solution of the goal pose listed and drawn as a ghost arm,
//! one made the goal with a click; the replay's start and goal ghosts.

use egui_kittest::kittest::Queryable;

use super::{harness, plan_and_pause, seed};
use crate::app::replay::Mode;
use crate::collision::Ball;
use crate::robot::solve_ik;
use crate::scene::{Goal, Scene};
use crate::view::{COLLIDING_GHOST, FREE_GHOST, GOAL_GHOST, START_GHOST};

/// The seed with a ball at the elbow of its last IK solution, so that some solutions collide.
fn seed_with_a_blocked_elbow() -> Scene {
    let mut scene = seed();
    let pose = scene.goal_pose().expect("the seed has a goal");
    let solutions = solve_ik(&scene.robot, &pose, &scene.start);
    let elbow = scene.robot.fk(solutions.last().expect("reachable"))[2]
        .translation
        .vector;
    scene.obstacles.push(Ball {
        center: [elbow.x, elbow.y, elbow.z],
        radius: 0.05,
    });
    scene
}

fn open_section(h: &mut egui_kittest::Harness<'_, crate::app::ArmvizApp>) {
    h.run();
    h.get_by_label("IK solutions").click();
    h.run();
}

#[test]
fn the_list_shows_every_solution_and_a_click_makes_one_the_goal() {
    let scene = seed();
    let pose = scene.goal_pose().expect("the seed has a goal");
    let expected = solve_ik(&scene.robot, &pose, &scene.start);
    assert!(expected.len() > 1, "the seed's target has several branches");
    let mut h = harness(scene);
    open_section(&mut h);

    let n = expected.len();
    for k in 1..=n {
        h.get_by_label(&format!("use solution {k} as goal"));
    }
    assert!(
        h.query_by_label(&format!("use solution {} as goal", n + 1))
            .is_none(),
        "exactly {n} rows"
    );
    assert!(
        h.query_by_label_contains(&format!("{n} solutions of the target's touch pose"))
            .is_some()
    );
    let listed: Vec<Vec<f64>> = h
        .state()
        .ik
        .solutions()
        .iter()
        .map(|s| s.q.clone())
        .collect();
    assert_eq!(listed, expected);
    // Every row named by its branch.
    for (k, solution) in h.state().ik.solutions().iter().enumerate() {
        assert!(
            solution.branch.is_some(),
            "the Puma's solutions have branches"
        );
        h.get_by_label(&format!("{}. {}", k + 1, solution.label(k)));
    }

    let current = h.state().ik.current().expect("the seed's goal is listed");
    assert_eq!(
        h.state().model.scene.goal_configuration().ok().as_ref(),
        Some(&expected[current])
    );
    let (k, chosen) = h
        .state()
        .ik
        .solutions()
        .iter()
        .enumerate()
        .find(|(k, s)| *k != current && !s.collides())
        .map(|(k, s)| (k, s.q.clone()))
        .expect("another free solution");
    h.get_by_label(&format!("use solution {} as goal", k + 1))
        .click();
    h.run();
    let scene = &h.state().model.scene;
    assert_eq!(scene.goal_configuration().expect("resolves"), chosen);
    assert_eq!(
        scene.goal,
        Some(Goal::Target(2)),
        "still touching the target"
    );
    assert_eq!(h.state().ik.current(), Some(k));
    assert!(h.state().model.is_dirty(), "an edit");
    // One undo step takes it back.
    h.state_mut().model.undo();
    h.run();
    assert_eq!(h.state().ik.current(), Some(current));
}

#[test]
fn colliding_solutions_say_what_they_hit_and_cannot_be_the_goal() {
    let mut h = harness(seed_with_a_blocked_elbow());
    open_section(&mut h);
    let solutions = h.state().ik.solutions().to_vec();
    let (k, hit) = solutions
        .iter()
        .enumerate()
        .find(|(_, s)| s.collides())
        .expect("the seed's target has a colliding solution");
    let first =
        hit.report.violations[0].describe(Some(&h.state().model.scene.robot), hit.report.clearance);
    // Under its row (and under its wrist-flipped twin's, which hits the same).
    let described = h.query_all_by_label_contains(&first).count();
    let same = solutions
        .iter()
        .filter(|s| s.report.violations.first() == hit.report.violations.first())
        .count();
    assert_eq!(described, same, "the contact is described: {first}");
    let before = h.state().model.scene.clone();
    h.get_by_label(&format!("use solution {} as goal", k + 1))
        .click();
    h.run();
    assert_eq!(h.state().model.scene, before, "a disabled button");
}

#[test]
fn ghosts_are_off_until_asked_for_and_a_hovered_row_lights_its_own() {
    let mut h = harness(seed_with_a_blocked_elbow());
    open_section(&mut h);
    let n = h.state().ik.solutions().len();
    let moving = h
        .state()
        .model
        .scene
        .robot
        .cylinders
        .iter()
        .filter(|c| c.frame != 0)
        .count();
    let translucent = |h: &egui_kittest::Harness<'_, crate::app::ArmvizApp>| {
        let frame = h.state().scene_frame();
        frame
            .cylinders
            .iter()
            .filter(|c| c.is_transparent())
            .copied()
            .collect::<Vec<_>>()
    };
    assert!(translucent(&h).is_empty(), "off by default");

    let label = h.state().ik.solutions()[1].label(1);
    h.get_by_label(&format!("2. {label}")).hover();
    h.run();
    let one = translucent(&h);
    assert_eq!(one.len(), moving, "the hovered row's arm alone");
    assert_eq!(one[0].color, h.state().ik.solutions()[1].ghost_color(true));

    h.get_by_label("Show ghosts").click();
    h.remove_cursor();
    h.run();
    let all = translucent(&h);
    assert_eq!(all.len(), n * moving, "one arm per solution");
    for (solution, arm) in h.state().ik.solutions().iter().zip(all.chunks(moving)) {
        assert_eq!(arm[0].color, solution.ghost_color(false));
    }
    assert!(all.iter().any(|c| c.color == COLLIDING_GHOST));

    // With the section closed the ghosts still follow edits: the blocking ball removed, every
    // arm is free.
    h.get_by_label("IK solutions").click();
    h.run();
    let ball = h.state().model.scene.obstacles.len() - 1;
    h.state_mut().model.remove_obstacle(ball);
    h.run();
    let all = translucent(&h);
    assert_eq!(all.len(), n * moving);
    assert!(all.iter().all(|c| c.color == FREE_GHOST));
}

#[test]
fn the_replay_shows_faint_start_and_goal_ghosts_unless_unticked() {
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    let colours = |h: &egui_kittest::Harness<'_, crate::app::ArmvizApp>| {
        let mut seen: Vec<[f32; 4]> = h
            .state()
            .scene_frame()
            .cylinders
            .iter()
            .filter(|c| c.is_transparent())
            .map(|c| c.color)
            .collect();
        seen.dedup();
        seen
    };
    assert_eq!(colours(&h), [START_GHOST, GOAL_GHOST]);
    h.get_by_label("Start and goal ghosts").click();
    h.run();
    assert!(colours(&h).is_empty());
    // Back on, and gone again outside the replay.
    h.get_by_label("Start and goal ghosts").click();
    h.run();
    assert_eq!(colours(&h), [START_GHOST, GOAL_GHOST]);
    h.state_mut().replay.mode = Mode::Pose;
    h.run();
    assert!(colours(&h).is_empty());
}

#[test]
fn clicking_a_free_ghost_in_the_3d_view_makes_it_the_goal() {
    let mut h = harness(seed());
    open_section(&mut h);
    h.get_by_label("Show ghosts").click();
    h.run();
    let view = h.get_by_label("3D view").rect();
    let size = glam::Vec2::new(view.width(), view.height());
    let current = h.state().ik.current().expect("the seed's goal is listed");
    // A free solution other than the goal, and a pixel on one of its links that no other
    // ghost or ball covers: the projection of the link's middle.
    let pick = {
        let app = h.state();
        let camera = app.viewport.camera;
        let mut scratch = crate::collision::Scratch::default();
        app.ik
            .solutions()
            .iter()
            .enumerate()
            .filter(|(k, s)| *k != current && !s.collides())
            .find_map(|(k, s)| {
                let links = app.model.world.pose_cylinders(&s.q, &mut scratch).to_vec();
                links.iter().find_map(|c| {
                    let middle = c.base + c.axis * (0.5 * c.length);
                    let middle = glam::Vec3::new(middle.x as f32, middle.y as f32, middle.z as f32);
                    let pixel = camera.project(middle, size)?;
                    let ray = camera.ray(pixel, size);
                    let clear = app.model.scene.obstacles.iter().all(|b| {
                        let centre = glam::Vec3::from_array(b.center.map(|v| v as f32));
                        let along = (centre - ray.0).dot(ray.1);
                        (ray.0 + ray.1 * along - centre).length() > b.radius as f32
                    });
                    (clear && app.ik.ghost_under(&app.model, ray) == Some(k)).then_some((k, pixel))
                })
            })
    };
    let (k, pixel) = pick.expect("some free ghost shows a link in the open");
    let goal_q = h.state().ik.solutions()[k].q.clone();
    let at = egui::Pos2::new(view.left() + pixel.x, view.top() + pixel.y);
    h.hover_at(at);
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    h.run();
    let goal = h.state().model.scene.goal_configuration().expect("a goal");
    let gap = goal
        .iter()
        .zip(&goal_q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-9, "solution {} is the goal: {gap}", k + 1);
    assert_eq!(h.state().ik.current(), Some(k));
    let notice = &h.state().notice.as_ref().expect("a notice").text;
    assert!(notice.ends_with("is now the goal"), "{notice}");
}
