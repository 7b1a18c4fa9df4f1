//! A synthetic scene renderer for the core's integration tests: a camera at a known height and
//! pitch above a tiled floor, with boxes standing on it and a wall far ahead. Written from the
//! geometry (ray casting), independent of the detector it tests.

#![allow(dead_code, reason = "each test binary uses part of the helpers")]

pub mod counting;

use sightline::camera::CameraModel;
use sightline::glam::DVec3;
use sightline::pose::Pose;

pub mod world;

/// An axis-aligned box standing on the floor (world metres: x east/right, y north/ahead, z up).
#[derive(Clone, Copy, Debug)]
pub struct BoxObstacle {
    /// Centre of the footprint, x (metres, right of the camera).
    pub centre_x_m: f64,
    /// Near face, y (metres ahead of the camera).
    pub near_y_m: f64,
    pub width_m: f64,
    pub depth_m: f64,
    pub height_m: f64,
    pub rgb: [f64; 3],
}

impl BoxObstacle {
    /// A 0.6 × 0.4 × 0.8 m dark blue-grey box.
    pub fn standard(centre_x_m: f64, near_y_m: f64) -> Self {
        Self {
            centre_x_m,
            near_y_m,
            width_m: 0.6,
            depth_m: 0.4,
            height_m: 0.8,
            rgb: [55.0, 62.0, 92.0],
        }
    }

    /// Horizontal distance from the camera to the nearest point of the footprint (metres).
    pub fn nearest_distance_m(&self) -> f64 {
        let half = self.width_m / 2.0;
        let dx = (self.centre_x_m.abs() - half).max(0.0);
        dx.hypot(self.near_y_m)
    }

    /// Bearing of the near face's centre (degrees, positive right).
    pub fn bearing_deg(&self) -> f64 {
        self.centre_x_m.atan2(self.near_y_m).to_degrees()
    }

    fn hit(&self, origin: DVec3, ray: DVec3) -> Option<(f64, usize)> {
        let lo = DVec3::new(self.centre_x_m - self.width_m / 2.0, self.near_y_m, 0.0);
        let hi = DVec3::new(
            self.centre_x_m + self.width_m / 2.0,
            self.near_y_m + self.depth_m,
            self.height_m,
        );
        slab_hit(lo, hi, origin, ray)
    }
}

/// The first hit (t > 0) of `origin + t·ray` on the axis-aligned cuboid `lo..hi`, and the axis
/// of the face it enters by.
fn slab_hit(lo: DVec3, hi: DVec3, origin: DVec3, ray: DVec3) -> Option<(f64, usize)> {
    let (mut t0, mut t1, mut axis) = (0.0f64, f64::INFINITY, 0);
    for a in 0..3 {
        let (o, r) = (origin[a], ray[a]);
        if r.abs() < 1e-12 {
            if o < lo[a] || o > hi[a] {
                return None;
            }
            continue;
        }
        let (mut ta, mut tb) = ((lo[a] - o) / r, (hi[a] - o) / r);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
        }
        if ta > t0 {
            t0 = ta;
            axis = a;
        }
        t1 = t1.min(tb);
    }
    (t0 <= t1 && t0 > 0.0).then_some((t0, axis))
}

/// A scene: camera height, boxes, a wall.
pub struct Scene {
    pub camera_height_m: f64,
    pub boxes: Vec<BoxObstacle>,
    pub wall_y_m: f64,
}

/// Colour of the sky (the far background) and of the wall.
const SKY: [f64; 3] = [200.0, 210.0, 230.0];
const WALL: [f64; 3] = [182.0, 176.0, 166.0];

fn hash(a: i64, b: i64, seed: u64) -> f64 {
    let mut h = (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (b as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ seed;
    h ^= h >> 31;
    h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h ^= h >> 29;
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// The light 0.3 m tiles of a floor point, with grout lines and a fine grain.
fn tiled_floor_rgb(p: DVec3) -> [f64; 3] {
    let (tx, ty) = ((p.x / 0.3).floor() as i64, (p.y / 0.3).floor() as i64);
    let tile = 100.0 + 50.0 * hash(tx, ty, 1);
    let grain = 10.0 * (hash((p.x * 100.0) as i64, (p.y * 100.0) as i64, 2) - 0.5);
    let grout = if (p.x / 0.3).fract().abs() < 0.03 || (p.y / 0.3).fract().abs() < 0.03 {
        -20.0
    } else {
        0.0
    };
    let i = tile + grain + grout;
    [i + 8.0, i + 3.0, i - 6.0]
}

impl Scene {
    fn shade(&self, ray: DVec3) -> [f64; 3] {
        let origin = DVec3::new(0.0, 0.0, self.camera_height_m);
        let mut best = (f64::INFINITY, SKY);
        if ray.y > 1e-9 {
            let t = self.wall_y_m / ray.y;
            let p = origin + t * ray;
            if p.z < 3.0 && p.z > 0.0 {
                best = (t, WALL);
            }
        }
        if ray.z < -1e-9 {
            let t = self.camera_height_m / -ray.z;
            if t < best.0 {
                best = (t, tiled_floor_rgb(origin + t * ray));
            }
        }
        for b in &self.boxes {
            if let Some((t, axis)) = b.hit(origin, ray) {
                if t < best.0 {
                    let light = [0.85, 1.0, 1.15][axis];
                    best = (t, b.rgb.map(|c| c * light));
                }
            }
        }
        best.1
    }

    /// Renders an RGBA frame through `camera` at `pose`, 3×3 supersampled.
    pub fn render(&self, camera: &CameraModel, pose: &Pose) -> Vec<u8> {
        render_rays(camera, pose, |ray| self.shade(ray))
    }
}

/// An RGBA frame through `camera` at `pose`, each pixel the mean of `shade` over a 3×3 grid of
/// rays (world frame) inside it.
fn render_rays(camera: &CameraModel, pose: &Pose, shade: impl Fn(DVec3) -> [f64; 3]) -> Vec<u8> {
    let (w, h) = (camera.width_px as usize, camera.height_px as usize);
    let mut out = Vec::with_capacity(w * h * 4);
    for v in 0..h {
        for u in 0..w {
            let mut sum = [0.0; 3];
            for sy in 0..3 {
                for sx in 0..3 {
                    let (fu, fv) = (
                        u as f64 + (f64::from(sx) + 0.5) / 3.0,
                        v as f64 + (f64::from(sy) + 0.5) / 3.0,
                    );
                    let c = shade(pose.to_world(camera.ray(fu, fv)));
                    for k in 0..3 {
                        sum[k] += c[k] / 9.0;
                    }
                }
            }
            out.extend(sum.map(|c| c.round().clamp(0.0, 255.0) as u8));
            out.push(255);
        }
    }
    out
}
