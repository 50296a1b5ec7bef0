//! Stage 2b's sub-pixel passages: where two obstacles (or an obstacle and the wall) are less
//! than about a pixel more than 2R apart, no pixel centre between them need have the clearance
//! T > R of the pixel test in [`super::refine`], so that test cannot see the passage. Its
//! bottleneck is a saddle of the true clearance (design.md §1): the midpoint of the closest
//! pair of points of the two obstacles, at half their distance. This finds those saddles near
//! the ridge cells of the distance field, so the refinement can keep them free as it keeps the
//! query points.
//!
//! A ridge cell is one where the clearance falls off on both sides along one of the four grid
//! directions, at least half a pixel per pixel: a passage (slope ≈ 1 on both sides) or a
//! corner less than 120° wide. From such a cell p the closest pair is found by alternating
//! nearest points: a the nearest obstacle point on one side of a line through the current
//! point s, b the nearest on the other side, s their midpoint, the line perpendicular to b − a.
//! In a passage this settles on the bottleneck; in a corner it runs into the corner, where the
//! clearance vanishes, and is dropped. By construction every obstacle point lies on one of the
//! two sides, so the clearance of s is exactly |a − b| / 2.

use crate::geometry::{Point, Rect};
use crate::map::{DistanceField, OccupancyMap};

/// A point of a passage narrower than the pixel test sees, free in the true model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Saddle {
    pub point: Point,
    /// Its true clearance to the occupied squares and the wall, m.
    pub clearance: f64,
}

/// Rounds of alternating nearest points.
const ITERATIONS: usize = 8;

/// The ridge test of the module docs on the distance field's cells.
pub(super) struct Ridges<'a> {
    field: &'a DistanceField,
    w: isize,
    h: isize,
}

impl<'a> Ridges<'a> {
    pub(super) fn new(map: &OccupancyMap, field: &'a DistanceField) -> Self {
        Self {
            field,
            w: map.width() as isize,
            h: map.height() as isize,
        }
    }

    /// The distance from the centre of (row, col) to the wall, px (negative outside the map).
    fn wall(&self, row: isize, col: isize) -> f64 {
        (col as f64 + 0.5)
            .min((self.w - col) as f64 - 0.5)
            .min(row as f64 + 0.5)
            .min((self.h - row) as f64 - 0.5)
    }

    fn inside(&self, row: isize, col: isize) -> bool {
        row >= 0 && col >= 0 && row < self.h && col < self.w
    }

    /// Whether the clearance estimate of (row, col), px (to the nearest occupied square, at
    /// most half a pixel off, and to the wall), is at most `level`; compared squared.
    fn at_most(&self, row: isize, col: isize, level: f64) -> bool {
        self.wall(row, col) <= level
            || (self.inside(row, col)
                && level + 0.5 >= 0.0
                && self
                    .field
                    .squared_centre_distance(row as usize, col as usize)
                    <= (level + 0.5) * (level + 0.5))
    }

    /// Whether the centre (row, col) is a ridge cell: along one of the four grid directions
    /// the estimate falls by at least half a pixel per pixel over two steps on both sides. It
    /// reads the field two rows above and below: called two rows behind a row-by-row pass,
    /// those rows are still in cache.
    pub(super) fn is_ridge(&self, row: usize, col: usize) -> bool {
        let (row, col) = (row as isize, col as isize);
        let g = (self
            .field
            .squared_centre_distance(row as usize, col as usize)
            .sqrt()
            - 0.5)
            .min(self.wall(row, col));
        [(0, 1), (1, 0), (1, 1), (1, -1)].iter().any(|&(dr, dc)| {
            let level = g - if dr != 0 && dc != 0 { 2f64.sqrt() } else { 1.0 };
            self.at_most(row + 2 * dr, col + 2 * dc, level)
                && self.at_most(row - 2 * dr, col - 2 * dc, level)
        })
    }
}

/// The saddles with true clearance in [`min_clearance`, `threshold`) found from the ridge
/// cells `ridges` ((row, col) of pixel centres that failed the pixel test, [`Ridges`]), at
/// most one per pixel.
pub(super) fn sub_pixel_saddles(
    map: &OccupancyMap,
    ridges: &[(u32, u32)],
    min_clearance: f64,
    threshold: f64,
) -> Vec<Saddle> {
    let res = map.resolution();
    let (w, h) = (map.width() as isize, map.height() as isize);
    let inside = |row: isize, col: isize| row >= 0 && col >= 0 && row < h && col < w;
    let bounds = map.bounds();
    let reach = (threshold / res).ceil() as isize + 3;
    let mut found: Vec<Saddle> = Vec::new();
    let mut taken = std::collections::HashSet::new();
    let mut sites: Vec<Rect> = Vec::new();
    for &(row, col) in ridges {
        let (row, col) = (row as isize, col as isize);
        // The occupied squares on an obstacle's outline within reach (an inner square is never
        // the nearest), and the four walls.
        sites.clear();
        for r in (row - reach).max(0)..=(row + reach).min(h - 1) {
            for c in (col - reach).max(0)..=(col + reach).min(w - 1) {
                let outline = || {
                    [(0, 1), (1, 0), (0, -1), (-1, 0)]
                        .iter()
                        .any(|&(dr, dc)| inside(r + dr, c + dc) && !map.is_occupied(r + dr, c + dc))
                };
                if map.is_occupied(r, c) && outline() {
                    sites.push(map.pixel_square(r as usize, c as usize));
                }
            }
        }
        let far = threshold + 4.0 * res;
        let (lo, hi) = (bounds.min, bounds.max);
        sites.extend([
            Rect::new(
                Point::new(lo.x - far, lo.y - far),
                Point::new(lo.x, hi.y + far),
            ),
            Rect::new(
                Point::new(hi.x, lo.y - far),
                Point::new(hi.x + far, hi.y + far),
            ),
            Rect::new(
                Point::new(lo.x - far, lo.y - far),
                Point::new(hi.x + far, lo.y),
            ),
            Rect::new(
                Point::new(lo.x - far, hi.y),
                Point::new(hi.x + far, hi.y + far),
            ),
        ]);
        let p = map.origin() + Point::new(col as f64 + 0.5, (h - row) as f64 - 0.5) * res;
        let Some(saddle) = closest_pair_midpoint(&sites, p) else {
            continue;
        };
        if saddle.clearance < min_clearance
            || saddle.clearance >= threshold
            || saddle.point.distance(p) > 2.0 * res
            || !bounds.contains(saddle.point)
        {
            continue;
        }
        let key = (
            (saddle.point.x / res).floor() as i64,
            (saddle.point.y / res).floor() as i64,
        );
        if taken.insert(key) {
            found.push(saddle);
        }
    }
    found
}

