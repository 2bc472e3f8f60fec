//! What comes closer than the clearance: a cylinder and an obstacle, a cylinder and the floor,
//! or two of the robot's own cylinders; and the one-line messages that name it.

use crate::robot::Robot;

/// One (cylinder, obstacle) pair and its distance; indices are 0-based into the robot's
/// cylinders and the world's full obstacle list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    pub cylinder: usize,
    pub obstacle: usize,
    pub distance: f64,
}

/// A cylinder's lowest point above the floor (negative: that far below it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorDistance {
    pub cylinder: usize,
    pub height: f64,
}

/// Two of the robot's cylinders (0-based, the lower index first) and their distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfDistance {
    pub cylinders: [usize; 2],
    pub distance: f64,
}

/// A contact closer than the clearance, or the closest one of its kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    Obstacle(PairDistance),
    Floor(FloorDistance),
    SelfPair(SelfDistance),
}

impl Contact {
    /// The distance (for the floor: the signed height of the lowest point).
    pub fn distance(&self) -> f64 {
        match self {
            Contact::Obstacle(p) => p.distance,
            Contact::Floor(f) => f.height,
            Contact::SelfPair(s) => s.distance,
        }
    }

    /// The robot cylinder the contact is about (the first of a self pair).
    pub fn cylinder(&self) -> usize {
        match self {
            Contact::Obstacle(p) => p.cylinder,
            Contact::Floor(f) => f.cylinder,
            Contact::SelfPair(s) => s.cylinders[0],
        }
    }

    /// What and how far, e.g. `cylinder 1 (link 2) and cylinder 4 (link 3): 0.000 m <
    /// clearance 0.010 m` or `cylinder 7 (link 6) is 0.052 m below the floor`.
    pub fn describe(&self, robot: Option<&Robot>, clearance: f64) -> String {
        let name = |k: usize| {
            let link = match robot.and_then(|r| r.cylinders.get(k)).map(|c| c.frame) {
                Some(0) => " (base)".to_string(),
                Some(frame) => format!(" (link {frame})"),
                None => String::new(),
            };
            format!("cylinder {k}{link}")
        };
        match self {
            Contact::Obstacle(p) => format!(
                "{} with obstacle {}: {:.3} m < clearance {clearance:.3} m",
                name(p.cylinder),
                p.obstacle,
                p.distance
            ),
            Contact::Floor(f) if f.height < 0.0 => {
                format!("{} is {:.3} m below the floor", name(f.cylinder), -f.height)
            }
            Contact::Floor(f) => format!(
                "{} is {:.3} m above the floor, < clearance {clearance:.3} m",
                name(f.cylinder),
                f.height
            ),
            Contact::SelfPair(s) => format!(
                "{} and {}: {:.3} m < clearance {clearance:.3} m",
                name(s.cylinders[0]),
                name(s.cylinders[1]),
                s.distance
            ),
        }
    }

    /// The refusal of a configuration, `what` being e.g. "start" or "goal": `start collides:
    /// …`, `start collides with itself: …`, `goal: cylinder 7 (link 6) is … below the floor`.
    pub fn refusal(&self, what: &str, robot: Option<&Robot>, clearance: f64) -> String {
        let verb = match self {
            Contact::Obstacle(_) => " collides",
            Contact::Floor(_) => "",
            Contact::SelfPair(_) => " collides with itself",
        };
        format!("{what}{verb}: {}", self.describe(robot, clearance))
    }
}
