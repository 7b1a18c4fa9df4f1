//! Finds the reference object in a grey frame: the largest 4-cornered blob (seed 001 looks for
//! the largest 4-point contour; here the contour is a connected region's convex hull, which is
//! robust to a card's rounded corners and to fingers over its edge).
//!
//! 1. Blur (5 × 5 Gaussian) and threshold at Otsu's level, both polarities (a light card on a
//!    dark table or a dark card on a light wall).
//! 2. Label connected regions (4-connected) large enough to measure.
//! 3. Each region's convex hull, and the largest-area quadrilateral on its vertices.
//! 4. Keep regions the quadrilateral fills (a rectangle seen in perspective), return the largest.
//! 5. Refine its sides to a fraction of a pixel: along each side's middle, the grey profile across
//!    it is read and the point where it crosses half-way between its inner and outer levels is
//!    found; a line fitted through those points per side, the corners are the lines' crossings.
//!    The hull alone is about a pixel short per side (the blur rounds the corners, and the
//!    threshold quantises), −1.4 % on a 150 px sheet.
//!
//! Seed 001's own pipeline (Canny edges and contours, as OpenCV does it) is kept for the
//! benchmarks only, in `sightline_lab::contour`: this is the one quad finder the app ships.
//!
//! Allocates: it runs while the user holds the object up during calibration, a few frames a
//! second, not on the walking path.

use super::known_width::Quad;
use crate::heapsort::sort_by;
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
    best.map(|(_, quad)| refine_sides(&quad, &blurred).unwrap_or(quad))
}

/// How far the grey profile across a side is read on either side of it (pixels).
const PROFILE_HALF_PX: f64 = 3.0;
/// Steps of the profile over `2 × PROFILE_HALF_PX`.
const PROFILE_STEPS: usize = 24;
/// Points read along each side, spread over its middle 60 % (the blur rounds the corners).
const SIDE_SAMPLES: usize = 16;
/// Smallest difference of the profile's inner and outer levels for an edge (grey levels).
const MIN_EDGE_CONTRAST: f64 = 20.0;
/// Largest move of a corner by the refinement (pixels): beyond it, it is not trusted.
const MAX_CORNER_MOVE_PX: f64 = 3.0;

/// The grey level at `(x, y)` by bilinear interpolation, in the corner coordinates of the quad
/// (pixel `i` spans `[i, i + 1]`); `None` outside the pixel centres' grid.
fn sample(plane: &Plane, x: f64, y: f64) -> Option<f64> {
    let (u, v) = (x - 0.5, y - 0.5);
    if !(u >= 0.0 && v >= 0.0) {
        return None;
    }
    let (x0, y0) = (u.floor() as usize, v.floor() as usize);
    if x0 + 1 >= plane.width() || y0 + 1 >= plane.height() {
        return None;
    }
    let (fx, fy) = (u - x0 as f64, v - y0 as f64);
    let g = |x: usize, y: usize| f64::from(plane.get(x, y));
    let top = g(x0, y0) * (1.0 - fx) + g(x0 + 1, y0) * fx;
    let bottom = g(x0, y0 + 1) * (1.0 - fx) + g(x0 + 1, y0 + 1) * fx;
    Some(top * (1.0 - fy) + bottom * fy)
}

/// Where the profile from `p` along the outward unit normal `n` first crosses half-way between
/// its inner and outer ends (pixels along `n`, 0 at `p`), if it is an edge.
fn crossing(plane: &Plane, p: [f64; 2], n: [f64; 2]) -> Option<f64> {
    let step = 2.0 * PROFILE_HALF_PX / PROFILE_STEPS as f64;
    let at = |k: usize| -PROFILE_HALF_PX + k as f64 * step;
    let mut values = [0.0; PROFILE_STEPS + 1];
    for (k, value) in values.iter_mut().enumerate() {
        *value = sample(plane, p[0] + n[0] * at(k), p[1] + n[1] * at(k))?;
    }
    let (inner, outer) = (values[0], values[PROFILE_STEPS]);
    if (inner - outer).abs() < MIN_EDGE_CONTRAST {
        return None;
    }
    let mid = 0.5 * (inner + outer);
    values.windows(2).enumerate().find_map(|(k, pair)| {
        let (a, b) = (pair[0] - mid, pair[1] - mid);
        (a == 0.0 || a.signum() != b.signum()).then(|| at(k) + step * a / (a - b))
    })
}

/// The least-squares line through `points`: a point on it and its unit direction.
fn fit_line(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let n = points.len() as f64;
    let m = [
        points.iter().map(|p| p[0]).sum::<f64>() / n,
        points.iter().map(|p| p[1]).sum::<f64>() / n,
    ];
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - m[0], p[1] - m[1]);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    (m, [angle.cos(), angle.sin()])
}

