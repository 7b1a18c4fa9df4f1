//! KITTI object labels (`kitti_object_tiny/kitti_objects_gt.csv`) and the evaluation of the
//! monocular methods on their truth boxes.
//!
//! Conventions of issue 4 §4: usable objects are cars, vans, trucks, pedestrians and cyclists
//! with truncation ≤ 0.3 and occlusion ≤ 1; the camera is level at the rig's nominal 1.65 m with
//! the horizon at `cy`; the truth is the horizontal distance from the camera (image_2's centre)
//! to the nearest point of the object's footprint, and, for comparison, the depth `Z` of its
//! centre. DisNet's split is by frame, in three folds, frames that show the same object always
//! in the same fold ([`assign_folds`]).

use crate::eval::footprint::Footprint;
use serde::Serialize;
use sightline::camera::CameraModel;

use crate::eval::methods::{method_tables, MethodBands};
use crate::eval::stats::KITTI_BANDS;
use crate::eval::table::{Table, TableError};
use sightline::box_px::BoxPx;
use sightline::context::FrameContext;
use sightline::estimate::{estimate_box, BoxEstimates, BoxReading, SizeAxis};
use sightline::methods::disnet::DisNet;
use sightline::methods::tilt::TiltNoise;
use sightline::pose::Pose;
use sightline::priors::{built_in, SizePrior, BUILT_IN_SIZES};

/// The rig's nominal camera height (metres).
pub const NOMINAL_CAMERA_HEIGHT_M: f64 = 1.65;
/// Relative SD of KITTI's calibrated focal lengths.
const FOCAL_REL_SIGMA: f64 = 0.005;
/// The classes issue 4 counts as usable.
pub const USABLE_CLASSES: [&str; 5] = ["Car", "Van", "Truck", "Pedestrian", "Cyclist"];

/// The tilt method's input noise on KITTI: the road's pitch under the car and under the
/// object (0.6°), the camera height over the object's foot (kerbs, 0.1 m) and a box edge (1 px).
pub const KITTI_TILT_NOISE: TiltNoise = TiltNoise {
    pitch_sigma_rad: 0.6 * std::f64::consts::PI / 180.0,
    height_sigma_m: 0.1,
    row_sigma_px: 1.0,
};

/// One labelled object.
#[derive(Debug, Clone, PartialEq)]
pub struct KittiObject {
    /// Frame number as in the labels (`000042`).
    pub frame: String,
    /// Index of the object in its frame's label file.
    pub obj_index: u32,
    /// KITTI class (`Car`, `Pedestrian`, …).
    pub class: String,
    /// Truncation (0–1).
    pub truncated: f64,
    /// Occlusion state (0 visible … 3 unknown).
    pub occluded: u8,
    /// The 2D box `[x1, y1, x2, y2]` in image_2 (pixels).
    pub box_px: BoxPx,
    /// The footprint of the 3D box (metres, camera-0 frame).
    pub footprint: Footprint,
    /// Depth of the 3D box's bottom centre (metres).
    pub z_m: f64,
    /// The object's labelled height (metres).
    pub height_m: f64,
    /// The camera's height over the object's foot (`Y_m`, metres): the rig's 1.65 m nominal
    /// height changed by kerbs and slopes.
    pub camera_height_m: f64,
    /// Focal length of image_2 (pixels).
    pub fx_px: f64,
    /// Principal point of image_2 (pixels).
    pub cx_px: f64,
    /// Principal point row of image_2 (pixels).
    pub cy_px: f64,
    /// Offset of image_2's centre along `x` from camera 0 (metres): image_2's frame is camera
    /// 0's shifted by `+P2_tx_m`.
    pub p2_tx_m: f64,
    /// The DisNet fold of its frame ([`assign_folds`]; `None` until assigned).
    pub fold: Option<u64>,
}

impl KittiObject {
    /// True for the objects issue 4 counts.
    #[must_use]
    pub fn usable(&self) -> bool {
        USABLE_CLASSES.contains(&self.class.as_str()) && self.truncated <= 0.3 && self.occluded <= 1
    }

