//! AR anchor (seed 002 §3.3): the distance from the camera to a point the AR system has placed
//! in the world, from WebXR poses (`immersive-ar` with `hit-test`, and `depth-sensing` where
//! present).
//!
//! Frame: the WebXR reference space the poses are given in (`local-floor` or `local`):
//! right-handed, `y` up, metres; a view looks along its own `−z`, its `+x` to the right of the
//! image and `+y` to its top. A pose is an `XRRigidTransform`: a position and a unit orientation
//! quaternion `(x, y, z, w)` that takes view-space vectors into the reference space.
//!
//! Uncertainty: tracking noise of both poses (a few centimetres) plus the placement error of the
//! anchor, which grows with distance — linearly for a hit test against a detected plane, about as
//! `d²` for a depth-sensing sample ([`AnchorNoise`]).

use glam::{DMat4, DQuat, DVec3, DVec4};

use crate::methods::{estimate, Method, MethodResult, NotApplicable};

/// A WebXR rigid transform: `transform.position` and `transform.orientation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct XrPose {
    /// `position.{x, y, z}` (metres, reference space).
    pub position_m: [f64; 3],
    /// `orientation.{x, y, z, w}`: a unit quaternion, view space → reference space.
    pub orientation_xyzw: [f64; 4],
}

impl XrPose {
    /// The position and the normalised rotation.
    ///
    /// # Errors
    /// [`NotApplicable::InvalidInput`] for non-finite values or a (near-)zero quaternion.
    pub fn to_glam(&self) -> Result<(DVec3, DQuat), NotApplicable> {
        let p = DVec3::from_array(self.position_m);
        let [x, y, z, w] = self.orientation_xyzw;
        let q = DQuat::from_xyzw(x, y, z, w);
        if !p.is_finite() || !q.is_finite() || q.length() < 1e-6 {
            return Err(NotApplicable::InvalidInput);
        }
        Ok((p, q.normalize()))
    }
}

/// The uncertainty model of an anchor distance: `σ² = σ_t² + (k₁·d)² + (k₂·d²)²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnchorNoise {
    /// Tracking noise of the two poses together (metres).
    pub tracking_sigma_m: f64,
    /// Placement error growing with distance (fraction of the distance).
    pub relative_sigma: f64,
    /// Placement error growing with the square of the distance (1/metres).
    pub quadratic_per_m: f64,
}

impl AnchorNoise {
    /// A hit test against a detected plane (ARCore): 2 cm and 2 % of the distance.
    pub const HIT_TEST: Self = Self {
        tracking_sigma_m: 0.02,
        relative_sigma: 0.02,
        quadratic_per_m: 0.0,
    };
    /// A depth-sensing sample (ARCore depth): 2 cm and 1 cm at 1 m, growing as `d²`.
    pub const DEPTH_SENSING: Self = Self {
        tracking_sigma_m: 0.02,
        relative_sigma: 0.0,
        quadratic_per_m: 0.01,
    };

    /// The SD at distance `distance_m` (metres).
    #[must_use]
    pub fn sigma_m(&self, distance_m: f64) -> f64 {
        self.tracking_sigma_m
            .hypot(self.relative_sigma * distance_m)
            .hypot(self.quadratic_per_m * distance_m * distance_m)
    }
}

/// Where the anchor lies relative to the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnchorGeometry {
    /// Straight-line distance camera → anchor (metres): seed 002's measure.
    pub euclidean_m: f64,
    /// Distance along the floor (metres): what a walker needs.
    pub horizontal_m: f64,
    /// Horizontal bearing relative to where the camera faces (radians, positive to the right).
    pub bearing_rad: f64,
    /// Height of the anchor above the camera (metres; negative below it).
    pub height_m: f64,
}

/// The anchor at `anchor_m` (reference space) seen from the camera pose `camera`.
///
/// # Errors
/// [`NotApplicable::InvalidInput`] for a bad pose or a non-finite anchor position.
pub fn geometry(camera: &XrPose, anchor_m: [f64; 3]) -> Result<AnchorGeometry, NotApplicable> {
    let (p, q) = camera.to_glam()?;
    let a = DVec3::from_array(anchor_m);
    if !a.is_finite() {
        return Err(NotApplicable::InvalidInput);
    }
    let d = a - p;
    // Where the camera faces on the floor: its −z, or, looking straight down, its image top.
    let mut facing = q * DVec3::NEG_Z;
    if facing.x.hypot(facing.z) < 1e-6 {
        facing = q * DVec3::Y;
    }
    let (fx, fz) = (facing.x, facing.z);
    // Right of the facing direction is (−fz, fx) in (x, z) with y up.
    let right = -fz * d.x + fx * d.z;
    let ahead = fx * d.x + fz * d.z;
    Ok(AnchorGeometry {
        euclidean_m: d.length(),
        horizontal_m: d.x.hypot(d.z),
        bearing_rad: right.atan2(ahead),
        height_m: d.y,
    })
}

