//! `sightline stereo --left L --right R --fx PX --baseline-m B [--doffs PX] --region x0,y0,x1,y1 …`:
//! the depth of regions of a rectified pair (seed 003's matched points, averaged).

use std::path::Path;

use serde::Serialize;
use sightline::methods::stereo::{estimate_region, RegionEstimate, StereoRig};
use sightline::methods::NotApplicable;
use sightline::vision::stereo_match::{MatchParams, Rect};
use sightline::vision::Plane;

use crate::flags::Flags;

/// The flags `stereo` accepts.
const FLAGS: &[&str] = &[
    "left",
    "right",
    "fx",
    "baseline-m",
    "doffs",
    "region",
    "max-disparity",
];

/// One region in the output, as the contract names its fields (`null`s where nothing matched).
#[derive(Serialize)]
struct RegionOut {
    region: [usize; 4],
    disparity_px: Option<f64>,
    distance_m: Option<f64>,
    sigma_m: Option<f64>,
}

#[derive(Serialize)]
struct StereoOut {
    regions: Vec<RegionOut>,
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, FLAGS)?;
    if let Some(extra) = flags.positional.first() {
        return Err(format!(
            "stereo takes no positional argument, got {extra:?}"
        ));
    }
    let rig = StereoRig::new(
        flags.required("fx")?,
        flags.required("baseline-m")?,
        flags.get("doffs")?.unwrap_or(0.0),
    )
    .map_err(|e| e.to_string())?;
    let left = load_grey(Path::new(&flags.required::<String>("left")?))?;
    let right = load_grey(Path::new(&flags.required::<String>("right")?))?;
    if !left.same_size(&right) {
        return Err("the left and right images differ in size".into());
    }
    let params = MatchParams {
        max_disparity_px: flags
            .get("max-disparity")?
            .unwrap_or_else(|| default_max_disparity(&left)),
        ..MatchParams::default()
    };
    let regions = flags
        .all("region")
        .map(|text| parse_region(text, &left))
        .collect::<Result<Vec<_>, _>>()?;
    if regions.is_empty() {
        return Err("give at least one --region x0,y0,x1,y1".into());
    }
    let mut scratch = Vec::new();
    let regions = regions
        .iter()
        .map(|rect| {
            region_out(
                rect,
                estimate_region(&rig, &left, &right, rect, &params, &mut scratch),
            )
        })
        .collect();
    serde_json::to_string(&StereoOut { regions }).map_err(|e| e.to_string())
}

/// The output row of a region, reporting on stderr when it gave no estimate.
fn region_out(rect: &Rect, result: Result<RegionEstimate, NotApplicable>) -> RegionOut {
    let region = [rect.x0, rect.y0, rect.x1, rect.y1];
    match result {
        Ok(r) => RegionOut {
            region,
            disparity_px: Some(r.disparity_px),
            distance_m: Some(r.estimate.distance_m),
            sigma_m: Some(r.estimate.sigma_m),
        },
        Err(why) => {
            eprintln!("region {region:?}: no estimate ({why:?})");
            RegionOut {
                region,
                disparity_px: None,
                distance_m: None,
                sigma_m: None,
            }
        }
    }
}

/// Without `--max-disparity`, disparities up to a quarter of the image width are searched.
pub fn default_max_disparity(plane: &Plane) -> usize {
    plane.width() / 4
}

/// Parses `x0,y0,x1,y1` (pixel indices, inclusive) and checks it lies inside the image.
fn parse_region(text: &str, image: &Plane) -> Result<Rect, String> {
    let numbers = text
        .split(',')
        .map(|v| v.trim().parse::<usize>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|_| format!("--region {text:?} is not four pixel indices x0,y0,x1,y1"))?;
    let [x0, y0, x1, y1] = numbers[..] else {
        return Err(format!(
            "--region {text:?} is not four pixel indices x0,y0,x1,y1"
        ));
    };
    let rect = Rect { x0, y0, x1, y1 };
    if !rect.inside(image) {
        return Err(format!(
            "--region {text:?} is empty or leaves the {}×{} image",
            image.width(),
            image.height()
        ));
    }
    Ok(rect)
}

/// Loads an image as a grey plane.
pub fn load_grey(path: &Path) -> Result<Plane, String> {
    let grey = image::open(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?
        .into_luma8();
    let (w, h) = (grey.width() as usize, grey.height() as usize);
    Plane::from_vec(w, h, grey.into_raw()).map_err(|e| e.to_string())
}
