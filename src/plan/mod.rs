//! Sampling-based planners in joint space, their replayable event log and path shortening.

mod config;
mod connect;
mod events;
mod goal;
mod metric;
mod nearest;
mod rrt;
mod search;
mod shortcut;
mod star;

pub use config::{Algorithm, GOAL_TOLERANCE_FACTORS, MAX_ITERATIONS, PlannerConfig};
pub use events::{BlockedExtension, Event, EventLog, NO_NODE, Outcome, Rewire, TreeSnapshot};
pub use goal::{GoalError, GoalSpec, resolve_goal};
pub use nearest::NearestIndex;
pub use search::{
    Failure, Progress, ProgressSnapshot, Prover, Sampler, SearchResult, SearchStats, distance,
};
pub use shortcut::{path_length, shorten};

use crate::collision::CollisionWorld;

/// Random shortcut attempts after the greedy pass.
pub const SHORTCUT_ROUNDS: usize = 200;

/// The endpoints inside the joint limits. Whether they collide the planners check once they
/// have measured their roots' margins (`SearchRun::colliding_endpoint`), which mostly
/// settle it.
fn check_limits(world: &CollisionWorld, start: &[f64], goal: &[f64]) -> Result<(), Failure> {
    let robot = world.robot();
    let outside = |q: &[f64]| {
        q.iter()
            .zip(&robot.links)
            .position(|(v, l)| *v < l.limits[0] || *v > l.limits[1])
    };
    if let Some(j) = outside(start) {
        return Err(Failure::StartOutsideLimits(j));
    }
    if let Some(j) = outside(goal) {
        return Err(Failure::GoalOutsideLimits(j));
    }
    Ok(())
}

/// Runs the configured planner from `start` to `goal`.
pub fn search(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
) -> SearchResult {
    search_reporting(world, start, goal, config, None)
}

/// [`search`], publishing its counters to `progress` as it goes.
pub fn search_reporting(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
    progress: Option<&Progress>,
) -> SearchResult {
    if let Err(failure) = check_limits(world, start, goal) {
        return SearchResult::refused(failure, start.len());
    }
    match config.algorithm {
        Algorithm::Rrt => rrt::goal_steered_rrt(world, start, goal, config, progress),
        Algorithm::RrtConnect => connect::rrt_connect(world, start, goal, config, progress),
        Algorithm::RrtStar => star::rrt_star(world, start, goal, config, progress),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin_scene;

    #[test]
    fn progress_ends_at_the_search_counts_and_changes_nothing() {
        let scene = builtin_scene("seed").expect("built in");
        let world = scene.collision_world();
        let goal = scene.goal_configuration().expect("a goal");
        for algorithm in Algorithm::ALL {
            let config = PlannerConfig {
                algorithm,
                max_iterations: 600,
                ..scene.planner.clone()
            };
            let progress = Progress::default();
            assert_eq!(progress.snapshot().best_cost, None);
            let reported = search_reporting(&world, &scene.start, &goal, &config, Some(&progress));
            let plain = search(&world, &scene.start, &goal, &config);
            assert_eq!(reported.log, plain.log, "{algorithm:?}: the same search");
            let now = progress.snapshot();
            assert!(now.searched);
            assert_eq!(now.iterations, reported.stats.iterations, "{algorithm:?}");
            assert_eq!(now.nodes, reported.stats.nodes, "{algorithm:?}");
            let best = reported.cost_history.last().map(|(_, c)| *c);
            assert_eq!(now.best_cost, best, "{algorithm:?}");

            // Cancelled, a search stops at its next iteration.
            let cancelled = Progress::default();
            cancelled.cancel();
            let stopped = search_reporting(&world, &scene.start, &goal, &config, Some(&cancelled));
            assert_eq!(stopped.stats.iterations, 0, "{algorithm:?}");
            assert!(stopped.path.is_err());
        }
    }
}
