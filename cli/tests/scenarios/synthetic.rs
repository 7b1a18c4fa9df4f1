//! The synthetic scenarios: a walk towards one obstacle through a rendered world (tests/common),
//! written as a recording folder — frames, orientation samples as a phone gives them, the truth
//! of every frame — with the expected.json its checks read, derived from the scene's error
//! sources.
//!
//! The walk: the camera 1.4 m above the floor, 25° down, 60° across 320 × 240 frames at 5 fps
//! (the page's rate while nothing is near; it keeps the committed folders small); 1 s standing,
//! then walking from 3.5 m to 1.5 m from the obstacle's nearest point — speeding up to 1 m/s
//! and slowing down again over 1 s each (at most 1.6 m/s², as people start and stop) — then
//! 4 s standing there, long enough for a wrong "Path clear." (3 s) to show. The obstacle's foot
//! stays in view (the bottom edge sees the floor from 1.24 m). Orientation samples come at
//! 60 Hz (a phone's `deviceorientation`), stamped when they arrive. The warning distance is the
//! default, 2.5 m.

use std::f64::consts::TAU;
use std::path::Path;

use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::engine::EngineConfig;
use sightline::glam::DVec2;
use sightline::pose::{OrientationSample, Reading};
use sightline::record::{FrameEntry, Recording, TruthEntry, FORMAT, VERSION};
use sightline::warn::WarnSettings;

use crate::check::{DistanceModel, Expected, FirstWarning, Scenario};
use crate::common::world::{add_sensor_noise, Floor, Object, Shadow, View, World};

/// Frame size, field of view, frame rate and sample rate of every synthetic walk.
const W: u32 = 320;
const H: u32 = 240;
const HFOV_DEG: f64 = 60.0;
const FRAME_MS: f64 = 200.0;
const SAMPLE_MS: f64 = 1000.0 / 60.0;
/// The camera's real height and mean pitch.
const HEIGHT_M: f64 = 1.4;
const PITCH_DEG: f64 = 25.0;
/// The walk: from 3.5 m to 1.5 m at up to 1 m/s, with 1 s to speed up and to slow down,
/// standing 1 s before and 4 s after.
const START_M: f64 = 3.5;
const STOP_M: f64 = 1.5;
const SPEED_MPS: f64 = 1.0;
const RAMP_MS: f64 = 1000.0;
const STILL_BEFORE_MS: f64 = 1000.0;
const STILL_AFTER_MS: f64 = 4000.0;
/// Noisy frames cycled while standing still (each a fresh draw of the noise).
const STILL_NOISE_FRAMES: u64 = 3;
/// Warn within 2.5 m (the default).
const WARN_M: f64 = 2.5;
/// SD of a foot point's row as the tilt method models it (the engine's `FOOT_ROW_SIGMA_PX`):
/// the 5×5 blur and the floor classification smear the boundary by about this much.
const ROW_SIGMA_PX: f64 = 1.5;
/// Warnings are checked to this many of the error model's SDs.
const K_SIGMA: f64 = 3.0;

/// How the phone moves and what its orientation sensor reports.
#[derive(Clone, Copy, Debug, Default)]
pub struct Motion {
    /// Walking bob: amplitude of the pitch's oscillation while walking (degrees).
    pub bob_deg: f64,
    /// Its frequency (Hz).
    pub bob_hz: f64,
    /// Each orientation sample arrives, and is stamped, this long after the pose it describes
    /// (ms).
    pub sample_lag_ms: f64,
    /// SD of the white noise on each sample's pitch (degrees).
    pub pitch_noise_deg: f64,
    /// SD of the image sensor's noise per colour channel (levels).
    pub image_noise_sd: f64,
}

/// One synthetic scenario.
pub struct Synthetic {
    pub name: &'static str,
    pub description: String,
    /// The world with the camera's start at the origin, heading north.
    pub world: World,
    pub motion: Motion,
    /// The camera height the engine is told (metres); the world's is the truth.
    pub stated_height_m: f64,
    /// Half the obstacle's width (metres): the spoken bearing must point at the obstacle.
    pub half_width_m: f64,
}

/// A world of `floor` with `object` straight ahead (its nearest point [`START_M`] away).
fn world(floor: Floor, object: Object) -> World {
    World {
        camera_height_m: HEIGHT_M,
        floor,
        shadows: vec![],
        objects: vec![object],
        wall_y_m: Some(12.0),
    }
}

/// The standard dark box, 0.6 m wide, at `x_m` and [`START_M`].
fn dark_box(x_m: f64) -> Object {
    Object::cuboid("box", x_m, START_M, [0.6, 0.4, 0.8], [55.0, 62.0, 92.0])
}

