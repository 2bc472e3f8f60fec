//! The TOML shapes of the scene and robot files (README "Files"), read and written alike:
//! `validate` and `read_robot` turn them into models, `write` turns models back into them. A
//! new key is a field here, plus its line in the reader and in the writer.
//!
//! A robot's own keys appear twice, in [`RobotFile`] and inline in [`RobotSection`]: serde's
//! `flatten` would lose the spans that place errors, so both lend a [`RobotKeys`] view.

use std::ops::Range;

use serde::de::{Error as _, IgnoredAny, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::Spanned;

use super::JointLimit;
use crate::robot::{Axis, Convention};

/// A TOML array of exactly `N` elements. serde reads a Rust array by taking its first `N`
/// elements, and the TOML reader does not refuse the rest: `center = [1, 2, 3, "junk"]` was
/// read as [1, 2, 3].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact<T, const N: usize>(pub [T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_seq(ExactVisitor(std::marker::PhantomData))
    }
}

/// Reads [`Exact`] element by element, so that a length error is raised while the array is
/// read and carries its line, and a value that is no array is told what is expected.
struct ExactVisitor<T, const N: usize>(std::marker::PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for ExactVisitor<T, N> {
    type Value = Exact<T, N>;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "an array of length {N}")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::with_capacity(N);
        while items.len() < N {
            match seq.next_element()? {
                Some(item) => items.push(item),
                None => return Err(A::Error::invalid_length(items.len(), &self)),
            }
        }
        let mut len = N;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            len += 1;
        }
        match <[T; N]>::try_from(items) {
            Ok(array) if len == N => Ok(Exact(array)),
            _ => Err(A::Error::invalid_length(len, &self)),
        }
    }
}

impl<T: Serialize, const N: usize> Serialize for Exact<T, N> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(serializer)
    }
}

impl<T: Default + Copy, const N: usize> Default for Exact<T, N> {
    fn default() -> Self {
        Self([T::default(); N])
    }
}

/// A value read from no file, for the writer: spans only place read errors.
pub fn unspanned<T>(value: T) -> Spanned<T> {
    Spanned::new(0..0, value)
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: Option<String>,
    pub clearance: Option<Spanned<f64>>,
    pub robot: Option<Spanned<RobotSection>>,
    #[serde(default)]
    pub obstacles: Vec<Spanned<ObstacleFile>>,
    pub start: Option<Spanned<StartFile>>,
    pub goal: Option<Spanned<GoalFile>>,
    pub planner: Option<PlannerFile>,
    pub trajectory: Option<TrajectoryFile>,
    pub world: Option<WorldFile>,
}

/// `[world]`: what besides the balls the arm must avoid.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WorldFile {
    pub floor: Option<bool>,
    pub floor_z: Option<Spanned<f64>>,
    pub self_collision: Option<bool>,
}

/// `[robot]`: a file reference or the robot's keys inline, plus an optional limits override.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    pub file: Option<Spanned<String>>,
    pub limits: Option<Spanned<Vec<Spanned<Exact<f64, 2>>>>>,
    pub name: Option<String>,
    pub convention: Option<Convention>,
    pub base: Option<Spanned<BaseFile>>,
    pub allowed_pairs: Option<Spanned<Vec<Exact<i64, 2>>>>,
    pub links: Option<Vec<Spanned<LinkFile>>>,
    pub cylinders: Option<Vec<Spanned<CylinderFile>>>,
}

impl RobotSection {
    /// True when the section gives any of the robot's own keys inline.
    pub fn has_inline_robot(&self) -> bool {
        self.name.is_some()
            || self.convention.is_some()
            || self.base.is_some()
            || self.allowed_pairs.is_some()
            || self.links.is_some()
            || self.cylinders.is_some()
    }

    /// The inline robot's keys; `section` is where the section starts in its file.
    pub fn keys(&self, section: Range<usize>) -> RobotKeys<'_> {
        RobotKeys {
            name: self.name.as_deref(),
            convention: self.convention,
            base: self.base.as_ref(),
            allowed_pairs: self.allowed_pairs.as_ref(),
            links: self.links.as_deref().unwrap_or_default(),
            cylinders: self.cylinders.as_deref().unwrap_or_default(),
            section: Some(section),
        }
    }
}

/// A robot file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    pub name: Option<String>,
    pub convention: Option<Convention>,
    pub base: Option<Spanned<BaseFile>>,
    pub allowed_pairs: Option<Spanned<Vec<Exact<i64, 2>>>>,
    pub links: Vec<Spanned<LinkFile>>,
    #[serde(default)]
    pub cylinders: Vec<Spanned<CylinderFile>>,
}

impl RobotFile {
    pub fn keys(&self) -> RobotKeys<'_> {
        RobotKeys {
            name: self.name.as_deref(),
            convention: self.convention,
            base: self.base.as_ref(),
            allowed_pairs: self.allowed_pairs.as_ref(),
            links: &self.links,
            cylinders: &self.cylinders,
            section: None,
        }
    }
}

/// A robot's own keys, from a robot file or a scene's inline `[robot]`.
pub struct RobotKeys<'a> {
    pub name: Option<&'a str>,
    pub convention: Option<Convention>,
    pub base: Option<&'a Spanned<BaseFile>>,
    pub allowed_pairs: Option<&'a Spanned<Vec<Exact<i64, 2>>>>,
    pub links: &'a [Spanned<LinkFile>],
    pub cylinders: &'a [Spanned<CylinderFile>],
    /// Where the keys start: the `[robot]` section (a robot file is placed by its name).
    pub section: Option<Range<usize>>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BaseFile {
    #[serde(default)]
    pub translation: Exact<f64, 3>,
    #[serde(default)]
    pub rpy: Exact<f64, 3>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LinkFile {
    pub alpha: Spanned<f64>,
    pub a: Spanned<f64>,
    pub d: Spanned<f64>,
    pub offset: Option<Spanned<f64>>,
    pub limits: Option<Spanned<Exact<f64, 2>>>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderFile {
    pub frame: Spanned<i64>,
    pub axis: Axis,
    pub from: Spanned<f64>,
    pub to: Spanned<f64>,
    pub radius: Spanned<f64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    pub center: Spanned<Exact<f64, 3>>,
    pub radius: Spanned<f64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StartFile {
    pub q: Spanned<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GoalFile {
    pub q: Option<Spanned<Vec<f64>>>,
    pub target: Option<Spanned<i64>>,
    pub pose: Option<Spanned<PoseFile>>,
    pub near: Option<Spanned<Vec<f64>>>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PoseFile {
    pub position: Exact<f64, 3>,
    pub rotation: Exact<Exact<f64, 3>, 3>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerFile {
    pub algorithm: Option<Spanned<String>>,
    pub step_deg: Option<Spanned<f64>>,
    pub kp: Option<Spanned<f64>>,
    pub max_iterations: Option<Spanned<i64>>,
    pub seed: Option<Spanned<i64>>,
    pub goal_bias: Option<Spanned<f64>>,
    pub range_deg: Option<Spanned<f64>>,
    pub time_budget_ms: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryFile {
    pub method: Option<Spanned<String>>,
    pub dt: Option<Spanned<f64>>,
    pub v_max: Option<Spanned<JointLimit>>,
    pub a_max: Option<Spanned<JointLimit>>,
    pub j_max: Option<Spanned<JointLimit>>,
}
