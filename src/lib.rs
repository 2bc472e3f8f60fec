//! armviz: robot-arm obstacle avoidance and trajectory planning, visualised.
//!
//! Layers, each depending only on those before it: [`robot`] (DH chains, FK, Jacobian, IK),
//! [`collision`] (exact cylinder–ball distances, proven-free edges), [`plan`] (RRT family,
//! event log, shortcutting), [`traj`] (min-jerk, min-snap, B-spline, Cartesian moves, proven
//! smoothing), [`scene`] (TOML files, validation, built-in assets), [`render`] (wgpu),
//! [`app`] (the eframe window) and [`cli`] (the commands of CONTRACT.md).
//!
//! ```
//! use armviz::scene::builtin_scene;
//!
//! let scene = builtin_scene("seed").expect("built in");
//! // At q = 0 the elbow frame sits 0.4318 m out along x, at the shoulder's height.
//! let frames = scene.robot.fk(&[0.0; 6]);
//! let elbow = frames[2].translation.vector;
//! assert!((elbow.x - 0.4318).abs() < 1e-12 && (elbow.z - 0.62).abs() < 1e-12);
//! // Plan, shorten and smooth: the path ends at the goal and the trajectory is proven free.
//! let planned = scene.plan().expect("the seed scene is solvable");
//! assert_eq!(planned.path.last(), Some(&planned.goal));
//! assert!(!planned.smoothed.stops_at_waypoints);
//! ```

pub mod app;
pub mod cli;
pub mod collision;
mod names;
pub mod plan;
pub mod render;
pub mod robot;
pub mod scene;
pub mod traj;
