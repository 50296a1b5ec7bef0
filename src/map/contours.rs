//! Stage 1: raw obstacle contours, traced along pixel corners (crack boundaries, design.md §1).
//!
//! A polygon that encloses every contour point of an obstacle encloses its pixel squares
//! exactly, which is what the mDP stage needs (paper §3).
//!
//! Obstacles are 4-connected sets of occupied pixels. Where two obstacle pixels touch only at a
//! corner (a "saddle"), the closed squares already meet, so no robot passes between them; the
//! tracer closes each saddle by counting one of its two free pixels as obstacle. That makes every
//! contour a simple ring (no point visited twice) and changes the free space only within one
//! pixel of obstacles — inside the configuration-space obstacle whenever R ≥ resolution.
//! Pixels outside the image count as free, so an obstacle touching the border is traced along
//! the border line; the wall itself is the workspace rectangle, with which such an obstacle
//! merges once polygons are clipped to the workspace.

use super::OccupancyMap;
use crate::geometry::{Point, signed_area};

/// One obstacle's boundary: an outer ring and the rings of its holes.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedObstacle {
    /// Outer boundary, counter-clockwise (obstacle on the left), only the corners where the
    /// boundary turns; no point repeats.
    pub outer: Vec<Point>,
    /// Boundaries of enclosed free regions, clockwise (obstacle on the left).
    pub holes: Vec<Vec<Point>>,
    /// Area of the traced region (outer minus holes), m².
    pub area: f64,
    /// Occupied pixels of the map in this obstacle.
    pub pixels: usize,
    /// Free pixels counted as obstacle to close saddles.
    pub closed_saddles: usize,
}

impl TracedObstacle {
    /// Contour points over all rings (the paper's "digitized points").
    pub fn contour_points(&self) -> usize {
        self.outer.len() + self.holes.iter().map(Vec::len).sum::<usize>()
    }
}

// Directions of boundary edges between pixel corners; 0 = no edge.
const EAST: u8 = 1;
const NORTH: u8 = 2;
const WEST: u8 = 3;
const SOUTH: u8 = 4;

/// Traces every obstacle of `map`, largest area first (the order `--obstacle K` uses).
pub fn trace_contours(map: &OccupancyMap) -> Vec<TracedObstacle> {
    let (w, h) = (map.width(), map.height());
    let mut solid = map.occupancy().to_vec();
    let closed = close_saddles(&mut solid, w, h);
    let (label, count) = label_components(&solid, w, h);

    let mut original = vec![0usize; count];
    let mut filled = vec![0usize; count];
    for (i, &l) in label.iter().enumerate() {
        if l != NO_LABEL {
            if closed[i] {
                filled[l as usize] += 1;
            } else {
                original[l as usize] += 1;
            }
        }
    }

    // Each corner has at most one outgoing boundary edge once saddles are closed.
    let cw = w + 1;
    let mut out = vec![0u8; cw * (h + 1)];
    let at = |r: isize, c: isize| -> bool {
        r >= 0
            && c >= 0
            && (r as usize) < h
            && (c as usize) < w
            && solid[r as usize * w + c as usize]
    };
    for r in 0..h {
        for c in 0..w {
            if !solid[r * w + c] {
                continue;
            }
            let (ri, ci) = (r as isize, c as isize);
            if !at(ri + 1, ci) {
                out[(r + 1) * cw + c] = EAST;
            }
            if !at(ri, ci + 1) {
                out[(r + 1) * cw + c + 1] = NORTH;
            }
            if !at(ri - 1, ci) {
                out[r * cw + c + 1] = WEST;
            }
            if !at(ri, ci - 1) {
                out[r * cw + c] = SOUTH;
            }
        }
    }

    let mut outers: Vec<Option<Vec<Point>>> = vec![None; count];
    let mut holes: Vec<Vec<Vec<Point>>> = vec![Vec::new(); count];
    for start in 0..out.len() {
        if out[start] == 0 {
            continue;
        }
        let (sx, sy) = (start % cw, start / cw);
        // The pixel on the left of the first edge names the obstacle.
        let (pr, pc) = match out[start] {
            EAST => (sy - 1, sx),
            NORTH => (sy - 1, sx - 1),
            WEST => (sy, sx - 1),
            _ => (sy, sx),
        };
        let obstacle = label[pr * w + pc] as usize;
        let ring = follow_ring(&mut out, cw, start, |cx, cy| map.corner(cx, cy));
        if signed_area(&ring) > 0.0 {
            outers[obstacle] = Some(ring);
        } else {
            holes[obstacle].push(ring);
        }
    }

    let res2 = map.resolution() * map.resolution();
    let mut obstacles: Vec<TracedObstacle> = outers
        .into_iter()
        .zip(holes)
        .enumerate()
        .filter_map(|(k, (outer, holes))| {
            let outer = outer?;
            Some(TracedObstacle {
                outer,
                holes,
                area: (original[k] + filled[k]) as f64 * res2,
                pixels: original[k],
                closed_saddles: filled[k],
            })
        })
        .collect();
    obstacles.sort_by(|a, b| {
        b.area
            .total_cmp(&a.area)
            .then(a.outer[0].x.total_cmp(&b.outer[0].x))
            .then(a.outer[0].y.total_cmp(&b.outer[0].y))
    });
    obstacles
}

