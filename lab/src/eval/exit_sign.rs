//! The exit-sign set (`exit_sign_iphone8/exit_sign_830_gt.csv`): 830 iPhone 8 photos of a
//! 0.335 × 0.195 m sign filed by nominal distance (2–9 m), with the sign's four corners labelled.
//!
//! The sign's box is taken as the labelled quadrilateral's mean long and short sides, centred on
//! its bounding box, so that a sign seen at an angle keeps its true width. The camera is the
//! set's (f = 1602 px at 1920×1440), its orientation unknown (the tilt method does not apply).
//! DisNet's split is by place: locations `a` and `d` (201 photos at every distance 2–9 m) are
//! held out, `b` and `c` train.

use crate::eval::methods::{method_tables, MethodBands};
use crate::eval::stats::Band;
use crate::eval::table::{Table, TableError};
use sightline::box_px::BoxPx;
use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::context::FrameContext;
use sightline::estimate::{estimate_box, BoxEstimates, BoxReading, SizeAxis};
use sightline::methods::disnet::DisNet;
use sightline::methods::tilt::TiltNoise;
use sightline::priors::{built_in, BUILT_IN_SIZES};

/// The class label of the sign in [`sightline::priors`].
pub const CLASS: &str = "Exit sign";
/// Locations held out from DisNet's training.
pub const HELD_OUT_LOCATIONS: [&str; 2] = ["a", "d"];

/// One labelled photo.
#[derive(Debug, Clone, PartialEq)]
pub struct SignPhoto {
    /// File name of the photo.
    pub image_id: String,
    /// The distance bin it was filed under (metres): the ground truth.
    pub nominal_m: f64,
    /// Where it was taken (`a`–`d`).
    pub location: String,
    /// The sign's box (pixels of the 1920×1440 frame), see the module doc.
    pub box_px: BoxPx,
    /// Focal length given with the set (pixels).
    pub f_px: f64,
    /// Image width (pixels).
    pub width_px: u32,
    /// Image height (pixels).
    pub height_px: u32,
}

impl SignPhoto {
    /// True for photos held out from DisNet's training.
    #[must_use]
    pub fn held_out(&self) -> bool {
        HELD_OUT_LOCATIONS.contains(&self.location.as_str())
    }

    /// The setup the methods use: the set's camera, no orientation, the sign's width.
    ///
    /// # Errors
    /// [`sightline::SightlineError::InvalidConfig`] for a focal length or size the camera model refuses.
    pub fn setup(&self) -> Result<FrameContext<'static>, sightline::SightlineError> {
        let intrinsics =
            CameraIntrinsics::from_focal_px(self.f_px, self.width_px, self.height_px, true)?;
        Ok(FrameContext {
            camera: CameraModel::new(&intrinsics, self.width_px, self.height_px)?,
            pose: None,
            camera_height_m: 1.5,
            tilt_noise: TiltNoise {
                pitch_sigma_rad: 0.0,
                height_sigma_m: 0.0,
                row_sigma_px: 0.0,
            },
            sizes: &BUILT_IN_SIZES,
        })
    }

    /// Every method on the sign's box.
    ///
    /// # Errors
    /// As [`SignPhoto::setup`].
    pub fn estimate(
        &self,
        disnet: Option<&mut DisNet>,
    ) -> Result<BoxEstimates, sightline::SightlineError> {
        Ok(estimate_box(
            &self.setup()?,
            &READING,
            &self.box_px,
            built_in(CLASS).as_ref(),
            disnet,
        ))
    }
}

/// How a sign's box is read: its width against the sign's, its edges to a pixel.
const READING: BoxReading = BoxReading {
    axis: SizeAxis::Width,
    edge_sigma_px: 1.0,
};

/// The nominal distances of the set (metres).
pub const NOMINAL_M: [f64; 8] = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];

/// One band per nominal distance, `±0.5 m` around it.
#[must_use]
pub fn nominal_bands() -> Vec<Band> {
    NOMINAL_M
        .iter()
        .map(|d| Band {
            lo_m: d - 0.5,
            hi_m: d + 0.5,
        })
        .collect()
}

/// Every method's statistics per nominal distance over the photos `keep` accepts
/// (`estimates` one per photo, in order), each band labelled by its distance (`"2 m"`).
#[must_use]
pub fn summarise(
    photos: &[SignPhoto],
    estimates: &[BoxEstimates],
    keep: impl Fn(&SignPhoto) -> bool,
) -> Vec<MethodBands> {
    let scored: Vec<(f64, &BoxEstimates)> = photos
        .iter()
        .zip(estimates)
        .filter(|(p, _)| keep(p))
        .map(|(p, e)| (p.nominal_m, e))
        .collect();
    let mut tables = method_tables(&scored, &nominal_bands());
    for table in &mut tables {
        for (band, d) in table.bands.iter_mut().zip(NOMINAL_M) {
            band.band = format!("{d} m");
        }
    }
    tables
}

/// Reads `exit_sign_830_gt.csv`.
///
/// # Errors
/// [`TableError`] for a missing column or a field that does not parse.
pub fn parse_photos(csv: &str) -> Result<Vec<SignPhoto>, TableError> {
    let t = Table::parse(csv)?;
    (0..t.len()).map(|i| photo(&t, i)).collect()
}

/// Record `i` of the table.
fn photo(t: &Table, i: usize) -> Result<SignPhoto, TableError> {
    let n = |name| t.number(i, name);
    let (xc, yc) = (
        (n("bbox_xmin")? + n("bbox_xmax")?) / 2.0,
        (n("bbox_ymin")? + n("bbox_ymax")?) / 2.0,
    );
    let (long, short) = (n("quad_long_side_px")?, n("quad_short_side_px")?);
    Ok(SignPhoto {
        image_id: t.text(i, "image_id")?.to_string(),
        nominal_m: n("nominal_distance_m")?,
        location: t.text(i, "location")?.to_string(),
        box_px: BoxPx::new(
            xc - long / 2.0,
            yc - short / 2.0,
            xc + long / 2.0,
            yc + short / 2.0,
        ),
        f_px: n("f_px")?,
        width_px: n("image_w")? as u32,
        height_px: n("image_h")? as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_photo_at_2_m() {
        let csv = "image_id,nominal_distance_m,location,shot,x0,y0,x1,y1,x2,y2,x3,y3,bbox_xmin,bbox_xmax,bbox_ymin,bbox_ymax,quad_long_side_px,quad_short_side_px,sign_width_m,sign_height_m,f_px,image_w,image_h,author_pnp_distance_m
2_a_imgs_1.jpg,2,a,1,544,587,376,592,386,845,555,846,376,555,587,846,256.22,168.54,0.335,0.195,1602,1920,1440,1.9068";
        let photos = parse_photos(csv).unwrap();
        let p = &photos[0];
        assert!(p.held_out());
        assert!((p.box_px.width() - 256.22).abs() < 1e-9);
        let e = p.estimate(None).unwrap();
        // 0.335 · 1602 / 256.22 = 2.095 m (a depth: the orientation is unknown).
        let d = e.pinhole.unwrap().distance_m;
        assert!((d - 2.0946).abs() < 1e-3, "{d}");
        assert!(e.tilt.is_err());
        let table = summarise(&photos, &[e], SignPhoto::held_out);
        assert_eq!(
            (table[2].method, table[2].bands[0].band.as_str()),
            ("pinhole", "2 m")
        );
        assert_eq!(table[2].bands[0].n, 1);
        assert_eq!(table[2].bands[1].n, 0);
    }
}
