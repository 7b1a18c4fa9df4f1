//! Canny edges (seed 001), bit-exact with OpenCV's `Canny(src, edges, low, high, 3, false)`:
//! 3×3 Sobel gradients with replicated borders, L1 magnitude `|dx| + |dy|`, non-maximum
//! suppression in four directions with OpenCV's fixed-point `tan 22.5°`, and hysteresis over
//! 8-connected neighbours. All buffers are owned by [`Canny`], made once per frame size.

use super::Plane;
use crate::error::SightlineError;

/// `tan 22.5°` in 15-bit fixed point, and that shift (OpenCV's `TG22`, `CANNY_SHIFT`).
const TG22: i32 = 13573;
const SHIFT: u32 = 15;
/// Edge-map values while the detector runs: not an edge, a weak candidate, an edge.
const NONE: u8 = 0;
const WEAK: u8 = 1;
const EDGE: u8 = 255;
/// Pixels per stretch that non-maximum suppression skips at once when none is a candidate.
const SKIP: usize = 32;

/// Scratch of the Canny detector for one frame size: three rows of gradients and magnitudes
/// (a ring), two rows of vertical sums, and the hysteresis stack (room for every pixel).
#[derive(Debug, Clone)]
pub struct Canny {
    width: usize,
    height: usize,
    sum: Vec<i16>,
    diff: Vec<i16>,
    dx: Vec<i16>,
    dy: Vec<i16>,
    mag: Vec<i16>,
    stack: Vec<u32>,
}