/// Walks the boundary ring through `start`, consuming its edges, and returns the corners where
/// it turns, in world coordinates.
fn follow_ring(
    out: &mut [u8],
    cw: usize,
    start: usize,
    corner: impl Fn(usize, usize) -> Point,
) -> Vec<Point> {
    let first = out[start];
    let mut points = Vec::new();
    let mut cur = start;
    let mut incoming = 0u8;
    loop {
        let dir = out[cur];
        debug_assert!(dir != 0, "boundary ring broken at corner {cur}");
        out[cur] = 0;
        if cur != start && dir != incoming {
            points.push(corner(cur % cw, cur / cw));
        }
        cur = match dir {
            EAST => cur + 1,
            NORTH => cur - cw,
            WEST => cur - 1,
            _ => cur + cw,
        };
        incoming = dir;
        if cur == start {
            break;
        }
    }
    if first != incoming {
        points.insert(0, corner(start % cw, start / cw));
    }
    points
}

/// Closes every 2×2 block whose occupied pixels touch only diagonally by marking one of its free
/// pixels as solid; repeats until no such block is left. Returns which pixels were closed.
fn close_saddles(solid: &mut [bool], w: usize, h: usize) -> Vec<bool> {
    let mut closed = vec![false; solid.len()];
    let mut changed = w > 0;
    while changed {
        changed = false;
        for r in 0..h.saturating_sub(1) {
            // The block's top row is row r (the only one a fill changes), its bottom row r + 1;
            // its left column is carried over from the block before.
            let (top, bottom) = solid[r * w..(r + 2) * w].split_at_mut(w);
            let (mut tl, mut bl) = (top[0], bottom[0]);
            for c in 0..w.saturating_sub(1) {
                let (tr, br) = (top[c + 1], bottom[c + 1]);
                let fill = if tl && br && !tr && !bl {
                    Some(c + 1)
                } else if tr && bl && !tl && !br {
                    Some(c)
                } else {
                    None
                };
                if let Some(i) = fill {
                    top[i] = true;
                    closed[r * w + i] = true;
                    changed = true;
                }
                (tl, bl) = (top[c + 1], br);
            }
        }
    }
    closed
}

const NO_LABEL: u32 = u32::MAX;

