//! A camera frame straight into a buffer in WASM memory, in one copy: `VideoFrame.copyTo` as
//! RGBA into a view of the memory over the buffer. The engine's module (`sightline-web`) and the
//! learned detector's (`sightline-web-ssd`) both take their frames so. Hand-written because it is
//! the boundary itself: web-sys gives the call, not the view of a Rust buffer that an
//! asynchronous copy needs (its `&mut [u8]` form copies back as soon as the call returns).

use std::fmt;

use wasm_bindgen::{JsCast, JsValue};

use crate::named_error;
use web_sys::{VideoFrame, VideoFrameCopyToOptions, VideoPixelFormat};

/// Why a copy could not start.
#[derive(Debug)]
pub enum CopyError {
    /// The frame's visible size is not the buffer's (pixels, width × height).
    Size {
        /// The buffer's frame size.
        expected: [u32; 2],
        /// The frame's visible size.
        got: [u32; 2],
    },
    /// The browser's own error (a closed frame: `InvalidStateError`).
    Js(JsValue),
}

impl fmt::Display for CopyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Size { expected, got } => write!(
                f,
                "a {}×{} frame where {}×{} was expected",
                got[0], got[1], expected[0], expected[1]
            ),
            Self::Js(err) => write!(f, "{err:?}"),
        }
    }
}

/// As the page sees it: a JS `Error` named `FrameSizeMismatch`, or the browser's own error.
impl From<CopyError> for JsValue {
    fn from(err: CopyError) -> Self {
        match err {
            CopyError::Size { .. } => named_error("FrameSizeMismatch", &err.to_string()),
            CopyError::Js(err) => err,
        }
    }
}

/// Starts copying `frame` as RGBA into `buffer`, the RGBA of a `width × height` frame (pixels).
/// Returns `copyTo`'s promise: the pixels are in once it resolves. Until then nothing may
/// allocate in WASM memory (a grown memory detaches the view), so the caller makes no other call
/// into the module meanwhile; and `buffer` must not move or be freed (an engine's or a
/// detector's own input buffer, made once).
///
/// # Errors
/// [`CopyError::Size`] for a frame of another visible size (or a buffer not of `width × height
/// × 4` bytes); [`CopyError::Js`] for what the browser throws (a closed frame).
pub fn copy_rgba(
    frame: &VideoFrame,
    buffer: &mut [u8],
    width: u32,
    height: u32,
) -> Result<js_sys::Promise, CopyError> {
    let visible = frame
        .visible_rect()
        .map_or([0, 0], |r| [r.width() as u32, r.height() as u32]);
    let options = VideoFrameCopyToOptions::new();
    options.set_format(VideoPixelFormat::Rgba);
    let bytes = frame
        .allocation_size_with_options(&options)
        .map_err(CopyError::Js)? as usize;
    if visible != [width, height] || bytes != buffer.len() {
        return Err(CopyError::Size {
            expected: [width, height],
            got: visible,
        });
    }
    let memory: js_sys::WebAssembly::Memory = wasm_bindgen::memory().unchecked_into();
    let view = js_sys::Uint8Array::new_with_byte_offset_and_length(
        &memory.buffer(),
        buffer.as_ptr() as u32,
        buffer.len() as u32,
    );
    Ok(frame
        .copy_to_with_u8_array_and_options(&view, &options)
        .unchecked_into())
}
