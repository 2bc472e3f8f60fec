//! The view as people expect it: the replay keeps time at any frame rate, the camera fits the
//! scene and zooms in small steps toward the cursor, the plot scrubs the replay, and a running
//! plan shows its progress.

use egui::{Event, Key, Modifiers, MouseWheelSource, MouseWheelUnit, Pos2, TouchPhase, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::Vec3;

use super::{harness, harness_stepping, plan_and_pause, scratch, seed, step_until};
use crate::app::ArmvizApp;
use crate::app::replay::Mode;
use crate::app::viewport::{MIN_DISTANCE, ZOOM_STEP};
use crate::collision::{Ball, CollisionWorld, balls};
use crate::names::fmt_fixed;

/// Seconds of egui's clock, which the harness moves on by its step each frame.
fn clock(h: &Harness<'_, ArmvizApp>) -> f64 {
    h.ctx.input(|i| i.time)
}

#[test]
fn replay_speed_under_simulated_slow_frames() {
    // Three frames a second: each frame is 0.33 s after the last.
    let mut h = harness_stepping(seed(), 0.33);
    plan_and_pause(&mut h);
    let duration = h.state().model.plan.as_ref().and_then(|p| p.duration());
    let duration = duration.expect("the seed plans a trajectory");
    assert!(duration > 1.0, "a trajectory of {duration} s is too short");

    let speed = 0.5;
    h.state_mut().replay.mode = Mode::Trajectory;
    h.state_mut().replay.speed = speed;
    h.run();
    h.get_by_label("Play trajectory").click();
    h.step();
    assert!(h.state().replay.traj_playing);
    let (t0, at0) = (h.state().replay.t, clock(&h));
    // Short of the end, so the loop does not wrap.
    let frames = ((0.8 * duration / (0.33 * speed)) as usize).clamp(3, 8);
    for _ in 0..frames {
        h.step();
    }
    let elapsed = clock(&h) - at0;
    assert!(elapsed > 0.9, "{frames} frames took {elapsed} s");
    let advanced = h.state().replay.t - t0;
    // The clock and the replay add the same frame times; 1 % covers their rounding.
    let expected = speed * elapsed;
    assert!(
        (advanced - expected).abs() < 0.01 * expected,
        "the trajectory advanced {advanced} s in {elapsed} s at {speed}×"
    );

    // The tree growth keeps its rate (iterations a second) too.
    let rate = 30.0;
    {
        let replay = &mut h.state_mut().replay;
        replay.mode = Mode::Tree;
        replay.iteration = 0;
        replay.rate = rate;
        replay.tree_playing = true;
        replay.then_trajectory = false;
    }
    h.step();
    let (i0, at0) = (h.state().replay.iteration, clock(&h));
    for _ in 0..4 {
        h.step();
    }
    let expected = rate * (clock(&h) - at0);
    let advanced = (h.state().replay.iteration - i0) as f64;
    assert!(
        (advanced - expected).abs() <= 1.0,
        "the tree advanced {advanced} iterations, expected {expected}"
    );
}

/// The viewport's size (glam) and its rect on the screen.
fn view(h: &Harness<'_, ArmvizApp>) -> (glam::Vec2, egui::Rect) {
    let rect = h.get_by_label("3D view").rect();
    (glam::Vec2::new(rect.width(), rect.height()), rect)
}

/// Panics unless the tool and every obstacle's centre project inside the viewport.
fn assert_all_in_view(h: &Harness<'_, ArmvizApp>, when: &str) {
    let (size, _) = view(h);
    let app = h.state();
    let m = &app.model;
    let mut points = vec![("tool", crate::view::tool_point(&m.scene.robot, &m.q))];
    for o in &m.scene.obstacles {
        points.push(("obstacle", Vec3::from(o.center.map(|v| v as f32))));
    }
    for (what, p) in points {
        let px = app
            .viewport
            .camera
            .project(p, size)
            .unwrap_or_else(|| panic!("{when}: the {what} at {p} is behind the camera"));
        assert!(
            px.x >= 0.0 && px.y >= 0.0 && px.x <= size.x && px.y <= size.y,
            "{when}: the {what} at {p} is at {px}, outside the {size} viewport"
        );
    }
}

/// Puts the camera far off, looking at nothing.
fn lose_the_camera(h: &mut Harness<'_, ArmvizApp>) {
    let camera = &mut h.state_mut().viewport.camera;
    camera.target = Vec3::new(6.0, -4.0, 3.0);
    camera.distance = 0.5;
    camera.azimuth = 2.5;
}

#[test]
fn fit_view_frames_the_tool_and_every_obstacle() {
    let mut h = harness(seed());
    h.run();
    lose_the_camera(&mut h);
    h.run();
    h.key_press(Key::F);
    h.run();
    assert_all_in_view(&h, "after F");
    // The orbit centre is on the robot: over its base, within its reach.
    let target = h.state().viewport.camera.target;
    assert!(
        Vec3::new(target.x, target.y, 0.0).length() < 0.8 && target.z < 1.5,
        "orbits about {target}"
    );

    lose_the_camera(&mut h);
    h.get_by_label("Fit view").click();
    h.run();
    assert_all_in_view(&h, "after the Fit button");

    // A double-click: frames 50 ms apart, inside egui's 0.3 s.
    let mut quick = harness_stepping(seed(), 0.05);
    quick.run();
    lose_the_camera(&mut quick);
    quick.run();
    let (_, rect) = view(&quick);
    let at = rect.center();
    quick.hover_at(at);
    quick.step();
    for pressed in [true, false, true, false] {
        quick.event(Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        });
        quick.step();
    }
    quick.run();
    assert_all_in_view(&quick, "after a double-click");

    // Open fits the new scene.
    lose_the_camera(&mut h);
    h.get_by_label("Path").set_text_value_accesskit("shelf");
    h.get_by_label("Open").click();
    h.run();
    assert_eq!(h.state().model.scene.name, "shelf");
    assert_all_in_view(&h, "after Open");
}

