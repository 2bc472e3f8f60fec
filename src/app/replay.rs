//! What the viewport replays: the pendant's pose, the tree's growth iteration by iteration,
//! or the trajectory in time.

use crate::view::Moment;

/// How long the tree growth takes when it auto-plays after a plan, seconds.
const AUTO_TREE_SECONDS: f64 = 4.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The pendant's pose (jogging).
    Pose,
    Tree,
    Trajectory,
}

pub struct Replay {
    pub mode: Mode,
    /// The tree iteration shown.
    pub iteration: usize,
    pub tree_playing: bool,
    /// Tree playback speed, iterations per second.
    pub rate: f64,
    /// Fractional iterations not yet shown.
    carry: f64,
    /// The trajectory time shown, seconds.
    pub t: f64,
    pub traj_playing: bool,
    pub looping: bool,
    /// Trajectory playback speed, times real time.
    pub speed: f64,
    /// Play the trajectory once the tree growth has played to its end.
    pub then_trajectory: bool,
}

impl Default for Replay {
    fn default() -> Self {
        Self {
            mode: Mode::Pose,
            iteration: 0,
            tree_playing: false,
            rate: 100.0,
            carry: 0.0,
            t: 0.0,
            traj_playing: false,
            looping: true,
            speed: 1.0,
            then_trajectory: false,
        }
    }
}

impl Replay {
    /// The moment the viewport shows.
    pub fn moment(&self) -> Moment {
        match self.mode {
            Mode::Pose => Moment::Pose,
            Mode::Tree => Moment::Tree(self.iteration),
            Mode::Trajectory => Moment::Trajectory(self.t),
        }
    }

    /// After a fresh plan: play the tree growth from the start in a few seconds, then the
    /// trajectory.
    pub fn start_tree(&mut self, iterations: usize) {
        self.mode = Mode::Tree;
        self.iteration = 0;
        self.carry = 0.0;
        self.rate = (iterations as f64 / AUTO_TREE_SECONDS)
            .clamp(10.0, 10_000.0)
            .round();
        self.tree_playing = true;
        self.then_trajectory = true;
        self.t = 0.0;
        self.traj_playing = false;
    }

    /// After a live replan: keep showing the trajectory, from its start.
    pub fn start_trajectory(&mut self) {
        self.mode = Mode::Trajectory;
        self.t = 0.0;
        self.traj_playing = true;
    }

    /// Shows the trajectory at `t` seconds, paused (the plot was clicked or dragged there).
    pub fn scrub(&mut self, t: f64) {
        self.mode = Mode::Trajectory;
        self.t = t;
        self.traj_playing = false;
        self.tree_playing = false;
        self.then_trajectory = false;
    }

    /// Steps the tree by `delta` iterations within `0..iterations`, pausing playback.
    pub fn step_tree(&mut self, delta: i64, iterations: usize) {
        self.mode = Mode::Tree;
        self.tree_playing = false;
        self.then_trajectory = false;
        let last = iterations.saturating_sub(1) as i64;
        self.iteration = (self.iteration as i64 + delta).clamp(0, last) as usize;
    }

    /// Advances playback by `dt` seconds; returns true while anything is playing.
    pub fn advance(&mut self, dt: f64, iterations: usize, duration: Option<f64>) -> bool {
        match self.mode {
            Mode::Pose => false,
            Mode::Tree if self.tree_playing => {
                self.carry += self.rate * dt;
                let whole = self.carry.floor();
                self.carry -= whole;
                let last = iterations.saturating_sub(1);
                self.iteration = (self.iteration + whole as usize).min(last);
                if self.iteration >= last {
                    self.tree_playing = false;
                    if self.then_trajectory && duration.is_some() {
                        self.then_trajectory = false;
                        self.start_trajectory();
                    }
                }
                true
            }
            Mode::Trajectory if self.traj_playing => {
                let Some(duration) = duration else {
                    self.traj_playing = false;
                    return false;
                };
                self.t += dt * self.speed;
                if self.t > duration {
                    if self.looping && duration > 0.0 {
                        self.t %= duration;
                    } else {
                        self.t = duration;
                        self.traj_playing = false;
                    }
                }
                true
            }
            _ => false,
        }
    }
}
