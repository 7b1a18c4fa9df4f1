//! Binary morphology with a 3×3 square: erosion (minimum) and dilation (maximum), borders
//! replicated. Seed 003 cleans its colour mask by erosion then dilation (an opening).

use super::Plane;
use crate::error::SightlineError;

/// Columns per strip of the single-pass 3×3 filter (a stack buffer, so nothing is allocated).
const STRIP: usize = 256;

/// Applies `pick` (min or max) over 3×3 neighbourhoods of `src` into `dst` (same size): per
/// output row and strip of columns, 1. the vertical pick of three rows, 2. the horizontal pick
/// of three columns of that. Plain loops over slices, which LLVM vectorises.
fn rank3(
    src: &Plane,
    dst: &mut Plane,
    pick: impl Fn(u8, u8) -> u8 + Copy,
) -> Result<(), SightlineError> {
    if !src.same_size(dst) {
        return Err(SightlineError::FrameSizeMismatch {
            expected: src.data().len(),
            got: dst.data().len(),
        });
    }
    let (w, h) = (src.width(), src.height());
    let row = |y: usize| &src.data()[y * w..(y + 1) * w];
    let mut column = [0u8; STRIP + 2];
    for (y, out) in dst.data_mut().chunks_exact_mut(w.max(1)).enumerate() {
        let (above, here, below) = (row(y.saturating_sub(1)), row(y), row((y + 1).min(h - 1)));
        for x0 in (0..w).step_by(STRIP) {
            let x1 = (x0 + STRIP).min(w);
            let n = x1 - x0;
            // 1. Columns x0 − 1 ..= x1 (replicated outside): column[i] is column x0 − 1 + i.
            let (a, b) = (x0.saturating_sub(1), (x1 + 1).min(w));
            let first = usize::from(x0 == 0);
            let v = &mut column[first..first + (b - a)];
            for (((o, &p), &q), &r) in v
                .iter_mut()
                .zip(&above[a..b])
                .zip(&here[a..b])
                .zip(&below[a..b])
            {
                *o = pick(pick(p, q), r);
            }
            if x0 == 0 {
                column[0] = column[1];
            }
            if x1 == w {
                column[n + 1] = column[n];
            }
            // 2. Horizontal pick of three neighbouring columns.
            let (l, c, r) = (&column[..n], &column[1..n + 1], &column[2..n + 2]);
            for (i, o) in out[x0..x1].iter_mut().enumerate() {
                *o = pick(pick(l[i], c[i]), r[i]);
            }
        }
    }
    Ok(())
}

/// Erosion: each pixel of `dst` becomes the minimum of its 3×3 neighbourhood in `src`.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when the planes differ in size.
pub fn erode3(src: &Plane, dst: &mut Plane) -> Result<(), SightlineError> {
    rank3(src, dst, u8::min)
}

/// Dilation: each pixel of `dst` becomes the maximum of its 3×3 neighbourhood in `src`.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when the planes differ in size.
pub fn dilate3(src: &Plane, dst: &mut Plane) -> Result<(), SightlineError> {
    rank3(src, dst, u8::max)
}

/// Seed 003's clean-up, in place: erosion then dilation (`iterations` times each), using
/// `scratch` (same size) for the intermediate plane.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when the planes differ in size.
pub fn open_in_place(
    mask: &mut Plane,
    scratch: &mut Plane,
    iterations: usize,
) -> Result<(), SightlineError> {
    for _ in 0..iterations {
        erode3(mask, scratch)?;
        std::mem::swap(mask, scratch);
    }
    for _ in 0..iterations {
        dilate3(mask, scratch)?;
        std::mem::swap(mask, scratch);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(w: usize, rows: &[&str]) -> Plane {
        let data = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| if b == b'#' { 255 } else { 0 }))
            .collect();
        Plane::from_vec(w, rows.len(), data).unwrap()
    }

    #[test]
    fn opening_removes_specks_and_keeps_blobs() {
        let mut mask = plane(
            8,
            &[
                "#.......", "........", "...####.", "...####.", "...####.", "...####.", "........",
                ".......#",
            ],
        );
        let want = plane(
            8,
            &[
                "........", "........", "...####.", "...####.", "...####.", "...####.", "........",
                "........",
            ],
        );
        let mut scratch = Plane::new(8, 8);
        open_in_place(&mut mask, &mut scratch, 1).unwrap();
        assert_eq!(mask, want);
    }

    /// 3×3 minimum or maximum written for clarity, borders replicated.
    fn naive(src: &Plane, max: bool) -> Vec<u8> {
        let (w, h) = (src.width() as isize, src.height() as isize);
        let mut out = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let values = (-1..=1).flat_map(|j| (-1..=1).map(move |i| (x + i, y + j)));
                let values = values.map(|(xx, yy)| {
                    src.get(xx.clamp(0, w - 1) as usize, yy.clamp(0, h - 1) as usize)
                });
                out.push(if max { values.max() } else { values.min() }.unwrap());
            }
        }
        out
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(13), ..proptest::prelude::ProptestConfig::default() })]
        #[test]
        fn matches_the_naive_reference(w in 1usize..600, h in 1usize..6, seed in proptest::prelude::any::<u64>()) {
            let mut state = seed | 1;
            let data = (0..w * h).map(|_| { state ^= state << 13; state ^= state >> 7; state ^= state << 17; (state >> 24) as u8 }).collect();
            let src = Plane::from_vec(w, h, data).unwrap();
            let mut dst = Plane::new(w, h);
            erode3(&src, &mut dst).unwrap();
            proptest::prop_assert_eq!(dst.data(), &naive(&src, false)[..]);
            dilate3(&src, &mut dst).unwrap();
            proptest::prop_assert_eq!(dst.data(), &naive(&src, true)[..]);
        }
    }

    #[test]
    fn erosion_and_dilation_match_imageproc() {
        use imageproc::distance_transform::Norm;
        let rows = [
            "..##....", ".####...", "..##..#.", "......##", "#.......", "##...###", ".....###",
            "........",
        ];
        let src = plane(8, &rows);
        let img = image::GrayImage::from_raw(8, 8, src.data().to_vec()).unwrap();
        let mut dst = Plane::new(8, 8);
        dilate3(&src, &mut dst).unwrap();
        assert_eq!(
            dst.data(),
            imageproc::morphology::dilate(&img, Norm::LInf, 1).as_raw()
        );
        // imageproc treats outside pixels as background; replicated borders agree inside.
        erode3(&src, &mut dst).unwrap();
        let theirs = imageproc::morphology::erode(&img, Norm::LInf, 1);
        for y in 1..7 {
            for x in 1..7 {
                assert_eq!(
                    dst.get(x, y),
                    theirs.get_pixel(x as u32, y as u32)[0],
                    "{x},{y}"
                );
            }
        }
        assert!(erode3(&src, &mut Plane::new(4, 4)).is_err());
    }
}