fn wheel(h: &Harness<'_, ArmvizApp>, unit: MouseWheelUnit, dy: f32) {
    h.event(Event::MouseWheel {
        unit,
        delta: Vec2::new(0.0, dy),
        phase: TouchPhase::Move,
        source: MouseWheelSource::Wheel,
        modifiers: Modifiers::NONE,
    });
}

#[test]
fn wheel_zoom_is_small_steps_toward_the_cursor() {
    let mut h = harness(seed());
    h.run();
    h.key_press(Key::F);
    h.run();
    let (_, rect) = view(&h);
    let d0 = h.state().viewport.camera.distance;

    // Eight notches over the arm: 10 % each, and the camera stays out of the arm.
    h.hover_at(rect.center());
    for _ in 0..8 {
        wheel(&h, MouseWheelUnit::Line, 1.0);
        h.step();
    }
    let d8 = h.state().viewport.camera.distance;
    let expected = (d0 * ZOOM_STEP.powi(8)).max(MIN_DISTANCE);
    assert!((d8 - expected).abs() < 1e-3 * d0, "{d0} m -> {d8} m");
    let eye = h.state().viewport.camera.eye();
    let m = &h.state().model;
    let eye_ball = Ball {
        center: [eye.x, eye.y, eye.z].map(f64::from),
        radius: 0.01,
    };
    let world = CollisionWorld::new(m.scene.robot.clone(), balls(&[eye_ball]), &[], 0.0);
    assert!(
        world.check(&m.q).min_distance().is_some_and(|d| d > 0.0),
        "the camera at {eye} is inside the arm"
    );

    // A wheel that reports 120 points a notch still zooms one notch; back out.
    wheel(&h, MouseWheelUnit::Point, -120.0);
    h.step();
    let d9 = h.state().viewport.camera.distance;
    assert!((d9 - d8 / ZOOM_STEP).abs() < 1e-3 * d8, "{d8} m -> {d9} m");

    // Off centre, the point under the cursor stays under it.
    let cursor = rect.min + (rect.size() * Vec2::new(0.8, 0.3));
    let local = glam::Vec2::new(cursor.x - rect.min.x, cursor.y - rect.min.y);
    let camera = h.state().viewport.camera;
    let (eye, dir) = camera.ray(local, glam::Vec2::new(rect.width(), rect.height()));
    let under = eye + dir * (camera.distance / dir.dot(camera.basis().2));
    h.hover_at(cursor);
    wheel(&h, MouseWheelUnit::Line, 1.0);
    h.step();
    let now = h
        .state()
        .viewport
        .camera
        .project(under, glam::Vec2::new(rect.width(), rect.height()))
        .expect("in front");
    assert!((now - local).length() < 0.5, "{local} -> {now}");
}

/// Presses and releases the primary button at `at`.
fn click_at(h: &mut Harness<'_, ArmvizApp>, at: Pos2) {
    h.hover_at(at);
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    h.run();
}

#[test]
fn clicking_in_the_plot_moves_the_replay_time() {
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    let duration = h.state().model.plan.as_ref().and_then(|p| p.duration());
    let duration = duration.expect("a trajectory");
    assert_eq!(h.state().replay.mode, Mode::Tree);
    let plot = h.get_by_label("joint curves").rect();
    assert!(
        plot.right() <= 1280.0 - 300.0,
        "the plot stays inside its panel: {plot:?}"
    );

    let y = plot.center().y;
    click_at(&mut h, Pos2::new(plot.left() + 0.75 * plot.width(), y));
    let replay = &h.state().replay;
    assert_eq!(
        replay.mode,
        Mode::Trajectory,
        "the click shows the trajectory"
    );
    assert!(!replay.traj_playing);
    let late = replay.t;
    assert!(
        late > 0.55 * duration && late < duration,
        "{late} s of {duration} s"
    );

    // Dragging scrubs back.
    let from = Pos2::new(plot.left() + 0.75 * plot.width(), y);
    h.hover_at(from);
    h.drag_at(from);
    h.step();
    for i in 1..=4 {
        h.hover_at(from - Vec2::new(0.5 * plot.width() * i as f32 / 4.0, 0.0));
        h.step();
    }
    h.drop_at(from - Vec2::new(0.5 * plot.width(), 0.0));
    h.run();
    let early = h.state().replay.t;
    assert!(early < 0.45 * duration, "{early} s of {duration} s");
    assert!(
        h.query_by_label_contains(&format!("t = {}", fmt_fixed(early, 2)))
            .is_some(),
        "the caption follows"
    );
}

