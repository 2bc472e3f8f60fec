//! IK solutions: every solution of the goal pose, named by branch, free or colliding (and
//! with what), shown as ghost arms in the 3D view; one of them can be made the goal.

use egui::{Grid, RichText, Ui};
use glam::Vec3;

use super::jog::contacts;
use super::{ERROR_COLOR, OK_COLOR, fixed_line};
use crate::app::state::Model;
use crate::app::status::{Message, Tone};
use crate::app::viewport::ray_capsule;
use crate::render::CylinderInstance;
use crate::scene::Goal;
use crate::view::{FREE_GHOST, IkSolution, ghost_cylinders, goal_solutions, solution_ghosts};

/// Joint distance under which a listed solution is the goal configuration (a joint goal is
/// typed or jogged, so it matches its recomputed solution only to rounding).
const SAME_CONFIGURATION: f64 = 1e-6;

/// The goal's IK solutions as last computed, and what the user points at.
pub struct IkPanel {
    /// Draw every solution's ghost (off: only the row hovered or selected).
    pub show_ghosts: bool,
    /// Draw the plan's start and goal as faint ghosts while the tree or trajectory replays.
    pub replay_ghosts: bool,
    hovered: Option<usize>,
    selected: Option<usize>,
    /// The scene revision the solutions are for.
    revision: Option<u64>,
    solutions: Vec<IkSolution>,
    /// Which of them the planner goes to.
    current: Option<usize>,
}

impl Default for IkPanel {
    fn default() -> Self {
        Self {
            show_ghosts: false,
            replay_ghosts: true,
            hovered: None,
            selected: None,
            revision: None,
            solutions: Vec::new(),
            current: None,
        }
    }
}

impl IkPanel {
    /// Recomputes the solutions after an edit (the goal, an obstacle or the robot moved).
    pub fn refresh(&mut self, model: &Model) {
        if self.revision == Some(model.revision) {
            return;
        }
        self.revision = Some(model.revision);
        self.solutions = goal_solutions(&model.scene, &model.world);
        let goal = model.scene.goal_configuration().ok();
        self.current = goal.and_then(|g| {
            self.solutions.iter().position(|s| {
                s.q.iter()
                    .zip(&g)
                    .all(|(a, b)| (a - b).abs() < SAME_CONFIGURATION)
            })
        });
        if self.selected.is_some_and(|k| k >= self.solutions.len()) {
            self.selected = None;
        }
    }

    #[cfg(test)]
    pub fn solutions(&self) -> &[IkSolution] {
        &self.solutions
    }

    /// Index of the solution the planner goes to, if it is among them.
    #[cfg(test)]
    pub fn current(&self) -> Option<usize> {
        self.current
    }

    /// True when [`Self::ghosts`] draws anything: only then does the 3D view need the
    /// solutions kept up to date (a numerically solved robot takes a while for each).
    pub fn draws_ghosts(&self) -> bool {
        self.show_ghosts || self.hovered.is_some() || self.selected.is_some()
    }

    /// The ghost arms the 3D view draws: all solutions with "Show ghosts", else only the one
    /// the pointer is on or that is selected.
    pub fn ghosts(&self, model: &Model) -> Vec<CylinderInstance> {
        let highlighted = self.hovered.or(self.selected);
        if self.show_ghosts {
            return solution_ghosts(&model.world, &self.solutions, highlighted);
        }
        match highlighted.and_then(|k| self.solutions.get(k)) {
            Some(one) => solution_ghosts(&model.world, std::slice::from_ref(one), Some(0)),
            None => Vec::new(),
        }
    }

    /// The drawn ghost a pointer ray (origin, unit direction) hits first, if any.
    pub fn ghost_under(&self, model: &Model, ray: (Vec3, Vec3)) -> Option<usize> {
        let highlighted = self.hovered.or(self.selected);
        let drawn: Vec<usize> = if self.show_ghosts {
            (0..self.solutions.len()).collect()
        } else {
            highlighted.into_iter().collect()
        };
        let mut nearest: Option<(usize, f32)> = None;
        for k in drawn {
            let Some(solution) = self.solutions.get(k) else {
                continue;
            };
            // The cylinders exactly as the ghost is drawn.
            for c in ghost_cylinders(&model.world, &[(&solution.q, FREE_GHOST)]) {
                if let Some(t) = ray_capsule(ray.0, ray.1, c.p0, c.p1, c.radius)
                    && nearest.is_none_or(|(_, best)| t < best)
                {
                    nearest = Some((k, t));
                }
            }
        }
        nearest.map(|(k, _)| k)
    }