impl Canny {
    /// Scratch for `width × height` planes (allocates once).
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            sum: vec![0; width + 2],
            diff: vec![0; width + 2],
            dx: vec![0; 3 * width],
            dy: vec![0; 3 * width],
            mag: vec![0; 4 * (width + 2)],
            stack: Vec::with_capacity(width * height),
        }
    }

    /// Writes the edges of `src` into `edges` (255 on an edge, 0 elsewhere). Gradients above
    /// `high` start an edge, those above `low` continue one (L1 magnitude units, 0–4080; floored
    /// to integers and swapped when `low > high`, as OpenCV does).
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when a plane is not the scratch's size;
    /// [`SightlineError::InvalidConfig`] when a threshold is not a finite number.
    pub fn edges_from_plane(
        &mut self,
        src: &Plane,
        low: f32,
        high: f32,
        edges: &mut Plane,
    ) -> Result<(), SightlineError> {
        let (low, high) = thresholds(low, high)?;
        let expected = self.width * self.height;
        for plane in [src, &*edges] {
            if plane.width() != self.width || plane.height() != self.height {
                return Err(SightlineError::FrameSizeMismatch {
                    expected,
                    got: plane.data().len(),
                });
            }
        }
        if expected == 0 {
            return Ok(());
        }
        // 1. Gradients row by row, one row ahead of 2. non-maximum suppression.
        self.stack.clear();
        self.gradient_row(src, 0);
        for y in 0..self.height {
            if y + 1 < self.height {
                self.gradient_row(src, y + 1);
            }
            self.suppress_row(y, low, high, edges.data_mut());
        }
        // 3. Hysteresis from the strong pixels, then 4. weak pixels left over are not edges.
        self.hysteresis(edges.data_mut());
        for v in edges.data_mut() {
            *v = if *v == EDGE { EDGE } else { NONE };
        }
        Ok(())
    }

    /// The ring slot of row `y` (`None` above or below the image: a zero row).
    fn slot(&self, y: isize) -> usize {
        if (0..self.height as isize).contains(&y) {
            y as usize % 3
        } else {
            3
        }
    }

    /// Sobel `dx`, `dy` and `|dx| + |dy|` of row `y` into its ring slot (replicated borders).
    fn gradient_row(&mut self, src: &Plane, y: usize) {
        let (w, h) = (self.width, self.height);
        let row = |yy: usize| &src.data()[yy * w..(yy + 1) * w];
        let (a, b, c) = (row(y.saturating_sub(1)), row(y), row((y + 1).min(h - 1)));
        // 1. Vertical smoothing and difference, padded by one replicated column each side.
        let (sum, diff) = (&mut self.sum[1..w + 1], &mut self.diff[1..w + 1]);
        for i in 0..w {
            let (p, q, r) = (i16::from(a[i]), i16::from(b[i]), i16::from(c[i]));
            sum[i] = p + 2 * q + r;
            diff[i] = r - p;
        }
        for s in [&mut self.sum, &mut self.diff] {
            s[0] = s[1];
            s[w + 1] = s[w];
        }
        // 2. Horizontal difference and smoothing, and the L1 magnitude.
        let k = y % 3;
        let (dx, dy) = (
            &mut self.dx[k * w..(k + 1) * w],
            &mut self.dy[k * w..(k + 1) * w],
        );
        let mag = &mut self.mag[k * (w + 2) + 1..k * (w + 2) + 1 + w];
        let (s0, s2) = (&self.sum[..w], &self.sum[2..w + 2]);
        let (d0, d1, d2) = (&self.diff[..w], &self.diff[1..w + 1], &self.diff[2..w + 2]);
        for i in 0..w {
            dx[i] = s2[i] - s0[i];
            dy[i] = d0[i] + 2 * d1[i] + d2[i];
            mag[i] = dx[i].abs() + dy[i].abs();
        }
    }

    /// Non-maximum suppression of row `y` into its row of `map` (strong pixels are stacked).
    fn suppress_row(&mut self, y: usize, low: i32, high: i32, map: &mut [u8]) {
        let w = self.width;
        let ring = |slot: usize| &self.mag[slot * (w + 2)..(slot + 1) * (w + 2)];
        let (prev, cur, next) = (
            ring(self.slot(y as isize - 1)),
            ring(self.slot(y as isize)),
            ring(self.slot(y as isize + 1)),
        );
        let k = y % 3;
        let (dx, dy) = (&self.dx[k * w..(k + 1) * w], &self.dy[k * w..(k + 1) * w]);
        let out = &mut map[y * w..(y + 1) * w];
        let quiet = low.clamp(i32::from(i16::MIN), i32::from(i16::MAX)) as i16;
        for x0 in (0..w).step_by(SKIP) {
            let x1 = (x0 + SKIP).min(w);
            // 1. Most stretches have no candidate: a vectorised maximum says so at once.
            if cur[x0 + 1..x1 + 1].iter().fold(i16::MIN, |a, &m| a.max(m)) <= quiet {
                out[x0..x1].fill(NONE);
                continue;
            }
            // 2. Otherwise pixel by pixel.
            for x in x0..x1 {
                out[x] = suppress_pixel(
                    &mut self.stack,
                    x,
                    [prev, cur, next],
                    dx[x],
                    dy[x],
                    (low, high),
                    y * w + x,
                );
            }
        }
    }

    /// Grows edges from the stacked pixels into 8-connected weak neighbours.
    fn hysteresis(&mut self, map: &mut [u8]) {
        let (w, h) = (self.width as isize, self.height as isize);
        while let Some(i) = self.stack.pop() {
            let (x, y) = ((i as isize) % w, (i as isize) / w);
            for (ox, oy) in NEIGHBOURS {
                let (nx, ny) = (x + ox, y + oy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let n = (ny * w + nx) as usize;
                if map[n] == WEAK {
                    map[n] = EDGE;
                    self.stack.push(n as u32);
                }
            }
        }
    }
}

