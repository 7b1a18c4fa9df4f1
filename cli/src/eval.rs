//! `sightline eval kitti DIR [--boxes truth|detector] --per-object OUT.csv [--disnet FILE]` and
//! `sightline eval all --data DIR [--disnet FILE]`: accuracy on the shared data sets, one JSON
//! document on stdout and the tables, in the layout of seed 002's Table 1, on stderr.

mod all;
mod kitti;
mod middlebury;
mod report;
mod through_app;

use std::path::Path;

use sightline::methods::disnet::DisNet;

use crate::datasets::read_text;
use crate::flags::Flags;

/// The same training without fold 1, then without fold 2: with the shipped model, every KITTI
/// frame has a model that never saw it.
const FOLD_DISNETS: [&str; 2] = [
    include_str!("../../models/disnet_fold1.json"),
    include_str!("../../models/disnet_fold2.json"),
];

/// The DisNet models an evaluation uses.
#[derive(Clone)]
pub struct Models {
    /// The shipped model, or the one given with `--disnet`.
    shipped: DisNet,
    /// The models of folds 1 and 2 (none when a model was given).
    folds: Vec<DisNet>,
}

impl Models {
    /// The model for a KITTI object of fold `fold`: one that never saw its frame, unless a single
    /// model was given.
    pub fn for_fold(&mut self, fold: Option<u64>) -> &mut DisNet {
        let index = fold
            .and_then(|f| usize::try_from(f).ok())
            .and_then(|f| f.checked_sub(1));
        match index {
            Some(i) if i < self.folds.len() => &mut self.folds[i],
            _ => &mut self.shipped,
        }
    }

    /// The shipped (or given) model.
    pub fn shipped(&mut self) -> &mut DisNet {
        &mut self.shipped
    }
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    match args.first().map(String::as_str) {
        Some("kitti") => kitti::run(&args[1..]),
        Some("all") => all::run(&args[1..]),
        _ => Err("usage: sightline eval kitti DIR [--boxes truth|detector] --per-object OUT.csv [--disnet FILE] | sightline eval all --data DIR [--disnet FILE]".into()),
    }
}

/// The DisNet of `--disnet FILE`, or the shipped ones.
fn disnet(flags: &Flags) -> Result<Models, String> {
    let load = |name: &str, json: &str| DisNet::from_json(json).map_err(|e| format!("{name}: {e}"));
    match flags.get::<String>("disnet")? {
        Some(path) => Ok(Models {
            shipped: load(&path, &read_text(Path::new(&path))?)?,
            folds: Vec::new(),
        }),
        None => Ok(Models {
            shipped: load(
                "models/disnet.json",
                sightline::methods::disnet::SHIPPED_JSON,
            )?,
            folds: FOLD_DISNETS
                .iter()
                .map(|json| load("models/disnet_fold*.json", json))
                .collect::<Result<_, _>>()?,
        }),
    }
}
