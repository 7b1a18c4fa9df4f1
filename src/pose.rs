//! Orientation samples → camera rotation → pitch, roll and horizon, at a frame's timestamp.
//!
//! Frames (all right-handed):
//! - **world**: `x` east, `y` north, `z` up (the W3C DeviceOrientation earth frame);
//! - **device**: `x` towards the right edge of the screen in its natural (portrait) orientation,
//!   `y` towards its top, `z` out of the screen towards the user;
//! - **camera**: `x` image right, `y` image down, `z` along the rear camera's optical axis (device `−z`).
//!
//! The browser delivers video frames upright for the *screen's* current orientation, so the image
//! axes turn with `screen.orientation.angle`: at angle `s` (degrees, counter-clockwise turns of the
//! device) image right is device `Rz(−s)·x` and image down is device `Rz(−s)·(−y)`.

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::camera::CameraModel;

/// Samples farther than this from a frame's time are not used for it (milliseconds).
pub const STALE_AFTER_MS: f64 = 500.0;
/// How many recent samples are kept for interpolation.
const HISTORY: usize = 32;
/// Standard gravity (m/s²); a gravity reading far from it is not a resting phone.
const MIN_GRAVITY_MS2: f64 = 1.0;
const MAX_GRAVITY_MS2: f64 = 100.0;
/// Largest magnitude accepted for a DeviceOrientation angle (degrees); the spec's ranges are
/// within ±360, anything beyond is a broken sensor.
const MAX_ANGLE_DEG: f64 = 720.0;

/// One reading of the phone's orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reading {
    /// A `deviceorientation` event: intrinsic Z-X'-Y'' angles in degrees, any of them null.
    /// `alpha` (compass heading) does not affect distances and is taken as 0 when null.
    Euler {
        /// Rotation about the device `z` axis (degrees, 0–360).
        alpha_deg: Option<f64>,
        /// Rotation about the device `x` axis (degrees, −180–180): 90 when upright.
        beta_deg: Option<f64>,
        /// Rotation about the device `y` axis (degrees, −90–90).
        gamma_deg: Option<f64>,
    },
    /// `devicemotion.accelerationIncludingGravity` (m/s², device frame): points **up** at rest,
    /// `(0, 0, 9.81)` for a phone lying screen-up. Gives pitch and roll but no heading.
    Gravity {
        /// Device `x` component (m/s²).
        x: f64,
        /// Device `y` component (m/s²).
        y: f64,
        /// Device `z` component (m/s²).
        z: f64,
    },
}

/// One timestamped orientation sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrientationSample {
    /// When the sample was taken (ms, the same clock as the frames).
    pub t_ms: f64,
    /// `screen.orientation.angle` at that time (degrees: 0, 90, 180 or 270).
    #[serde(default)]
    pub screen_angle_deg: f64,
    /// The reading.
    pub reading: Reading,
}

impl OrientationSample {
    /// A phone held upright in portrait, facing ahead with no roll, pitched `pitch_deg` below
    /// the horizontal (degrees; `beta` = 90 − pitch), at `t_ms` (ms): the pose of a still scene.
    #[must_use]
    pub fn portrait_pitched(t_ms: f64, pitch_deg: f64) -> Self {
        Self {
            t_ms,
            screen_angle_deg: 0.0,
            reading: Reading::Euler {
                alpha_deg: Some(0.0),
                beta_deg: Some(90.0 - pitch_deg),
                gamma_deg: Some(0.0),
            },
        }
    }
}

/// What became of a pushed sample.
#[must_use]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleOutcome {
    /// Stored for interpolation.
    Accepted,
    /// All-null (desktop and headless browsers fire one): ignored.
    IgnoredNull,
    /// NaN, infinite or out-of-range values, or a time that is not finite: ignored.
    IgnoredInvalid,
    /// Older than the newest stored sample: ignored.
    IgnoredOutOfOrder,
}

/// The camera's rotation at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Rotation taking camera-frame vectors to world-frame vectors.
    pub camera_to_world: DQuat,
}