    /// Horizontal distance from image_2's centre to the footprint's nearest point (metres).
    #[must_use]
    pub fn nearest_m(&self) -> f64 {
        self.footprint.distance_from(-self.p2_tx_m, 0.0)
    }

    /// True for objects of frames held out from the shipped DisNet's training (fold 0).
    #[must_use]
    pub fn held_out(&self) -> bool {
        self.fold == Some(0)
    }

    /// The DisNet fold of the object's frame (see [`assign_folds`]).
    #[must_use]
    pub fn fold(&self) -> Option<u64> {
        self.fold
    }

    /// What identifies one physical object across frames: KITTI labels an object with the same
    /// class and 3-D size (to the centimetre) wherever it appears.
    fn identity(&self) -> (&str, [i64; 3]) {
        let cm = |v: f64| (v * 100.0).round() as i64;
        (
            self.class.as_str(),
            [
                cm(self.height_m),
                cm(self.footprint.width_m),
                cm(self.footprint.length_m),
            ],
        )
    }

    /// The setup the methods use for this object's frame: level camera, the rig's nominal
    /// height, unless `knowing` gives the object's own.
    #[must_use]
    pub fn setup(&self, knowing: Knowing) -> FrameContext<'static> {
        let (camera_height_m, tilt_noise) = if knowing.camera_height() {
            let exact = TiltNoise {
                height_sigma_m: KNOWN_SIZE_SIGMA_M,
                ..KITTI_TILT_NOISE
            };
            (self.camera_height_m, exact)
        } else {
            (NOMINAL_CAMERA_HEIGHT_M, KITTI_TILT_NOISE)
        };
        FrameContext {
            camera: CameraModel {
                width_px: (2.0 * self.cx_px).round() as u32,
                height_px: (2.0 * self.cy_px).round() as u32,
                focal_px: self.fx_px,
                cx_px: self.cx_px,
                cy_px: self.cy_px,
                calibrated: true,
                focal_rel_sigma: FOCAL_REL_SIGMA,
            },
            pose: Some(Pose::from_pitch_roll(0.0, 0.0)),
            camera_height_m,
            tilt_noise,
            sizes: &BUILT_IN_SIZES,
        }
    }

    /// The size prior of the object's class, with its own labelled height when `knowing` says
    /// so (`None` for a class without a prior).
    #[must_use]
    pub fn prior(&self, knowing: Knowing) -> Option<SizePrior> {
        built_in(&self.class).map(|p| {
            if knowing.height() {
                SizePrior {
                    height_m: self.height_m,
                    height_sigma_m: KNOWN_SIZE_SIGMA_M,
                    ..p
                }
            } else {
                p
            }
        })
    }

    /// Every method on this object's truth box, told what `knowing` says.
    pub fn estimate(&self, knowing: Knowing, disnet: Option<&mut DisNet>) -> BoxEstimates {
        estimate_box(
            &self.setup(knowing),
            &READING,
            &self.box_px,
            self.prior(knowing).as_ref(),
            disnet,
        )
    }
}

/// How a labelled or detected box is read: its height against the class's, its edges to a
/// pixel.
pub const READING: BoxReading = BoxReading {
    axis: SizeAxis::Height,
    edge_sigma_px: 1.0,
};

/// SD of a size the labels give (metres): KITTI's 3D boxes are fitted to lidar points, to a few
/// centimetres.
const KNOWN_SIZE_SIGMA_M: f64 = 0.03;

/// What the methods are told about an object beyond its box. The app knows nothing more; the
/// other cases measure what each method's assumption costs — how much better it would be with
/// the object's own height in place of its class's, or the camera's own height over the
/// object's foot in place of the rig's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Knowing {
    /// The class's size prior and the rig's nominal camera height (what the app has).
    Nothing,
    /// The object's own labelled height.
    OwnHeight,
    /// The camera's own height over the object's foot (`Y_m`).
    OwnCameraHeight,
    /// Both.
    Both,
}

impl Knowing {
    /// The cases beyond [`Knowing::Nothing`], in the order the evaluation reports them.
    pub const DIAGNOSTICS: [Self; 3] = [Self::OwnHeight, Self::OwnCameraHeight, Self::Both];