#[test]
fn a_running_plan_shows_its_progress_and_cancel_stops_it() {
    // No steering and a huge budget: the search runs for long, and fails in the end.
    let mut scene = seed();
    scene.planner.kp = 0.0;
    scene.planner.max_iterations = 2_000_000;
    let mut h = harness(scene);
    h.run();
    h.get_by_label("Plan").click();
    h.step();
    step_until(&mut h, "progress", |h| {
        h.state()
            .worker
            .progress()
            .is_some_and(|p| p.iterations >= 10)
    });
    h.step();
    assert!(
        h.query_by_label_contains("/ 2000000 iterations ·")
            .is_some(),
        "the progress bar counts"
    );
    assert!(
        h.state()
            .plan_status()
            .is_some_and(|m| m.text.contains(" iterations, ")),
        "the status bar too"
    );
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.state().worker.progress().is_none());
    assert!(h.query_by_label_contains("/ 2000000 iterations").is_none());
}

#[test]
fn an_export_asks_before_replacing_a_file_and_names_it_in_full() {
    let dir = scratch("export-replace");
    let path = dir.join("planned.toml");
    let json = dir.join("planned.json");
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    h.get_by_label("Path")
        .set_text_value_accesskit(&path.display().to_string());
    h.get_by_label("Export JSON").click();
    h.run();
    let notice = h.state().notice.as_ref().map(|m| m.text.clone());
    let full = std::path::absolute(&json).expect("absolute");
    assert_eq!(notice, Some(format!("wrote {}", full.display())));

    std::fs::write(&json, "mine").expect("writes");
    h.get_by_label("Export JSON").click();
    h.run();
    assert!(h.query_by_label("Replace the file?").is_some(), "it asks");
    h.get_by_label("Cancel, keep the file").click();
    h.run();
    assert_eq!(std::fs::read_to_string(&json).ok().as_deref(), Some("mine"));

    h.get_by_label("Export JSON").click();
    h.run();
    h.get_by_label("Replace").click();
    h.run();
    let text = std::fs::read_to_string(&json).expect("written");
    assert!(text.starts_with('{'), "replaced by the export");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn saving_over_another_existing_file_asks_and_saving_the_own_file_does_not() {
    let dir = scratch("save-replace");
    let other = dir.join("other.toml");
    std::fs::write(&other, "mine").expect("writes");
    let mut h = harness(seed());
    h.run();
    h.get_by_label("Path")
        .set_text_value_accesskit(&other.display().to_string());
    h.get_by_label("Save").click();
    h.run();
    assert!(h.query_by_label("Replace the file?").is_some(), "it asks");
    h.get_by_label("Cancel, keep the file").click();
    h.run();
    assert_eq!(
        std::fs::read_to_string(&other).ok().as_deref(),
        Some("mine")
    );

    h.get_by_label("Save").click();
    h.run();
    h.get_by_label("Replace").click();
    h.run();
    let saved = std::fs::read_to_string(&other).expect("written");
    assert!(saved.contains("[goal]"), "replaced by the scene: {saved}");

    // Now it is the scene's own file: saving again does not ask.
    std::fs::write(&other, "edited elsewhere").expect("writes");
    h.get_by_label("Save").click();
    h.run();
    assert!(h.query_by_label("Replace the file?").is_none());
    let saved = std::fs::read_to_string(&other).expect("written");
    assert!(saved.contains("[goal]"), "saved without asking");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn f1_opens_the_help_and_the_frame_time_readout_counts() {
    let mut h = harness(seed());
    h.run();
    assert!(h.query_by_label_contains("fit: frame the arm").is_none());
    h.key_press(Key::F1);
    h.run();
    assert!(h.query_by_label_contains("fit: frame the arm").is_some());
    h.key_press(Key::F1);
    h.run();
    assert!(h.query_by_label_contains("fit: frame the arm").is_none());

    // The harness steps 0.25 s a frame: 250 ms, 4 fps.
    h.get_by_label("Frame time").click();
    for _ in 0..5 {
        h.step();
    }
    assert!(
        h.query_by_label_contains("250.0 ms/frame · 4 fps")
            .is_some(),
        "{}",
        h.state().clock.readout()
    );
}
