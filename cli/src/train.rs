//! `sightline train disnet --data DIR --out FILE [--seed N] [--epochs N] [--hidden 16,16]`:
//! trains DisNet on the KITTI truth boxes of the training frames and the exit-sign photos of the
//! training places, and writes the weights file.

use std::path::Path;

use serde::Serialize;
use sightline::methods::disnet::{features, DisNet, DisNetModel, Provenance, FEATURES};
use sightline::priors::built_in;
use sightline_lab::eval::exit_sign::CLASS as SIGN_CLASS;
use sightline_lab::eval::kitti::FOLDS;

use crate::datasets::{kitti_csv_in, kitti_objects, sign_photos};
use crate::detect::matching_labels;
use crate::flags::Flags;
use sightline_lab::train::{blank_model, train, Example, Settings};

/// The flags `train disnet` accepts.
const FLAGS: &[&str] = &["data", "out", "fold", "seed", "epochs", "hidden"];

/// What the command prints.
#[derive(Serialize)]
struct TrainOut {
    model: String,
    kitti_examples: usize,
    exit_sign_examples: usize,
    hidden: Vec<usize>,
    rel_sigma: f64,
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, FLAGS)?;
    if flags.positional != ["disnet"] {
        return Err("usage: sightline train disnet --data DIR --out FILE [--fold K] [--seed N] [--epochs N] [--hidden 16,16]".into());
    }
    let data: String = flags.required("data")?;
    let out: String = flags.required("out")?;
    let fold: u64 = flags.get("fold")?.unwrap_or(0);
    if fold >= FOLDS {
        return Err(format!("--fold {fold}: expected 0, 1 or 2"));
    }
    let settings = Settings {
        hidden: parse_hidden(flags.get::<String>("hidden")?.as_deref().unwrap_or("16,16"))?,
        epochs: flags.get("epochs")?.unwrap_or(6000),
        learning_rate: 0.01,
        weight_decay: 1e-5,
        seed: flags.get("seed")?.unwrap_or(1),
    };
    let (kitti, signs) = examples(Path::new(&data), fold)?;
    let all: Vec<Example> = kitti.iter().chain(&signs).copied().collect();
    eprintln!(
        "training on {} KITTI objects and {} exit-sign photos",
        kitti.len(),
        signs.len()
    );
    let model = train(&all, &settings, blank(&settings, fold, &out));
    DisNet::new(model.clone()).map_err(|e| format!("trained model does not validate: {e}"))?;
    let json = serde_json::to_string_pretty(&model).map_err(|e| e.to_string())?;
    std::fs::write(&out, json + "\n").map_err(|e| format!("cannot write {out}: {e}"))?;
    serde_json::to_string(&TrainOut {
        model: out,
        kitti_examples: kitti.len(),
        exit_sign_examples: signs.len(),
        hidden: settings.hidden,
        rel_sigma: model.rel_sigma,
    })
    .map_err(|e| e.to_string())
}

/// Parses `16,16` into hidden-layer widths.
fn parse_hidden(text: &str) -> Result<Vec<usize>, String> {
    text.split(',')
        .map(|v| {
            v.trim()
                .parse::<usize>()
                .ok()
                .filter(|n| (1..=512).contains(n))
        })
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| format!("--hidden {text:?} is not a list of widths 1–512 like 16,16"))
}

/// The training examples: KITTI's usable objects outside the frames of `fold` (truth: distance
/// to the footprint's nearest point) and the exit-sign photos outside the held-out places (truth:
/// the nominal distance). A KITTI object's class sizes are those of the label the app's
/// detector gives its class (a pedestrian is a "Person", a van a "Car"): DisNet is given the
/// same inputs in training as in the app.
fn examples(data: &Path, fold: u64) -> Result<(Vec<Example>, Vec<Example>), String> {
    let kitti = kitti_objects(&kitti_csv_in(data))?
        .iter()
        .filter(|o| o.usable() && o.fold().is_some_and(|f| f != fold))
        .filter_map(|o| {
            let prior = built_in(matching_labels(&o.class)?.first()?)?;
            let b = o.box_px;
            let v = features(b.width(), b.height(), o.fx_px, &prior).ok()?;
            Some(example(v, o.nearest_m()))
        })
        .collect();
    let sign = built_in(SIGN_CLASS).ok_or("no size prior for the exit sign")?;
    let signs = sign_photos(data)?
        .iter()
        .filter(|p| !p.held_out())
        .filter_map(|p| {
            let b = p.box_px;
            features(b.width(), b.height(), p.f_px, &sign)
                .ok()
                .map(|v| example(v, p.nominal_m))
        })
        .collect();
    Ok((kitti, signs))
}

fn example(features: [f64; FEATURES], distance_m: f64) -> Example {
    Example {
        features,
        distance_m,
    }
}

/// An untrained model carrying the provenance the file records.
fn blank(settings: &Settings, fold: u64, out: &str) -> DisNetModel {
    blank_model(Provenance {
            command: format!(
                "sightline train disnet --data ../shared/data --out {out} --fold {fold} --seed {} --epochs {} --hidden {}",
                settings.seed,
                settings.epochs,
                settings.hidden.iter().map(ToString::to_string).collect::<Vec<_>>().join(",")
            ),
            data: vec![
                format!("kitti_object_tiny/kitti_objects_gt.csv: usable objects (Car, Van, Truck, Pedestrian, Cyclist; truncation <= 0.3, occlusion <= 1) of the frames outside fold {fold} (frames that show one object share a fold); class sizes of the app's detector label (Car for Car, Van, Truck; Person for Pedestrian, Cyclist); truth = horizontal distance to the footprint's nearest point"),
                "exit_sign_iphone8/exit_sign_830_gt.csv: photos of locations b and c; truth = nominal distance".into(),
            ],
            licence: "CC BY-NC-SA 3.0 (inherited from KITTI; the exit-sign set is for research use): not for a commercial app bundle".into(),
            settings: format!(
                "features [1/Bh, 1/Bw, 1/Bd, Ch, Cw, Cb] with box sides over the focal length; tanh hidden layers {:?}; full-batch Adam, lr {} with cosine decay to a tenth, weight decay {}, {} epochs, SplitMix64 seed {}; loss mean(((D_hat - D)/D)^2); rel_sigma = RMS relative training residual",
                settings.hidden, settings.learning_rate, settings.weight_decay, settings.epochs, settings.seed
            ),
        })
}
