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
//!
//! The work follows the map's structure, not its pixel count: saddles are closed on the bit
//! rows a word at a time, obstacles and the free regions they enclose are labelled as row runs
//! (union-find), and each ring is walked once from its first corner. With saddles closed, every
//! ring separates one obstacle from one free region, so the rings are exactly: each obstacle's
//! outer ring, starting at the top-left corner of its first pixel (row-major), and one hole ring
//! per enclosed free region, starting at the top-left corner of that region's first pixel.

use super::{Occupancy, OccupancyMap};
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

/// Directions of boundary edges between pixel corners, counter-clockwise in the world (y up;
/// image rows grow downwards): a left turn is `+ 1`, a right turn `+ 3` (mod 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dir {
    East,
    North,
    West,
    South,
}

impl Dir {
    const ALL: [Dir; 4] = [Dir::East, Dir::North, Dir::West, Dir::South];

    fn turned(self, quarter_turns_left: usize) -> Dir {
        Dir::ALL[(self as usize + quarter_turns_left) % 4]
    }
}

/// Where a ring starts: corner (`x`, `y`) (column line, row line), its first edge, and the
/// obstacle on the edge's left.
struct RingStart {
    x: usize,
    y: usize,
    dir: Dir,
    obstacle: usize,
}

/// Traces every obstacle of `map`, largest area first (the order `--obstacle K` uses).
pub fn trace_contours(map: &OccupancyMap) -> Vec<TracedObstacle> {
    trace(map.occupancy(), map.resolution(), |x, y| map.corner(x, y))
}

/// [`trace_contours`] on bare bits of any size, with corner (column line `x`, row line `y`) at
/// `corner(x, y)` in the world.
fn trace(
    occupancy: &Occupancy,
    resolution: f64,
    corner: impl Fn(usize, usize) -> Point,
) -> Vec<TracedObstacle> {
    let mut solid = occupancy.clone();
    close_saddles(&mut solid);
    let regions = Regions::new(&solid);

    // Obstacles are numbered in the order of their first runs; a region's root is its first
    // run, so the root is labelled before any other run of the region.
    let mut label = vec![usize::MAX; regions.runs.len()];
    let mut size = Vec::new();
    let mut starts = Vec::new();
    for (y, runs) in regions.rows().enumerate() {
        for i in runs {
            let (run, root) = (regions.runs[i], regions.root[i] as usize);
            if run.solid {
                if root == i {
                    label[i] = size.len();
                    starts.push(RingStart {
                        x: run.start as usize,
                        y,
                        dir: Dir::South,
                        obstacle: size.len(),
                    });
                    size.push(0);
                } else {
                    label[i] = label[root];
                }
                size[label[i]] += (run.end - run.start) as usize;
            } else if root == i && !regions.open[i] {
                // An enclosed free region: the pixel above its first one is the obstacle
                // around it (y > 0, or the region would touch the border).
                let above = regions.run_at(y - 1, run.start as usize);
                starts.push(RingStart {
                    x: run.start as usize,
                    y,
                    dir: Dir::East,
                    obstacle: label[above],
                });
            }
        }
    }

    // The pixels closing saddles: solid now, free in the map.
    let mut filled = vec![0usize; size.len()];
    for y in 0..solid.height() {
        let now = solid.row_words(y);
        for (k, (&now, &was)) in now.iter().zip(occupancy.row_words(y)).enumerate() {
            let mut closed = now & !was;
            while closed != 0 {
                let x = k * 64 + closed.trailing_zeros() as usize;
                filled[label[regions.run_at(y, x)]] += 1;
                closed &= closed - 1;
            }
        }
    }

    let mut outers: Vec<Option<Vec<Point>>> = vec![None; size.len()];
    let mut holes: Vec<Vec<Vec<Point>>> = vec![Vec::new(); size.len()];
    for start in starts {
        let ring = follow_ring(&solid, &start, &corner);
        if signed_area(&ring) > 0.0 {
            outers[start.obstacle] = Some(ring);
        } else {
            holes[start.obstacle].push(ring);
        }
    }

    let res2 = resolution * resolution;
    let mut obstacles: Vec<TracedObstacle> = outers
        .into_iter()
        .zip(holes)
        .zip(size.into_iter().zip(filled))
        .filter_map(|((outer, holes), (size, filled))| {
            let outer = outer?;
            Some(TracedObstacle {
                outer,
                holes,
                area: size as f64 * res2,
                pixels: size - filled,
                closed_saddles: filled,
            })
        })
        .collect();
    sort_largest_first(&mut obstacles);
    obstacles
}

