//! Which square crops of a frame the network sees: [`TilePlan`], and which of them one detector
//! frame runs: [`TilePlan::turn`].

use serde::Serialize;

use super::decode::SMALLEST_ANCHOR_SCALE;
use crate::box_px::{BoxPx, MAX_COVERS};

/// A square crop of the frame: origin and side (pixels).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tile {
    /// Left column (pixels).
    pub x0: f64,
    /// Top row (pixels).
    pub y0: f64,
    /// Side (pixels).
    pub side: f64,
    /// Which edges (left, top, right, bottom) lie inside the frame, so that an object reaching
    /// them may continue beyond the tile.
    #[serde(skip)]
    pub inner_edges: [bool; 4],
    /// True for a tile of the horizon row ([`TilePlan::new`]'s half-side tiles): it runs once in
    /// [`ZOOMED_ROUNDS`] rounds of the full-frame tiles, and its answers are held as many times
    /// longer.
    #[serde(skip)]
    pub zoomed: bool,
}

/// A tile narrower than this share of the frame's short side is a zoomed one (the horizon
/// row's are half of it).
const ZOOMED_BELOW: f64 = 0.75;

/// Rounds of the full-frame tiles in which each zoomed tile runs once while the detector is calm
/// ([`Pace::Calm`]). The zoomed tiles look for what is far (a pedestrian 15–30 m ahead, under the
/// full-frame tiles' smallest anchor), which a walker at 1.5 m/s takes 7 s or more to reach, and
/// whose distance the tracker's motion carries between runs; the full-frame tiles see what may
/// soon be near. So, calm, the full-frame tiles take every other detector frame and the horizon
/// row, half of it at a time, the others: of a level phone's six tiles, two inferences a frame,
/// the full-frame tiles run every 2 frames and each zoomed tile every 4 (every 3, both, before).
pub const ZOOMED_ROUNDS: u64 = 2;

/// How close to a tile's edge a box must come to count as reaching it (fraction of the side).
const EDGE_MARGIN: f64 = 0.03;

/// Share of a box's area inside a tile for the tile to have seen it whole.
const WHOLE_COVERAGE: f64 = 0.9;

impl Tile {
    /// A tile of `side` at `(x0, y0)` in a `width × height` frame (pixels).
    #[must_use]
    pub fn in_frame(x0: f64, y0: f64, side: f64, width: f64, height: f64) -> Self {
        let inside = |edge: f64, len: f64| edge > 0.5 && edge < len - 0.5;
        Self {
            x0,
            y0,
            side,
            inner_edges: [
                inside(x0, width),
                inside(y0, height),
                inside(x0 + side, width),
                inside(y0 + side, height),
            ],
            zoomed: side < ZOOMED_BELOW * width.min(height),
        }
    }

    /// The sides (left, top, right, bottom) at which box `b` (frame pixels) reaches one of the
    /// tile's inner edges.
    #[must_use]
    pub fn cut_edges(&self, b: &BoxPx) -> [bool; 4] {
        let margin = EDGE_MARGIN * self.side;
        let reaches = [
            b.left <= self.x0 + margin,
            b.top <= self.y0 + margin,
            b.right >= self.x0 + self.side - margin,
            b.bottom >= self.y0 + self.side - margin,
        ];
        std::array::from_fn(|i| self.inner_edges[i] && reaches[i])
    }

    /// Values per tile in a flat array: x0, y0, side (pixels).
    pub const FLAT_LEN: usize = 3;

    /// This tile as [`Tile::FLAT_LEN`] values, appended to `out`.
    pub fn push_flat(&self, out: &mut Vec<f64>) {
        out.extend([self.x0, self.y0, self.side]);
    }

    /// Reads tiles from a flat array of [`Tile::FLAT_LEN`] values each, scaled by `scale` into
    /// a `width × height` frame (e.g. from the detector's frame to the working frame); tiles
    /// that are not finite or have no side are skipped. Calls `each` per tile, so that nothing
    /// is allocated.
    pub fn each_from_flat(
        flat: &[f64],
        scale: f64,
        width: f64,
        height: f64,
        mut each: impl FnMut(Self),
    ) {
        for chunk in flat.chunks_exact(Self::FLAT_LEN) {
            let [x0, y0, side] = [chunk[0], chunk[1], chunk[2]].map(|v| v * scale);
            if x0.is_finite() && y0.is_finite() && side.is_finite() && side > 0.0 {
                each(Self::in_frame(x0, y0, side, width, height));
            }
        }
    }