    fn height(self) -> bool {
        matches!(self, Self::OwnHeight | Self::Both)
    }

    fn camera_height(self) -> bool {
        matches!(self, Self::OwnCameraHeight | Self::Both)
    }
}

/// Which truth an estimate is scored against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Truth {
    /// Horizontal distance to the footprint's nearest point (what a walker needs).
    NearestFace,
    /// Depth `Z` of the object's centre.
    CentreDepth,
}

impl Truth {
    /// The truth of `object` (metres).
    #[must_use]
    pub fn of(self, object: &KittiObject) -> f64 {
        match self {
            Self::NearestFace => object.nearest_m(),
            Self::CentreDepth => object.z_m,
        }
    }
}

/// The accuracy of every method on a subset of the objects, against both truths.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KittiSummary {
    /// Objects in the subset.
    pub objects: usize,
    /// Against the distance to the nearest face, per method and band.
    pub nearest_face: Vec<MethodBands>,
    /// Against the centre depth `Z`, per method and band.
    pub centre_depth: Vec<MethodBands>,
}

/// Summarises `estimates` (one per object, in order) over the objects `keep` accepts.
#[must_use]
pub fn summarise(
    objects: &[KittiObject],
    estimates: &[BoxEstimates],
    keep: impl Fn(&KittiObject) -> bool,
) -> KittiSummary {
    let chosen: Vec<(&KittiObject, &BoxEstimates)> = objects
        .iter()
        .zip(estimates)
        .filter(|(o, _)| keep(o))
        .collect();
    let table = |truth: Truth| {
        let scored: Vec<(f64, &BoxEstimates)> =
            chosen.iter().map(|(o, e)| (truth.of(o), *e)).collect();
        method_tables(&scored, &KITTI_BANDS)
    };
    KittiSummary {
        objects: chosen.len(),
        nearest_face: table(Truth::NearestFace),
        centre_depth: table(Truth::CentreDepth),
    }
}

/// Number of folds the frames are split into for DisNet.
pub const FOLDS: u64 = 3;

