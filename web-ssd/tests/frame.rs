//! The detector's `copyFrame` in headless Chromium (there is no `VideoFrame` in Node): a frame of
//! its size goes in and its tiles are planned; another size is a named error.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::Uint8Array;
use sightline_web_ssd::Detector;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{VideoFrame, VideoFrameBufferInit, VideoPixelFormat};

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
async fn a_frame_of_its_size_is_copied_in_and_another_size_refused() {
    let mut detector = Detector::new(80, 60).expect("a valid size");
    let frame_of = |w: u32, h: u32| {
        let pixels = Uint8Array::new_with_length(w * h * 4);
        let init = VideoFrameBufferInit::new(h, w, VideoPixelFormat::Rgba, 0);
        VideoFrame::new_with_u8_array_and_video_frame_buffer_init(&pixels, &init)
            .expect("a VideoFrame of RGBA bytes")
    };
    let copied = detector.copy_frame(&frame_of(80, 60)).expect("its size");
    JsFuture::from(copied).await.expect("copyTo resolves");
    assert_eq!(
        detector.plan(None, false),
        2,
        "two overlapping 60-px squares over the 80 × 60 frame"
    );
    let err = detector
        .copy_frame(&frame_of(60, 80))
        .expect_err("the frame turned");
    let error: &js_sys::Error = err.dyn_ref().expect("a JS Error");
    assert_eq!(String::from(error.name()), "FrameSizeMismatch");
}
