//! Image operations the detectors need, written into caller-owned buffers so that the per-frame
//! path allocates nothing (STYLE #4, #5).
//!
//! Why by hand: `image` and `imageproc` return freshly allocated images from their conversions
//! and filters (`grayscale`, `gaussian_blur_f32`, `separable_filter_equal`), which the per-frame
//! path must not do. The kernels here are small and are checked against `imageproc` in tests.

pub mod blur;
pub mod canny;
pub mod color;
pub mod contours;
pub mod gray;
pub mod hsv;
pub mod moments;
pub mod morph;
pub mod polygon;
pub mod resize;
pub mod stereo_match;

use crate::error::SightlineError;

/// A single-channel 8-bit image, row-major, `width × height` bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plane {
    width: usize,
    height: usize,
    data: Vec<u8>,
}

impl Plane {
    /// A black plane of `width × height` pixels (allocates once).
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            data: vec![0; width * height],
        }
    }

    /// A plane holding `data`, which must have `width × height` bytes.
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] for any other length.
    pub fn from_vec(width: usize, height: usize, data: Vec<u8>) -> Result<Self, SightlineError> {
        check_len(data.len(), width * height)?;
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// Width (pixels).
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (pixels).
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixels, row-major.
    #[must_use]
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// The pixels, row-major, writable.
    pub fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// The value at column `x`, row `y`; both must be inside the plane.
    #[must_use]
    pub fn get(&self, x: usize, y: usize) -> u8 {
        self.data[y * self.width + x]
    }

    /// True when `other` has the same size.
    #[must_use]
    pub fn same_size(&self, other: &Plane) -> bool {
        self.width == other.width && self.height == other.height
    }
}

/// Checks a buffer length against the expected one.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when they differ.
pub fn check_len(got: usize, expected: usize) -> Result<(), SightlineError> {
    if got == expected {
        Ok(())
    } else {
        Err(SightlineError::FrameSizeMismatch { expected, got })
    }
}