/// Splits the frames of `objects` into [`FOLDS`] folds, setting every object's `fold`: frames
/// that show the same object ([`KittiObject::identity`]) are kept in one fold, so that no
/// object is both trained on and scored (neighbouring KITTI frames show the same cars: frames
/// 000001, 000023 and 000081 one truck). Groups of frames go, largest first, to the fold with the
/// fewest usable objects so far (ties to the lowest fold, then by first frame), which is
/// deterministic. Fold 0 is held out from the shipped model's training; the models of folds 1
/// and 2, each trained without its fold, give every frame an estimate from a model that never
/// saw it.
pub fn assign_folds(objects: &mut [KittiObject]) {
    let mut frames: Vec<String> = objects.iter().map(|o| o.frame.clone()).collect();
    frames.sort_unstable();
    frames.dedup();
    let index = |frame: &str| {
        frames
            .binary_search_by(|f| f.as_str().cmp(frame))
            .unwrap_or(0)
    };
    // Union–find over frames, joined by shared objects.
    let mut parent: Vec<usize> = (0..frames.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut first_seen: std::collections::BTreeMap<(String, [i64; 3]), usize> =
        std::collections::BTreeMap::new();
    for o in objects.iter() {
        let frame = index(&o.frame);
        let (class, size) = o.identity();
        let seen = *first_seen.entry((class.to_owned(), size)).or_insert(frame);
        let (a, b) = (root(&mut parent, seen), root(&mut parent, frame));
        parent[a.max(b)] = a.min(b);
    }
    // Each group's frames and usable objects, largest group first.
    let mut usable = vec![0usize; frames.len()];
    for o in objects.iter().filter(|o| o.usable()) {
        usable[root(&mut parent, index(&o.frame))] += 1;
    }
    let mut groups: Vec<usize> = (0..frames.len())
        .filter(|&i| root(&mut parent, i) == i)
        .collect();
    groups.sort_by_key(|&g| (std::cmp::Reverse(usable[g]), g));
    let mut fold_of_group = vec![0u64; frames.len()];
    let mut load = [0usize; FOLDS as usize];
    for g in groups {
        let lightest = (0..load.len()).min_by_key(|&f| (load[f], f)).unwrap_or(0);
        load[lightest] += usable[g];
        fold_of_group[g] = lightest as u64;
    }
    let folds: Vec<u64> = (0..frames.len())
        .map(|i| fold_of_group[root(&mut parent, i)])
        .collect();
    for o in objects.iter_mut() {
        o.fold = Some(folds[index(&o.frame)]);
    }
}

/// Reads `kitti_objects_gt.csv`.
///
/// # Errors
/// [`TableError`] for a missing column or a field that does not parse.
pub fn parse_objects(csv: &str) -> Result<Vec<KittiObject>, TableError> {
    let t = Table::parse(csv)?;
    let mut objects = (0..t.len())
        .map(|i| object(&t, i))
        .collect::<Result<Vec<_>, _>>()?;
    assign_folds(&mut objects);
    Ok(objects)
}

/// Record `i` of the table.
fn object(t: &Table, i: usize) -> Result<KittiObject, TableError> {
    let n = |name| t.number(i, name);
    Ok(KittiObject {
        frame: t.text(i, "frame")?.to_string(),
        obj_index: n("obj_index")? as u32,
        class: t.text(i, "class")?.to_string(),
        truncated: n("truncated")?,
        occluded: n("occluded")? as u8,
        box_px: BoxPx::new(n("x1")?, n("y1")?, n("x2")?, n("y2")?),
        footprint: Footprint {
            x_m: n("X_m")?,
            z_m: n("Z_m")?,
            length_m: n("l3d_m")?,
            width_m: n("w3d_m")?,
            rotation_rad: n("rotation_y")?,
        },
        z_m: n("Z_m")?,
        height_m: n("h3d_m")?,
        camera_height_m: n("Y_m")?,
        fx_px: n("fx_px")?,
        cx_px: n("cx_px")?,
        cy_px: n("cy_px")?,
        p2_tx_m: n("P2_tx_m")?,
        fold: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = "frame,image,obj_index,class,truncated,occluded,alpha,x1,y1,x2,y2,bbox_w_px,bbox_h_px,h3d_m,w3d_m,l3d_m,X_m,Y_m,Z_m,rotation_y,range_m,ground_dist_m,fx_px,fy_px,cx_px,cy_px,P2_tx_m,u_foot_px,v_foot_px,v_top_px,proj_h_px,cam_height_nominal_m
000000,image_2/000000.jpg,0,Pedestrian,0.0,0,-0.2,712.4,143.0,810.73,307.92,98.33,164.92,1.89,0.48,1.2,1.84,1.47,8.41,0.01,8.734,8.609,707.0493,707.0493,604.0814,180.5066,0.06472,763.76,303.87,145.07,158.8,1.65
000001,image_2/000001.jpg,0,Truck,0.0,0,-1.57,599.41,156.4,629.75,189.25,30.34,32.85,2.85,2.63,12.34,0.47,1.49,69.44,-1.56,69.458,69.442,721.5377,721.5377,609.5593,172.854,0.06217,615.06,188.33,158.72,29.61,1.65";

    #[test]
    fn parses_rows_and_measures_the_nearest_face() {
        let objects = parse_objects(TWO).unwrap();
        assert_eq!(objects.len(), 2);
        let ped = &objects[0];
        assert!(ped.usable() && ped.held_out());
        // Its 1.2 m length across the view (rotation ≈ 0): the nearest point is the near corner,
        // 0.6 m nearer the centre line and 0.24 m nearer the camera.
        let corner = (1.84f64 - 0.6 + 0.06472).hypot(8.41 - 0.24);
        assert!(
            (ped.nearest_m() - corner).abs() < 0.01,
            "{}",
            ped.nearest_m()
        );
        // The truck, length along the view: its rear is half its 12.34 m closer.
        let truck = &objects[1];
        assert!(!truck.held_out());
        assert!(
            (truck.nearest_m() - (69.44 - 6.17)).abs() < 0.05,
            "{}",
            truck.nearest_m()
        );
        let e = ped.estimate(Knowing::Nothing, None);
        let d = e.pinhole.unwrap().distance_m;
        assert!((d - ped.nearest_m()).abs() / ped.nearest_m() < 0.15, "{d}");
        assert!(parse_objects("frame,class\n1,Car\n").is_err());
        let estimates: Vec<_> = objects
            .iter()
            .map(|o| o.estimate(Knowing::Nothing, None))
            .collect();
        let summary = summarise(&objects, &estimates, KittiObject::usable);
        assert_eq!(summary.objects, 2);
        let pinhole = &summary.nearest_face[2];
        assert_eq!(
            (pinhole.method, pinhole.bands[0].n, pinhole.bands[3].objects),
            ("pinhole", 1, 0)
        );
        assert_eq!(
            summary.centre_depth[3].bands[0].n, 0,
            "no DisNet model given"
        );
    }

    #[test]
    fn told_the_objects_own_sizes_the_methods_use_them() {
        let ped = &parse_objects(TWO).unwrap()[0];
        let nothing = ped.setup(Knowing::Nothing);
        assert_eq!(nothing.camera_height_m, NOMINAL_CAMERA_HEIGHT_M);
        assert_eq!(nothing.tilt_noise, KITTI_TILT_NOISE);
        assert_eq!(ped.prior(Knowing::Nothing), built_in("Pedestrian"));
        // Its own height (1.89 m, against the class's 1.76) and the camera's 1.47 m over its
        // foot (a kerb), each with the labels' few centimetres.
        let own = ped.prior(Knowing::OwnHeight).unwrap();
        assert_eq!(
            (own.height_m, own.height_sigma_m),
            (1.89, KNOWN_SIZE_SIGMA_M)
        );
        assert_eq!(own.width_m, built_in("Pedestrian").unwrap().width_m);
        let camera = ped.setup(Knowing::OwnCameraHeight);
        assert_eq!(camera.camera_height_m, 1.47);
        assert_eq!(camera.tilt_noise.height_sigma_m, KNOWN_SIZE_SIGMA_M);
        assert_eq!(ped.prior(Knowing::OwnCameraHeight), built_in("Pedestrian"));
        assert_eq!(ped.setup(Knowing::Both), camera);
        // Told both, the pedestrian's truth box gives its nearest face within 3 % by either
        // method: what is left of their error is the box and the geometry.
        let e = ped.estimate(Knowing::Both, None);
        for d in [e.tilt, e.pinhole].map(|r| r.unwrap().distance_m) {
            assert!(
                (d / ped.nearest_m() - 1.0).abs() < 0.03,
                "{d} vs {}",
                ped.nearest_m()
            );
        }
    }

    #[test]
    fn frames_showing_one_object_share_a_fold() {
        // Frames 000001 and 000002 show the same truck (class and 3-D size), 000003 another.
        let row = |frame: &str, class: &str, h: f64| {
            format!("{frame},image_2/{frame}.jpg,0,{class},0.0,0,0,1,2,3,4,2,2,{h},2.63,12.34,0.47,1.49,69.44,-1.56,69,69,721.5,721.5,609.5,172.8,0.06,615,188,158,29,1.65")
        };
        let head = TWO.lines().next().unwrap();
        let csv = [
            head.to_string(),
            row("000001", "Truck", 2.85),
            row("000002", "Truck", 2.85),
            row("000003", "Truck", 3.10),
            row("000004", "Car", 1.50),
        ]
        .join("\n");
        let objects = parse_objects(&csv).unwrap();
        let fold = |i: usize| objects[i].fold().unwrap();
        assert_eq!(fold(0), fold(1));
        assert_ne!(fold(0), fold(2));
        assert!(objects.iter().all(|o| o.fold().is_some_and(|f| f < FOLDS)));
        // The larger group goes first, to fold 0; the others spread over the lighter folds.
        assert_eq!((fold(0), fold(2), fold(3)), (0, 1, 2));
    }
}
