//! What the window says about itself. Each message belongs to what it describes: the plan
//! line is derived every frame from the plan shown (or the request running), so it changes
//! with the plan and goes when the scene is replaced; the notice is the outcome of the last
//! other action (a file read or written) and is replaced by the next one.

use std::time::Duration;

use super::state::PlanView;
use crate::plan::ProgressSnapshot;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tone {
    Plain,
    Good,
    Warn,
    Bad,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub text: String,
    pub tone: Tone,
}

impl Message {
    pub fn new(text: impl Into<String>, tone: Tone) -> Self {
        Self {
            text: text.into(),
            tone,
        }
    }
}

/// What a request for a plan is called: its number, and whether it was a live replan.
pub fn plan_name(number: u64, live: bool) -> String {
    if live {
        format!("live replan #{number}")
    } else {
        format!("plan #{number}")
    }
}

/// A live replan is requested while dragging only when the last one took less than this.
pub const LIVE_BUDGET_MS: f64 = 100.0;

/// True when a live plan took longer than a drag may wait for.
pub fn over_budget(view: &PlanView) -> bool {
    view.live && view.elapsed_ms > LIVE_BUDGET_MS
}

/// The plan line of the status bar: the request running (a plan, not a live replan, which is
/// too quick to read) with its search's counters, else what happened to the last request (`note`: cancelled, or no
/// thread), else the shown plan's outcome.
pub fn plan_line(
    running: Option<(Duration, bool)>,
    progress: Option<ProgressSnapshot>,
    note: Option<&Message>,
    plan: Option<&PlanView>,
    outdated: bool,
) -> Option<Message> {
    if let Some((elapsed, false)) = running {
        let mut text = format!("planning… {:.1} s", elapsed.as_secs_f64());
        if let Some(p) = progress.filter(|p| !p.searched) {
            text += &format!(" · {} iterations, {} nodes", p.iterations, p.nodes);
        }
        return Some(Message::new(text, Tone::Plain));
    }
    if let Some(note) = note {
        return Some(note.clone());
    }
    let view = plan?;
    let name = plan_name(view.number, view.live);
    let mut line = match &view.outcome {
        Ok(_) => Message::new(
            format!("{name}: path found in {:.0} ms", view.elapsed_ms),
            Tone::Good,
        ),
        Err(why) => Message::new(format!("{name} failed: {why}"), Tone::Bad),
    };
    if over_budget(view) {
        line.text += " · over the live budget: replans on release";
        line.tone = line.tone.max_warn();
    }
    if outdated {
        line.text += " · outdated: the scene was edited since";
        line.tone = line.tone.max_warn();
    }
    Some(line)
}

impl Tone {
    /// At least a warning: a failure stays one.
    fn max_warn(self) -> Self {
        match self {
            Tone::Bad => Tone::Bad,
            _ => Tone::Warn,
        }
    }
}
