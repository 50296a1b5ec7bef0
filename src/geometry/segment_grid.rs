//! A uniform grid of segments: the spatial index for "which edges may meet this segment"
//! (visibility, free drops to the walls). Cells are walked along the query segment (Amanatides
//! & Woo 1987), so a short query costs a few cells whatever the map size.

use super::{Point, Rect};

/// Segments bucketed by the grid cells their bounding boxes overlap. The buckets are packed
/// (one offset per cell, one `u32` per entry): a noisy 8000 × 8000 px map has millions of
/// boundary edges, and a `Vec` per cell cost more than the segments themselves.
#[derive(Debug, Clone)]
pub struct SegmentGrid {
    pub segments: Vec<(Point, Point)>,
    min: Point,
    size: f64,
    nx: usize,
    ny: usize,
    /// Cell c's segments are `entries[offsets[c]..offsets[c + 1]]`, in increasing order.
    offsets: Vec<u32>,
    entries: Vec<u32>,
}

impl SegmentGrid {
    /// Indexes `segments` over `area` with about two segments' spacing per cell.
    pub fn new(segments: Vec<(Point, Point)>, area: &Rect) -> Self {
        let mut g = Self::buckets_only(segments.len(), |k| segments[k], area);
        g.segments = segments;
        g
    }

    /// The grid of `n` segments, segment k being `segment(k)` (asked twice: to count, then to
    /// fill), without keeping them: `segments` is empty, for a caller that looks up its own
    /// data by index (no copy of millions of edges or boxes, even for a moment).
    pub fn buckets_only(n: usize, segment: impl Fn(usize) -> (Point, Point), area: &Rect) -> Self {
        let size = ((area.area() / n.max(1) as f64).sqrt() * 2.0).max(1e-3);
        let nx = ((area.width() / size).ceil() as usize).clamp(1, 4096);
        let ny = ((area.height() / size).ceil() as usize).clamp(1, 4096);
        let mut g = Self {
            segments: Vec::new(),
            min: area.min,
            size,
            nx,
            ny,
            offsets: vec![0; nx * ny + 1],
            entries: Vec::new(),
        };
        // Counted, then filled: the cells of segment k are its box's.
        let cells_of = |g: &Self, (a, b): (Point, Point)| {
            let ((c0, r0), (c1, r1)) = (g.cell(a.min(b)), g.cell(a.max(b)));
            (r0..=r1).flat_map(move |r| (c0..=c1).map(move |c| r * nx + c))
        };
        let id = |k: usize| u32::try_from(k).expect("over 2^32 segments in a grid");
        let mut count = vec![0u32; nx * ny];
        for k in 0..n {
            for cell in cells_of(&g, segment(k)) {
                count[cell] += 1;
            }
        }
        let mut total = 0u32;
        for (cell, n) in count.iter().enumerate() {
            g.offsets[cell] = total;
            total = total.checked_add(*n).expect("over 2^32 grid entries");
        }
        g.offsets[nx * ny] = total;
        drop(count);
        let mut fill: Vec<u32> = g.offsets[..nx * ny].to_vec();
        g.entries = vec![0; total as usize];
        for k in 0..n {
            for cell in cells_of(&g, segment(k)) {
                g.entries[fill[cell] as usize] = id(k);
                fill[cell] += 1;
            }
        }
        g
    }

    /// The segments bucketed in cell `cell` (row-major), in increasing order.
    fn bucket(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let (lo, hi) = (self.offsets[cell] as usize, self.offsets[cell + 1] as usize);
        self.entries[lo..hi].iter().map(|&k| k as usize)
    }

    fn cell(&self, p: Point) -> (usize, usize) {
        let q = (p - self.min) / self.size;
        (
            super::floor_index(q.x, self.nx),
            super::floor_index(q.y, self.ny),
        )
    }

