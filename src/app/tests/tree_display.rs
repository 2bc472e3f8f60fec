//! The tree display options: the whole tree, only the branch to the current node, or none.

use egui_kittest::kittest::Queryable;

use super::{harness, plan_and_pause, seed};
use crate::plan::{NO_NODE, Outcome};

#[test]
fn the_tree_display_draws_the_whole_tree_the_branch_or_no_edges() {
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    let iterations = h
        .state()
        .model
        .plan
        .as_ref()
        .and_then(|p| p.log())
        .map(|l| l.iterations());
    let iterations = iterations.expect("a search");
    let k = iterations / 2;
    h.state_mut().replay.step_tree(k as i64, iterations);
    h.run();
    let k = h.state().replay.iteration;

    // The edges at iteration k and the depth of its current node, from the log itself.
    let (edges, depth) = {
        let log = h
            .state()
            .model
            .plan
            .as_ref()
            .and_then(|p| p.log())
            .expect("a log");
        let parents = log.snapshot(k).parents;
        let event = log.events[k];
        let mut node = match event.outcome {
            Outcome::Added | Outcome::Reached => event.nodes_after as usize - 1,
            _ => event.near as usize,
        };
        let mut depth = 0;
        while parents[node] != NO_NODE {
            node = parents[node] as usize;
            depth += 1;
        }
        (parents.iter().filter(|p| **p != NO_NODE).count(), depth)
    };
    assert!(
        depth >= 2 && edges > depth,
        "{edges} edges, depth {depth}: a test that can fail"
    );

    let lines = |h: &mut egui_kittest::Harness<'_, super::ArmvizApp>, option: &str| {
        h.get_by_label(option).click();
        h.run();
        h.state().scene_frame().lines.len()
    };
    h.get_by_label("Tree display").click();
    h.run();
    let hidden = lines(&mut h, "Hidden");
    let branch = lines(&mut h, "Branch");
    let all = lines(&mut h, "Whole tree");
    assert_eq!(all - hidden, edges);
    assert_eq!(branch - hidden, depth);
    let faint = |h: &egui_kittest::Harness<'_, super::ArmvizApp>| {
        let lines = h.state().scene_frame().lines;
        lines.iter().filter(|l| l.color[3] < 0.5).count()
    };
    assert_eq!(faint(&h), 0, "every edge opaque");
    h.get_by_label("Fade by age").click();
    h.run();
    assert!(faint(&h) > edges / 4, "the older edges fade: {}", faint(&h));
    h.get_by_label("iteration 0").scroll_to_me();
    assert!(
        h.query_by_label(&format!("iteration {}", iterations - 1))
            .is_some()
    );
}