/// The midpoint of the closest pair of points of `sites` on the two sides of a line, found by
/// alternating nearest points from `p` (module docs); `None` when p touches a site.
fn closest_pair_midpoint(sites: &[Rect], p: Point) -> Option<Saddle> {
    let nearest = |s: Point, side: &dyn Fn(Point) -> bool| -> Option<Point> {
        sites
            .iter()
            .map(|r| s.clamp(r.min, r.max))
            .filter(|&q| side(q))
            .min_by(|a, b| a.distance_squared(s).total_cmp(&b.distance_squared(s)))
    };
    let a = nearest(p, &|_| true)?;
    let mut u = (p - a).try_normalize()?;
    let mut s = p;
    for _ in 0..ITERATIONS {
        let a = nearest(s, &|q| (q - s).dot(u) <= 0.0)?;
        let b = nearest(s, &|q| (q - s).dot(u) > 0.0)?;
        u = (b - a).try_normalize()?;
        let next = (a + b) / 2.0;
        let settled = next.distance_squared(s) < 1e-24;
        s = next;
        if settled {
            break;
        }
    }
    // Every site point is on one side of the last line: the clearance of s is the nearer of
    // the two, which are equally far.
    let a = nearest(s, &|q| (q - s).dot(u) <= 0.0)?;
    let b = nearest(s, &|q| (q - s).dot(u) > 0.0)?;
    let clearance = a.distance(s).min(b.distance(s));
    Some(Saddle {
        point: s,
        clearance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two square blocks whose facing corners are `gap_px` apart along a diagonal, at 0.1 m/px.
    fn corners(gap_px: usize) -> OccupancyMap {
        OccupancyMap::from_fn(60, 60, 0.1, |c, r| {
            (r >= 30 && c < 20) || (r + gap_px < 30 && c >= 20 + gap_px)
        })
    }

    #[test]
    fn the_bottleneck_between_two_corners_is_found_with_its_clearance() {
        let map = corners(6);
        let field = DistanceField::new(&map);
        let r = 0.38;
        // Corners (2.0, 3.0) and (2.6, 3.6): 0.6·√2 = 0.8485 m apart, half 0.4243 m.
        let ridges = Ridges::new(&map, &field);
        let all: Vec<(u32, u32)> = (0..60u32)
            .flat_map(|r| (0..60u32).map(move |c| (r, c)))
            .filter(|&(r, c)| ridges.is_ridge(r as usize, c as usize))
            .collect();
        let found = sub_pixel_saddles(&map, &all, r, r + 0.2);
        let best = found
            .iter()
            .find(|s| s.point.distance(Point::new(2.3, 3.3)) < 0.05)
            .expect("the saddle between the corners");
        assert!(
            (best.clearance - 0.6 * 2f64.sqrt() / 2.0).abs() < 1e-9,
            "{best:?}"
        );
        // Nothing is found in the open or along the straight sides.
        for s in &found {
            assert!(s.clearance >= r && s.clearance < r + 0.2);
            assert!(
                (map.clearance(s.point, 1.0) - s.clearance).abs() < 1e-9,
                "{s:?} is not its true clearance"
            );
        }
    }

    #[test]
    fn a_corner_bisector_is_no_saddle() {
        // An L: the inside corner's bisector is a ridge, but it runs into the corner.
        let map = OccupancyMap::from_fn(40, 40, 0.1, |c, r| {
            (r >= 30 && c < 30) || (c < 10 && r >= 5)
        });
        let field = DistanceField::new(&map);
        let ridges = Ridges::new(&map, &field);
        let all: Vec<(u32, u32)> = (0..40u32)
            .flat_map(|r| (0..40u32).map(move |c| (r, c)))
            .filter(|&(r, c)| ridges.is_ridge(r as usize, c as usize))
            .collect();
        assert!(!all.is_empty(), "the bisector is a ridge");
        let found = sub_pixel_saddles(&map, &all, 0.3, 0.5);
        // Only the wall-to-obstacle gaps at the map's border may give saddles; none near the
        // inside corner at (1.0, 1.0).
        assert!(
            found
                .iter()
                .all(|s| s.point.distance(Point::new(1.0, 1.0)) > 0.6),
            "{found:?}"
        );
    }
}
