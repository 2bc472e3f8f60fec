//! Undo and redo over scene edits: a bounded stack of scene snapshots. Edits made while one
//! widget is dragged or typed into (a "gesture") are one step, so a drag or a typed value is
//! undone at once.

use std::collections::VecDeque;

use crate::scene::Scene;

/// How many steps back undo reaches.
const DEPTH: usize = 200;

/// The document as it was before an edit.
pub struct Step {
    pub scene: Scene,
    pub selected: Option<usize>,
}

/// The widget whose interaction edits belong to (egui's id of it, as a number).
pub type Gesture = u64;

#[derive(Default)]
pub struct History {
    undo: VecDeque<Step>,
    redo: Vec<Step>,
    gesture: Option<Gesture>,
    /// The current gesture has its step on the undo stack already.
    gesture_recorded: bool,
}

impl History {
    /// Says which gesture is going on (`None`: none); a new one starts a new step.
    pub fn set_gesture(&mut self, gesture: Option<Gesture>) {
        if gesture != self.gesture {
            self.gesture = gesture;
            self.gesture_recorded = false;
        }
    }

    /// Records the state before an edit, unless the current gesture already did.
    pub fn record(&mut self, before: impl FnOnce() -> Step) {
        self.redo.clear();
        if self.gesture.is_some() && self.gesture_recorded {
            return;
        }
        self.gesture_recorded = self.gesture.is_some();
        if self.undo.len() == DEPTH {
            self.undo.pop_front();
        }
        self.undo.push_back(before());
    }

    /// Takes back a step: `now` goes to the redo stack, the step before it is returned.
    pub fn undo(&mut self, now: Step) -> Option<Step> {
        let step = self.undo.pop_back()?;
        self.redo.push(now);
        // Edits after an undo are a step of their own, even within the same gesture.
        self.gesture_recorded = false;
        Some(step)
    }

    /// Redoes an undone step: `now` goes back on the undo stack.
    pub fn redo(&mut self, now: Step) -> Option<Step> {
        let step = self.redo.pop()?;
        self.undo.push_back(now);
        self.gesture_recorded = false;
        Some(step)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Steps that undo can take back.
    pub fn undo_depth(&self) -> usize {
        self.undo.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin_scene;

    fn step(clearance: f64) -> Step {
        let mut scene = builtin_scene("seed").expect("built in");
        scene.clearance = clearance;
        Step {
            scene,
            selected: None,
        }
    }

    #[test]
    fn a_gesture_is_one_step_and_undo_redo_walk_the_stacks() {
        let mut h = History::default();
        h.record(|| step(1.0));
        h.set_gesture(Some(7));
        h.record(|| step(2.0));
        h.record(|| panic!("a gesture records once"));
        h.set_gesture(None);
        h.record(|| step(3.0));
        assert_eq!(h.undo_depth(), 3);

        let back = h.undo(step(4.0)).expect("a step");
        assert_eq!(back.scene.clearance, 3.0);
        assert!(h.can_redo());
        let forward = h.redo(step(3.0)).expect("a step");
        assert_eq!(forward.scene.clearance, 4.0);
        // A new edit drops what could be redone.
        h.undo(step(4.0));
        h.record(|| step(3.0));
        assert!(!h.can_redo());
    }

    #[test]
    fn the_stack_is_bounded() {
        let mut h = History::default();
        for i in 0..DEPTH + 20 {
            h.record(|| step(i as f64));
        }
        assert_eq!(h.undo_depth(), DEPTH);
        let mut oldest = None;
        while let Some(s) = h.undo(step(0.0)) {
            oldest = Some(s.scene.clearance);
        }
        assert_eq!(oldest, Some(20.0));
    }
}
