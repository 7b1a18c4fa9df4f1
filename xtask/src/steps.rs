//! Running steps: each an external command under a banner, its wall time recorded so that the
//! run ends with a table of where the time went (the CI log's per-step breakdown). Beside the
//! wall time, the CPU time the step's processes used and the machine's load when it ended: on a
//! shared machine the wall time of a step says little without them.

use std::fs;
use std::io::{self, BufRead, BufReader, Write as _};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::Instant;

/// A failed step: what it was and why.
pub struct Failure {
    /// The step's banner text.
    pub step: String,
    /// Why it failed, in one line.
    pub reason: String,
}

/// The result of a step.
pub type Outcome = Result<(), Failure>;

/// What one step cost.
struct StepTime {
    /// The step's banner text.
    step: String,
    /// Wall time (seconds).
    wall_s: f64,
    /// CPU time, user + system, of the processes it ran (seconds; `None` off Linux).
    cpu_s: Option<f64>,
    /// The 1-minute load average when it ended (`None` off Linux).
    load: Option<f64>,
}

/// Every step run so far, in order.
static TIMES: Mutex<Vec<StepTime>> = Mutex::new(Vec::new());

/// When a step started.
struct Start {
    wall: Instant,
    cpu_s: Option<f64>,
}

/// Now, for timing a step.
#[allow(
    clippy::disallowed_methods,
    reason = "the build tool times its steps; the core's no-clock rule is for the core"
)]
fn start() -> Start {
    Start {
        wall: Instant::now(),
        cpu_s: children_cpu_s(),
    }
}

/// CPU seconds (user + system) of the child processes this one has waited for, with all of
/// theirs: what every command run so far cost (`/proc/self/stat`'s `cutime` + `cstime`, in
/// Linux's fixed 100 ticks a second).
fn children_cpu_s() -> Option<f64> {
    let stat = fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (in parentheses, possibly with spaces) start at field 3.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |field: usize| fields.get(field - 3)?.parse::<f64>().ok();
    Some((ticks(16)? + ticks(17)?) / 100.0)
}

/// The 1-minute load average (`/proc/loadavg`).
fn load_average() -> Option<f64> {
    fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Prints the step's banner.
pub fn banner(step: &str) {
    eprintln!("\n==> {step}");
}

/// Records what `step`, begun at `start`, cost, and prints it under the step's output.
fn record(step: &str, start: &Start) {
    let time = StepTime {
        step: step.to_owned(),
        wall_s: start.wall.elapsed().as_secs_f64(),
        cpu_s: start.cpu_s.zip(children_cpu_s()).map(|(a, b)| b - a),
        load: load_average(),
    };
    eprintln!(
        "<== {step}: {:.1} s (CPU {}, load {})",
        time.wall_s,
        or_dash(time.cpu_s, " s"),
        or_dash(time.load, "")
    );
    if let Ok(mut times) = TIMES.lock() {
        times.push(time);
    }
}

/// `value` with one decimal and `unit`, or `-` when unknown.
fn or_dash(value: Option<f64>, unit: &str) -> String {
    value.map_or_else(|| "-".to_owned(), |v| format!("{v:.1}{unit}"))
}

/// The failure of `step` for `reason`.
pub fn failure(step: &str, reason: impl Into<String>) -> Failure {
    Failure {
        step: step.to_owned(),
        reason: reason.into(),
    }
}

/// Starts `command` for `step`, naming the program when it cannot start.
fn spawn(step: &str, command: &mut Command) -> Result<Child, Failure> {
    command.spawn().map_err(|err| {
        failure(
            step,
            format!("could not start {:?}: {err}", command.get_program()),
        )
    })
}

/// Waits for `child` and fails `step` unless it exited with success.
fn finish(step: &str, mut child: Child) -> Outcome {
    let status = child.wait().map_err(|err| failure(step, err.to_string()))?;
    if status.success() {
        Ok(())
    } else {
        Err(failure(step, format!("exited with {status}")))
    }
}

/// Runs `command` as the step named `step`, inheriting stdio, and times it.
pub fn run(step: &str, command: &mut Command) -> Outcome {
    banner(step);
    let start = start();
    let outcome = spawn(step, command).and_then(|child| finish(step, child));
    record(step, &start);
    outcome
}

/// Runs `command` as `step` with its stdout and stderr merged into one stream, echoed line by
/// line to our stdout and returned as text (in the order the lines were written), and times it.
/// A test runner's banners (on stderr) then stay next to its results (on stdout).
pub fn run_merged(step: &str, command: &mut Command) -> Result<String, Failure> {
    banner(step);
    let start = start();
    let result = merged(step, command);
    record(step, &start);
    result
}

/// [`run_merged`]'s body, untimed.
fn merged(step: &str, command: &mut Command) -> Result<String, Failure> {
    let io_failure = |err: io::Error| failure(step, err.to_string());
    let (reader, writer) = io::pipe().map_err(io_failure)?;
    command
        .stdout(writer.try_clone().map_err(io_failure)?)
        .stderr(writer);
    let child = spawn(step, command)?;
    // The child holds the write end now; ours must close, or the read below never ends.
    command.stdout(Stdio::null()).stderr(Stdio::null());
    let mut text = String::new();
    let mut out = io::stdout().lock();
    for line in BufReader::new(reader).lines().map_while(Result::ok) {
        let _ = writeln!(out, "{line}");
        text.push_str(&line);
        text.push('\n');
    }
    drop(out);
    finish(step, child).map(|()| text)
}

/// Runs `body` as the step `step` (a step that is not one command), timed like one.
pub fn timed(step: &str, body: impl FnOnce() -> Outcome) -> Outcome {
    banner(step);
    let start = start();
    let outcome = body();
    record(step, &start);
    outcome
}

/// Prints the table of every step's wall time, CPU time and load, and their totals.
pub fn print_summary() {
    let Ok(times) = TIMES.lock() else {
        return;
    };
    if times.is_empty() {
        return;
    }
    let width = times
        .iter()
        .map(|t| t.step.chars().count())
        .max()
        .unwrap_or(0);
    eprintln!("\nxtask: time per step");
    eprintln!(
        "  {:<width$}  {:>8}  {:>8}  {:>5}",
        "step", "wall s", "CPU s", "load"
    );
    for t in times.iter() {
        eprintln!(
            "  {:<width$}  {:>8.1}  {:>8}  {:>5}",
            t.step,
            t.wall_s,
            or_dash(t.cpu_s, ""),
            or_dash(t.load, "")
        );
    }
    let wall: f64 = times.iter().map(|t| t.wall_s).sum();
    let cpu: Option<f64> = times.iter().map(|t| t.cpu_s).sum();
    eprintln!(
        "  {:<width$}  {:>8.1}  {:>8}",
        "total",
        wall,
        or_dash(cpu, "")
    );
}
