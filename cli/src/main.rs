//! `sightline`: the command-line tool. Every subcommand prints one JSON document on stdout,
//! human-readable text on stderr, and exits non-zero with a one-line reason on bad input
//! (the contract in DESIGN.md).

mod app_path;
mod bench_ssd;
mod calibrate;
mod datasets;
mod detect;
mod eval;
mod flags;
mod replay;
mod stereo;
mod train;

use std::process::ExitCode;

const USAGE: &str = "usage: sightline replay RECORDING   (a recording directory or its recording.json)
       sightline detect [--model M] [--min-score S] [--horizon-row PX] IMAGE…
       sightline bench-ssd [--iters N] [--model M]
       sightline stereo --left L --right R --fx PX --baseline-m B [--doffs PX] [--max-disparity PX] --region x0,y0,x1,y1 [--region …]
       sightline eval kitti DIR [--boxes truth|detector | --through app [--view crop|full] [--hold-ms MS] [--inference-ms MS] [--frames 000001,…]] --per-object OUT.csv [--disnet FILE]
       sightline eval all --data DIR [--disnet FILE]
       sightline train disnet --data DIR --out FILE [--fold K] [--seed N] [--epochs N] [--hidden 16,16]
       sightline calibrate chessboard --inner COLSxROWS --square-mm S IMAGE…
       sightline calibrate known-width --object id1|a4|letter|LONGxSHORT_MM --image-size WxH --shot WIDTH_PX@DISTANCE_M…
       sightline calibrate exif IMAGE [--stream WxH]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("replay") => replay::run(&args[1..]),
        Some("calibrate") => calibrate::run(&args[1..]),
        Some("detect") => detect::run(&args[1..]),
        Some("bench-ssd") => bench_ssd::run(&args[1..]),
        Some("stereo") => stereo::run(&args[1..]),
        Some("train") => train::run(&args[1..]),
        Some("eval") => eval::run(&args[1..]),
        Some("--help" | "-h") | None => Err(USAGE.to_string()),
        // One line, as every error (the usage has a line per command: `sightline --help`).
        Some(other) => Err(format!(
            "unknown command {other:?}; `sightline --help` lists the commands"
        )),
    };
    match result {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(reason) => {
            eprintln!("sightline: {reason}");
            ExitCode::FAILURE
        }
    }
}
