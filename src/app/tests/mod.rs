//! The window driven headless through egui_kittest and its AccessKit tree, on the software
//! adapter (lavapipe or llvmpipe) so the 3D view is drawn through the paint callback too.

use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::{Harness, SnapshotOptions};

use super::replay::Mode;
use super::{ArmvizApp, Startup};
use crate::scene::{Goal, JointLimit, Scene, builtin_scene};
use scratch::scratch;

mod bench;
mod cspace;
mod film;
mod ghosts;
mod honesty;
mod pendant;
mod random_edits;
#[path = "../../../tests/common/scratch.rs"]
mod scratch;
mod status;
mod tree_display;
mod view;
mod work;

fn seed() -> Scene {
    builtin_scene("seed").expect("the seed scene is built in")
}

/// The app on `scene` with autosave off, so no test reads or writes the user's state folder.
fn harness(scene: Scene) -> Harness<'static, ArmvizApp> {
    harness_stepping(scene, 1.0 / 4.0)
}

/// [`harness`] whose frames are `step_dt` seconds apart.
fn harness_stepping(scene: Scene, step_dt: f32) -> Harness<'static, ArmvizApp> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(step_dt)
        .wgpu()
        .build_eframe(move |cc| {
            let startup = Startup {
                autosave: None,
                plan_now: false,
            };
            ArmvizApp::with_startup(cc, scene, None, startup)
        })
}