impl Pose {
    /// The pose of a sample, or `None` when the sample cannot give one.
    #[must_use]
    pub fn from_sample(sample: &OrientationSample) -> Option<Self> {
        let device_to_world = device_to_world(&sample.reading)?;
        let screen = finite_within(sample.screen_angle_deg, MAX_ANGLE_DEG)?;
        let camera_to_device = DQuat::from_rotation_z(-screen.to_radians())
            * DQuat::from_rotation_x(std::f64::consts::PI);
        Some(Self {
            camera_to_world: (device_to_world * camera_to_device).normalize(),
        })
    }

    /// A level-free pose from pitch and roll (radians), heading north; for tests and scenes.
    #[must_use]
    pub fn from_pitch_roll(pitch_rad: f64, roll_rad: f64) -> Self {
        // Camera looking north, level: x → east, y → down, z → north.
        let level = DQuat::from_mat3(&glam::DMat3::from_cols(DVec3::X, DVec3::NEG_Z, DVec3::Y));
        let pitch = DQuat::from_rotation_x(-pitch_rad);
        let roll = DQuat::from_rotation_z(roll_rad);
        Self {
            camera_to_world: (level * pitch * roll).normalize(),
        }
    }

    /// A camera-frame direction expressed in the world frame.
    #[must_use]
    pub fn to_world(&self, camera_dir: DVec3) -> DVec3 {
        self.camera_to_world * camera_dir
    }

    /// Angle of the optical axis below the horizontal (radians; negative when looking up).
    #[must_use]
    pub fn pitch_rad(&self) -> f64 {
        angle_below_horizontal(self.to_world(DVec3::Z))
    }

    /// Rotation of the image about the optical axis (radians), positive when the image's right
    /// edge points down (the camera turned clockwise as seen from behind it: the horizon then
    /// rises towards the image's right).
    #[must_use]
    pub fn roll_rad(&self) -> f64 {
        let right = self.to_world(DVec3::X);
        let down = self.to_world(DVec3::Y);
        (-right.z).atan2(-down.z)
    }

    /// Horizontal bearing of a camera-frame direction relative to where the camera faces
    /// (radians, positive to the right). When the camera looks straight down, "where it faces"
    /// is the image's up direction.
    #[must_use]
    pub fn bearing_rad(&self, camera_dir: DVec3) -> f64 {
        let mut facing = self.to_world(DVec3::Z).truncate();
        if facing.length_squared() < 1e-12 {
            facing = self.to_world(DVec3::NEG_Y).truncate();
        }
        let dir = self.to_world(camera_dir).truncate();
        // Clockwise seen from above (east of north) is to the right.
        (-facing.perp_dot(dir)).atan2(facing.dot(dir))
    }

    /// The image row where the horizon crosses column `u_px`, or `None` when the horizon is
    /// (nearly) vertical in the image there.
    #[must_use]
    pub fn horizon_row(&self, camera: &CameraModel, u_px: f64) -> Option<f64> {
        // Points on the horizon have rays r with up·(R r) = 0, i.e. n·r = 0 with n = Rᵀ·up.
        let n = self.camera_to_world.inverse() * DVec3::Z;
        if n.y.abs() < 1e-9 {
            return None;
        }
        let x = (u_px - camera.cx_px) / camera.focal_px;
        let y = -(n.x * x + n.z) / n.y;
        Some(camera.cy_px + camera.focal_px * y)
    }
}

/// The floor in view along one image column, for a camera above a flat floor: what a "the path
/// is clear" claim can be about.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FloorView {
    /// Horizontal distance of the floor seen at the image's bottom row (metres): nearer floor
    /// is out of view.
    pub near_m: f64,
    /// Horizontal distance of the floor seen at the image's top row (metres), or `None` when
    /// the top row is at or above the horizon (the floor is in view out to the horizon).
    pub far_m: Option<f64>,
}

impl Pose {
    /// The floor in view along column `u_px` for a camera `height_m` (metres) above a flat
    /// floor, or `None` when even the bottom row looks at or above the horizon.
    #[must_use]
    pub fn floor_in_view(
        &self,
        camera: &CameraModel,
        u_px: f64,
        height_m: f64,
    ) -> Option<FloorView> {
        let below = |v_px: f64| angle_below_horizontal(self.to_world(camera.ray(u_px, v_px)));
        let floor_at = |angle: f64| (angle > 1e-9).then(|| height_m / angle.tan());
        let near_m = floor_at(below(f64::from(camera.height_px)))?;
        let far_m = floor_at(below(0.0));
        Some(FloorView { near_m, far_m })
    }
}

