//! The Bench panel: the chosen planners on the scene as it is, reported as the library
//! measures them.

use egui_kittest::kittest::Queryable;

use super::{harness, seed, step_until};
use crate::names::fmt_num;
use crate::plan::Algorithm;
use crate::scene::bench::{percentile, run_query};

#[test]
fn bench_panel_runs_the_chosen_planners_and_shows_what_they_measure() {
    let scene = seed();
    let mut h = harness(scene.clone());
    // The panel sits low in the scene column: scrolled to before it is opened.
    h.get_by_label("Bench").scroll_to_me();
    h.run();
    h.get_by_label("Bench").click();
    h.run();
    // rrt and rrt-connect are chosen at first; leave rrt-connect alone.
    h.get_by_label("bench rrt").scroll_to_me();
    h.run();
    h.get_by_label("bench rrt").click();
    h.run();
    h.get_by_label("Queries").set_value_accesskit(3.0);
    h.run();
    h.get_by_label("Run bench").scroll_to_me();
    h.run();
    h.get_by_label("Run bench").click();
    // A running bench repaints on every query: step, not run to a rest.
    h.step();
    // The results' table appears when the run has ended.
    step_until(&mut h, "bench", |h| {
        h.query_by_label("median path").is_some()
    });
    h.run();
    // The same queries through the library: seeds 1..=3, search then shortening.
    let (world, goal) = (
        scene.collision_world(),
        scene.goal_configuration().expect("a goal"),
    );
    let outcomes: Vec<_> = (1..=3)
        .map(|seed| run_query(&scene, &world, &goal, Algorithm::RrtConnect, seed))
        .collect();
    let solved = outcomes.iter().filter(|q| q.solved).count();
    let mut lengths: Vec<f64> = outcomes
        .iter()
        .filter(|q| q.solved)
        .map(|q| q.path_length)
        .collect();
    let median = percentile(&mut lengths, 0.5);
    assert!(h.query_by_label(&format!("{solved}/3")).is_some());
    let shown = format!("{} rad", fmt_num(median, 3));
    assert!(h.query_by_label(&shown).is_some(), "the median {shown}");
    // rrt was not chosen: no row for it.
    assert!(h.query_by_label("rrt").is_none());
    assert!(h.query_by_label("rrt-connect").is_some());
}