/// Non-maximum suppression of one pixel of the current row (`rows`: the magnitudes of the
/// rows above, here and below, padded by one): its edge-map value (strong pixels, at
/// `index`, are stacked).
fn suppress_pixel(
    stack: &mut Vec<u32>,
    x: usize,
    rows: [&[i16]; 3],
    xs: i16,
    ys: i16,
    (low, high): (i32, i32),
    index: usize,
) -> u8 {
    let [prev, cur, next] = rows;
    let m = i32::from(cur[x + 1]);
    if m <= low {
        return NONE;
    }
    let (xs, ys) = (i32::from(xs), i32::from(ys));
    let (ax, ay) = (xs.abs(), ys.abs() << SHIFT);
    let tg22x = ax * TG22;
    let peak = if ay < tg22x {
        m > i32::from(cur[x]) && m >= i32::from(cur[x + 2])
    } else if ay > tg22x + (ax << (SHIFT + 1)) {
        m > i32::from(prev[x + 1]) && m >= i32::from(next[x + 1])
    } else {
        let (before, after) = if (xs ^ ys) < 0 {
            (x + 2, x)
        } else {
            (x, x + 2)
        };
        m > i32::from(prev[before]) && m > i32::from(next[after])
    };
    match (peak, m > high) {
        (false, _) => NONE,
        (true, false) => WEAK,
        (true, true) => {
            stack.push(index as u32);
            EDGE
        }
    }
}

