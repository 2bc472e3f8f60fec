//! armviz: robot-arm obstacle avoidance and trajectory planning, visualised.
//!
//! Layers, each depending only on those before it: [`robot`] (DH chains, FK, Jacobian, IK),
//! [`collision`] (exact distances to balls, the floor and the arm itself; proven-free edges), [`plan`] (RRT family,
//! event log, shortcutting), [`traj`] (min-jerk, min-snap, B-spline, Cartesian moves, proven
//! smoothing), [`scene`] (TOML files, validation, built-in assets), [`render`] (wgpu),
//! [`view`] (a scene and its plan at one moment of the replay, as a frame to render),
//! [`app`] (the eframe window) and [`cli`] (the commands of the README).
//!
//! The README's section "As a library" shows a plan from scene to proven trajectory.

pub mod app;
pub mod cli;
pub mod collision;
mod names;
pub mod plan;
pub mod render;
pub mod robot;
pub mod scene;
pub mod traj;
pub mod view;

/// The README's Rust examples, compiled and run as doctests so they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
