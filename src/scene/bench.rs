//! Planner comparison: a planner on a scene over seeds 1..=N, each query searched and
//! shortened as `armviz plan` does, and the five-number summaries its box plots show.
//! `armviz bench` (table, JSON, `--plot`) and the window's Bench panel both report these.

use super::Scene;
use crate::collision::CollisionWorld;
use crate::plan::{self, Algorithm, PlannerConfig};

/// What one query (one seed) gave.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryOutcome {
    pub solved: bool,
    /// Search time, ms (shortening not included).
    pub ms: f64,
    pub nodes: u64,
    pub checks: u64,
    pub edges: u64,
    /// Joint-space length of the planner's path (NaN when unsolved).
    pub path_length: f64,
    /// ... and of the shortened one.
    pub shortened_length: f64,
}

/// One planner's queries on one scene.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerRuns {
    pub scene: String,
    pub planner: Algorithm,
    pub queries: Vec<QueryOutcome>,
}

impl PlannerRuns {
    pub fn solved(&self) -> usize {
        self.queries.iter().filter(|q| q.solved).count()
    }

    pub fn success_rate(&self) -> f64 {
        self.solved() as f64 / self.queries.len().max(1) as f64
    }

    /// Every query's search time, unsolved ones too (the time spent before giving up).
    pub fn times_ms(&self) -> Vec<f64> {
        self.queries.iter().map(|q| q.ms).collect()
    }

    /// Path lengths of the solved queries.
    pub fn path_lengths(&self) -> Vec<f64> {
        self.queries
            .iter()
            .filter(|q| q.solved)
            .map(|q| q.path_length)
            .collect()
    }
}

/// Plans from the scene's start to `goal` with `algorithm` and `seed`, the scene's other
/// planner settings kept.
pub fn run_query(
    scene: &Scene,
    world: &CollisionWorld,
    goal: &[f64],
    algorithm: Algorithm,
    seed: u64,
) -> QueryOutcome {
    let config = PlannerConfig {
        algorithm,
        seed,
        ..scene.planner.clone()
    };
    let searched = scene.search_to(world, goal, &config);
    let stats = &searched.result.stats;
    let (path_length, shortened_length) = match (&searched.result.path, &searched.shortened) {
        (Ok(path), Some(short)) => (plan::path_length(path), plan::path_length(short)),
        _ => (f64::NAN, f64::NAN),
    };
    QueryOutcome {
        solved: searched.result.path.is_ok(),
        ms: searched.search_ms,
        nodes: stats.nodes,
        checks: stats.collision_checks,
        edges: stats.edges,
        path_length,
        shortened_length,
    }
}

/// The value of rank `p` (0..=1, nearest rank) of `values`, sorting them; NaN when empty.
pub fn percentile(values: &mut [f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let rank = ((values.len() - 1) as f64 * p).round() as usize;
    values[rank]
}

/// A box plot's numbers (Tukey's): quartiles by linear interpolation between ranks, whiskers
/// at the farthest values within 1.5 interquartile ranges of the box, the rest outliers.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxStats {
    pub low_whisker: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub high_whisker: f64,
    pub outliers: Vec<f64>,
}

impl BoxStats {
    /// None without finite values.
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut sorted: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        if sorted.is_empty() {
            return None;
        }
        sorted.sort_by(f64::total_cmp);
        let quantile = |p: f64| {
            let rank = p * (sorted.len() - 1) as f64;
            let (below, above) = (rank.floor() as usize, rank.ceil() as usize);
            sorted[below] + (sorted[above] - sorted[below]) * (rank - below as f64)
        };
        let (q1, median, q3) = (quantile(0.25), quantile(0.5), quantile(0.75));
        let reach = 1.5 * (q3 - q1);
        let inside = |v: &&f64| **v >= q1 - reach && **v <= q3 + reach;
        let low_whisker = *sorted.iter().find(inside).unwrap_or(&q1);
        let high_whisker = *sorted.iter().rev().find(inside).unwrap_or(&q3);
        let outliers = sorted.iter().copied().filter(|v| !inside(&v)).collect();
        Some(Self {
            low_whisker,
            q1,
            median,
            q3,
            high_whisker,
            outliers,
        })
    }

    /// The smallest and largest value shown (whisker or outlier).
    pub fn extent(&self) -> (f64, f64) {
        self.outliers
            .iter()
            .fold((self.low_whisker, self.high_whisker), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_stats_are_tukeys() {
        let b = BoxStats::of(&[9.0, 1.0, 5.0, 3.0, 7.0, 2.0, 8.0, 4.0, 6.0]).expect("values");
        assert_eq!((b.q1, b.median, b.q3), (3.0, 5.0, 7.0));
        assert_eq!((b.low_whisker, b.high_whisker), (1.0, 9.0));
        assert!(b.outliers.is_empty());
        // 100 lies beyond 7 + 1.5 * 4: an outlier; the whisker stops at the last value within.
        let b = BoxStats::of(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 100.0]).expect("values");
        assert_eq!((b.q1, b.median, b.q3), (3.0, 5.0, 7.0));
        assert_eq!(b.high_whisker, 8.0);
        assert_eq!(b.outliers, vec![100.0]);
        assert_eq!(b.extent(), (1.0, 100.0));
        // Interpolated quartiles; non-finite values (unsolved lengths) are left out.
        let b = BoxStats::of(&[4.0, f64::NAN, 1.0, 2.0, 3.0]).expect("values");
        assert_eq!((b.q1, b.median, b.q3), (1.75, 2.5, 3.25));
        assert_eq!(BoxStats::of(&[f64::NAN]), None);
        assert_eq!(BoxStats::of(&[]), None);
    }

    #[test]
    fn nearest_rank_percentile() {
        let mut v = vec![4.0, 1.0, 3.0, 2.0, 5.0];
        assert_eq!(percentile(&mut v, 0.5), 3.0);
        assert_eq!(percentile(&mut v, 0.9), 5.0);
        assert!(percentile(&mut [], 0.5).is_nan());
    }
}