    /// The tile's square (pixels).
    #[must_use]
    pub fn square(&self) -> BoxPx {
        BoxPx::new(self.x0, self.y0, self.x0 + self.side, self.y0 + self.side)
    }

    /// The tile in a frame scaled by `factor` (its pixels times `factor`).
    #[must_use]
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            x0: self.x0 * factor,
            y0: self.y0 * factor,
            side: self.side * factor,
            ..*self
        }
    }
}

/// True when the network, given `tiles` (one detector frame's), could have found an object with
/// box `b` (pixels of the same frame): (almost) all of the box lies inside tiles at whose scale
/// its longer side is at least the network's smallest anchor. Not finding such an object there
/// is evidence that it is not there; tiles that hold only part of it, or see it at a scale too
/// coarse for it (a far pedestrian in the full-frame tile, found by a horizon tile), are not.
#[must_use]
pub fn tiles_see(tiles: &[Tile], b: &BoxPx) -> bool {
    covered(tiles, b, b.width().max(b.height()))
}

/// The shortest longer side (pixels) a box of a `width × height` frame must have for the plan's
/// full-frame tiles (of the frame's short side) to see it ([`tiles_see`]): their smallest
/// anchor. Smaller objects only the zoomed tiles see.
#[must_use]
pub fn full_frame_min_side_px(width: f64, height: f64) -> f64 {
    f64::from(SMALLEST_ANCHOR_SCALE) * width.min(height)
}

/// True when box `b` (pixels) lies (almost) wholly inside `tiles`, whatever its size: the
/// network looked at that place, at some scale.
#[must_use]
pub fn tiles_cover(tiles: &[Tile], b: &BoxPx) -> bool {
    covered(tiles, b, f64::INFINITY)
}

/// True when (almost) all of `b` lies inside the squares of those of `tiles` (the first
/// [`MAX_COVERS`]) whose smallest anchor is at most `longer_px` (one function for both
/// questions: a copy for each would weigh on the walk's WASM module).
fn covered(tiles: &[Tile], b: &BoxPx, longer_px: f64) -> bool {
    let mut squares = [BoxPx::default(); MAX_COVERS];
    let mut n = 0;
    for t in tiles {
        if n < MAX_COVERS && longer_px >= f64::from(SMALLEST_ANCHOR_SCALE) * t.side {
            squares[n] = t.square();
            n += 1;
        }
    }
    b.coverage_by_union(&squares[..n]) >= WHOLE_COVERAGE
}

/// Most tiles a busy detector frame runs, and the most a plan may have to run whole every frame
/// ([`TilePlan::keep_turn`]). Each inference costs as much as the next (one 300×300 input), so
/// a detector frame's time is its tiles' inferences plus the core's input and decoding: two
/// keeps it within issue 14's 3× one inference, where a level phone's whole plan of 5–6 tiles
/// took 5–6.4×.
pub const TILES_PER_TURN: usize = 2;

/// The crops fed to the network for one frame size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TilePlan {
    /// The crops, at most [`TilePlan::MAX_TILES`].
    pub tiles: Vec<Tile>,
}

impl TilePlan {
    /// Most crops per frame.
    pub const MAX_TILES: usize = 12;