/// The order of [`trace_contours`]: largest area first, ties by the first outer corner.
fn sort_largest_first(obstacles: &mut [TracedObstacle]) {
    obstacles.sort_by(|a, b| {
        b.area
            .total_cmp(&a.area)
            .then(a.outer[0].x.total_cmp(&b.outer[0].x))
            .then(a.outer[0].y.total_cmp(&b.outer[0].y))
    });
}

/// Walks the boundary ring from `start` with the obstacle on its left and returns the corners
/// where it turns, in world coordinates, beginning at the start corner if it is one.
///
/// At each corner only the two pixels ahead decide: the left one free turns left, the right one
/// solid turns right, otherwise the ring goes straight (closed saddles rule out the fourth case).
fn follow_ring(
    solid: &Occupancy,
    start: &RingStart,
    corner: impl Fn(usize, usize) -> Point,
) -> Vec<Point> {
    let (w, h) = (solid.width(), solid.height());
    // Pixels outside the image are free; −1 wraps to usize::MAX, which is outside too.
    let at = |r: usize, c: usize| r < h && c < w && solid.get(r, c);
    let mut points = Vec::new();
    let (mut x, mut y, mut dir) = (start.x, start.y, start.dir);
    loop {
        let incoming = dir;
        // Step along the edge, then look at the two pixels ahead of the new corner.
        let (left, right) = match dir {
            Dir::East => {
                x += 1;
                (at(y.wrapping_sub(1), x), at(y, x))
            }
            Dir::North => {
                y -= 1;
                (
                    at(y.wrapping_sub(1), x.wrapping_sub(1)),
                    at(y.wrapping_sub(1), x),
                )
            }
            Dir::West => {
                x -= 1;
                (
                    at(y, x.wrapping_sub(1)),
                    at(y.wrapping_sub(1), x.wrapping_sub(1)),
                )
            }
            Dir::South => {
                y += 1;
                (at(y, x), at(y, x.wrapping_sub(1)))
            }
        };
        dir = match (left, right) {
            (false, _) => incoming.turned(1),
            (true, false) => incoming,
            (true, true) => incoming.turned(3),
        };
        if (x, y) == (start.x, start.y) {
            if start.dir != incoming {
                points.insert(0, corner(x, y));
            }
            return points;
        }
        if dir != incoming {
            points.push(corner(x, y));
        }
    }
}

/// Closes every 2×2 block whose occupied pixels touch only diagonally by marking one of its free
/// pixels as solid; repeats until no such block is left.
///
/// A block's fill lands in its top row and depends on its two rows only, so one sweep down the
/// rows fills row r from rows r and r + 1 as the sweep before left them, a word at a time. A
/// later sweep needs to look only at the rows above the rows that just changed (a row's own
/// fills never make it a new saddle with the row below).
fn close_saddles(solid: &mut Occupancy) {
    let mut todo: Vec<usize> = (0..solid.height().saturating_sub(1)).collect();
    let mut fill = Vec::new();
    while !todo.is_empty() {
        let mut changed = Vec::new();
        for &r in &todo {
            saddle_fills(solid.row_words(r), solid.row_words(r + 1), &mut fill);
            if fill.iter().any(|&f| f != 0) {
                for (k, &f) in fill.iter().enumerate() {
                    solid.or_word(r, k, f);
                }
                changed.push(r);
            }
        }
        todo = changed
            .into_iter()
            .filter_map(|r| r.checked_sub(1))
            .collect();
    }
}