impl Pose {
    /// The horizontal distance (metres) to where the ray of pixel (`u_px`, `v_px`) meets a flat
    /// floor `height_m` below the camera, or `None` at or above the horizon: `h·tan a`, `a` the
    /// ray's angle from the vertical, computed as the tilt method computes it.
    #[must_use]
    pub fn floor_distance_m(
        &self,
        camera: &CameraModel,
        u_px: f64,
        v_px: f64,
        height_m: f64,
    ) -> Option<f64> {
        let below = angle_below_horizontal(self.to_world(camera.ray(u_px, v_px)));
        (below > 0.0).then(|| height_m * (std::f64::consts::FRAC_PI_2 - below).tan())
    }
}

/// Angle of a world direction below the horizontal plane (radians).
#[must_use]
pub fn angle_below_horizontal(world_dir: DVec3) -> f64 {
    (-world_dir.z).atan2(world_dir.truncate().length())
}

fn finite_within(value: f64, limit: f64) -> Option<f64> {
    (value.is_finite() && value.abs() <= limit).then_some(value)
}

/// Device-to-world rotation of a reading, or `None` when it is null or invalid.
fn device_to_world(reading: &Reading) -> Option<DQuat> {
    match *reading {
        Reading::Euler {
            alpha_deg,
            beta_deg,
            gamma_deg,
        } => {
            let beta = finite_within(beta_deg?, MAX_ANGLE_DEG)?.to_radians();
            let gamma = finite_within(gamma_deg?, MAX_ANGLE_DEG)?.to_radians();
            let alpha = match alpha_deg {
                Some(a) => finite_within(a, MAX_ANGLE_DEG)?.to_radians(),
                None => 0.0,
            };
            Some(
                DQuat::from_rotation_z(alpha)
                    * DQuat::from_rotation_x(beta)
                    * DQuat::from_rotation_y(gamma),
            )
        }
        Reading::Gravity { x, y, z } => {
            let up = DVec3::new(x, y, z);
            let g = up.length();
            (up.is_finite() && (MIN_GRAVITY_MS2..=MAX_GRAVITY_MS2).contains(&g))
                .then(|| DQuat::from_rotation_arc(up / g, DVec3::Z))
        }
    }
}

fn is_null(reading: &Reading) -> bool {
    matches!(
        reading,
        Reading::Euler {
            alpha_deg: None,
            beta_deg: None,
            gamma_deg: None
        }
    )
}

/// The most recent orientation samples, and the pose at any frame time between them.
///
/// Holds a fixed number of samples: pushing and looking up never allocate.
#[derive(Debug, Clone)]
pub struct PoseTrack {
    samples: [(f64, DQuat); HISTORY],
    len: usize,
    /// Index of the oldest sample in the ring.
    start: usize,
}

impl Default for PoseTrack {
    fn default() -> Self {
        Self {
            samples: [(0.0, DQuat::IDENTITY); HISTORY],
            len: 0,
            start: 0,
        }
    }
}

impl PoseTrack {
    /// Stores a sample if it is usable; says what became of it.
    pub fn push(&mut self, sample: &OrientationSample) -> SampleOutcome {
        if is_null(&sample.reading) {
            return SampleOutcome::IgnoredNull;
        }
        let Some(pose) = sample
            .t_ms
            .is_finite()
            .then(|| Pose::from_sample(sample))
            .flatten()
        else {
            return SampleOutcome::IgnoredInvalid;
        };
        if self.newest().is_some_and(|(t, _)| sample.t_ms < t) {
            return SampleOutcome::IgnoredOutOfOrder;
        }
        let slot = (self.start + self.len) % HISTORY;
        self.samples[slot] = (sample.t_ms, pose.camera_to_world);
        if self.len == HISTORY {
            self.start = (self.start + 1) % HISTORY;
        } else {
            self.len += 1;
        }
        SampleOutcome::Accepted
    }