/// Every synthetic scenario.
pub fn all() -> Vec<Synthetic> {
    let still = Motion::default();
    let plain = |name, description: &str, world, half_width_m| Synthetic {
        name,
        description: description.to_owned(),
        world,
        motion: still,
        stated_height_m: HEIGHT_M,
        half_width_m,
    };
    let bob = Motion {
        bob_deg: 3.0,
        bob_hz: 2.0,
        ..still
    };
    vec![
        plain(
            "box_on_tiles",
            "the reference: a dark 0.6 × 0.4 × 0.8 m box, 0.2 m right of the path, on light tiles",
            world(Floor::Tiles, dark_box(0.2)),
            0.3,
        ),
        plain(
            "person_on_tiles",
            "a standing person (1.74 m: shoes, legs, torso, arms, head) 0.3 m left of the path",
            world(Floor::Tiles, Object::person(-0.3, START_M)),
            0.28,
        ),
        plain(
            "thin_pole",
            "a metal pole 6 cm thick and 2.5 m tall, 0.25 m right of the path",
            world(Floor::Tiles, Object::pole(0.25, START_M + 0.03, 0.06, 2.5)),
            0.03,
        ),
        plain(
            "table_on_legs",
            "a wooden table 1.2 × 0.7 m, 0.75 m high, on four 5 cm legs, straight ahead",
            world(Floor::Tiles, Object::table(0.0, START_M)),
            0.6,
        ),
        plain(
            "bright_on_dark",
            "a white 0.5 × 0.5 × 1.0 m bin on dark asphalt, 0.2 m left of the path",
            world(
                Floor::Plain {
                    rgb: [48.0, 48.0, 52.0],
                    grain: 12.0,
                },
                Object::cuboid("bin", -0.2, START_M, [0.5, 0.5, 1.0], [232.0, 232.0, 226.0]),
            ),
            0.25,
        ),
        plain(
            "patterned_floor",
            "the dark box on a black-and-white chequered floor of 0.4 m tiles",
            world(
                Floor::Checker {
                    tile_m: 0.4,
                    a: [30.0, 30.0, 32.0],
                    b: [222.0, 220.0, 214.0],
                },
                dark_box(0.2),
            ),
            0.3,
        ),
        plain(
            "shadow_across_floor",
            "a shadow band 0.6 m wide (60 % darker) across the floor 2.2 m ahead, the dark box \
             behind it",
            World {
                shadows: vec![Shadow {
                    from: DVec2::new(0.0, 2.2),
                    along: DVec2::new(1.0, 0.15),
                    width_m: 0.6,
                    darkness: 0.6,
                }],
                ..world(Floor::Tiles, dark_box(0.2))
            },
            0.3,
        ),
        Synthetic {
            stated_height_m: HEIGHT_M + 0.2,
            ..plain(
                "height_0_2_m_high",
                "the reference walk with the camera height stated 0.2 m too high (1.6 m for 1.4 m): \
                 tilt's distances must read d·1.6/1.4",
                world(Floor::Tiles, dark_box(0.2)),
                0.3,
            )
        },
        Synthetic {
            motion: bob,
            ..plain(
                "walking_bob",
                "the reference walk with a walking bob: pitch 25° ± 3° at 2 Hz",
                world(Floor::Tiles, dark_box(0.2)),
                0.3,
            )
        },
        Synthetic {
            motion: Motion {
                sample_lag_ms: 80.0,
                ..bob
            },
            ..plain(
                "orientation_80_ms_late",
                "the walking bob with every orientation sample arriving 80 ms after the pose it \
                 describes (stamped on arrival, as the browser does)",
                world(Floor::Tiles, dark_box(0.2)),
                0.3,
            )
        },
        Synthetic {
            motion: Motion {
                pitch_noise_deg: 0.5,
                image_noise_sd: 6.0,
                ..still
            },
            ..plain(
                "sensor_noise",
                "the reference walk with sensor noise: 6 levels SD on every pixel's channels, \
                 0.5° SD on every orientation sample's pitch",
                world(Floor::Tiles, dark_box(0.2)),
                0.3,
            )
        },
    ]
}

impl Synthetic {
    /// How long the walk takes (ms): the cruise plus one ramp (two half-lost ramps).
    fn walk_ms() -> f64 {
        (START_M - STOP_M) / SPEED_MPS * 1000.0 + RAMP_MS
    }

    /// The walking speed at `t_ms` (m/s): raised-cosine ramps up and down.
    fn speed_mps(t_ms: f64) -> f64 {
        let ramp =
            |x: f64| 0.5 - 0.5 * (std::f64::consts::PI * (x / RAMP_MS).clamp(0.0, 1.0)).cos();
        let tau = t_ms - STILL_BEFORE_MS;
        SPEED_MPS * ramp(tau) * ramp(Self::walk_ms() - tau)
    }