    /// Square tiles covering a `width × height` frame: side = the short side, evenly spaced along
    /// the long side with overlap. With `horizon_row` (pixels, from the pose or the camera model),
    /// `zoom_rows` rows of tiles of half that side are added across the frame, centred on the
    /// horizon, where distant objects appear small — only when the horizon is in the frame: a
    /// camera pitched down far enough to put it above the top sees no distant objects, and
    /// magnified tiles of the near floor and walls only invite false detections (the e2e
    /// scene's wall, zoomed, scored 0.76 as a "Laptop").
    #[must_use]
    pub fn new(width: usize, height: usize, horizon_row: Option<f64>, zoom: bool) -> Self {
        let (w, h) = (width as f64, height as f64);
        let side = w.min(h);
        let mut tiles = Vec::with_capacity(Self::MAX_TILES);
        push_row_of_tiles(&mut tiles, w, h, side, 0.0, 0.2);
        let in_frame = |r: &f64| r.is_finite() && (0.0..h).contains(r);
        if let (true, Some(horizon)) = (zoom, horizon_row.filter(in_frame)) {
            let small = side / 2.0;
            let y0 = (horizon - small * 0.5).clamp(0.0, (h - small).max(0.0));
            push_row_of_tiles(&mut tiles, w, h, small, y0, 0.25);
        }
        Self { tiles }
    }

    /// Keeps only the tiles of detector frame number `turn` at `pace`, in place (no
    /// allocation). A plan of at most [`TILES_PER_TURN`] tiles runs whole every frame.
    /// - [`Pace::Busy`]: [`TILES_PER_TURN`] tiles a frame, taken in the plan's order round the
    ///   plan (the full-frame tiles first), so that every tile runs once in
    ///   [`TilePlan::turns_per_round`] frames.
    /// - [`Pace::Calm`], with zoomed tiles in the plan: even turns run the full-frame tiles, odd
    ///   turns a [`ZOOMED_ROUNDS`]th of the zoomed ones, each share in turn. A level 640×480
    ///   frame's two full-frame and four zoomed tiles go two a frame either way.
    pub fn keep_turn(&mut self, turn: u64, pace: Pace) {
        let n = self.tiles.len();
        if n <= TILES_PER_TURN {
            return;
        }
        if !self.calm_turns(pace) {
            let first = (turn % n as u64) as usize * TILES_PER_TURN % n;
            self.tiles.rotate_left(first);
            self.tiles.truncate(TILES_PER_TURN);
            return;
        }
        if turn % 2 == 0 {
            self.tiles.retain(|t| !t.zoomed);
            return;
        }
        let zoomed_tiles = self.tiles.iter().filter(|t| t.zoomed).count();
        let share = zoomed_tiles.div_ceil(ZOOMED_ROUNDS as usize);
        let first = (turn / 2 % ZOOMED_ROUNDS) as usize * share;
        let mut zoomed = 0;
        self.tiles.retain(|t| {
            let keep = t.zoomed && (first..first + share).contains(&zoomed);
            zoomed += usize::from(t.zoomed);
            keep
        });
    }

    /// True when turns at `pace` take the full-frame and the zoomed tiles apart.
    fn calm_turns(&self, pace: Pace) -> bool {
        pace == Pace::Calm && self.tiles.iter().any(|t| t.zoomed)
    }

    /// How many detector frames at `pace` it takes for every full-frame tile of the plan to run
    /// once: at [`Pace::Calm`] with zoomed tiles, 2 (and each zoomed tile runs once in
    /// [`ZOOMED_ROUNDS`] of them); else, for every tile, the plan's tiles over
    /// [`TILES_PER_TURN`].
    #[must_use]
    pub fn turns_per_round(&self, pace: Pace) -> usize {
        if self.tiles.len() > TILES_PER_TURN && self.calm_turns(pace) {
            2
        } else {
            self.tiles.len().div_ceil(TILES_PER_TURN).max(1)
        }
    }
}

/// How often the learned detector runs, which decides how a frame's turn of the plan is chosen
/// ([`TilePlan::keep_turn`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pace {
    /// Something is near, or a track waits to be confirmed: the detector runs as often as it
    /// can, and every tile in turn, so that something new, near or far, is confirmed or dropped
    /// within three rounds.
    Busy,
    /// Nothing near, nothing pending: the detector runs within its CPU budget (`web/js/pace.js`),
    /// and the full-frame tiles, which see what may soon be near, run twice as often as the
    /// zoomed ones ([`ZOOMED_ROUNDS`]).
    Calm,
}

