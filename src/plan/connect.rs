//! RRT-Connect (Kuffner & LaValle): two trees, one from each end; each iteration extends one
//! toward a sample and greedily connects the other to the new node, then they swap roles.

use super::config::PlannerConfig;
use super::events::{NO_NODE, Refusal};
use super::nearest::NearestIndex;
use super::search::{Nearest, Progress, SearchResult, SearchRun, branch, steer_into};
use crate::collision::CollisionWorld;

/// The two trees of a bidirectional search, their nodes kept in the run's log.
pub(super) struct Trees {
    /// 0 grows from the start, 1 from the goal.
    pub index: [NearestIndex; 2],
    pub roots: [u32; 2],
    /// When the trees met: the start tree's node and the goal tree's node of the free edge
    /// that joins them.
    pub joined: Option<(u32, u32)>,
}

/// Grows two trees from `start` and `goal` until they meet or the iterations are spent.
pub(super) fn connect_trees(
    run: &mut SearchRun,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
) -> Trees {
    let dof = run.log.dof;
    let mut trees = [NearestIndex::new(dof), NearestIndex::new(dof)];
    let roots = [
        run.log.add_node(start, NO_NODE, 0),
        run.log.add_node(goal, NO_NODE, 1),
    ];
    trees[0].insert(start, roots[0]);
    trees[1].insert(goal, roots[1]);
    for root in roots {
        run.prover.measure_root(&run.log, root, config.range);
    }
    // Kept across iterations: the configurations an iteration steers between.
    let mut sample = Vec::with_capacity(dof);
    let (mut q_new, mut q_step) = (Vec::with_capacity(dof), Vec::with_capacity(dof));
    let mut joined: Option<(u32, u32)> = None;
    let mut active = 0usize;

    for _ in 0..config.max_iterations {
        if !run.tick() {
            break;
        }
        let other_root = run.log.node(roots[1 - active] as usize);
        run.sampler
            .biased(config.effective_goal_bias(), other_root, &mut sample);
        let (near, _) = trees[active].nearest(&sample).expect("trees have roots");
        steer_into(
            run.log.node(near as usize),
            &sample,
            config.range,
            &mut q_new,
        );
        let refusal = if q_new == run.log.node(near as usize) {
            Some(Refusal::Degenerate)
        } else {
            Refusal::of(&run.prover.edge_from(&run.log, near, &q_new).verdict)
        };
        if let Some(refusal) = refusal {
            run.log
                .record_refused(&sample, active as u8, near, &q_new, refusal);
            active = 1 - active;
            continue;
        }
        let new = run.log.add_node(&q_new, near, active as u8);
        run.prover.keep_end(&run.log, new);
        trees[active].insert(&q_new, new);

        // Connect: step the other tree toward q_new until it arrives or is stopped.
        let other = 1 - active;
        let (mut tip, _) = trees[other].nearest(&q_new).expect("trees have roots");
        loop {
            let arrived = steer_into(
                run.log.node(tip as usize),
                &q_new,
                config.range,
                &mut q_step,
            );
            if !run.prover.edge_from(&run.log, tip, &q_step).is_free() {
                break;
            }
            if arrived {
                joined = Some(if active == 0 { (new, tip) } else { (tip, new) });
                break;
            }
            let id = run.log.add_node(&q_step, tip, other as u8);
            run.prover.keep_end(&run.log, id);
            trees[other].insert(&q_step, id);
            tip = id;
        }
        run.log
            .record_added(&sample, active as u8, near, joined.is_some());
        if joined.is_some() {
            break;
        }
        active = other;
    }
    Trees {
        index: trees,
        roots,
        joined,
    }
}

pub fn rrt_connect(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
    progress: Option<&Progress>,
) -> SearchResult {
    let mut run = SearchRun::new(world, config, progress);
    let trees = connect_trees(&mut run, start, goal, config);
    let found = match trees.joined {
        Some((start_side, goal_side)) => {
            let mut path = branch(&run.log, &run.log.first_parent, start_side);
            let mut back = branch(&run.log, &run.log.first_parent, goal_side);
            back.reverse();
            // The two sides meet in the same configuration when the connect step arrived.
            if path.last() == back.first() {
                back.remove(0);
            }
            path.extend(back);
            Ok(path)
        }
        None => Err(Nearest::in_index(&trees.index[0], &run.log, goal)),
    };
    run.finish(found, Vec::new())
}