/// The pixels of row `top` that close a saddle of a block over rows `top` and `bottom`: free,
/// above an occupied pixel, and beside a pixel occupied in `top` but free in `bottom`.
fn saddle_fills(top: &[u64], bottom: &[u64], fill: &mut Vec<u64>) {
    fill.clear();
    // Bit c of `diag[k]`: pixel 64k + c is occupied on top and free below.
    let diag = |k: usize| top[k] & !bottom[k];
    for k in 0..top.len() {
        let d = diag(k);
        let before = if k > 0 { diag(k - 1) >> 63 } else { 0 };
        let after = if k + 1 < top.len() {
            diag(k + 1) << 63
        } else {
            0
        };
        let beside = d << 1 | before | d >> 1 | after;
        fill.push(bottom[k] & !top[k] & beside);
    }
}

/// One row's maximal stretch of equal pixels, columns `start..end`.
#[derive(Debug, Clone, Copy)]
struct Run {
    start: u32,
    end: u32,
    solid: bool,
}

/// The runs of every row (row-major; each row's runs cover it) joined into 4-connected regions
/// of equal pixels.
struct Regions {
    runs: Vec<Run>,
    /// Row r's runs are `runs[row_start[r]..row_start[r + 1]]`.
    row_start: Vec<usize>,
    /// Each run's region, named by its first run (so regions come in the order of their first
    /// pixels, row-major).
    root: Vec<u32>,
    /// For a free region's root: whether it touches the image border (is not enclosed).
    open: Vec<bool>,
}

impl Regions {
    fn new(solid: &Occupancy) -> Self {
        let (w, h) = (solid.width(), solid.height());
        let mut runs = Vec::new();
        let mut row_start = vec![0];
        // Union-find parents, each at most its run's own index (a set's root is its smallest
        // run), so after the joins one forward pass turns every parent into the root.
        let mut root: Vec<u32> = Vec::new();
        let mut open = Vec::new();
        for r in 0..h {
            let first = runs.len();
            push_row_runs(solid.row_words(r), w, &mut runs);
            for run in &runs[first..] {
                root.push(root.len() as u32);
                open.push(
                    !run.solid && (r == 0 || r + 1 == h || run.start == 0 || run.end as usize == w),
                );
            }
            if r > 0 {
                // Runs of the two rows that share a column and a value are 4-connected.
                let (mut i, mut j) = (row_start[r - 1], first);
                while i < first && j < runs.len() {
                    if runs[i].solid == runs[j].solid {
                        join(&mut root, &mut open, i, j);
                    }
                    let (a, b) = (runs[i].end, runs[j].end);
                    i += usize::from(a <= b);
                    j += usize::from(b <= a);
                }
            }
            row_start.push(runs.len());
        }
        for i in 0..root.len() {
            root[i] = root[root[i] as usize];
        }
        Self {
            runs,
            row_start,
            root,
            open,
        }
    }

    /// Each row's run indices.
    fn rows(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.row_start.windows(2).map(|s| s[0]..s[1])
    }

    /// The run of row `r` holding column `c`.
    fn run_at(&self, r: usize, c: usize) -> usize {
        let (lo, hi) = (self.row_start[r], self.row_start[r + 1]);
        lo + self.runs[lo..hi].partition_point(|run| run.end as usize <= c)
    }
}

/// The root of run `i`'s set (halving the path on the way).
fn find(parent: &mut [u32], mut i: usize) -> usize {
    while parent[i] as usize != i {
        parent[i] = parent[parent[i] as usize];
        i = parent[i] as usize;
    }
    i
}

/// Joins the sets of runs `a` and `b` under the smaller root, which inherits whether the other
/// touched the border.
fn join(parent: &mut [u32], open: &mut [bool], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    let (lo, hi) = (ra.min(rb), ra.max(rb));
    if lo != hi {
        parent[hi] = lo as u32;
        open[lo] |= open[hi];
    }
}