/// Adds a horizontal row of square tiles of `side` at `y0`, overlapping by at least `overlap`
/// of a side, spanning the full width (and, for a tall frame, a column spanning the height).
fn push_row_of_tiles(tiles: &mut Vec<Tile>, w: f64, h: f64, side: f64, y0: f64, overlap: f64) {
    let along = |length: f64| -> usize {
        if length <= side {
            1
        } else {
            ((length - side) / (side * (1.0 - overlap))).ceil() as usize + 1
        }
    };
    let (nx, ny) = (along(w), if side >= w.min(h) { along(h) } else { 1 });
    for j in 0..ny {
        for i in 0..nx {
            if tiles.len() == TilePlan::MAX_TILES {
                return;
            }
            let x0 = if nx == 1 {
                0.0
            } else {
                (w - side) * i as f64 / (nx - 1) as f64
            };
            let y = if ny == 1 {
                y0
            } else {
                (h - side) * j as f64 / (ny - 1) as f64
            };
            tiles.push(Tile::in_frame(x0, y, side, w, h));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_wide_and_tall_frames() {
        let wide = TilePlan::new(1242, 375, Some(180.0), true);
        let full: Vec<&Tile> = wide.tiles.iter().filter(|t| t.side == 375.0).collect();
        assert_eq!(full.len(), 4);
        assert_eq!(full[0].x0, 0.0);
        assert!((full[3].x0 + 375.0 - 1242.0).abs() < 1e-9);
        let zoomed: Vec<&Tile> = wide.tiles.iter().filter(|t| t.side < 375.0).collect();
        assert!(
            !zoomed.is_empty()
                && zoomed
                    .iter()
                    .all(|t| t.y0 <= 180.0 && t.y0 + t.side >= 180.0)
        );
        assert!(wide.tiles.len() <= TilePlan::MAX_TILES);
        // A horizon above or below the frame adds no zoomed tiles.
        for outside in [-56.0, 375.0, 900.0] {
            let plan = TilePlan::new(1242, 375, Some(outside), true);
            assert!(plan.tiles.iter().all(|t| t.side == 375.0), "{outside}");
        }
        let tall = TilePlan::new(240, 320, None, false);
        assert_eq!(tall.tiles.len(), 2);
        assert!((tall.tiles[1].y0 - 80.0).abs() < 1e-9);
    }

    #[test]
    fn busy_turns_take_every_tile_in_order_two_at_a_time() {
        // A level 640×480 frame: 2 full-frame tiles and 4 along the horizon, 3 turns a round.
        let plan = TilePlan::new(640, 480, Some(240.0), true);
        assert_eq!((plan.tiles.len(), plan.turns_per_round(Pace::Busy)), (6, 3));
        let turn = |p: &TilePlan, k| {
            let mut p = p.clone();
            p.keep_turn(k, Pace::Busy);
            p.tiles
        };
        assert_eq!(turn(&plan, 0), plan.tiles[0..2]);
        assert_eq!(turn(&plan, 1), plan.tiles[2..4]);
        assert_eq!(turn(&plan, 2), plan.tiles[4..6]);
        assert_eq!(turn(&plan, 3), turn(&plan, 0));
        // A portrait frame's 5 tiles: every tile within 3 turns, round the end.
        let tall = TilePlan::new(480, 640, Some(320.0), true);
        assert_eq!((tall.tiles.len(), tall.turns_per_round(Pace::Busy)), (5, 3));
        assert_eq!(turn(&tall, 2), [tall.tiles[4], tall.tiles[0]]);
        // A plan of two runs whole every turn.
        let pitched = TilePlan::new(640, 480, None, false);
        assert_eq!(turn(&pitched, 7), pitched.tiles);
    }

    #[test]
    fn calm_full_frame_tiles_take_every_other_turn_and_the_horizon_row_the_others_in_shares() {
        // A level 640×480 frame: 2 full-frame tiles and 4 along the horizon. The full-frame
        // tiles run every 2 turns, each horizon tile every 4.
        let plan = TilePlan::new(640, 480, Some(240.0), true);
        assert_eq!((plan.tiles.len(), plan.turns_per_round(Pace::Calm)), (6, 2));
        assert_eq!(plan.tiles.iter().filter(|t| t.zoomed).count(), 4);
        let turn = |p: &TilePlan, k| {
            let mut p = p.clone();
            p.keep_turn(k, Pace::Calm);
            p.tiles
        };
        assert_eq!(turn(&plan, 0), plan.tiles[0..2]);
        assert_eq!(turn(&plan, 1), plan.tiles[2..4]);
        assert_eq!(turn(&plan, 2), plan.tiles[0..2]);
        assert_eq!(turn(&plan, 3), plan.tiles[4..6]);
        assert_eq!(turn(&plan, 4), turn(&plan, 0));
        assert_eq!(turn(&plan, 5), turn(&plan, 1));
        // A portrait frame's 2 full-frame and 3 horizon tiles: the horizon row as 2, then 1.
        let tall = TilePlan::new(480, 640, Some(320.0), true);
        assert_eq!((tall.tiles.len(), tall.turns_per_round(Pace::Calm)), (5, 2));
        assert_eq!(turn(&tall, 2), tall.tiles[0..2]);
        assert_eq!(turn(&tall, 1), tall.tiles[2..4]);
        assert_eq!(turn(&tall, 3), [tall.tiles[4]]);
        // A plan of two runs whole every turn; one of full-frame tiles only goes round as when
        // busy.
        let pitched = TilePlan::new(640, 480, None, false);
        assert_eq!(pitched.turns_per_round(Pace::Calm), 1);
        assert_eq!(turn(&pitched, 7), pitched.tiles);
        let wide = TilePlan::new(1242, 375, None, false);
        assert_eq!((wide.tiles.len(), wide.turns_per_round(Pace::Calm)), (4, 2));
        assert_eq!(turn(&wide, 1), wide.tiles[2..4]);
    }

    #[test]
    fn tiles_see_what_they_hold_whole_at_their_scale() {
        let (left, right) = (
            Tile::in_frame(0.0, 0.0, 480.0, 640.0, 480.0),
            Tile::in_frame(160.0, 0.0, 480.0, 640.0, 480.0),
        );
        // A car of 200 px inside the left tile: seen. Half outside it: not, unless the right
        // tile holds the rest.
        assert!(tiles_see(&[left], &BoxPx::new(100.0, 200.0, 300.0, 330.0)));
        let wide = BoxPx::new(100.0, 200.0, 580.0, 330.0);
        assert!(!tiles_see(&[left], &wide) && !tiles_see(&[right], &wide));
        assert!(tiles_see(&[left, right], &wide));
        // A far pedestrian of 30 px: under the smallest anchor (48 px) of these tiles, but seen
        // by a horizon tile of half the side (24 px).
        let far = BoxPx::new(200.0, 220.0, 212.0, 250.0);
        assert!(!tiles_see(&[left, right], &far));
        let horizon = Tile::in_frame(100.0, 120.0, 240.0, 640.0, 480.0);
        assert!(tiles_see(&[left, horizon], &far));
        // The horizon tile alone does not see the wide car.
        assert!(!tiles_see(&[horizon], &wide));
        // The full-frame tiles cover the far pedestrian's place, though they cannot see it.
        assert!(tiles_cover(&[left, right], &far) && !tiles_cover(&[horizon], &wide));
        // Scaled to the working frame, they see the same.
        assert!(tiles_see(&[horizon.scaled(0.5)], &far.scaled(0.5)));
    }

    #[test]
    fn tiles_go_through_a_flat_array_and_bad_ones_are_skipped() {
        let tile = Tile::in_frame(160.0, 0.0, 480.0, 640.0, 480.0);
        let mut flat = vec![];
        tile.push_flat(&mut flat);
        flat.extend([f64::NAN, 0.0, 10.0, 0.0, 0.0, 0.0, 1.0]);
        let mut read = vec![];
        Tile::each_from_flat(&flat, 0.5, 320.0, 240.0, |t| read.push(t));
        assert_eq!(read, [Tile::in_frame(80.0, 0.0, 240.0, 320.0, 240.0)]);
    }
}
