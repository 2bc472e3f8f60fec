//! Exact distances between the robot's solid cylinders and solid obstacles; configuration
//! checks and proven-free joint-space edges.

pub mod distance;
mod edge;
mod shapes;
mod world;

pub use edge::{EdgeReport, EdgeScratch, EdgeVerdict};
pub use shapes::{Ball, Obstacle, PosedCylinder};
pub use world::{CheckReport, CollisionWorld, PairDistance, Scratch, balls};
