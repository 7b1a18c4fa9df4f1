//! Side by side: the host's tests and the wasm32 tests, build and e2e share no build products
//! (they use different cargo profiles and targets, so neither waits on the other's lock). Each
//! runs as its own `xtask lane NAME` process, its lines prefixed with its name; each prints its
//! own table of steps. The host lane runs at the lowest priority (nice 19): the wasm lane leads to the e2e
//! tests, which run in real time and must not be slowed by a compile beside them, and the host
//! lane fills what CPU they leave.

use std::env;
use std::io::{self, BufRead, BufReader, Write as _};
use std::process::{Child, Command};
use std::thread::{self, JoinHandle};
use std::time::Duration;

use crate::steps::{failure, Outcome};

/// One lane to run: its name (the `xtask lane` argument) and whether it yields the CPU.
pub struct Lane {
    /// The lane's name.
    pub name: &'static str,
    /// Run under `nice -n 10`.
    pub low_priority: bool,
}

/// A lane started: its process and the thread that prints its output.
struct Running {
    name: &'static str,
    child: Child,
    printer: JoinHandle<()>,
}

/// Runs `lanes` side by side as the step `step`; when one fails, the others are stopped.
///
/// # Errors
/// The failure of `step`, naming the lanes that failed.
pub fn run_side_by_side(step: &str, lanes: &[Lane]) -> Outcome {
    let mut running = Vec::new();
    for lane in lanes {
        match start(lane) {
            Ok(r) => running.push(r),
            Err(err) => {
                stop(&mut running);
                return Err(failure(step, format!("lane {}: {err}", lane.name)));
            }
        }
    }
    let mut failed: Vec<&str> = Vec::new();
    let mut done = vec![false; running.len()];
    while done.iter().any(|d| !d) {
        for (i, lane) in running.iter_mut().enumerate() {
            if done[i] {
                continue;
            }
            match lane.child.try_wait() {
                Ok(None) => {}
                Ok(Some(status)) => {
                    done[i] = true;
                    if !status.success() {
                        failed.push(lane.name);
                    }
                }
                Err(_) => {
                    done[i] = true;
                    failed.push(lane.name);
                }
            }
        }
        if !failed.is_empty() {
            break;
        }
        thread::sleep(Duration::from_millis(200));
    }
    if !failed.is_empty() {
        // The others' processes are stopped; their children die on their next write to the
        // closed pipe.
        stop(&mut running);
        return Err(failure(
            step,
            format!("lane {} failed (see its lines above)", failed.join(", ")),
        ));
    }
    for lane in running {
        let _ = lane.printer.join();
    }
    Ok(())
}

/// Starts `lane`'s process, its stdout and stderr merged into one pipe that a thread prints.
fn start(lane: &Lane) -> io::Result<Running> {
    let exe = env::current_exe()?;
    let mut command = if lane.low_priority {
        let mut nice = Command::new("nice");
        nice.args(["-n", "19"]).arg(exe);
        nice
    } else {
        Command::new(exe)
    };
    command.args(["lane", lane.name]);
    let (reader, writer) = io::pipe()?;
    command.stdout(writer.try_clone()?).stderr(writer);
    let child = command.spawn()?;
    // The child holds the write end now: dropping the command closes ours.
    drop(command);
    let prefix = format!("[{}] ", lane.name);
    let printer = thread::spawn(move || {
        for line in BufReader::new(reader).lines().map_while(Result::ok) {
            let _ = writeln!(io::stdout(), "{prefix}{line}");
        }
    });
    Ok(Running {
        name: lane.name,
        child,
        printer,
    })
}

/// Stops every lane still running (their printers are left to end with the process).
fn stop(running: &mut [Running]) {
    for lane in running {
        if let Ok(None) = lane.child.try_wait() {
            let _ = lane.child.kill();
            let _ = lane.child.wait();
        }
    }
}
