//! Recordings: frames at the working size plus the orientation samples and settings of a walk,
//! for replay by the command-line tool, as test fixtures and as the desktop demo.
//!
//! On disk a recording is a directory holding `recording.json` (this module's [`Recording`]) and
//! one image file per frame (PNG, RGB or RGBA, exactly `config.width_px × config.height_px`).
//! The core does no I/O: [`replay`] asks its caller for each frame's pixels.

use serde::{Deserialize, Serialize};

use crate::engine::{Engine, EngineConfig, FrameReport};
use crate::error::SightlineError;
use crate::pose::OrientationSample;

/// The `format` field's value.
pub const FORMAT: &str = "sightline-recording";
/// The version this core reads and writes.
pub const VERSION: u32 = 1;

/// One frame of a recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameEntry {
    /// When the frame was captured (ms).
    pub t_ms: f64,
    /// Its image file, a plain name inside the recording's directory.
    pub file: String,
}

/// What was really there at one time (synthetic scenes and measured walks).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruthEntry {
    /// Time (ms).
    pub t_ms: f64,
    /// Horizontal distance to the nearest point of the nearest obstacle (metres).
    pub distance_m: f64,
    /// Its bearing (degrees, positive right).
    pub bearing_deg: f64,
}

/// A recording's manifest (`recording.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recording {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// What was recorded, for people.
    #[serde(default)]
    pub description: String,
    /// The engine configuration of the walk (frame size, camera, height, warnings).
    pub config: EngineConfig,
    /// The frames, in time order.
    pub frames: Vec<FrameEntry>,
    /// Orientation samples, in time order.
    #[serde(default)]
    pub orientation: Vec<OrientationSample>,
    /// Ground truth, where known.
    #[serde(default)]
    pub truth: Vec<TruthEntry>,
}

fn invalid(reason: impl Into<String>) -> SightlineError {
    SightlineError::InvalidRecording {
        reason: reason.into(),
    }
}

impl Recording {
    /// Parses and validates a manifest.
    ///
    /// # Errors
    /// [`SightlineError::InvalidRecording`] for bad JSON, another format or version, frame files
    /// that are not plain names, or times that are not finite and increasing;
    /// [`SightlineError::InvalidConfig`] for a bad configuration.
    pub fn from_json(json: &str) -> Result<Self, SightlineError> {
        let recording: Self = serde_json::from_str(json).map_err(|e| invalid(e.to_string()))?;
        recording.validate()?;
        Ok(recording)
    }

    /// The manifest as pretty JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        // Serialising plain data with string keys cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks format, version, configuration, frame names and times.
    ///
    /// # Errors
    /// As [`Recording::from_json`].
    pub fn validate(&self) -> Result<(), SightlineError> {
        if self.format != FORMAT || self.version != VERSION {
            return Err(invalid(format!(
                "format {} v{}, expected {FORMAT} v{VERSION}",
                self.format, self.version
            )));
        }
        self.config.validate()?;
        let mut previous = f64::NEG_INFINITY;
        for frame in &self.frames {
            if !frame.t_ms.is_finite() || frame.t_ms < previous {
                return Err(invalid(format!(
                    "frame {} has time {} out of order",
                    frame.file, frame.t_ms
                )));
            }
            previous = frame.t_ms;
            let plain = !frame.file.is_empty()
                && !frame.file.contains(['/', '\\'])
                && frame.file != ".."
                && frame.file != ".";
            if !plain {
                return Err(invalid(format!(
                    "frame file {:?} is not a plain file name",
                    frame.file
                )));
            }
        }
        Ok(())
    }
}

/// Replays a recording through a new engine: before each frame, every orientation sample up to
/// the frame's time is pushed; `load_frame` writes the frame's RGBA pixels into the engine's
/// buffer; `on_report` sees each report.
///
/// # Errors
/// The first error of the configuration, of `load_frame` or of the engine.
pub fn replay<E>(
    recording: &Recording,
    mut load_frame: impl FnMut(&FrameEntry, &mut [u8]) -> Result<(), E>,
    mut on_report: impl FnMut(&FrameReport),
) -> Result<usize, E>
where
    E: From<SightlineError>,
{
    let mut engine = Engine::new(recording.config.clone())?;
    let mut samples = recording.orientation.iter().peekable();
    for frame in &recording.frames {
        while let Some(sample) = samples.next_if(|s| s.t_ms <= frame.t_ms) {
            let _ = engine.push_orientation(sample);
        }
        load_frame(frame, engine.input_rgba_mut())?;
        on_report(engine.process_frame(frame.t_ms)?);
    }
    Ok(recording.frames.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Reading;

    fn recording() -> Recording {
        Recording {
            format: FORMAT.into(),
            version: VERSION,
            description: "test".into(),
            config: EngineConfig::new(4, 3),
            frames: vec![
                FrameEntry {
                    t_ms: 0.0,
                    file: "frame_0000.png".into(),
                },
                FrameEntry {
                    t_ms: 100.0,
                    file: "frame_0001.png".into(),
                },
            ],
            orientation: vec![OrientationSample {
                t_ms: 0.0,
                screen_angle_deg: 0.0,
                reading: Reading::Euler {
                    alpha_deg: None,
                    beta_deg: Some(70.0),
                    gamma_deg: Some(0.0),
                },
            }],
            truth: vec![],
        }
    }

    #[test]
    fn json_round_trip() {
        let r = recording();
        assert_eq!(Recording::from_json(&r.to_json()).unwrap(), r);
    }

    #[test]
    fn bad_recordings_are_refused() {
        let mut r = recording();
        r.frames[1].file = "../etc/passwd".into();
        assert!(Recording::from_json(&r.to_json()).is_err());
        let mut r = recording();
        r.frames[1].t_ms = -5.0;
        assert!(r.validate().is_err());
        let mut r = recording();
        r.version = 9;
        assert!(r.validate().is_err());
        let mut r = recording();
        r.config.camera_height_m = f64::NAN;
        assert_eq!(r.validate().unwrap_err().name(), "InvalidConfig");
        assert!(Recording::from_json("{").is_err());
    }

    #[test]
    fn replay_feeds_samples_before_frames() {
        let r = recording();
        let mut statuses = vec![];
        let n = replay::<SightlineError>(
            &r,
            |_, buf| {
                buf.fill(100);
                Ok(())
            },
            |rep| {
                statuses.push(rep.pose.is_some());
            },
        )
        .unwrap();
        assert_eq!(n, 2);
        assert_eq!(statuses, [true, true]);
    }
}
