//! Finds the reference object in a grey frame: the largest 4-cornered blob (seed 001 looks for
//! the largest 4-point contour; here the contour is a connected region's convex hull, which is
//! robust to a card's rounded corners and to fingers over its edge).
//!
//! 1. Blur (5 × 5 Gaussian) and threshold at Otsu's level, both polarities (a light card on a
//!    dark table or a dark card on a light wall).
//! 2. Label connected regions (4-connected) large enough to measure.
//! 3. Each region's convex hull, and the largest-area quadrilateral on its vertices.
//! 4. Keep regions the quadrilateral fills (a rectangle seen in perspective), return the largest.
//!
//! Allocates: it runs while the user holds the object up during calibration, a few frames a
//! second, not on the walking path.

use super::known_width::Quad;
use crate::vision::blur::gaussian_blur5;
use crate::vision::Plane;

/// Smallest region considered (fraction of the frame's pixels).
const MIN_AREA_FRACTION: f64 = 0.002;
/// Smallest fraction of a region's area its quadrilateral must cover: a rectangle's rounded
/// corners and blur lose a few per cent, a disc (π/2 ≈ 0.64 of its best square) fails.
const MIN_FILL: f64 = 0.88;

/// Largest fraction: a region with a hole (a frame around something) covers less than its outline.
const MAX_FILL: f64 = 1.05;

/// How many of the frame's four borders `region` touches.
fn borders_touched(region: &[usize], w: usize, h: usize) -> usize {
    let mut touched = [false; 4];
    for &i in region {
        let (x, y) = (i % w, i / w);
        touched[0] |= x == 0;
        touched[1] |= x + 1 == w;
        touched[2] |= y == 0;
        touched[3] |= y + 1 == h;
    }
    touched.iter().filter(|&&t| t).count()
}

/// The largest quadrilateral-shaped region in `grey`, its corners in order around it (pixels),
/// or `None` when no region looks like a flat rectangle.
#[must_use]
pub fn quad_from_plane(grey: &Plane) -> Option<Quad> {
    let (w, h) = (grey.width(), grey.height());
    if w < 3 || h < 3 {
        return None;
    }
    let mut blurred = Plane::new(w, h);
    gaussian_blur5(grey, &mut blurred, &mut Vec::new()).ok()?;
    let level = otsu_level(blurred.data());
    let min_area = ((w * h) as f64 * MIN_AREA_FRACTION).max(16.0) as usize;
    let mut best: Option<(usize, Quad)> = None;
    for light in [true, false] {
        let mask: Vec<bool> = blurred
            .data()
            .iter()
            .map(|&v| (v > level) == light)
            .collect();
        for region in regions(&mask, w, h, min_area) {
            if borders_touched(&region, w, h) >= 3 {
                continue; // the background, not an object held in view
            }
            let hull = convex_hull(&row_extremes(&region, w));
            let Some((quad, quad_area)) = largest_quad(&hull) else {
                continue;
            };
            let fill = quad_area / region.len() as f64;
            let better = best.as_ref().is_none_or(|(area, _)| region.len() > *area);
            if (MIN_FILL..=MAX_FILL).contains(&fill) && better {
                best = Some((region.len(), quad));
            }
        }
    }
    best.map(|(_, quad)| quad)
}

/// Otsu's threshold: the level maximising the between-class variance of the histogram.
fn otsu_level(pixels: &[u8]) -> u8 {
    let mut histogram = [0u64; 256];
    for &p in pixels {
        histogram[usize::from(p)] += 1;
    }
    let total = pixels.len() as f64;
    let sum_all: f64 = histogram
        .iter()
        .enumerate()
        .map(|(v, &n)| v as f64 * n as f64)
        .sum();
    let (mut count_low, mut sum_low, mut best) = (0.0, 0.0, (0.0, 0u8));
    for (level, &n) in histogram.iter().enumerate() {
        count_low += n as f64;
        sum_low += level as f64 * n as f64;
        let count_high = total - count_low;
        if count_low == 0.0 || count_high == 0.0 {
            continue;
        }
        let diff = sum_low / count_low - (sum_all - sum_low) / count_high;
        let between = count_low * count_high * diff * diff;
        if between > best.0 {
            best = (between, level as u8);
        }
    }
    best.1
}