    /// Calls `visit(k)` for the segments in the cells the segment `a → b` passes through, in
    /// order from `a`, until `visit` returns true (then returns true). A segment may be visited
    /// more than once.
    pub fn any_near(&self, a: Point, b: Point, mut visit: impl FnMut(usize) -> bool) -> bool {
        let (mut c, mut r) = self.cell(a);
        let (c1, r1) = self.cell(b);
        let d = b - a;
        let step_x: isize = if d.x > 0.0 { 1 } else { -1 };
        let step_y: isize = if d.y > 0.0 { 1 } else { -1 };
        let q = (a - self.min) / self.size;
        let next_boundary = |pos: f64, cell: usize, step: isize| {
            if step > 0 {
                (cell + 1) as f64 - pos
            } else {
                pos - cell as f64
            }
        };
        let dx = d.x.abs() / self.size;
        let dy = d.y.abs() / self.size;
        let mut t_max_x = if dx > 0.0 {
            next_boundary(q.x, c, step_x) / dx
        } else {
            f64::INFINITY
        };
        let mut t_max_y = if dy > 0.0 {
            next_boundary(q.y, r, step_y) / dy
        } else {
            f64::INFINITY
        };
        let t_dx = if dx > 0.0 { 1.0 / dx } else { f64::INFINITY };
        let t_dy = if dy > 0.0 { 1.0 / dy } else { f64::INFINITY };
        for _ in 0..(self.nx + self.ny + 2) {
            if self.bucket(r * self.nx + c).any(&mut visit) {
                return true;
            }
            if (c, r) == (c1, r1) {
                return false;
            }
            if t_max_x < t_max_y {
                let nc = c as isize + step_x;
                if nc < 0 || nc >= self.nx as isize {
                    return false;
                }
                c = nc as usize;
                t_max_x += t_dx;
            } else {
                let nr = r as isize + step_y;
                if nr < 0 || nr >= self.ny as isize {
                    return false;
                }
                r = nr as usize;
                t_max_y += t_dy;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walks_the_cells_along_a_segment() {
        let area = Rect::new(Point::ZERO, Point::new(100.0, 100.0));
        let segs: Vec<(Point, Point)> = (0..100)
            .map(|k| {
                let x = (k % 10) as f64 * 10.0 + 5.0;
                let y = (k / 10) as f64 * 10.0 + 5.0;
                (Point::new(x - 1.0, y), Point::new(x + 1.0, y))
            })
            .collect();
        let g = SegmentGrid::new(segs, &area);
        // Every segment found by a brute-force test is visited by the walk.
        for (a, b) in [
            (Point::new(0.5, 0.5), Point::new(99.5, 99.5)),
            (Point::new(99.0, 3.0), Point::new(2.0, 97.0)),
            (Point::new(5.0, 0.0), Point::new(5.0, 100.0)),
        ] {
            let mut seen = std::collections::HashSet::new();
            g.any_near(a, b, |k| {
                seen.insert(k);
                false
            });
            for (k, &(c, d)) in g.segments.iter().enumerate() {
                if crate::geometry::segment_intersection(a, b, c, d, 1e-9).is_some() {
                    assert!(seen.contains(&k), "missed segment {k}");
                }
            }
        }
    }

    #[test]
    fn buckets_only_visits_what_the_full_grid_visits_in_the_same_order() {
        let area = Rect::new(Point::ZERO, Point::new(50.0, 30.0));
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut next = || rng.random::<f64>();
        let segs: Vec<(Point, Point)> = (0..500)
            .map(|_| {
                let a = Point::new(next() * 50.0, next() * 30.0);
                (a, a + Point::new(next() * 6.0 - 3.0, next() * 6.0 - 3.0))
            })
            .collect();
        let full = SegmentGrid::new(segs.clone(), &area);
        let bare = SegmentGrid::buckets_only(segs.len(), |k| segs[k], &area);
        assert!(bare.segments.is_empty() && full.segments == segs);
        let mut total = 0;
        for _ in 0..200 {
            let (a, b) = (
                Point::new(next() * 50.0, next() * 30.0),
                Point::new(next() * 50.0, next() * 30.0),
            );
            let visits = |g: &SegmentGrid| {
                let mut seen = Vec::new();
                g.any_near(a, b, |k| {
                    seen.push(k);
                    false
                });
                seen
            };
            let seen = visits(&full);
            total += seen.len();
            assert_eq!(seen, visits(&bare));
        }
        assert!(total > 1000, "{total}");
    }
}