/// Steps the window until `done` holds of it (a background thread's result has arrived);
/// fails after two minutes, saying that no `what` came.
fn step_until(
    h: &mut Harness<'_, ArmvizApp>,
    what: &str,
    done: impl Fn(&Harness<'_, ArmvizApp>) -> bool,
) {
    let began = Instant::now();
    while !done(h) {
        assert!(
            began.elapsed() < Duration::from_secs(120),
            "no {what} after two minutes"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
}

/// Steps until the worker's plan has arrived.
fn wait_for_plan(h: &mut Harness<'_, ArmvizApp>) {
    step_until(h, "plan", |h| h.state().model.plan.is_some());
    h.step();
}

/// Presses Plan, waits for the result and stops the auto-play where the tree begins.
fn plan_and_pause(h: &mut Harness<'_, ArmvizApp>) {
    h.get_by_label("Plan").click();
    wait_for_plan(h);
    h.get_by_label("Pause tree").click();
    h.run();
}

#[test]
fn plan_grows_a_tree_that_the_replay_slider_spans() {
    let mut h = harness(seed());
    h.run();
    assert!(h.state().model.plan.is_none());
    assert!(
        h.query_by_label("Iteration").is_none(),
        "no replay before planning"
    );
    plan_and_pause(&mut h);

    let plan = h.state().model.plan.as_ref().expect("a plan");
    assert!(
        plan.planned().is_some(),
        "the seed scene plans: {:?}",
        plan.outcome.as_ref().err()
    );
    let log = plan.log().expect("a search log");
    assert!(log.node_count() > 1, "the tree has grown");
    let iterations = log.iterations();
    assert_eq!(h.state().replay.mode, Mode::Tree);
    let slider = h
        .get_by_role_and_label(Role::Slider, "Iteration")
        .accesskit_node();
    // Counted from 1, as the planner's statistics count them.
    assert_eq!(slider.min_numeric_value(), Some(1.0));
    assert_eq!(slider.max_numeric_value(), Some(iterations as f64));

    // An edit after planning marks the plan outdated instead of changing it.
    h.get_by_label("Add obstacle").click();
    h.run();
    assert!(h.state().model.plan_outdated());
    assert!(
        h.query_by_label_contains("outdated: the scene was edited after planning")
            .is_some()
    );
    assert_eq!(
        h.state()
            .model
            .plan
            .as_ref()
            .and_then(|p| p.log())
            .map(|l| l.iterations()),
        Some(iterations)
    );
}

#[test]
fn stepping_the_replay_moves_the_marked_node() {
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    let markers = |h: &Harness<'_, ArmvizApp>| h.state().scene_frame().markers;
    let before = markers(&h);
    assert_eq!(before.len(), 3, "sample, nearest and new node are marked");
    let at = h.state().replay.iteration;

    h.get_by_label("step +10").click();
    h.run();
    assert_eq!(h.state().replay.iteration, at + 10);
    let after = markers(&h);
    assert_ne!(
        before[2].position, after[2].position,
        "the new node moved on"
    );
    assert_ne!(before[0].position, after[0].position, "so did the sample");

    h.get_by_label("step -1").click();
    h.run();
    assert_eq!(h.state().replay.iteration, at + 9);
}

#[test]
fn editing_a_dh_value_changes_the_tool_readout() {
    let mut h = harness(seed());
    h.get_by_label("Robot").click();
    h.run();
    let readout =
        |h: &Harness<'_, ArmvizApp>| h.get_by_label_contains("XYZ").value().expect("a readout");
    let before = readout(&h);

    h.get_by_label("joint 3 a").set_text_value_accesskit("0.5");
    h.run();
    assert_eq!(h.state().model.scene.robot.links[2].a, 0.5);
    assert_ne!(readout(&h), before, "FK follows the table");

    // A bad value is flagged and the last valid robot stays.
    h.get_by_label("joint 3 min")
        .set_text_value_accesskit("200");
    h.run();
    assert!(
        h.query_by_label_contains("lower limit").is_some(),
        "the limit error is shown"
    );
    let robot = &h.state().model.scene.robot;
    assert_eq!(robot.links[2].limits, seed().robot.links[2].limits);
    assert_eq!(robot.links[2].a, 0.5);
}

#[test]
fn jogging_plus_x_moves_the_tool_ten_millimetres() {
    let mut h = harness(seed());
    // Away from the wrist singularity of the zero pose.
    h.state_mut()
        .model
        .set_q(vec![0.1, -0.4, 0.3, 0.2, 0.7, -0.3]);
    h.run();
    let tool = |h: &Harness<'_, ArmvizApp>| {
        let m = &h.state().model;
        m.scene.robot.tool_pose(&m.q)
    };
    let before = tool(&h);
    h.get_by_label("+X").click();
    h.run();
    let after = tool(&h);
    let moved = after.translation.vector - before.translation.vector;
    assert!((moved.x - 0.010).abs() < 1e-6, "moved {moved:?}");
    assert!(
        moved.y.abs() < 1e-6 && moved.z.abs() < 1e-6,
        "moved {moved:?}"
    );
    assert!((after.rotation.matrix() - before.rotation.matrix()).norm() < 1e-6);
    assert_eq!(h.state().replay.mode, Mode::Pose);
}

#[test]
fn obstacles_are_added_and_removed() {
    let mut h = harness(seed());
    h.run();
    let count = |h: &Harness<'_, ArmvizApp>| h.state().model.scene.obstacles.len();
    assert_eq!(count(&h), 5);

    h.get_by_label("Add obstacle").click();
    h.run();
    assert_eq!(count(&h), 6);
    assert_eq!(h.state().model.selected, Some(5));
    assert!(
        h.query_by_label("centre x (m)").is_some(),
        "the new obstacle's fields show"
    );

    // Removing an obstacle before the target renumbers the goal.
    h.get_by_label("remove obstacle 0").click();
    h.run();
    assert_eq!(count(&h), 5);
    assert_eq!(h.state().model.scene.goal, Some(Goal::Target(1)));
    h.get_by_label("remove obstacle 4").click();
    h.run();
    assert_eq!(count(&h), 4);
    assert!(h.state().model.is_dirty());
}

#[test]
fn open_save_open_round_trips_a_scene() {
    let dir = scratch("round-trip");
    let path = dir.join("edited.toml");
    let mut h = harness(seed());
    h.get_by_label("Add obstacle").click();
    h.state_mut().model.edit(|s| {
        s.planner.kp = 2.25;
        s.trajectory.v_max = JointLimit::Same(0.8);
    });
    h.run();
    let edited = h.state().model.scene.clone();

    h.get_by_label("Path")
        .set_text_value_accesskit(&path.display().to_string());
    h.get_by_label("Save").click();
    h.run();
    assert!(
        !h.state().model.is_dirty(),
        "{:?}",
        h.state().notice.as_ref().map(|s| &s.text)
    );
    // The file stands alone: the library (and so `armviz plan`) loads the same scene.
    assert_eq!(Scene::load(&path).expect("the saved file loads"), edited);

    h.get_by_label("remove obstacle 5").click();
    h.run();
    assert_ne!(h.state().model.scene, edited);
    h.get_by_label("Open").click();
    h.run();
    h.get_by_label("Discard changes and open").click();
    h.run();
    assert_eq!(h.state().model.scene, edited);
    assert_eq!(h.state().model.path.as_deref(), Some(path.as_path()));
    assert!(!h.state().model.is_dirty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn window_snapshot() {
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    for _ in 0..30 {
        h.get_by_label("step +10").click();
        h.step();
    }
    h.remove_cursor();
    h.run();
    // Timings differ run to run, and so does the width of their text: the masks reach past it.
    for text in ["path found in", "took "] {
        let rect = h.get_by_label_contains(text).rect();
        h.mask(rect.with_max_x(rect.max.x + 80.0));
    }
    // The snapshot is taken on Vulkan (lavapipe, what CI installs); GL (llvmpipe) rasterises
    // ~700 edge pixels of the arm and its translucent ghosts differently. A moved ball or a
    // missing link differs in thousands, a changed layout in far more.
    let options = SnapshotOptions::new().max_failed_pixels(1000);
    h.snapshot_options("app_window", &options);
}

#[test]
fn the_json_export_describes_the_plan_as_planned() {
    let dir = scratch("export-json");
    let path = dir.join("planned.toml");
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    let planned = h.state().model.scene.clone();
    // Edits after planning do not leak into the export of that plan.
    h.state_mut().model.edit(|s| {
        s.trajectory.dt *= 2.0;
        s.planner.algorithm = crate::plan::Algorithm::RrtStar;
        s.planner.seed = 99;
    });
    h.get_by_label("Path")
        .set_text_value_accesskit(&path.display().to_string());
    h.get_by_label("Export JSON").click();
    h.run();
    let text = std::fs::read_to_string(dir.join("planned.json")).unwrap_or_else(|e| {
        panic!(
            "no export ({e}); status: {:?}",
            h.state().notice.as_ref().map(|s| &s.text)
        )
    });
    let json: serde_json::Value = serde_json::from_str(&text).expect("the export is JSON");
    let numbers = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .expect("an array")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect()
    };
    let samples = &json["trajectory"]["samples"];
    assert_eq!(numbers(&samples[0]["q"]), planned.start);
    assert_eq!(samples[1]["t"].as_f64(), Some(planned.trajectory.dt));
    assert_eq!(json["stats"]["seed"], planned.planner.seed);
    assert_eq!(json["stats"]["planner"], planned.planner.algorithm.name());
    assert_eq!(json["trajectory"]["method"], "min-jerk");
    assert_eq!(json["trajectory"]["smoothing"]["stops_at_waypoints"], false);
    std::fs::remove_dir_all(&dir).ok();
}
