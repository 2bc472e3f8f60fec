//! Regressions: inputs that once crashed or exhausted memory, one test each.

use armviz::traj::{EndConditions, MAX_SAMPLES, Method, TrajError};

/// A 10 KB `armviz traj` request of 1000 joints at dt = 1 µs asked for 10^6 samples of 1000
/// joints (32 GB) and aborted on allocation failure; the sample limit now scales with the
/// joint count (6·10^6 values), so it is refused before anything is allocated.
#[test]
fn many_joints_at_a_tiny_dt_are_refused_before_allocating() {
    let waypoints = [vec![0.0; 1000], vec![1.0; 1000]];
    for method in Method::ALL {
        let traj = method
            .build(&waypoints, &[1.0], &EndConditions::default())
            .expect("a valid trajectory");
        match traj.sample(1e-6) {
            Err(TrajError::TooManySamples { max, .. }) => assert_eq!(max, 6000),
            other => panic!(
                "{}: expected TooManySamples, got {:?}",
                method.name(),
                other.map(|s| s.len())
            ),
        }
        let samples = traj
            .sample(2e-4)
            .expect("5001 samples of 1000 joints are allowed");
        assert_eq!(samples.len(), 5001);
    }
    // Up to six joints keep the documented 10^6 samples; seven get 6·10^6 / 7.
    let refused_max = |dof: usize, dt: f64| {
        let w = [vec![0.0; dof], vec![1.0; dof]];
        let traj = Method::MinJerk
            .build(&w, &[1.0], &EndConditions::default())
            .expect("valid");
        match traj.sample(dt) {
            Err(TrajError::TooManySamples { max, .. }) => Some(max),
            _ => None,
        }
    };
    assert_eq!(refused_max(6, 1e-6), Some(MAX_SAMPLES));
    assert_eq!(refused_max(7, 1.0 / 900_000.0), Some(857_142));
}