/// Seed 002's AR distance: the Euclidean distance camera → anchor, with `noise`'s uncertainty.
///
/// # Errors
/// As [`geometry`]; [`NotApplicable::BeyondRange`] beyond the methods' range.
pub fn estimate_euclidean(
    camera: &XrPose,
    anchor_m: [f64; 3],
    noise: &AnchorNoise,
) -> MethodResult {
    let g = geometry(camera, anchor_m)?;
    estimate(g.euclidean_m, noise.sigma_m(g.euclidean_m), Method::Anchor)
}

/// The horizontal distance camera → anchor (what the other methods report), with `noise`'s
/// uncertainty at the Euclidean distance (the horizontal part of an error is no larger).
///
/// # Errors
/// As [`geometry`]; [`NotApplicable::InvalidInput`] for an anchor straight above or below the
/// camera; [`NotApplicable::BeyondRange`] beyond the methods' range.
pub fn estimate_horizontal(
    camera: &XrPose,
    anchor_m: [f64; 3],
    noise: &AnchorNoise,
) -> MethodResult {
    let g = geometry(camera, anchor_m)?;
    estimate(g.horizontal_m, noise.sigma_m(g.euclidean_m), Method::Anchor)
}

/// The reference-space point of a depth-sensing sample: `depth_m` (metres, along the view's
/// `−z`, as `XRCPUDepthInformation.getDepthInMeters(u, v)` returns it) at normalised view
/// coordinates `(u, v)` (0–1, origin at the image's top left), for the view at `view` with
/// `projection` (`XRView.projectionMatrix`, 16 numbers, column-major).
///
/// # Errors
/// [`NotApplicable::InvalidInput`] for a bad pose, a singular projection, coordinates outside
/// 0–1 or a depth that is not finite and positive.
pub fn point_from_depth(
    view: &XrPose,
    projection: &[f64; 16],
    u: f64,
    v: f64,
    depth_m: f64,
) -> Result<[f64; 3], NotApplicable> {
    let (p, q) = view.to_glam()?;
    let inverse = DMat4::from_cols_array(projection).inverse();
    let in_unit = |x: f64| (0.0..=1.0).contains(&x);
    let valid =
        inverse.is_finite() && in_unit(u) && in_unit(v) && depth_m.is_finite() && depth_m > 0.0;
    if !valid {
        return Err(NotApplicable::InvalidInput);
    }
    // A point of the pixel's ray on the near plane, in view space, then scaled to the depth.
    let near = inverse * DVec4::new(2.0 * u - 1.0, 1.0 - 2.0 * v, -1.0, 1.0);
    let on_ray = near.truncate() / near.w;
    if on_ray.z >= -1e-12 || !on_ray.is_finite() {
        return Err(NotApplicable::InvalidInput);
    }
    let point = on_ray * (depth_m / -on_ray.z);
    Ok((p + q * point).to_array())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(position_m: [f64; 3], q: DQuat) -> XrPose {
        XrPose {
            position_m,
            orientation_xyzw: q.to_array(),
        }
    }

    #[test]
    fn euclidean_and_horizontal_distance_and_bearing() {
        // Camera 1.4 m above the floor facing −z; an anchor on the floor 3 m ahead, 1 m right.
        let camera = pose([0.0, 1.4, 0.0], DQuat::IDENTITY);
        let anchor = [1.0, 0.0, -3.0];
        let g = geometry(&camera, anchor).unwrap();
        assert!((g.horizontal_m - 10f64.sqrt()).abs() < 1e-12);
        assert!((g.euclidean_m - (10.0f64 + 1.96).sqrt()).abs() < 1e-12);
        assert!(
            (g.bearing_rad - (1.0f64 / 3.0).atan()).abs() < 1e-12,
            "right is positive"
        );
        assert!((g.height_m + 1.4).abs() < 1e-12);
        let e = estimate_euclidean(&camera, anchor, &AnchorNoise::HIT_TEST).unwrap();
        assert_eq!(e.method, Method::Anchor);
        assert!((e.sigma_m - 0.02f64.hypot(0.02 * e.distance_m)).abs() < 1e-12);
        let h = estimate_horizontal(&camera, anchor, &AnchorNoise::HIT_TEST).unwrap();
        assert!((h.distance_m - 10f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_camera_turned_and_tilted() {
        // Turned 90° to the left (about +y) and pitched 40° down: the anchor 2 m to the world's
        // −x is straight ahead.
        let q = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2)
            * DQuat::from_rotation_x(-40f64.to_radians());
        let camera = pose([5.0, 1.5, 5.0], q);
        let g = geometry(&camera, [3.0, 0.0, 5.0]).unwrap();
        assert!(g.bearing_rad.abs() < 1e-9, "{}", g.bearing_rad);
        assert!((g.horizontal_m - 2.0).abs() < 1e-12);
        // Looking straight down, the image's top is "ahead".
        let down = pose(
            [0.0, 1.5, 0.0],
            DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
        );
        let g = geometry(&down, [0.0, 0.0, -1.0]).unwrap();
        assert!(g.bearing_rad.abs() < 1e-9, "{}", g.bearing_rad);
        // A quaternion that is not unit is normalised; a zero one is refused.
        let scaled = XrPose {
            orientation_xyzw: (q * 3.0).to_array(),
            ..camera
        };
        assert!((geometry(&scaled, [3.0, 0.0, 5.0]).unwrap().bearing_rad).abs() < 1e-9);
        let zero = XrPose {
            orientation_xyzw: [0.0; 4],
            ..camera
        };
        assert_eq!(geometry(&zero, [0.0; 3]), Err(NotApplicable::InvalidInput));
        assert_eq!(
            geometry(&camera, [f64::NAN, 0.0, 0.0]),
            Err(NotApplicable::InvalidInput)
        );
        assert_eq!(
            estimate_euclidean(&camera, [300.0, 0.0, 5.0], &AnchorNoise::HIT_TEST),
            Err(NotApplicable::BeyondRange)
        );
    }

    /// A WebXR-style (OpenGL) projection matrix, column-major.
    fn gl_perspective(fov_y: f64, aspect: f64, near: f64, far: f64) -> [f64; 16] {
        let f = 1.0 / (fov_y / 2.0).tan();
        let (a, b) = ((far + near) / (near - far), 2.0 * far * near / (near - far));
        [
            f / aspect,
            0.0,
            0.0,
            0.0,
            0.0,
            f,
            0.0,
            0.0,
            0.0,
            0.0,
            a,
            -1.0,
            0.0,
            0.0,
            b,
            0.0,
        ]
    }

    #[test]
    fn depth_sample_back_to_the_world() {
        let projection = gl_perspective(60f64.to_radians(), 0.75, 0.1, 100.0);
        let camera = pose([0.0, 1.4, 0.0], DQuat::from_rotation_x(-20f64.to_radians()));
        // The image centre at 2.5 m depth is 2.5 m along the optical axis.
        let centre = point_from_depth(&camera, &projection, 0.5, 0.5, 2.5).unwrap();
        let axis = camera.to_glam().unwrap().1 * DVec3::NEG_Z * 2.5;
        assert!((DVec3::from_array(centre) - (DVec3::new(0.0, 1.4, 0.0) + axis)).length() < 1e-9);
        // A point at the right edge, top row: its view-space z is the depth, x to the right.
        let corner =
            point_from_depth(&pose([0.0; 3], DQuat::IDENTITY), &projection, 1.0, 0.0, 2.0).unwrap();
        assert!((corner[2] + 2.0).abs() < 1e-9 && corner[0] > 0.0 && corner[1] > 0.0);
        // Depth sensing's uncertainty grows as d².
        let noise = AnchorNoise::DEPTH_SENSING;
        assert!(noise.sigma_m(4.0) > 0.15 && noise.sigma_m(1.0) < 0.03);
        assert!(point_from_depth(&camera, &projection, 1.5, 0.5, 2.0).is_err());
        assert!(point_from_depth(&camera, &projection, 0.5, 0.5, 0.0).is_err());
        assert!(point_from_depth(&camera, &[0.0; 16], 0.5, 0.5, 1.0).is_err());
    }
}
