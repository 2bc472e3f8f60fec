//! What a planning query asks for.

use crate::names::spelled;

/// The planners (README, How it works: Planners).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// The seed blog's goal-steered RRT: each extension is steered toward the goal by Kp.
    Rrt,
    RrtConnect,
    RrtStar,
}

spelled!(
    Algorithm,
    "planner",
    [
        Rrt = "rrt",
        RrtConnect = "rrt-connect",
        RrtStar = "rrt-star"
    ]
);

/// The goal-steered RRT's per-joint goal tolerance, in multiples of ten steps (README, How it
/// works: Planners); joints past the sixth reuse the last factor.
pub const GOAL_TOLERANCE_FACTORS: [f64; 6] = [2.0, 2.0, 2.0, 20.0, 15.0, 15.0];

/// Parameters of one planning query.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    pub algorithm: Algorithm,
    /// Joint-space step of the goal-steered RRT, radians.
    pub step: f64,
    /// The goal-steered RRT's goal attraction weight.
    pub kp: f64,
    pub max_iterations: u64,
    pub seed: u64,
    /// Probability of sampling the goal instead of a uniform sample; `None` takes the
    /// algorithm's default (0 for the goal-steered RRT, which steers by Kp instead).
    pub goal_bias: Option<f64>,
    /// Longest extension of RRT-Connect and RRT*, radians (edges are proven, so it can be long):
    /// RRT-Connect's (and so RRT*'s until its trees meet) in the lever-weighted joint metric of
    /// `metric`, RRT*'s own in joint space.
    pub range: f64,
    /// RRT*: stop improving after this many milliseconds (None: only the iteration budget).
    pub time_budget_ms: Option<f64>,
}

/// Largest iteration budget a query may ask for; bounds memory (the event log) and time.
pub const MAX_ITERATIONS: u64 = 10_000_000;

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            // A scene that names no planner gets the one that solves the most (CONTRACT); the
            // seed scene names the blog's `rrt` itself.
            algorithm: Algorithm::RrtConnect,
            step: 0.2_f64.to_radians(),
            kp: 1.5,
            max_iterations: 15_000,
            seed: 1,
            goal_bias: None,
            range: 45.0_f64.to_radians(),
            time_budget_ms: None,
        }
    }
}

impl PlannerConfig {
    /// The goal bias in force for the configured algorithm.
    pub fn effective_goal_bias(&self) -> f64 {
        self.goal_bias.unwrap_or(match self.algorithm {
            Algorithm::Rrt => 0.0,
            Algorithm::RrtConnect | Algorithm::RrtStar => 0.05,
        })
    }

    /// The goal-steered RRT's goal tolerance per joint: `step * 10 * factor`.
    pub fn goal_tolerance(&self, dof: usize) -> Vec<f64> {
        (0..dof)
            .map(|j| {
                self.step * 10.0 * GOAL_TOLERANCE_FACTORS[j.min(GOAL_TOLERANCE_FACTORS.len() - 1)]
            })
            .collect()
    }
}
