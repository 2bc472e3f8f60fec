//! Path shortening: greedy and random shortcuts, each edge proven free.
//!
//! Every edge of the result is either proven here or a sub-segment of an edge that was
//! proven before (a sub-segment of a free straight edge is free), so the result stays proven.

use super::search::{Prover, Sampler, distance};

/// Total joint-space length of a path.
pub fn path_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| distance(&w[0], &w[1])).sum()
}

/// From each waypoint, jump to the farthest later one that it sees directly.
fn greedy(prover: &mut Prover, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out = vec![path[0].clone()];
    let mut at = 0;
    while at + 1 < path.len() {
        let mut next = at + 1;
        for j in (at + 2..path.len()).rev() {
            if prover.edge(&path[at], &path[j]).is_free() {
                next = j;
                break;
            }
        }
        out.push(path[next].clone());
        at = next;
    }
    out
}

fn lerp(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
}

/// Greedy shortcuts, then `rounds` random ones between points on two segments, then greedy
/// again to drop waypoints the random pass made redundant.
pub fn shorten(
    prover: &mut Prover,
    path: &[Vec<f64>],
    sampler: &mut Sampler,
    rounds: usize,
) -> Vec<Vec<f64>> {
    if path.len() < 3 {
        return path.to_vec();
    }
    let mut current = greedy(prover, path);
    for _ in 0..rounds {
        if current.len() < 3 {
            break;
        }
        let segments = current.len() - 1;
        let mut a = sampler.index(segments);
        let mut b = sampler.index(segments);
        if a == b {
            continue;
        }
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        let x = lerp(&current[a], &current[a + 1], sampler.unit());
        let y = lerp(&current[b], &current[b + 1], sampler.unit());
        let old: f64 = distance(&x, &current[a + 1])
            + path_length(&current[a + 1..=b])
            + distance(&current[b], &y);
        if distance(&x, &y) + 1e-12 >= old {
            continue;
        }
        if prover.edge(&x, &y).is_free() {
            let mut next = current[..=a].to_vec();
            next.push(x);
            next.push(y);
            next.extend_from_slice(&current[b + 1..]);
            current = next;
        }
    }
    let mut out = greedy(prover, &current);
    out.dedup();
    out
}
