//! Tightening (issue 13 item 3): the method's path, collision-free in the true model but
//! planned in the more conservative mDP configuration space, made taut against the true model
//! in (essentially) the same homotopy class.
//!
//! The search is the enclosing approximation's bitangent graph of the exact reference
//! ([`super::bitangent`]) at its first level, with bends restricted to the corners within a
//! tube of half-width w around the input path: the result bends only where the input path
//! runs close by, so it follows the sleeve the input crosses (a segment between two tube
//! corners could still pass an obstacle smaller than the tube on its other side; that only
//! shortens it). Every segment is checked against the true model like the reference's upper
//! path, so the result is collision-free; when the tube holds no path, it is widened (×2, a
//! few times); the result is never longer than the input (else the input is returned).

use super::ExactReference;
use super::bitangent;
use crate::geometry::{Point, distance_point_segment, floor_index, polyline_length};

/// A taut path from the input's start to its goal, collision-free in the true model.
#[derive(Debug, Clone, PartialEq)]
pub struct Tightened {
    pub points: Vec<Point>,
    /// The length of `points`, m (≤ the input's).
    pub length_m: f64,
}

/// First tube half-width, in robot radii, and how often it is doubled.
const TUBE_RADII: f64 = 4.0;
const WIDENINGS: usize = 2;

/// The corners of the enclosing approximation (first level) bucketed on a uniform grid, for
/// "which corners lie within w of this segment".
#[derive(Debug, Clone)]
pub(crate) struct NodeGrid {
    min: Point,
    size: f64,
    nx: usize,
    ny: usize,
    /// Cell c's points are `entries[offsets[c]..offsets[c + 1]]`, ascending (packed: up to
    /// 4096² cells, and a `Vec` each cost more than the points).
    offsets: Vec<u32>,
    entries: Vec<u32>,
}

impl NodeGrid {
    pub(crate) fn new(points: &[Point], min: Point, max: Point, size: f64) -> Self {
        let nx = (((max.x - min.x) / size).ceil() as usize).clamp(1, 4096);
        let ny = (((max.y - min.y) / size).ceil() as usize).clamp(1, 4096);
        let mut g = Self {
            min,
            size,
            nx,
            ny,
            offsets: vec![0; nx * ny + 1],
            entries: vec![0; points.len()],
        };
        let id = |k: usize| u32::try_from(k).expect("over 2^32 tube nodes");
        let cells: Vec<u32> = points
            .iter()
            .map(|&p| {
                let (c, r) = g.cell(p);
                id(r * nx + c)
            })
            .collect();
        for &c in &cells {
            g.offsets[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            g.offsets[c + 1] += g.offsets[c];
        }
        let mut fill = g.offsets.clone();
        for (k, &c) in cells.iter().enumerate() {
            g.entries[fill[c as usize] as usize] = id(k);
            fill[c as usize] += 1;
        }
        g
    }

    fn cell(&self, p: Point) -> (usize, usize) {
        let q = (p - self.min) / self.size;
        (floor_index(q.x, self.nx), floor_index(q.y, self.ny))
    }

    /// Marks in `mask` (and lists in `out`) the points within `w` of the segment a → b.
    fn mark_near(
        &self,
        points: &[Point],
        a: Point,
        b: Point,
        w: f64,
        mask: &mut [bool],
        out: &mut Vec<usize>,
    ) {
        let (c0, r0) = self.cell(a.min(b) - Point::splat(w));
        let (c1, r1) = self.cell(a.max(b) + Point::splat(w));
        for r in r0..=r1 {
            for c in c0..=c1 {
                let cell = r * self.nx + c;
                let range = self.offsets[cell] as usize..self.offsets[cell + 1] as usize;
                for &k in &self.entries[range] {
                    let k = k as usize;
                    if !mask[k] && distance_point_segment(points[k], a, b) <= w {
                        mask[k] = true;
                        out.push(k);
                    }
                }
            }
        }
    }
}

/// The taut version of `path` (start to goal, collision-free for the reference's robot in the
/// true model); `None` for fewer than two points or non-finite ones. Never longer than `path`:
/// when no shorter path is found in the tube, `path` itself is returned.
pub fn tighten(reference: &ExactReference, path: &[Point]) -> Option<Tightened> {
    if path.len() < 2 || path.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let input = polyline_length(path);
    let (start, goal) = (path[0], path[path.len() - 1]);
    let nodes = reference.tube_nodes();
    let grid = reference.tube_grid();
    let mut mask = vec![false; nodes.len()];
    let mut subset = Vec::new();
    let mut w = TUBE_RADII * reference.robot_radius();
    let mut best: Option<Tightened> = None;
    for _ in 0..=WIDENINGS {
        for seg in path.windows(2) {
            grid.mark_near(&nodes.points, seg[0], seg[1], w, &mut mask, &mut subset);
        }
        if let Some(found) = bitangent::shortest_path_among(
            reference.obstacles(),
            nodes,
            start,
            goal,
            &subset,
            &mask,
        ) {
            best = Some(Tightened {
                length_m: found.length,
                points: found.points,
            });
            break;
        }
        w *= 2.0;
    }
    match best {
        Some(t) if t.length_m <= input => Some(t),
        _ => Some(Tightened {
            points: path.to_vec(),
            length_m: input,
        }),
    }
}