/// 4-connected component labels of solid pixels (`NO_LABEL` for free ones) and their count.
fn label_components(solid: &[bool], w: usize, h: usize) -> (Vec<u32>, usize) {
    let mut label = vec![NO_LABEL; solid.len()];
    let mut count = 0u32;
    let mut stack = Vec::new();
    for seed in 0..solid.len() {
        if !solid[seed] || label[seed] != NO_LABEL {
            continue;
        }
        label[seed] = count;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            let (r, c) = (i / w, i % w);
            let mut visit = |j: usize| {
                if solid[j] && label[j] == NO_LABEL {
                    label[j] = count;
                    stack.push(j);
                }
            };
            if r > 0 {
                visit(i - w);
            }
            if r + 1 < h {
                visit(i + w);
            }
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < w {
                visit(i + 1);
            }
        }
        count += 1;
    }
    (label, count as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring_is_simple;
    use std::path::Path;

    /// The saddle closing as first written (every block's four pixels read afresh): the
    /// reference for the one that carries the left column over.
    fn close_saddles_reference(solid: &mut [bool], w: usize, h: usize) -> Vec<bool> {
        let mut closed = vec![false; solid.len()];
        let mut changed = true;
        while changed {
            changed = false;
            for r in 0..h.saturating_sub(1) {
                for c in 0..w.saturating_sub(1) {
                    let (tl, tr) = (r * w + c, r * w + c + 1);
                    let (bl, br) = (tl + w, tr + w);
                    let fill = if solid[tl] && solid[br] && !solid[tr] && !solid[bl] {
                        Some(tr)
                    } else if solid[tr] && solid[bl] && !solid[tl] && !solid[br] {
                        Some(tl)
                    } else {
                        None
                    };
                    if let Some(i) = fill {
                        solid[i] = true;
                        closed[i] = true;
                        changed = true;
                    }
                }
            }
        }
        closed
    }

    #[test]
    fn saddles_close_as_the_reference_closes_them() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let mut fills = 0;
        for (w, h) in [
            (0, 4),
            (4, 0),
            (1, 5),
            (5, 1),
            (2, 2),
            (17, 13),
            (64, 40),
            (130, 9),
        ] {
            for density in [0.2, 0.5, 0.8] {
                let grid: Vec<bool> = (0..w * h).map(|_| rng.random_bool(density)).collect();
                let (mut fast, mut slow) = (grid.clone(), grid);
                let closed = close_saddles(&mut fast, w, h);
                assert_eq!(
                    closed,
                    close_saddles_reference(&mut slow, w, h),
                    "{w} × {h}"
                );
                assert_eq!(fast, slow, "{w} × {h}");
                fills += closed.iter().filter(|&&c| c).count();
            }
        }
        // Random grids are full of diagonal pairs: the comparison saw fills.
        assert!(fills > 100, "{fills}");
    }

    /// A map from rows of `#` (obstacle) and `.` (free), resolution 1.
    pub(crate) fn ascii_map(rows: &[&str]) -> OccupancyMap {
        let h = rows.len();
        let w = rows[0].len();
        let occ = rows
            .iter()
            .flat_map(|r| r.chars().map(|ch| ch == '#'))
            .collect();
        OccupancyMap::new(Path::new("ascii"), w, h, 1.0, Point::ZERO, occ).unwrap()
    }

    #[test]
    fn single_pixel_is_a_unit_square() {
        let m = ascii_map(&["...", ".#.", "..."]);
        let obs = trace_contours(&m);
        assert_eq!(obs.len(), 1);
        let o = &obs[0];
        assert_eq!(o.outer.len(), 4);
        assert_eq!(signed_area(&o.outer), 1.0);
        assert!(o.outer.contains(&Point::new(1.0, 1.0)));
        assert!(o.outer.contains(&Point::new(2.0, 2.0)));
        assert_eq!((o.pixels, o.area), (1, 1.0));
    }

    #[test]
    fn ring_obstacle_has_a_clockwise_hole() {
        let m = ascii_map(&["#####", "#...#", "#...#", "#####"]);
        let obs = trace_contours(&m);
        assert_eq!(obs.len(), 1);
        assert_eq!(obs[0].holes.len(), 1);
        assert!(signed_area(&obs[0].holes[0]) < 0.0);
        let area = signed_area(&obs[0].outer) + signed_area(&obs[0].holes[0]);
        assert_eq!(area, obs[0].area);
        assert_eq!(obs[0].pixels, 14);
    }

    #[test]
    fn diagonal_touch_is_closed_into_one_simple_ring() {
        let m = ascii_map(&["#..", ".#.", "..#"]);
        let obs = trace_contours(&m);
        assert_eq!(obs.len(), 1);
        assert_eq!(obs[0].pixels, 3);
        assert_eq!(obs[0].closed_saddles, 2);
        assert!(ring_is_simple(&obs[0].outer, 1e-9));
    }

    #[test]
    fn border_obstacles_are_traced_on_the_border() {
        let m = ascii_map(&["##..", "##..", "...."]);
        let obs = trace_contours(&m);
        assert_eq!(obs.len(), 1);
        assert!(obs[0].outer.contains(&Point::new(0.0, 3.0)));
        assert_eq!(signed_area(&obs[0].outer), 4.0);
    }

    #[test]
    fn obstacles_are_sorted_largest_first() {
        let m = ascii_map(&["#.....", "......", "...###", "...###"]);
        let obs = trace_contours(&m);
        assert_eq!(obs.len(), 2);
        assert_eq!(obs[0].pixels, 6);
        assert_eq!(obs[1].pixels, 1);
    }
}