    /// How far the camera has walked north at `t_ms` (metres): the speed's integral.
    fn walked_m(t_ms: f64) -> f64 {
        // Distance covered `tau` ms into a ramp up.
        let up = |tau: f64| {
            let tau = tau.clamp(0.0, RAMP_MS);
            SPEED_MPS / 1000.0
                * (tau / 2.0 - RAMP_MS / TAU * (std::f64::consts::PI * tau / RAMP_MS).sin())
        };
        let (tau, total) = (t_ms - STILL_BEFORE_MS, Self::walk_ms());
        let walk = START_M - STOP_M;
        if tau <= RAMP_MS {
            up(tau)
        } else if tau >= total - RAMP_MS {
            walk - up(total - tau)
        } else {
            up(RAMP_MS) + SPEED_MPS * (tau - RAMP_MS) / 1000.0
        }
    }

    fn walking(t_ms: f64) -> bool {
        Self::speed_mps(t_ms) > 0.0
    }

    fn duration_ms() -> f64 {
        STILL_BEFORE_MS + Self::walk_ms() + STILL_AFTER_MS
    }

    /// The camera's true pitch at `t_ms` (degrees): the bob while walking.
    fn pitch_deg(&self, t_ms: f64) -> f64 {
        let phase = TAU * self.motion.bob_hz * (t_ms - STILL_BEFORE_MS) / 1000.0;
        let stride = Self::speed_mps(t_ms) / SPEED_MPS;
        PITCH_DEG + self.motion.bob_deg * stride * phase.sin()
    }

    fn view(&self, t_ms: f64) -> View {
        View {
            at: DVec2::new(0.0, Self::walked_m(t_ms)),
            pitch_rad: self.pitch_deg(t_ms).to_radians(),
            roll_rad: 0.0,
        }
    }

    /// The orientation samples: every [`SAMPLE_MS`] from before the first frame, each the pose
    /// `sample_lag_ms` before its stamp, with noise on the pitch.
    fn samples(&self) -> Vec<(f64, f64)> {
        let (mut out, mut k) = (vec![], 0u32);
        loop {
            let t_ms = -93.0 + f64::from(k) * SAMPLE_MS;
            if t_ms > Self::duration_ms() {
                return out;
            }
            let noise = self.motion.pitch_noise_deg * gaussian(u64::from(k), 11);
            out.push((
                t_ms,
                self.pitch_deg(t_ms - self.motion.sample_lag_ms) + noise,
            ));
            k += 1;
        }
    }

    /// RMS of the pitch error the engine sees at the frames while walking (degrees): the pitch
    /// of the last sample at or before each frame (the engine holds it) against the true pitch.
    fn pitch_error_rms_deg(&self, frames: &[f64], samples: &[(f64, f64)]) -> f64 {
        let errors: Vec<f64> = frames
            .iter()
            .filter(|&&t| Self::walking(t) || self.motion.pitch_noise_deg > 0.0)
            .filter_map(|&t| {
                let held = samples.iter().rev().find(|(s, _)| *s <= t)?;
                Some(held.1 - self.pitch_deg(t))
            })
            .collect();
        let n = errors.len().max(1) as f64;
        (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt()
    }

    /// Writes the recording and expected.json into `dir` (old frames removed).
    pub fn write(&self, dir: &Path) {
        std::fs::create_dir_all(dir).unwrap();
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            if entry.file_name().to_string_lossy().ends_with(".png") {
                std::fs::remove_file(entry.path()).unwrap();
            }
        }
        let config = self.config();
        let camera = CameraModel::new(&config.camera, W, H).unwrap();
        let (mut frames, mut truth) = (vec![], vec![]);
        // The view drawn last and its files: one, or a few draws of the noise to cycle through
        // while standing still.
        let mut current: Option<(View, Vec<String>)> = None;
        let draws = if self.motion.image_noise_sd > 0.0 {
            STILL_NOISE_FRAMES
        } else {
            1
        };
        let mut n = 0u64;
        for (i, t_ms) in Self::frame_times().into_iter().enumerate() {
            let view = self.view(t_ms);
            let same = current
                .as_ref()
                .is_some_and(|(v, _)| v.at == view.at && v.pitch_rad == view.pitch_rad);
            if !same {
                current = Some((view, vec![]));
            }
            let files = &mut current.as_mut().unwrap().1;
            if (files.len() as u64) < draws {
                let file = format!("frame_{n:04}.png");
                let mut rgba = self.world.render(&camera, &view);
                if self.motion.image_noise_sd > 0.0 {
                    add_sensor_noise(&mut rgba, self.motion.image_noise_sd, n);
                }
                write_png(&dir.join(&file), &rgba);
                files.push(file);
                n += 1;
            }
            let file = files[i % files.len()].clone();
            frames.push(FrameEntry { t_ms, file });
            let nearest = self.world.nearest(&view).unwrap();
            truth.push(TruthEntry {
                t_ms,
                distance_m: nearest.nearest_distance_m(view.at),
                bearing_deg: nearest.bearing_deg(view.at),
            });
        }
        let samples = self.samples();
        let orientation = samples
            .iter()
            .map(|&(t_ms, pitch)| OrientationSample {
                t_ms: round3(t_ms),
                screen_angle_deg: 0.0,
                reading: Reading::Euler {
                    alpha_deg: Some(0.0),
                    beta_deg: Some(round3(90.0 - pitch)),
                    gamma_deg: Some(0.0),
                },
            })
            .collect();
        let recording = Recording {
            format: FORMAT.into(),
            version: VERSION,
            description: format!(
                "{} (synthetic: cli/tests/scenarios/synthetic.rs)",
                self.description
            ),
            config,
            frames,
            orientation,
            truth,
        };
        std::fs::write(dir.join("recording.json"), recording.to_json()).unwrap();
        std::fs::write(dir.join("expected.json"), self.expected_json()).unwrap();
    }

