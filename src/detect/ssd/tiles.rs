//! Which square crops of a frame the network sees: [`TilePlan`].

use serde::Serialize;

use crate::box_px::BoxPx;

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
}

/// How close to a tile's edge a box must come to count as reaching it (fraction of the side).
const EDGE_MARGIN: f64 = 0.03;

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
}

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
}
