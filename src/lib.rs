pub mod cli;
pub mod collision;
pub mod plan;
pub mod render;
pub mod robot;
pub mod scene;
pub mod traj;