/// The 4-connected regions of `mask` with at least `min_area` pixels, as pixel indices.
fn regions(mask: &[bool], w: usize, h: usize, min_area: usize) -> Vec<Vec<usize>> {
    let mut seen = vec![false; mask.len()];
    let mut found = Vec::new();
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        let mut region = Vec::new();
        seen[start] = true;
        stack.push(start);
        while let Some(i) = stack.pop() {
            region.push(i);
            let (x, y) = (i % w, i / w);
            let neighbours = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            for n in neighbours.into_iter().flatten() {
                if mask[n] && !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        if region.len() >= min_area {
            found.push(region);
        }
    }
    found
}

/// The outer corners of each row's leftmost and rightmost pixel of a region: enough for its hull.
fn row_extremes(region: &[usize], w: usize) -> Vec<[f64; 2]> {
    let mut rows: std::collections::BTreeMap<usize, (usize, usize)> =
        std::collections::BTreeMap::new();
    for &i in region {
        let (x, y) = (i % w, i / w);
        let e = rows.entry(y).or_insert((x, x));
        e.0 = e.0.min(x);
        e.1 = e.1.max(x);
    }
    rows.iter()
        .flat_map(|(&y, &(x0, x1))| {
            let (y, x0, x1) = (y as f64, x0 as f64, x1 as f64 + 1.0);
            [[x0, y], [x0, y + 1.0], [x1, y], [x1, y + 1.0]]
        })
        .collect()
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Convex hull by Andrew's monotone chain, counter-clockwise in image coordinates' sense of
/// `cross`, without collinear points.
fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * sorted.len());
    for pass in [false, true] {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass {
            Box::new(sorted.iter().rev())
        } else {
            Box::new(sorted.iter())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The quadrilateral of largest area with vertices on the convex polygon `hull` (in order), and
/// its area (pixels²). `O(n³)` over the hull's vertices, which number tens for a card.
fn largest_quad(hull: &[[f64; 2]]) -> Option<(Quad, f64)> {
    let n = hull.len();
    if n < 4 {
        return None;
    }
    let tri = |a: usize, b: usize, c: usize| cross(hull[a], hull[b], hull[c]).abs() / 2.0;
    let mut best: Option<(f64, [usize; 4])> = None;
    for i in 0..n {
        for j in i + 2..n {
            // The diagonal i–j splits the hull: the farthest vertex on each side.
            let side = |range: &mut dyn Iterator<Item = usize>| {
                range
                    .map(|k| (tri(i, j, k), k))
                    .max_by(|a, b| a.0.total_cmp(&b.0))
            };
            let (Some((a1, k)), Some((a2, l))) =
                (side(&mut (i + 1..j)), side(&mut (j + 1..n).chain(0..i)))
            else {
                continue;
            };
            if best.is_none_or(|(area, _)| a1 + a2 > area) {
                best = Some((a1 + a2, [i, k, j, l]));
            }
        }
    }
    best.map(|(area, idx)| (idx.map(|k| hull[k]), area))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibrate::known_width::{guidance_from_quad, Guidance, QuadSides, ReferenceObject};

    /// A `w × h` frame: a textured dark background with a light rotated card
    /// (`long × short` pixels, centre `(cx, cy)`, angle `a` radians), 4 × 4 supersampled.
    fn frame(w: usize, h: usize, card: (f64, f64, f64, f64, f64)) -> Plane {
        let (cx, cy, long, short, a) = card;
        let (c, s) = (a.cos(), a.sin());
        let mut data = vec![0u8; w * h];
        for (i, px) in data.iter_mut().enumerate() {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let mut inside = 0.0;
            for k in 0..16 {
                let (px_, py_) = (
                    x + (f64::from(k % 4) + 0.5) / 4.0 - cx,
                    y + (f64::from(k / 4) + 0.5) / 4.0 - cy,
                );
                let (u, v) = (c * px_ + s * py_, -s * px_ + c * py_);
                inside +=
                    f64::from(u8::from(u.abs() <= long / 2.0 && v.abs() <= short / 2.0)) / 16.0;
            }
            let texture = ((i * 7919) % 23) as f64;
            *px = (40.0 + texture + inside * 170.0) as u8;
        }
        Plane::from_vec(w, h, data).unwrap()
    }

    #[test]
    fn finds_a_rotated_card_to_a_pixel() {
        let card = ReferenceObject::Id1Card;
        let long = 200.0;
        let short = long * 53.98 / 85.60;
        let plane = frame(640, 480, (330.0, 250.0, long, short, 0.3));
        let quad = quad_from_plane(&plane).unwrap();
        let sides = QuadSides::from_quad(&quad);
        assert!(
            (sides.long_px - long).abs() < 2.0 && (sides.short_px - short).abs() < 2.0,
            "{sides:?}"
        );
        assert_eq!(
            guidance_from_quad(Some(&quad), &card, 640, 480),
            Guidance::Found {
                width_px: sides.long_px
            }
        );
    }

    #[test]
    fn a_card_off_the_edge_is_cut_off_and_a_blank_frame_has_none() {
        let card = ReferenceObject::Id1Card;
        let plane = frame(640, 480, (40.0, 250.0, 200.0, 126.0, 0.0));
        let quad = quad_from_plane(&plane);
        assert_eq!(
            guidance_from_quad(quad.as_ref(), &card, 640, 480),
            Guidance::CutOffAtEdge
        );
        let blank = Plane::from_vec(64, 48, vec![90; 64 * 48]).unwrap();
        assert_eq!(quad_from_plane(&blank), None);
        assert_eq!(quad_from_plane(&Plane::new(2, 2)), None);
    }

    #[test]
    fn a_disc_is_not_a_card() {
        let (w, h) = (200, 160);
        let data = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f64 - 100.0, (i / w) as f64 - 80.0);
                if x.hypot(y) < 50.0 {
                    220
                } else {
                    40
                }
            })
            .collect();
        assert_eq!(quad_from_plane(&Plane::from_vec(w, h, data).unwrap()), None);
    }
}
