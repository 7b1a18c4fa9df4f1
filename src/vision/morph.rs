//! Binary morphology with a 3×3 square: erosion (minimum) and dilation (maximum), borders
//! replicated. Seed 003 cleans its colour mask by erosion then dilation (an opening).

use super::Plane;
use crate::error::SightlineError;

/// Minimum or maximum over each pixel's 3×3 neighbourhood.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rank {
    Min,
    Max,
}

/// Applies `rank` over 3×3 neighbourhoods of `src` into `dst` (same size).
fn rank3(src: &Plane, dst: &mut Plane, rank: Rank) -> Result<(), SightlineError> {
    if !src.same_size(dst) {
        return Err(SightlineError::FrameSizeMismatch {
            expected: src.data().len(),
            got: dst.data().len(),
        });
    }
    let (w, h) = (src.width(), src.height());
    for y in 0..h {
        let rows = [y.saturating_sub(1), y, (y + 1).min(h - 1)];
        for x in 0..w {
            let cols = [x.saturating_sub(1), x, (x + 1).min(w - 1)];
            let values = rows
                .iter()
                .flat_map(|&yy| cols.iter().map(move |&xx| src.get(xx, yy)));
            let v = match rank {
                Rank::Min => values.min(),
                Rank::Max => values.max(),
            };
            dst.data_mut()[y * w + x] = v.unwrap_or(0);
        }
    }
    Ok(())
}

/// Erosion: each pixel of `dst` becomes the minimum of its 3×3 neighbourhood in `src`.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when the planes differ in size.
pub fn erode3(src: &Plane, dst: &mut Plane) -> Result<(), SightlineError> {
    rank3(src, dst, Rank::Min)
}

/// Dilation: each pixel of `dst` becomes the maximum of its 3×3 neighbourhood in `src`.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when the planes differ in size.
pub fn dilate3(src: &Plane, dst: &mut Plane) -> Result<(), SightlineError> {
    rank3(src, dst, Rank::Max)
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
