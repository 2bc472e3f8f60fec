//! The JSON Lines of `fk`, `check` and `ik`: one output line per input line, in order; a
//! malformed line stops with exit 2 naming its line number.

use std::io::{BufRead, BufWriter, Read, Write};

use serde::de::DeserializeOwned;

use super::CliError;
use super::line::LineAnswer;
use super::{check, kinematics};
use crate::collision::CollisionWorld;
use crate::scene::{MAX_FILE_BYTES, Scene, one_line, past_input_limit, utf8_text};

/// The commands that answer JSON Lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineCommand {
    Fk,
    Check,
    Ik,
}

/// Answers the lines of one command on one scene; what the scene's lines share (its
/// collision world) is built once.
pub struct LineAnswerer<'a> {
    scene: &'a Scene,
    answering: Answering,
}

enum Answering {
    Fk,
    Check(Box<CollisionWorld>),
    Ik,
}

impl<'a> LineAnswerer<'a> {
    pub fn new(command: LineCommand, scene: &'a Scene) -> Self {
        let answering = match command {
            LineCommand::Fk => Answering::Fk,
            LineCommand::Check => Answering::Check(Box::new(scene.collision_world())),
            LineCommand::Ik => Answering::Ik,
        };
        Self { scene, answering }
    }

    /// Answers one non-blank line; a bad request is an error of one line.
    pub fn answer(&self, line: &str) -> Result<LineAnswer, String> {
        let answer = match &self.answering {
            Answering::Fk => kinematics::fk(&self.scene.robot, parse(line)?),
            Answering::Ik => kinematics::ik(self.scene, parse(line)?),
            Answering::Check(world) => check::check(self.scene, world, parse(line)?),
        };
        // Messages may quote the request (serde's do, `\n` escapes included).
        answer.map_err(|e| one_line(&e).into_owned())
    }
}

fn parse<T: DeserializeOwned>(line: &str) -> Result<T, String> {
    serde_json::from_str(line).map_err(|e| one_line(&e.to_string()).into_owned())
}

/// Reads stdin line by line and writes each answer; blank lines are skipped.
pub fn process(answerer: &LineAnswerer) -> Result<(), CliError> {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut failures = 0usize;
    let mut input = stdin.lock();
    for number in 1.. {
        let line = match next_line(&mut input) {
            Ok(Some(line)) => line,
            Ok(None) => break,
            Err(e) => {
                return Err(CliError::input(format!("stdin:{number}: cannot read: {e}")));
            }
        };
        if line.trim().is_empty() {
            continue;
        }
        let answer = answerer
            .answer(&line)
            .map_err(|e| CliError::input(format!("stdin:{number}: {e}")))?;
        if let Some(reason) = answer.failure {
            eprintln!("armviz: stdin:{number}: {reason}");
            failures += 1;
        }
        out.write_all(answer.json.as_bytes())
            .map_err(super::stdout_error)?;
        out.write_all(b"\n").map_err(super::stdout_error)?;
    }
    out.flush().map_err(super::stdout_error)?;
    if failures > 0 {
        return Err(CliError::job(format!(
            "{failures} line(s) could not be answered"
        )));
    }
    Ok(())
}

/// The next line of `input` without its `\n` or `\r\n`, `None` at the end. A line is read
/// only up to the input limit, so an endless one (`armviz fk < /dev/zero`) is refused rather
/// than grown until memory runs out.
fn next_line(input: &mut impl BufRead) -> std::io::Result<Option<String>> {
    let mut bytes = Vec::new();
    input
        .take(MAX_FILE_BYTES + 1)
        .read_until(b'\n', &mut bytes)?;
    if bytes.is_empty() {
        return Ok(None);
    }
    if bytes.last() == Some(&b'\n') {
        bytes.pop();
        if bytes.last() == Some(&b'\r') {
            bytes.pop();
        }
    } else if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(past_input_limit("line longer than"));
    }
    utf8_text(bytes).map(Some)
}