    /// A click on ghost `k` in the 3D view: a free one becomes the goal, a colliding one is
    /// selected (it cannot be the goal). What happened, for the status bar.
    pub fn click_ghost(&mut self, model: &mut Model, k: usize) -> Option<Message> {
        let solution = self.solutions.get(k)?;
        let name = format!("solution {} ({})", k + 1, solution.label(k));
        self.selected = Some(k);
        if solution.collides() {
            let why = contacts(&solution.report, &model.scene.robot);
            return Some(Message::new(
                format!("{name} collides ({why}): it cannot be the goal"),
                Tone::Bad,
            ));
        }
        if self.current == Some(k) {
            return Some(Message::new(format!("{name} is the goal"), Tone::Plain));
        }
        let q = solution.q.clone();
        use_as_goal(model, &q);
        self.refresh(model);
        Some(Message::new(format!("{name} is now the goal"), Tone::Good))
    }

    /// Called every frame before the panel: a collapsed panel has no row under the pointer.
    pub fn forget_hover(&mut self) {
        self.hovered = None;
    }

    pub fn show(&mut self, ui: &mut Ui, model: &mut Model) {
        self.refresh(model);
        ui.checkbox(&mut self.show_ghosts, "Show ghosts")
            .on_hover_text("draw every solution as a translucent arm: green free, red colliding");
        let width = ui.available_width();
        let Some(goal) = &model.scene.goal else {
            let none = Message::new(
                "No goal: pick a target or set one from the pendant",
                Tone::Plain,
            );
            fixed_line(ui, width, Some(&none));
            return;
        };
        if self.solutions.is_empty() {
            let none = Message::new(
                "the goal pose is out of reach: no IK solution within the joint limits",
                Tone::Bad,
            );
            fixed_line(ui, width, Some(&none));
            return;
        }
        let free = self.solutions.iter().filter(|s| !s.collides()).count();
        let of = match goal {
            Goal::Joints(_) => "the joint goal's tool pose",
            Goal::Target(_) => "the target's touch pose",
            Goal::Pose(_) => "the goal pose",
        };
        ui.label(format!(
            "{} solutions of {of}, {free} free; nearest the start first",
            self.solutions.len()
        ));
        let mut chosen = None;
        Grid::new("ik solutions")
            .num_columns(3)
            .spacing([8.0, 4.0])
            .show(ui, |ui| {
                for (k, solution) in self.solutions.iter().enumerate() {
                    let text = format!("{}. {}", k + 1, solution.label(k));
                    let row = ui.selectable_label(self.selected == Some(k), text);
                    if row.hovered() {
                        self.hovered = Some(k);
                    }
                    if row.clicked() {
                        self.selected = (self.selected != Some(k)).then_some(k);
                    }
                    let state = if solution.collides() {
                        RichText::new("colliding").color(ERROR_COLOR)
                    } else {
                        RichText::new("free").color(OK_COLOR)
                    };
                    ui.label(state);
                    let name = format!("use solution {} as goal", k + 1);
                    let button = if self.current == Some(k) {
                        ui.add_enabled(false, egui::Button::new("Goal"))
                            .on_disabled_hover_text("the planner goes to this solution")
                    } else if solution.collides() {
                        ui.add_enabled(false, egui::Button::new("Use as goal"))
                            .on_disabled_hover_text("it collides: the planner cannot end there")
                    } else {
                        ui.button("Use as goal")
                            .on_hover_text("plan to this solution from now on")
                    };
                    if button.accessible_name(&name).clicked() {
                        chosen = Some(k);
                    }
                    ui.end_row();
                    if solution.collides() {
                        ui.label(
                            RichText::new(format!(
                                "   {}",
                                contacts(&solution.report, &model.scene.robot)
                            ))
                            .small(),
                        );
                        ui.end_row();
                    }
                }
            });
        if let Some(k) = chosen {
            use_as_goal(model, &self.solutions[k].q);
            self.refresh(model);
        }
    }
}

/// Makes `q` the goal configuration: a joint goal becomes `q`; a target or pose goal keeps its
/// pose (and a target stays out of the checks) and picks the solution nearest `q`, which is `q`.
fn use_as_goal(model: &mut Model, q: &[f64]) {
    let q = q.to_vec();
    model.edit(|scene| match scene.goal {
        Some(Goal::Joints(_)) => scene.goal = Some(Goal::Joints(q)),
        Some(_) => scene.goal_near = Some(q),
        None => {}
    });
}