/// Where two lines (point, unit direction) cross, unless they are nearly parallel.
fn intersect(a: ([f64; 2], [f64; 2]), b: ([f64; 2], [f64; 2])) -> Option<[f64; 2]> {
    let ((p, d), (q, e)) = (a, b);
    let denom = d[0] * e[1] - d[1] * e[0];
    if denom.abs() < 1e-6 {
        return None;
    }
    let t = ((q[0] - p[0]) * e[1] - (q[1] - p[1]) * e[0]) / denom;
    Some([p[0] + t * d[0], p[1] + t * d[1]])
}

/// Step 5: `quad` (corners in order) with its sides moved to the grey edges of `blurred`, or
/// `None` when a side has too few edge points or a corner would move too far.
fn refine_sides(quad: &Quad, blurred: &Plane) -> Option<Quad> {
    let c = [
        quad.iter().map(|p| p[0]).sum::<f64>() / 4.0,
        quad.iter().map(|p| p[1]).sum::<f64>() / 4.0,
    ];
    let mut lines = [([0.0; 2], [0.0; 2]); 4];
    for (i, line) in lines.iter_mut().enumerate() {
        let (a, b) = (quad[i], quad[(i + 1) % 4]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if len < 8.0 {
            return None;
        }
        let d = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let outward = (mid[0] - c[0]) * -d[1] + (mid[1] - c[1]) * d[0] >= 0.0;
        let n = if outward {
            [-d[1], d[0]]
        } else {
            [d[1], -d[0]]
        };
        let mut points = [[0.0; 2]; SIDE_SAMPLES];
        let mut count = 0;
        for k in 0..SIDE_SAMPLES {
            let t = 0.2 + 0.6 * (k as f64 + 0.5) / SIDE_SAMPLES as f64;
            let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            if let Some(s) = crossing(blurred, p, n) {
                points[count] = [p[0] + n[0] * s, p[1] + n[1] * s];
                count += 1;
            }
        }
        if count < SIDE_SAMPLES / 2 {
            return None;
        }
        *line = fit_line(&points[..count]);
    }
    let mut refined = *quad;
    for (i, corner) in refined.iter_mut().enumerate() {
        let p = intersect(lines[(i + 3) % 4], lines[i])?;
        if (p[0] - quad[i][0]).hypot(p[1] - quad[i][1]) > MAX_CORNER_MOVE_PX {
            return None;
        }
        *corner = p;
    }
    Some(refined)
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
    sort_by(&mut sorted, |a, b| {
        a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])).is_lt()
    });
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
    fn a_sheet_facing_the_camera_is_measured_to_a_fraction_of_a_pixel() {
        // A4's sides at 1 m, 2/3 m and 2 m with f = 512 px, edges drawn by area coverage; and
        // the same turned by 0.3 rad.
        for angle in [0.0, 0.3] {
            for (long, short) in [(152.06, 107.52), (101.4, 71.7), (300.0, 212.0)] {
                let plane = frame(640, 480, (320.0, 240.0, long, short, angle));
                let quad = quad_from_plane(&plane).unwrap();
                let sides = QuadSides::from_quad(&quad);
                assert!(
                    (sides.long_px - long).abs() <= 0.3 && (sides.short_px - short).abs() <= 0.3,
                    "{long} × {short} at {angle} rad: {sides:?}"
                );
            }
        }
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
    fn noise_of_any_size_never_panics_and_any_quad_is_finite_and_inside() {
        let mut state = 0x2545_f491_u32;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        };
        for (w, h) in [(3, 3), (4, 17), (31, 9), (64, 48), (97, 61)] {
            for blocky in [1, 3, 8] {
                let data = (0..w * h)
                    .map(|i| {
                        let cell = (i % w) / blocky + 1000 * ((i / w) / blocky);
                        (next() % 256) as u8 / if cell % 2 == 0 { 1 } else { 2 }
                    })
                    .collect();
                let plane = Plane::from_vec(w, h, data).unwrap();
                if let Some(quad) = quad_from_plane(&plane) {
                    for [x, y] in quad {
                        assert!(x.is_finite() && y.is_finite(), "{w}×{h}: {quad:?}");
                        assert!((-1.0..=w as f64 + 1.0).contains(&x), "{w}×{h}: {quad:?}");
                        assert!((-1.0..=h as f64 + 1.0).contains(&y), "{w}×{h}: {quad:?}");
                    }
                }
            }
        }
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