/// The eight neighbours' offsets `(dx, dy)`.
const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// OpenCV's integer thresholds: floored, in order.
fn thresholds(low: f32, high: f32) -> Result<(i32, i32), SightlineError> {
    for (field, value) in [("canny_low", low), ("canny_high", high)] {
        if !value.is_finite() {
            return Err(SightlineError::config(
                field,
                value,
                "a finite gradient magnitude",
            ));
        }
    }
    let (low, high) = if low > high { (high, low) } else { (low, high) };
    let floor = |v: f32| v.floor().clamp(-1.0, 32767.0) as i32;
    Ok((floor(low), floor(high)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Canny written for clarity: whole-image gradient arrays, a zero-padded magnitude, and a
    /// flood fill from the strong pixels.
    fn naive(src: &Plane, low: i32, high: i32) -> Vec<u8> {
        let (w, h) = (src.width() as isize, src.height() as isize);
        let at = |x: isize, y: isize| {
            i32::from(src.get(x.clamp(0, w - 1) as usize, y.clamp(0, h - 1) as usize))
        };
        let idx = |x: isize, y: isize| (y * w + x) as usize;
        let mut dx = vec![0; (w * h) as usize];
        let mut dy = dx.clone();
        for y in 0..h {
            for x in 0..w {
                dx[idx(x, y)] = (at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1))
                    - (at(x - 1, y - 1) + 2 * at(x - 1, y) + at(x - 1, y + 1));
                dy[idx(x, y)] = (at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1))
                    - (at(x - 1, y - 1) + 2 * at(x, y - 1) + at(x + 1, y - 1));
            }
        }
        let mag = |x: isize, y: isize| {
            if x < 0 || y < 0 || x >= w || y >= h {
                0
            } else {
                dx[idx(x, y)].abs() + dy[idx(x, y)].abs()
            }
        };
        let mut state = vec![0u8; (w * h) as usize]; // 0 none, 1 weak, 2 strong
        for y in 0..h {
            for x in 0..w {
                let m = mag(x, y);
                let (gx, gy) = (f64::from(dx[idx(x, y)]), f64::from(dy[idx(x, y)]));
                // The direction classes by exact rational comparisons with tan 22.5° ≈ TG22 / 2^15.
                let t = f64::from(TG22) / 32768.0;
                let peak = if gy.abs() < gx.abs() * t {
                    m > mag(x - 1, y) && m >= mag(x + 1, y)
                } else if gy.abs() > gx.abs() * (t + 2.0) {
                    m > mag(x, y - 1) && m >= mag(x, y + 1)
                } else if (gx < 0.0) != (gy < 0.0) {
                    m > mag(x + 1, y - 1) && m > mag(x - 1, y + 1)
                } else {
                    m > mag(x - 1, y - 1) && m > mag(x + 1, y + 1)
                };
                if m > low && peak {
                    state[idx(x, y)] = if m > high { 2 } else { 1 };
                }
            }
        }
        let mut todo: Vec<(isize, isize)> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| state[idx(x, y)] == 2)
            .collect();
        while let Some((x, y)) = todo.pop() {
            for (ox, oy) in NEIGHBOURS {
                let (nx, ny) = (x + ox, y + oy);
                if nx >= 0 && ny >= 0 && nx < w && ny < h && state[idx(nx, ny)] == 1 {
                    state[idx(nx, ny)] = 2;
                    todo.push((nx, ny));
                }
            }
        }
        state
            .iter()
            .map(|&s| if s == 2 { 255 } else { 0 })
            .collect()
    }

    fn random_plane(w: usize, h: usize, seed: u64, smooth: bool) -> Plane {
        let mut state = seed | 1;
        let data: Vec<u8> = (0..w * h)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 24) as u8
            })
            .collect();
        let plane = Plane::from_vec(w, h, data).unwrap();
        if !smooth {
            return plane;
        }
        let mut out = Plane::new(w, h);
        super::super::blur::gaussian_blur5(&plane, &mut out, &mut Vec::new()).unwrap();
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 96, rng_seed: proptest::test_runner::RngSeed::Fixed(5), ..ProptestConfig::default() })]
        #[test]
        fn matches_the_naive_reference(w in 1usize..40, h in 1usize..40, seed in any::<u64>(), smooth in any::<bool>(), low in 0i32..120, span in 0i32..200) {
            let src = random_plane(w, h, seed, smooth);
            let mut edges = Plane::new(w, h);
            let mut canny = Canny::new(w, h);
            canny.edges_from_plane(&src, low as f32, (low + span) as f32, &mut edges).unwrap();
            prop_assert_eq!(edges.data(), &naive(&src, low, low + span)[..]);
            // Repeatable on the same scratch.
            canny.edges_from_plane(&src, low as f32, (low + span) as f32, &mut edges).unwrap();
            prop_assert_eq!(edges.data(), &naive(&src, low, low + span)[..]);
        }
    }

    #[test]
    fn a_bright_square_has_a_closed_one_pixel_outline() {
        let (w, h) = (24, 20);
        let mut src = Plane::new(w, h);
        for y in 6..14 {
            for x in 8..18 {
                src.data_mut()[y * w + x] = 200;
            }
        }
        let mut edges = Plane::new(w, h);
        Canny::new(w, h)
            .edges_from_plane(&src, 50.0, 150.0, &mut edges)
            .unwrap();
        // imageproc's Canny (its own blur and L2 norm) finds the same square, give or take a pixel.
        let img = image::GrayImage::from_raw(w as u32, h as u32, src.data().to_vec()).unwrap();
        let theirs = imageproc::edges::canny(&img, 50.0, 150.0);
        for y in 0..h {
            for x in 0..w {
                let on_outline = (5..=14).contains(&y)
                    && (7..=18).contains(&x)
                    && !((7..13).contains(&y) && (9..17).contains(&x));
                if edges.get(x, y) == 255 {
                    assert!(on_outline, "edge at {x},{y} off the square's outline");
                }
                if theirs.get_pixel(x as u32, y as u32)[0] == 255 {
                    assert!(
                        on_outline,
                        "imageproc edge at {x},{y} off the square's outline"
                    );
                }
            }
        }
        let count = edges.data().iter().filter(|&&v| v == 255).count();
        assert!((30..=60).contains(&count), "{count} edge pixels");
    }

    #[test]
    fn bad_sizes_and_thresholds_are_errors() {
        let mut canny = Canny::new(4, 4);
        let src = Plane::new(4, 4);
        assert!(canny
            .edges_from_plane(&src, 1.0, 2.0, &mut Plane::new(4, 3))
            .is_err());
        assert!(canny
            .edges_from_plane(&Plane::new(3, 4), 1.0, 2.0, &mut Plane::new(4, 4))
            .is_err());
        assert!(canny
            .edges_from_plane(&src, f32::NAN, 2.0, &mut Plane::new(4, 4))
            .is_err());
        assert_eq!(thresholds(150.7, 50.2).unwrap(), (50, 150));
    }
}
