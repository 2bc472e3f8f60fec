//! Nearest-neighbour index over joint vectors: an incremental kd-tree with bucket leaves.
//!
//! Written here rather than taken from kiddo because kiddo fixes the dimension at compile time
//! and a chain's joint count is a runtime value. Below `BUCKET` points it is a linear scan.

/// Points per leaf before it splits.
const BUCKET: usize = 24;
/// Up to this many points a linear scan beats the tree (`benches/planning.rs`: at 16 points
/// 113 ns against 265 ns, even at 64, the tree ahead from 256).
const LINEAR_BELOW: usize = 64;

#[derive(Debug, Clone)]
enum KdNode {
    Leaf(Vec<u32>),
    Split {
        dim: usize,
        value: f64,
        left: usize,
        right: usize,
    },
}

/// Points with an item id each; Euclidean metric (RRT-Connect gives it its points in the
/// coordinates of its lever-weighted metric, where that metric is Euclidean).
#[derive(Debug, Clone)]
pub struct NearestIndex {
    dof: usize,
    points: Vec<f64>,
    items: Vec<u32>,
    nodes: Vec<KdNode>,
}

/// What a kd-tree search keeps of the points offered to it (squared distance, slot), and the
/// squared distance past which a cell cannot hold anything it would keep.
trait Candidates {
    fn bound(&self) -> f64;
    fn offer(&mut self, d: f64, slot: u32);
}

/// The nearest point so far; ties go to the lower slot.
struct One(f64, u32);

impl Candidates for One {
    fn bound(&self) -> f64 {
        self.0
    }

    fn offer(&mut self, d: f64, slot: u32) {
        if d < self.0 || (d == self.0 && slot < self.1) {
            *self = One(d, slot);
        }
    }
}

/// The `k` nearest points within squared distance `r2` so far, nearest first; ties go to the
/// lower slot.
struct Nearest {
    k: usize,
    r2: f64,
    best: Vec<(f64, u32)>,
}

impl Candidates for Nearest {
    /// The k-th best distance once k are held, else the radius.
    fn bound(&self) -> f64 {
        if self.best.len() == self.k {
            self.best[self.k - 1].0
        } else {
            self.r2
        }
    }

    fn offer(&mut self, d: f64, slot: u32) {
        if d <= self.bound() {
            let at = self
                .best
                .partition_point(|&(bd, bs)| bd < d || (bd == d && bs < slot));
            self.best.insert(at, (d, slot));
            self.best.truncate(self.k);
        }
    }
}

impl NearestIndex {
    pub fn new(dof: usize) -> Self {
        Self {
            dof,
            points: Vec::new(),
            items: Vec::new(),
            nodes: vec![KdNode::Leaf(Vec::new())],
        }
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    fn point(&self, slot: u32) -> &[f64] {
        let s = slot as usize * self.dof;
        &self.points[s..s + self.dof]
    }

    pub fn insert(&mut self, q: &[f64], item: u32) {
        let slot = self.items.len() as u32;
        self.points.extend_from_slice(q);
        self.items.push(item);
        let mut at = 0;
        loop {
            match &mut self.nodes[at] {
                KdNode::Split {
                    dim,
                    value,
                    left,
                    right,
                } => at = if q[*dim] < *value { *left } else { *right },
                KdNode::Leaf(slots) => {
                    slots.push(slot);
                    if slots.len() > BUCKET {
                        self.split(at);
                    }
                    return;
                }
            }
        }
    }

    /// Splits a full leaf at the median of its widest dimension.
    fn split(&mut self, at: usize) {
        let KdNode::Leaf(slots) = &self.nodes[at] else {
            return;
        };
        let mut slots = slots.clone();
        let (dim, spread) = (0..self.dof)
            .map(|d| {
                let (lo, hi) =
                    slots
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &s| {
                            let v = self.point(s)[d];
                            (lo.min(v), hi.max(v))
                        });
                (d, hi - lo)
            })
            .fold(
                (0, -1.0),
                |best, cur| if cur.1 > best.1 { cur } else { best },
            );
        if spread <= 0.0 {
            return; // all points coincide: keep one oversized leaf
        }
        slots.sort_by(|a, b| self.point(*a)[dim].total_cmp(&self.point(*b)[dim]));
        let mid = slots.len() / 2;
        let value = self.point(slots[mid])[dim];
        let (left, right): (Vec<u32>, Vec<u32>) =
            slots.iter().partition(|&&s| self.point(s)[dim] < value);
        if left.is_empty() {
            return; // the median equals the minimum: no useful split yet
        }
        let left_id = self.nodes.len();
        self.nodes.push(KdNode::Leaf(left));
        self.nodes.push(KdNode::Leaf(right));
        self.nodes[at] = KdNode::Split {
            dim,
            value,
            left: left_id,
            right: left_id + 1,
        };
    }

