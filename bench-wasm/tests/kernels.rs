//! The WASM-only SIMD128 paths of the core's kernels against their plain formulas, in Node:
//! `cargo test --target wasm32-unknown-unknown -p sightline-bench` (the wasm-bindgen test
//! runner of `.cargo/config.toml`). Natively the core's own tests check the portable paths.
#![allow(clippy::unwrap_used, reason = "tests fail loudly")]

use sightline::vision::gray::gray_from_rgba;
use sightline::vision::Plane;

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn grey_matches_the_fixed_point_formula() {
    // 1. Pseudo-random RGBA over a length that leaves a remainder after the 16-pixel blocks.
    let n = 16 * 40 + 7;
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let rgba: Vec<u8> = (0..n * 4)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 32) as u8
        })
        .collect();
    // 2. The kernel against OpenCV's 15-bit formula, pixel by pixel.
    let mut gray = Plane::new(n, 1);
    gray_from_rgba(&rgba, &mut gray).unwrap();
    for (i, px) in rgba.chunks_exact(4).enumerate() {
        let (r, g, b) = (u32::from(px[0]), u32::from(px[1]), u32::from(px[2]));
        let want = (9798 * r + 19235 * g + 3735 * b + (1 << 14)) >> 15;
        assert_eq!(u32::from(gray.get(i, 0)), want, "pixel {i}");
    }
}