/// Appends the runs of one row (`line`, its words; `width` pixels) to `runs`.
fn push_row_runs(line: &[u64], width: usize, runs: &mut Vec<Run>) {
    let Some(&first) = line.first() else {
        return;
    };
    let mut run = Run {
        start: 0,
        end: 0,
        solid: first & 1 == 1,
    };
    // The pixel before each word's first (for the first word: pixel 0 itself, so no change).
    let mut carry = first & 1;
    for (k, &word) in line.iter().enumerate() {
        // Bit c: pixel 64k + c differs from the pixel before it.
        let mut change = word ^ (word << 1 | carry);
        carry = word >> 63;
        if k + 1 == line.len() && !width.is_multiple_of(64) {
            change &= (1 << (width % 64)) - 1;
        }
        while change != 0 {
            run.end = (k * 64) as u32 + change.trailing_zeros();
            runs.push(run);
            run = Run {
                start: run.end,
                end: 0,
                solid: !run.solid,
            };
            change &= change - 1;
        }
    }
    run.end = width as u32;
    runs.push(run);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring_is_simple;
    use rand::{Rng, SeedableRng};
    use std::path::Path;

    /// The tracer as first written, pixel by pixel on booleans: the reference for the one on
    /// bits and runs. Saddles closed block by block, components flood-filled, every boundary
    /// edge marked on a corner grid, and rings followed from a scan of that grid.
    mod reference {
        use super::super::TracedObstacle;
        use crate::geometry::{Point, signed_area};
        use crate::map::Occupancy;

        const EAST: u8 = 1;
        const NORTH: u8 = 2;
        const WEST: u8 = 3;
        const SOUTH: u8 = 4;
        const NO_LABEL: u32 = u32::MAX;

        pub fn trace(
            occupancy: &Occupancy,
            resolution: f64,
            corner: impl Fn(usize, usize) -> Point,
        ) -> Vec<TracedObstacle> {
            let (w, h) = (occupancy.width(), occupancy.height());
            let mut solid = occupancy.to_vec();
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
                let (pr, pc) = match out[start] {
                    EAST => (sy - 1, sx),
                    NORTH => (sy - 1, sx - 1),
                    WEST => (sy, sx - 1),
                    _ => (sy, sx),
                };
                let obstacle = label[pr * w + pc] as usize;
                let ring = follow_ring(&mut out, cw, start, &corner);
                if signed_area(&ring) > 0.0 {
                    outers[obstacle] = Some(ring);
                } else {
                    holes[obstacle].push(ring);
                }
            }

            let res2 = resolution * resolution;
            let mut obstacles: Vec<TracedObstacle> = outers
                .into_iter()
                .zip(holes)
                .enumerate()
                .filter_map(|(k, (outer, holes))| {
                    Some(TracedObstacle {
                        outer: outer?,
                        holes,
                        area: (original[k] + filled[k]) as f64 * res2,
                        pixels: original[k],
                        closed_saddles: filled[k],
                    })
                })
                .collect();
            super::super::sort_largest_first(&mut obstacles);
            obstacles
        }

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
                assert!(dir != 0, "boundary ring broken at corner {cur}");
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

        /// Every block's four pixels read afresh, sweeps repeated until nothing changes.
        pub fn close_saddles(solid: &mut [bool], w: usize, h: usize) -> Vec<bool> {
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
    }

    /// Map sizes for the comparisons: empty, one row or column, widths around multiples of 64.
    const SIZES: [(usize, usize); 16] = [
        (0, 4),
        (4, 0),
        (1, 1),
        (1, 37),
        (37, 1),
        (130, 1),
        (2, 2),
        (3, 3),
        (17, 13),
        (63, 20),
        (64, 40),
        (65, 33),
        (127, 9),
        (128, 17),
        (130, 9),
        (200, 150),
    ];

    #[test]
    fn saddles_close_as_the_reference_closes_them() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let mut fills = 0;
        for (w, h) in SIZES {
            for density in [0.2, 0.5, 0.8] {
                let grid: Vec<bool> = (0..w * h).map(|_| rng.random_bool(density)).collect();
                let mut bits = Occupancy::from_bools(w, h, &grid);
                close_saddles(&mut bits);
                let mut want = grid.clone();
                let closed = reference::close_saddles(&mut want, w, h);
                assert_eq!(bits.to_vec(), want, "{w} × {h}");
                fills += closed.iter().filter(|&&c| c).count();
            }
        }
        // Random grids are full of diagonal pairs: the comparison saw fills.
        assert!(fills > 100, "{fills}");
    }

    /// A `w × h` map of free pixels with `rects` random rectangles (some reaching past the
    /// border) alternately filled and cleared, so obstacles nest in holes of obstacles.
    fn nested_rects(w: usize, h: usize, rects: usize, rng: &mut impl Rng) -> Vec<bool> {
        let mut grid = vec![false; w * h];
        for k in 0..rects {
            let (x0, y0) = (rng.random_range(0..w + 2), rng.random_range(0..h + 2));
            let (x1, y1) = (
                (x0 + rng.random_range(0..w / 2 + 2)).min(w + 1),
                (y0 + rng.random_range(0..h / 2 + 2)).min(h + 1),
            );
            for y in y0.saturating_sub(1)..y1.saturating_sub(1).min(h) {
                for x in x0.saturating_sub(1)..x1.saturating_sub(1).min(w) {
                    grid[y * w + x] = k % 3 != 2;
                }
            }
        }
        grid
    }

    #[test]
    fn the_tracer_matches_the_pixel_by_pixel_reference() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (mut obstacles, mut holes, mut saddles) = (0, 0, 0);
        for (w, h) in SIZES {
            let mut grids: Vec<Vec<bool>> = [0.004, 0.05, 0.3, 0.5, 0.7, 0.97, 1.0]
                .iter()
                .map(|&p| (0..w * h).map(|_| rng.random_bool(p)).collect())
                .collect();
            for rects in [1, 4, 12, 40] {
                grids.push(nested_rects(w, h, rects, &mut rng));
            }
            for (g, grid) in grids.into_iter().enumerate() {
                let bits = Occupancy::from_bools(w, h, &grid);
                // Corners as `OccupancyMap::corner` places them, from an off-grid origin.
                let res = 0.05;
                let corner = |x: usize, y: usize| {
                    Point::new(-3.7 + x as f64 * res, 12.1 + (h - y) as f64 * res)
                };
                let got = trace(&bits, res, corner);
                assert_eq!(
                    got,
                    reference::trace(&bits, res, corner),
                    "{w} × {h}, grid {g}"
                );
                obstacles += got.len();
                holes += got.iter().map(|o| o.holes.len()).sum::<usize>();
                saddles += got.iter().map(|o| o.closed_saddles).sum::<usize>();
            }
        }
        // The maps had obstacles with holes and saddles to close.
        assert!(
            obstacles > 1000 && holes > 100 && saddles > 1000,
            "{obstacles} {holes} {saddles}"
        );
    }

    #[test]
    fn the_tracer_matches_the_reference_on_repository_and_synthetic_maps() {
        use crate::map::{LoadOptions, Scenario, speckle};
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut maps: Vec<OccupancyMap> = [
            "maps/scenario1.toml",
            "maps/ros/willow.toml",
            "maps/movingai/Berlin_0_256.toml",
        ]
        .iter()
        .map(|p| {
            let scenario = Scenario::load(&root.join(p)).unwrap();
            scenario.load_map(&LoadOptions::default()).unwrap()
        })
        .collect();
        maps.push(speckle::speckle(300, 0.05, 0.004, 1));
        maps.push(speckle::block_pattern(333, 200, 0.1));
        maps.push(speckle::blobs(400, 300, 0.05, 60, 3));
        for map in &maps {
            let want = reference::trace(map.occupancy(), map.resolution(), |x, y| map.corner(x, y));
            assert_eq!(trace_contours(map), want, "{}", map.width());
        }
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