    fn distance_sq(&self, slot: u32, q: &[f64]) -> f64 {
        self.point(slot)
            .iter()
            .zip(q)
            .map(|(a, b)| (a - b) * (a - b))
            .sum()
    }

    /// The item nearest `q` and its squared distance; ties go to the earliest inserted.
    pub fn nearest(&self, q: &[f64]) -> Option<(u32, f64)> {
        if self.items.len() <= LINEAR_BELOW {
            return self.nearest_linear(q);
        }
        // The cell offsets on the stack, and no list: a search asks once or twice an iteration.
        const ON_STACK: usize = 16;
        let mut best = One(f64::INFINITY, u32::MAX);
        if self.dof <= ON_STACK {
            self.search_in(0, q, 0.0, &mut [0.0; ON_STACK][..self.dof], &mut best);
        } else {
            self.search_in(0, q, 0.0, &mut vec![0.0; self.dof], &mut best);
        }
        // None only where no distance compared (a NaN query), as the k-nearest search gives.
        let One(d, slot) = best;
        (slot != u32::MAX).then(|| (self.items[slot as usize], d))
    }

    /// The `k` nearest items within `radius` of `q`, nearest first (ties by insertion order).
    pub fn nearest_k(&self, q: &[f64], k: usize, radius: f64) -> Vec<(u32, f64)> {
        let mut found = Nearest {
            k,
            r2: if radius.is_finite() {
                radius * radius
            } else {
                f64::INFINITY
            },
            best: Vec::with_capacity(k + 1),
        };
        if k > 0 {
            self.search_in(0, q, 0.0, &mut vec![0.0; self.dof], &mut found);
        }
        found
            .best
            .into_iter()
            .map(|(d, s)| (self.items[s as usize], d))
            .collect()
    }

    /// Offers `found` every point of the subtree at `at` that its bound does not rule out.
    ///
    /// Cells are pruned by their full squared distance to `q`, kept incrementally per
    /// dimension (Arya & Mount), not by the one split gap: in six dimensions the one-gap test
    /// visits most leaves whenever the sample lies far from the tree, as RRT samples do.
    fn search_in(
        &self,
        at: usize,
        q: &[f64],
        cell_distance: f64,
        offsets: &mut [f64],
        found: &mut impl Candidates,
    ) {
        match &self.nodes[at] {
            KdNode::Leaf(slots) => {
                for &s in slots {
                    found.offer(self.distance_sq(s, q), s);
                }
            }
            KdNode::Split {
                dim,
                value,
                left,
                right,
            } => {
                let gap = q[*dim] - value;
                let (first, second) = if gap < 0.0 {
                    (*left, *right)
                } else {
                    (*right, *left)
                };
                self.search_in(first, q, cell_distance, offsets, found);
                let old = offsets[*dim];
                let far_distance = cell_distance - old * old + gap * gap;
                if far_distance <= found.bound() {
                    offsets[*dim] = gap;
                    self.search_in(second, q, far_distance, offsets, found);
                    offsets[*dim] = old;
                }
            }
        }
    }

    /// Linear-scan nearest, the reference the kd-tree is tested and benchmarked against.
    pub fn nearest_linear(&self, q: &[f64]) -> Option<(u32, f64)> {
        (0..self.items.len() as u32)
            .map(|s| (s, self.distance_sq(s, q)))
            .fold(None, |best: Option<(u32, f64)>, cur| match best {
                Some(b) if b.1 <= cur.1 => Some(b),
                _ => Some(cur),
            })
            .map(|(s, d)| (self.items[s as usize], d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a coarse grid tie often: past the linear scan's size the tree's nearest gives
    /// the k-nearest search's first item and the linear scan's, ties to the earliest inserted,
    /// for six joints (cell offsets on the stack) and for twenty (on the heap); a NaN query
    /// finds nothing.
    #[test]
    fn the_nearest_node_breaks_ties_as_the_other_searches_do() {
        for dof in [6, 20] {
            let mut index = NearestIndex::new(dof);
            let grid = |i: usize, d: usize| ((i * 7 + d * 3) % 5) as f64 * 0.5;
            for i in 0..400 {
                let q: Vec<f64> = (0..dof).map(|d| grid(i % 37, d)).collect();
                index.insert(&q, i as u32);
            }
            for probe in 0..60 {
                let q: Vec<f64> = (0..dof)
                    .map(|d| grid(probe, d) + 0.25 * (d % 2) as f64)
                    .collect();
                let found = index.nearest(&q);
                assert_eq!(found, index.nearest_linear(&q), "dof {dof}, probe {probe}");
                assert_eq!(
                    found,
                    index.nearest_k(&q, 1, f64::INFINITY).first().copied()
                );
            }
            assert_eq!(index.nearest(&vec![f64::NAN; dof]), None);
        }
    }
}