    /// When the (stated) distance first comes within the warning distance (ms).
    fn crossing_ms(&self) -> f64 {
        let scale = self.stated_height_m / HEIGHT_M;
        let mut t = STILL_BEFORE_MS;
        while scale * (START_M - Self::walked_m(t)) > WARN_M {
            t += 1.0;
        }
        t
    }

    /// The frames' times (ms).
    fn frame_times() -> Vec<f64> {
        let n = (Self::duration_ms() / FRAME_MS).floor() as u32;
        (0..=n).map(|i| f64::from(i) * FRAME_MS).collect()
    }

    /// The engine configuration the recording is made for.
    fn config(&self) -> EngineConfig {
        EngineConfig {
            camera: CameraIntrinsics::from_long_side_fov_deg(HFOV_DEG, true).unwrap(),
            camera_height_m: self.stated_height_m,
            warn: WarnSettings {
                warn_distance_m: WARN_M,
                ..WarnSettings::default()
            },
            ..EngineConfig::new(W, H)
        }
    }

    /// expected.json: the checks and their tolerances, from the scene's error sources.
    pub fn expected_json(&self) -> String {
        let camera = self.config().validate().unwrap();
        let pitch_error_deg = self.pitch_error_rms_deg(&Self::frame_times(), &self.samples());
        let distance = DistanceModel {
            scale: self.stated_height_m / HEIGHT_M,
            k_sigma: K_SIGMA,
            pitch_error_deg: round3(pitch_error_deg),
            row_sigma_px: ROW_SIGMA_PX,
            why: format!(
                "tilt's error model, d = h·tan a: σ_d = (d² + h²)/h · σ_a, with σ_a from the foot \
                 row's SD ({ROW_SIGMA_PX} px over f = {:.1} px) and the pitch error this scene \
                 feeds the engine ({:.3}° RMS: the orientation sample held at each frame against \
                 the true pitch, with the samples' noise and lag); allowed: {K_SIGMA} σ_d, times \
                 the stated/true height ratio {:.4} (d' = d·h'/h)",
                camera.focal_px,
                pitch_error_deg,
                self.stated_height_m / HEIGHT_M
            ),
        };
        let allowed_at_warn = distance.allowed_m(WARN_M, HEIGHT_M, camera.focal_px);
        let speed = Self::speed_mps(self.crossing_ms());
        let within_ms = FRAME_MS + allowed_at_warn / speed * 1000.0;
        let expected = Expected {
            description: self.description.clone(),
            detector: false,
            distance,
            half_width_m: self.half_width_m,
            first_warning: Some(FirstWarning {
                within_ms: within_ms.round(),
                why: format!(
                    "the obstacle comes within {WARN_M} m at {speed:.2} m/s: the warning is due \
                     one frame ({FRAME_MS} ms) after the track's distance crosses it, which is \
                     at most the allowed error at {WARN_M} m ({allowed_at_warn:.3} m) late"
                ),
            }),
            clear_margin_m: 0.5,
        };
        Scenario::Walk(expected).to_json()
    }
}

/// A standard normal deviate from a hash of `(k, seed)` (Box–Muller).
fn gaussian(k: u64, seed: u64) -> f64 {
    let u = |salt: u64| {
        let mut h = (k ^ (seed << 32) ^ salt).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        h ^= h >> 31;
        h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
        h ^= h >> 29;
        ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (-2.0 * u(1).ln()).sqrt() * (TAU * u(2)).cos()
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Writes an RGBA frame as an RGB PNG, compressed as much as the encoder can.
fn write_png(path: &Path, rgba: &[u8]) {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    PngEncoder::new_with_quality(file, CompressionType::Best, FilterType::Adaptive)
        .write_image(&rgb, W, H, image::ExtendedColorType::Rgb8)
        .unwrap();
}
