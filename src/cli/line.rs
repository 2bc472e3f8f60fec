//! One answered line of the JSON Lines commands, and the checks their handlers share.

use serde::Serialize;

use crate::names::shown;
use crate::scene::MAX_ANGLE;

/// What one input line produced.
#[derive(Debug)]
pub struct LineAnswer {
    /// The answer, one line of JSON.
    pub json: String,
    /// Set when the job failed for this line (the answer is still written; exit 1 at the end).
    pub failure: Option<String>,
}

impl LineAnswer {
    pub(super) fn output(value: &impl Serialize) -> Self {
        Self {
            json: serde_json::to_string(value).expect("answers hold only serialisable values"),
            failure: None,
        }
    }

    pub(super) fn failed(value: &impl Serialize, reason: impl Into<String>) -> Self {
        Self {
            failure: Some(reason.into()),
            ..Self::output(value)
        }
    }
}

/// Checks a joint vector's length and finiteness.
pub fn joint_vector(q: &[f64], dof: usize, key: &str) -> Result<(), String> {
    if q.len() != dof {
        return Err(format!(
            "{key} has {} values, the robot has {dof} joints",
            q.len()
        ));
    }
    if let Some((j, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(format!("{key}[{j}] = {v} is not a finite number"));
    }
    // A scene file's limit: past it a joint's sine and cosine lose their digits.
    values_within(key, q, MAX_ANGLE)
}

/// Refuses a value of `values` (`key`) beyond ±`max`; non-finite ones are left to the caller
/// to name.
pub fn values_within(key: &str, values: &[f64], max: f64) -> Result<(), String> {
    match values.iter().position(|v| v.abs() > max && v.is_finite()) {
        Some(j) => Err(format!(
            "{key}[{j}] = {} is out of range (|x| <= {})",
            shown(values[j]),
            shown(max)
        )),
        None => Ok(()),
    }
}
