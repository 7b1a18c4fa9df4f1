//! `copy_rgba` in headless Chromium (there is no `VideoFrame` in Node): the frame's bytes land
//! in the buffer in order, a second frame overwrites the first, and a frame of another size or a
//! closed one is refused before anything is copied.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::Uint8Array;
use sightline_web_edge::{copy_rgba, CopyError};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

const W: u32 = 64;
const H: u32 = 48;

/// A `VideoFrame` of `w × h` opaque RGBA pixels (a camera's) whose colour bytes count up from
/// `seed` (wrapping), and those bytes. (Not opaque, its colours would come back premultiplied.)
fn rgba_frame(w: u32, h: u32, seed: u8) -> (web_sys::VideoFrame, Vec<u8>) {
    let bytes: Vec<u8> = (0..w * h * 4)
        .map(|i| {
            if i % 4 == 3 {
                255
            } else {
                seed.wrapping_add((i % 251) as u8)
            }
        })
        .collect();
    let init = web_sys::VideoFrameBufferInit::new(h, w, web_sys::VideoPixelFormat::Rgba, 0);
    let frame = web_sys::VideoFrame::new_with_u8_array_and_video_frame_buffer_init(
        &Uint8Array::from(bytes.as_slice()),
        &init,
    )
    .expect("a VideoFrame from RGBA bytes");
    (frame, bytes)
}

/// Copies `frame` into `buffer` and waits for it.
async fn copy(frame: &web_sys::VideoFrame, buffer: &mut [u8]) {
    let copied = copy_rgba(frame, buffer, W, H).expect("a frame of the buffer's size");
    JsFuture::from(copied).await.expect("copyTo resolves");
}

#[wasm_bindgen_test]
async fn a_video_frame_is_copied_into_the_buffer_byte_for_byte() {
    let mut buffer = vec![0_u8; (W * H * 4) as usize];
    let (frame, bytes) = rgba_frame(W, H, 7);
    copy(&frame, &mut buffer).await;
    let first = buffer.iter().zip(&bytes).position(|(a, b)| a != b);
    assert_eq!(
        first,
        None,
        "first differing byte: got {:?}, sent {:?}",
        first.map(|i| &buffer[i.saturating_sub(4)..i + 4]),
        first.map(|i| &bytes[i.saturating_sub(4)..i + 4])
    );
    // A second frame overwrites the first, in the same buffer.
    let (next, next_bytes) = rgba_frame(W, H, 100);
    copy(&next, &mut buffer).await;
    assert!(buffer == next_bytes);
}

#[wasm_bindgen_test]
fn a_video_frame_of_another_size_or_closed_is_refused() {
    let mut buffer = vec![0_u8; (W * H * 4) as usize];
    let (small, _) = rgba_frame(W / 2, H, 0);
    match copy_rgba(&small, &mut buffer, W, H) {
        Err(CopyError::Size { expected, got }) => assert_eq!((expected, got), ([W, H], [W / 2, H])),
        other => panic!("half the width: {other:?}"),
    }
    // The same number of bytes, turned: refused too.
    let (turned, _) = rgba_frame(H, W, 0);
    assert!(matches!(
        copy_rgba(&turned, &mut buffer, W, H),
        Err(CopyError::Size { .. })
    ));
    let err = JsValue::from(copy_rgba(&turned, &mut buffer, W, H).expect_err("turned"));
    let error: &js_sys::Error = err.dyn_ref().expect("a JS Error");
    assert_eq!(String::from(error.name()), "FrameSizeMismatch");
    let (closed, _) = rgba_frame(W, H, 0);
    closed.close();
    assert!(
        matches!(copy_rgba(&closed, &mut buffer, W, H), Err(CopyError::Js(_))),
        "a closed frame"
    );
}
