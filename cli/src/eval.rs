//! `sightline eval kitti DIR [--boxes truth|detector] --per-object OUT.csv [--disnet FILE]` and
//! `sightline eval all --data DIR [--disnet FILE]`: accuracy on the shared data sets, one JSON
//! document on stdout and the tables, in the layout of seed 002's Table 1, on stderr.

mod all;
mod kitti;
mod middlebury;
mod report;

use std::path::Path;

use sightline::methods::disnet::DisNet;

use crate::datasets::read_text;
use crate::flags::Flags;

/// The shipped DisNet weights, built into the tool so that `eval` needs no model path.
const SHIPPED_DISNET: &str = include_str!("../../models/disnet.json");

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    match args.first().map(String::as_str) {
        Some("kitti") => kitti::run(&args[1..]),
        Some("all") => all::run(&args[1..]),
        _ => Err("usage: sightline eval kitti DIR [--boxes truth|detector] --per-object OUT.csv [--disnet FILE] | sightline eval all --data DIR [--disnet FILE]".into()),
    }
}

/// The DisNet of `--disnet FILE`, or the shipped one.
fn disnet(flags: &Flags) -> Result<DisNet, String> {
    match flags.get::<String>("disnet")? {
        Some(path) => {
            DisNet::from_json(&read_text(Path::new(&path))?).map_err(|e| format!("{path}: {e}"))
        }
        None => DisNet::from_json(SHIPPED_DISNET).map_err(|e| format!("models/disnet.json: {e}")),
    }
}
