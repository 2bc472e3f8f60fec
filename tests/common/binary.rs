//! Running the `armviz` binary from the integration tests: one runner with a wall-clock
//! deadline (the child is killed and the test fails past it) and, through `sh -c ulimit -v`,
//! an address-space cap, so that a hang fails the test and a runaway allocation aborts the
//! child instead of the machine.

use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address-space cap of every child, KiB.
pub const MEMORY_KIB: u64 = 4 << 20;
/// Deadline of a run that names none: generous for a debug build on a loaded 2-core machine.
pub const DEADLINE: Duration = Duration::from_secs(120);

/// A finished run of the binary.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub elapsed: Duration,
}

impl Run {
    pub fn success(&self) -> bool {
        self.code == Some(0)
    }
}

/// Runs `armviz args` with `stdin` under the default deadline.
pub fn armviz(args: &[&str], stdin: &str) -> Run {
    armviz_with(args, stdin, DEADLINE, &[])
}

/// Runs `armviz args` with `stdin` and extra environment variables, killing it after
/// `deadline`.
pub fn armviz_with(args: &[&str], stdin: &str, deadline: Duration, env: &[(&str, &str)]) -> Run {
    let script = format!("ulimit -v {MEMORY_KIB} && exec \"$0\" \"$@\"");
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_armviz"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        command.env(k, v);
    }
    let began = Instant::now();
    let mut child = command.spawn().expect("the binary runs");
    let mut input = child.stdin.take().expect("stdin is piped");
    let stdin = stdin.to_string();
    let writer = std::thread::spawn(move || {
        // The child may stop reading early (a bad line): a broken pipe is fine.
        let _ = input.write_all(stdin.as_bytes());
    });
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            pipe.read_to_end(&mut bytes).ok();
            String::from_utf8_lossy(&bytes).into_owned()
        })
    };
    let stdout = drain(Box::new(child.stdout.take().expect("stdout is piped")));
    let stderr = drain(Box::new(child.stderr.take().expect("stderr is piped")));
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait works") {
            break status;
        }
        if began.elapsed() > deadline {
            child.kill().ok();
            child.wait().ok();
            panic!("armviz {args:?} still running after {deadline:?}: a hang");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let elapsed = began.elapsed();
    writer.join().expect("stdin writer");
    Run {
        code: status.code(),
        stdout: stdout.join().expect("stdout reader"),
        stderr: stderr.join().expect("stderr reader"),
        elapsed,
    }
}

/// Writes `text` to `dir/name` and returns the path as the binary's argument.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("scratch file");
    path.to_str().expect("utf-8 path").to_string()
}