    /// Forgets every sample.
    pub fn clear(&mut self) {
        self.len = 0;
        self.start = 0;
    }

    fn get(&self, i: usize) -> (f64, DQuat) {
        self.samples[(self.start + i) % HISTORY]
    }

    fn newest(&self) -> Option<(f64, DQuat)> {
        self.len.checked_sub(1).map(|i| self.get(i))
    }

    /// The pose at `t_ms`: the two samples around it interpolated (slerp), or the nearest one;
    /// `None` when no sample lies within [`STALE_AFTER_MS`] of `t_ms`.
    #[must_use]
    pub fn pose_at(&self, t_ms: f64) -> Option<Pose> {
        if !t_ms.is_finite() {
            return None;
        }
        let fresh = |t: f64| (t - t_ms).abs() <= STALE_AFTER_MS;
        let after = (0..self.len).find(|&i| self.get(i).0 > t_ms);
        let before = match after {
            Some(i) => i.checked_sub(1),
            None => self.len.checked_sub(1),
        };
        let rotation = match (before.map(|i| self.get(i)), after.map(|i| self.get(i))) {
            (Some((t0, q0)), Some((t1, q1))) if fresh(t0) && fresh(t1) => {
                q0.slerp(q1, (t_ms - t0) / (t1 - t0))
            }
            (Some((t0, q0)), _) if fresh(t0) => q0,
            (_, Some((t1, q1))) if fresh(t1) => q1,
            _ => return None,
        };
        Some(Pose {
            camera_to_world: rotation,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{CameraIntrinsics, CameraModel};

    fn euler(t_ms: f64, screen: f64, a: f64, b: f64, g: f64) -> OrientationSample {
        OrientationSample {
            t_ms,
            screen_angle_deg: screen,
            reading: Reading::Euler {
                alpha_deg: Some(a),
                beta_deg: Some(b),
                gamma_deg: Some(g),
            },
        }
    }

    fn pose(s: &OrientationSample) -> Pose {
        Pose::from_sample(s).unwrap()
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn portrait_pitch_is_90_minus_beta() {
        for beta in [90.0, 70.0, 55.0, 30.0, 0.0] {
            let p = pose(&euler(0.0, 0.0, 123.0, beta, 0.0));
            assert!(
                close(p.pitch_rad().to_degrees(), 90.0 - beta),
                "beta {beta}"
            );
            if beta > 0.0 {
                assert!(close(p.roll_rad(), 0.0));
            }
        }
        // Tilted back past vertical: looking up.
        assert!(pose(&euler(0.0, 0.0, 0.0, 100.0, 0.0)).pitch_rad() < 0.0);
    }

    #[test]
    fn portrait_upside_down_is_pitch_beta_minus_90() {
        // Upside down (screen angle 180): the device's top points to the floor, beta ≈ −90 + tilt.
        let p = pose(&euler(0.0, 180.0, 0.0, -70.0, 0.0));
        assert!(close(p.pitch_rad().to_degrees(), 20.0));
        assert!(close(p.roll_rad(), 0.0));
    }

    #[test]
    fn landscape_left_and_right() {
        // Device turned counter-clockwise (top to the left): screen angle 90, gamma ≈ −90 + tilt.
        // The rear camera looks 20° below the horizon when the screen leans back by 20°.
        let left = pose(&euler(0.0, 90.0, 0.0, 0.0, -70.0));
        assert!(
            close(left.pitch_rad().to_degrees(), 20.0),
            "{}",
            left.pitch_rad().to_degrees()
        );
        assert!(close(left.roll_rad(), 0.0), "{}", left.roll_rad());
        // Turned clockwise: screen angle 270, gamma ≈ 90 − tilt.
        let right = pose(&euler(0.0, 270.0, 0.0, 0.0, 70.0));
        assert!(close(right.pitch_rad().to_degrees(), 20.0));
        assert!(close(right.roll_rad(), 0.0));
        // The same device attitude with the wrong screen angle is rolled by a right angle.
        let wrong = pose(&euler(0.0, 0.0, 0.0, 0.0, -70.0));
        assert!(
            close(wrong.roll_rad().abs().to_degrees(), 90.0),
            "{}",
            wrong.roll_rad().to_degrees()
        );
    }

    #[test]
    fn turning_about_the_screen_normal_rolls_the_image() {
        // Upright portrait turned 10° clockwise as the user sees the screen: the device's right edge
        // rises, up in the device frame leans towards +x, and the image's right edge points up.
        let r = 10f64.to_radians();
        let g = OrientationSample {
            t_ms: 0.0,
            screen_angle_deg: 0.0,
            reading: Reading::Gravity {
                x: 9.81 * r.sin(),
                y: 9.81 * r.cos(),
                z: 0.0,
            },
        };
        assert!(close(pose(&g).roll_rad(), -r), "{}", pose(&g).roll_rad());
        assert!(close(pose(&g).pitch_rad(), 0.0));
        // gamma tips the right edge away from the user: roll has its sign, and is symmetric.
        let p = pose(&euler(0.0, 0.0, 0.0, 80.0, 10.0));
        let q = pose(&euler(0.0, 0.0, 0.0, 80.0, -10.0));
        assert!(p.roll_rad() > 0.0 && close(p.roll_rad(), -q.roll_rad()));
    }

    #[test]
    fn gravity_matches_euler() {
        // Upright portrait tilted 20° forward: up is mostly device +y, partly +z.
        let a = 20f64.to_radians();
        let g = OrientationSample {
            t_ms: 0.0,
            screen_angle_deg: 0.0,
            reading: Reading::Gravity {
                x: 0.0,
                y: 9.81 * a.cos(),
                z: 9.81 * a.sin(),
            },
        };
        let e = euler(0.0, 0.0, 0.0, 70.0, 0.0);
        assert!(close(pose(&g).pitch_rad(), pose(&e).pitch_rad()));
        assert!(close(pose(&g).roll_rad(), pose(&e).roll_rad()));
        // Free fall or a broken sensor gives no pose.
        let bad = OrientationSample {
            reading: Reading::Gravity {
                x: 0.0,
                y: 0.0,
                z: 0.1,
            },
            ..g
        };
        assert!(Pose::from_sample(&bad).is_none());
    }

    #[test]
    fn from_pitch_roll_round_trips() {
        let p = Pose::from_pitch_roll(0.3, -0.2);
        assert!(close(p.pitch_rad(), 0.3));
        assert!(close(p.roll_rad(), -0.2));
    }

    #[test]
    fn horizon_row_follows_pitch_and_roll() {
        let cam = CameraModel::new(
            &CameraIntrinsics::from_focal_px(500.0, 640, 480, true).unwrap(),
            640,
            480,
        )
        .unwrap();
        let level = Pose::from_pitch_roll(0.0, 0.0);
        assert!(close(level.horizon_row(&cam, 320.0).unwrap(), 240.0));
        let down = Pose::from_pitch_roll(20f64.to_radians(), 0.0);
        let expected = 240.0 - 500.0 * 20f64.to_radians().tan();
        assert!(close(down.horizon_row(&cam, 320.0).unwrap(), expected));
        // Positive roll: the horizon rises to the right, by f·tan(roll) per f columns.
        let rolled = Pose::from_pitch_roll(0.0, 0.1);
        let (left, right) = (
            rolled.horizon_row(&cam, 0.0).unwrap(),
            rolled.horizon_row(&cam, 640.0).unwrap(),
        );
        assert!(close(left - right, 640.0 * 0.1f64.tan()), "{left} {right}");
    }

    #[test]
    fn floor_in_view_follows_the_pitch() {
        let cam = CameraModel::new(
            &CameraIntrinsics::from_focal_px(500.0, 640, 480, true).unwrap(),
            640,
            480,
        )
        .unwrap();
        // 35° down, half the vertical field atan(240/500) = 25.6°: floor from 0.79 m to 8.3 m
        // for a camera 1.4 m up.
        let half = (240.0f64 / 500.0).atan();
        let view = Pose::from_pitch_roll(35f64.to_radians(), 0.0)
            .floor_in_view(&cam, 320.0, 1.4)
            .unwrap();
        assert!(close(view.near_m, 1.4 / (35f64.to_radians() + half).tan()));
        assert!(close(
            view.far_m.unwrap(),
            1.4 / (35f64.to_radians() - half).tan()
        ));
        // Level: the top half is sky; the floor goes out to the horizon.
        let level = Pose::from_pitch_roll(0.0, 0.0)
            .floor_in_view(&cam, 320.0, 1.4)
            .unwrap();
        assert!(close(level.near_m, 1.4 / half.tan()) && level.far_m.is_none());
        // Looking up at the sky: no floor at all.
        assert!(Pose::from_pitch_roll(-40f64.to_radians(), 0.0)
            .floor_in_view(&cam, 320.0, 1.4)
            .is_none());
    }

    #[test]
    fn bearing_is_positive_to_the_right() {
        let level = Pose::from_pitch_roll(0.0, 0.0);
        let right = DVec3::new(1.0, 0.0, 1.0);
        assert!((level.bearing_rad(right).to_degrees() - 45.0).abs() < 1e-9);
        assert!((level.bearing_rad(DVec3::new(-1.0, 0.0, 1.0)).to_degrees() + 45.0).abs() < 1e-9);
        // Pitched down, the same image column leans further out: atan(1 / cos pitch).
        let p = Pose::from_pitch_roll(0.3, 0.0);
        assert!((p.bearing_rad(right) - (1.0 / 0.3f64.cos()).atan()).abs() < 1e-9);
        // Straight down: image up is "ahead", image right is still right.
        let down = Pose::from_pitch_roll(std::f64::consts::FRAC_PI_2, 0.0);
        assert!((down.bearing_rad(DVec3::new(1.0, 0.0, 1e-3)).to_degrees() - 90.0).abs() < 1e-6);
    }

    #[test]
    fn track_interpolates_and_drops_stale_and_null() {
        let mut track = PoseTrack::default();
        let null = OrientationSample {
            t_ms: 0.0,
            screen_angle_deg: 0.0,
            reading: Reading::Euler {
                alpha_deg: None,
                beta_deg: None,
                gamma_deg: None,
            },
        };
        assert_eq!(track.push(&null), SampleOutcome::IgnoredNull);
        assert!(track.pose_at(0.0).is_none());
        assert_eq!(
            track.push(&euler(100.0, 0.0, 0.0, 80.0, 0.0)),
            SampleOutcome::Accepted
        );
        assert_eq!(
            track.push(&euler(200.0, 0.0, 0.0, 60.0, 0.0)),
            SampleOutcome::Accepted
        );
        assert_eq!(
            track.push(&euler(150.0, 0.0, 0.0, 60.0, 0.0)),
            SampleOutcome::IgnoredOutOfOrder
        );
        assert_eq!(
            track.push(&euler(f64::NAN, 0.0, 0.0, 60.0, 0.0)),
            SampleOutcome::IgnoredInvalid
        );
        assert_eq!(
            track.push(&euler(300.0, 0.0, 0.0, f64::INFINITY, 0.0)),
            SampleOutcome::IgnoredInvalid
        );
        let mid = track.pose_at(150.0).unwrap().pitch_rad().to_degrees();
        assert!((mid - 20.0).abs() < 1e-6, "{mid}");
        assert!((track.pose_at(600.0).unwrap().pitch_rad().to_degrees() - 30.0).abs() < 1e-9);
        assert!(track.pose_at(701.0).is_none(), "stale after 500 ms");
        assert!(track.pose_at(-401.0).is_none());
        assert!(track.pose_at(f64::NAN).is_none());
    }

    #[test]
    fn track_keeps_only_recent_history() {
        let mut track = PoseTrack::default();
        for i in 0..100 {
            let _ = track.push(&euler(
                f64::from(i) * 10.0,
                0.0,
                0.0,
                90.0 - f64::from(i) * 0.1,
                0.0,
            ));
        }
        let p = track.pose_at(990.0).unwrap();
        assert!((p.pitch_rad().to_degrees() - 9.9).abs() < 1e-9);
    }
}
