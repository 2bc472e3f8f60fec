//! Exact distances between the robot's solid cylinders and solid obstacles, the floor and each
//! other; configuration checks and proven-free joint-space edges.

mod batch;
mod check;
mod contact;
mod coverage;
pub mod distance;
mod edge;
mod margins;
mod self_pairs;
mod shapes;
mod world;

pub use batch::{BATCH, BatchScratch};
pub use check::CheckReport;
pub use contact::{Contact, FloorDistance, PairDistance, SelfDistance};
pub use coverage::{Uncovered, fit_cylinders_to_links, uncovered_links};
pub use edge::{ConfigMargins, EdgeReport, EdgeScratch, EdgeVerdict};
pub use shapes::{Ball, Obstacle, PosedCylinder};
pub use world::{CollisionWorld, Scratch, WorldOptions, allowed_pairs, balls};
