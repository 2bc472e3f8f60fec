//! The JSON Lines loop shared by `fk`, `check` and `ik`: one output line per input line, in
//! order; a malformed line stops with exit 2 naming its line number.

use std::io::{BufRead, BufWriter, Write};

use serde::Serialize;
use serde::de::DeserializeOwned;

use super::CliError;
use crate::scene::one_line;

/// What one input line produced.
pub enum LineOutcome<T> {
    Output(T),
    /// An answer was written, but the job failed for this line (exit 1 at the end).
    Failed(T, String),
}

/// Reads stdin line by line, answering each with `handle`; blank lines are skipped.
pub fn process<In, Out>(
    mut handle: impl FnMut(In) -> Result<LineOutcome<Out>, String>,
) -> Result<(), CliError>
where
    In: DeserializeOwned,
    Out: Serialize,
{
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut failures = 0usize;
    let write_error = |e: std::io::Error| CliError::job(format!("stdout: {e}"));
    for (index, line) in stdin.lock().lines().enumerate() {
        let number = index + 1;
        let line =
            line.map_err(|e| CliError::input(format!("stdin:{number}: cannot read: {e}")))?;
        if line.trim().is_empty() {
            continue;
        }
        // serde's messages quote the line's text (`\n` escapes included): keep them one line.
        let request: In = serde_json::from_str(&line).map_err(|e| {
            CliError::input(format!("stdin:{number}: {}", one_line(&e.to_string())))
        })?;
        let outcome = handle(request)
            .map_err(|e| CliError::input(format!("stdin:{number}: {}", one_line(&e))))?;
        let value = match outcome {
            LineOutcome::Output(v) => v,
            LineOutcome::Failed(v, reason) => {
                eprintln!("armviz: stdin:{number}: {reason}");
                failures += 1;
                v
            }
        };
        serde_json::to_writer(&mut out, &value)
            .map_err(|e| CliError::job(format!("stdout: {e}")))?;
        out.write_all(b"\n").map_err(write_error)?;
    }
    out.flush().map_err(write_error)?;
    if failures > 0 {
        return Err(CliError::job(format!(
            "{failures} line(s) could not be answered"
        )));
    }
    Ok(())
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
    Ok(())
}
