//! RRT-Connect (Kuffner & LaValle): two trees, one from each end; each iteration extends one
//! toward a sample and greedily connects the other to the new node. The next iteration
//! extends the tree with fewer nodes, the two taking turns while they are as large (LaValle's
//! balanced bidirectional search): a tree that its extensions cannot grow, one trapped in a
//! narrow passage, gets the attempts it needs, where strict turns gave it only every other
//! one; after [`REFUSALS_BEFORE_A_TURN`] refused extensions in a row the other tree takes one
//! turn, so that a tree that cannot grow at all does not starve the other, whose nodes could
//! come within a short step of it. Nearness and steps are measured in the lever-weighted
//! joint metric (`metric`).

use std::cmp::Ordering;

use super::config::PlannerConfig;
use super::events::{EventLog, NO_NODE, Refusal};
use super::metric::JointMetric;
use super::nearest::NearestIndex;
use super::search::{Failure, Nearest, Progress, SearchResult, SearchRun, branch, distance};
use crate::collision::CollisionWorld;

/// The two trees of a bidirectional search, their nodes kept in the run's log.
pub(super) struct Trees {
    /// 0 grows from the start, 1 from the goal.
    pub index: [NearestIndex; 2],
    pub roots: [u32; 2],
    /// When the trees met: the start tree's node and the goal tree's node of the free edge
    /// that joins them.
    pub joined: Option<(u32, u32)>,
    /// The metric the indices hold their points in.
    metric: JointMetric,
}

impl Trees {
    /// The start tree's node nearest `goal` in the search's metric, with its joint-space
    /// distance to it.
    pub fn nearest_to(&self, log: &EventLog, goal: &[f64]) -> Nearest {
        let mut scaled = Vec::with_capacity(goal.len());
        self.metric.scaled_into(goal, &mut scaled);
        let (id, _) = self.index[0]
            .nearest(&scaled)
            .expect("the tree has its root");
        let q = log.node(id as usize).to_vec();
        Nearest {
            gap: distance(&q, goal),
            q,
        }
    }
}

/// Grows two trees from `start` and `goal` until they meet or the iterations are spent; the
/// failure of an endpoint that collides.
pub(super) fn connect_trees(
    run: &mut SearchRun,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
) -> Result<Trees, Failure> {
    let dof = run.log.dof;
    let metric = JointMetric::of(run.prover.world);
    // Kept across iterations: the configurations an iteration steers between, and one in the
    // index's coordinates.
    let mut sample = Vec::with_capacity(dof);
    let (mut q_new, mut q_step) = (Vec::with_capacity(dof), Vec::with_capacity(dof));
    let mut scaled = Vec::with_capacity(dof);
    let mut trees = [NearestIndex::new(dof), NearestIndex::new(dof)];
    let roots = [
        run.log.add_node(start, NO_NODE, 0),
        run.log.add_node(goal, NO_NODE, 1),
    ];
    for (tree, (q, root)) in trees.iter_mut().zip([(start, roots[0]), (goal, roots[1])]) {
        metric.scaled_into(q, &mut scaled);
        tree.insert(&scaled, root);
    }
    let reach = metric.joint_reach(config.range, &run.prover.world.robot().limits());
    let proven_free = roots.map(|root| run.prover.measure_root(&run.log, root, &reach));
    if let Some(failure) = run.colliding_endpoint(start, goal, proven_free) {
        return Err(failure);
    }
    let mut joined: Option<(u32, u32)> = None;
    let mut active = 0usize;
    let mut refused_in_a_row = 0u32;

    for _ in 0..config.max_iterations {
        if !run.tick() {
            break;
        }
        let other_root = run.log.node(roots[1 - active] as usize);
        run.sampler
            .biased(config.effective_goal_bias(), other_root, &mut sample);
        metric.scaled_into(&sample, &mut scaled);
        let (near, _) = trees[active].nearest(&scaled).expect("trees have roots");
        metric.steer_into(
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
            refused_in_a_row += 1;
            active = next_tree(&trees, active, refused_in_a_row);
            continue;
        }
        refused_in_a_row = 0;
        let new = run.log.add_node(&q_new, near, active as u8);
        run.prover.keep_end(&run.log, new);
        metric.scaled_into(&q_new, &mut scaled);
        trees[active].insert(&scaled, new);

        // Connect: step the other tree toward q_new until it arrives or is stopped.
        let other = 1 - active;
        let (mut tip, _) = trees[other].nearest(&scaled).expect("trees have roots");
        loop {
            let arrived = metric.steer_into(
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
            metric.scaled_into(&q_step, &mut scaled);
            trees[other].insert(&scaled, id);
            tip = id;
        }
        run.log
            .record_added(&sample, active as u8, near, joined.is_some());
        if joined.is_some() {
            break;
        }
        active = next_tree(&trees, active, refused_in_a_row);
    }
    Ok(Trees {
        index: trees,
        roots,
        joined,
        metric,
    })
}

/// Refused extensions in a row after which the other tree takes a turn, however small the
/// one refused: 16 cost 2 % of the search time over 200 seeds on the shipped scenes (narrow
/// 12 %), 8 cost 6 % and 4 cost 10 %.
const REFUSALS_BEFORE_A_TURN: u32 = 16;

/// The tree the next iteration extends after one of `active`: the other after every
/// [`REFUSALS_BEFORE_A_TURN`] refusals in a row, else the smaller, and the other one while
/// they are as large.
fn next_tree(trees: &[NearestIndex; 2], active: usize, refused_in_a_row: u32) -> usize {
    if refused_in_a_row > 0 && refused_in_a_row.is_multiple_of(REFUSALS_BEFORE_A_TURN) {
        return 1 - active;
    }
    match trees[0].len().cmp(&trees[1].len()) {
        Ordering::Less => 0,
        Ordering::Greater => 1,
        Ordering::Equal => 1 - active,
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
    let trees = match connect_trees(&mut run, start, goal, config) {
        Ok(trees) => trees,
        Err(failure) => return SearchResult::refused(failure, start.len()),
    };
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
        None => Err(trees.nearest_to(&run.log, goal)),
    };
    run.finish(found, Vec::new())
}
