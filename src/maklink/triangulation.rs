//! Constrained Delaunay triangulation of the free space (crate `spade`): its edges are the
//! candidate free lines. Every edge of a constrained triangulation is free by construction — it
//! crosses no constraint (obstacle or wall edge) — and no two edges cross, so the lines chosen
//! from it need no free-ness or crossing tests at all.
//!
//! Besides the polygon vertices, the foot of every obstacle vertex's perpendicular on each wall
//! is inserted into the wall edges it falls on, so perpendicular drops to the walls (the
//! paper's second kind of Maklink line, §2) are available as candidates.

use rayon::prelude::*;
use spade::handles::{FixedFaceHandle, InnerTag};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::MaklinkParams;
use crate::geometry::{Point, Polygon, Rect, SegmentGrid};

/// A triangle mesh of the free space.
#[derive(Debug, Clone)]
pub struct FreeMesh {
    pub points: Vec<Point>,
    /// Counter-clockwise vertex indices of the free triangles (u32: a noisy 8000² map has
    /// millions, and the mesh is the peak of the decomposition's memory).
    triangles: Vec<[u32; 3]>,
    /// Across edge k (from vertex k to k+1): the neighbouring free triangle, or
    /// [`FreeMesh::NONE`] on the free-space boundary.
    neighbours: Vec<[u32; 3]>,
}

impl FreeMesh {
    /// No neighbour: the edge is on the free-space boundary.
    const NONE: u32 = u32::MAX;

    /// The number of free triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Triangle `t`'s vertex indices, counter-clockwise.
    pub fn triangle(&self, t: usize) -> [usize; 3] {
        self.triangles[t].map(|v| v as usize)
    }

    /// The free triangle across edge k (from vertex k to k + 1) of triangle `t`, if the edge
    /// is not on the free-space boundary.
    pub fn neighbour(&self, t: usize, k: usize) -> Option<usize> {
        let u = self.neighbours[t][k];
        (u != Self::NONE).then_some(u as usize)
    }
}

/// Why the free space could not be triangulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TriangulationError {
    #[error("cannot triangulate the free space: {0}")]
    Insertion(String),
}

fn too_many(i: usize) -> TriangulationError {
    TriangulationError::Insertion(format!(
        "{i} triangles or vertices: more than a 32-bit index holds"
    ))
}

/// Triangulates the free components inside `workspace`.
pub fn triangulate(free: &[Polygon], workspace: &Rect) -> Result<FreeMesh, TriangulationError> {
    triangulate_with(free, workspace, &MaklinkParams::default())
}

/// [`triangulate`] with the tolerances given (`params.wall`, `params.drop_touch`).
pub fn triangulate_with(
    free: &[Polygon],
    workspace: &Rect,
    params: &MaklinkParams,
) -> Result<FreeMesh, TriangulationError> {
    let feet = wall_feet(free, workspace, params);
    // The rings with their wall feet, one after another in one array (`ends[k]` is where
    // ring k ends): not a vector per ring, whose hundreds of thousands of small
    // allocations, freed, would stay with the allocator beside the triangulation's peak.
    let rings = || {
        free.iter()
            .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
    };
    let mut corners = Vec::with_capacity(
        rings().map(Vec::len).sum::<usize>() + feet.iter().map(Vec::len).sum::<usize>(),
    );
    let ends: Vec<usize> = rings()
        .map(|r| {
            with_wall_feet(r, &feet, workspace, params.wall, &mut corners);
            corners.len()
        })
        .collect();
    // Sized up front (a planar triangulation of n points has < 3n edges and < 2n faces):
    // growing by doubling would hold the old and the new arrays at once, on a noisy
    // 8000 × 8000 px map over a gigabyte.
    let n_points = corners.len();
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::with_capacity(
        n_points,
        3 * n_points,
        2 * n_points,
    );
    let mut handles = Vec::with_capacity(n_points);
    for p in &corners {
        let h = cdt
            .insert(Point2::new(p.x, p.y))
            .map_err(|e| TriangulationError::Insertion(format!("{e:?}")))?;
        handles.push(h);
    }
    drop(corners);
    let starts = std::iter::once(0).chain(ends.iter().copied());
    for (start, &end) in starts.zip(&ends) {
        let hs = &handles[start..end];
        for k in 0..hs.len() {
            let (a, b) = (hs[k], hs[(k + 1) % hs.len()]);
            if a == b {
                continue;
            }
            if cdt.can_add_constraint(a, b) {
                cdt.add_constraint(a, b);
            } else {
                cdt.add_constraint_and_split(a, b, |p| p);
            }
        }
    }
    drop((handles, ends));

    let points: Vec<Point> = cdt
        .vertices()
        .map(|v| {
            let p = v.position();
            Point::new(p.x, p.y)
        })
        .collect();
    // Inner faces are spade's faces 1.. (0 is the outer face): inner face t is face t + 1.
    // Everything below reads the triangulation in place and keeps only the free triangles,
    // so nothing per face but a parity byte and a number sits beside it (on a noisy
    // 8000 × 8000 px map the triangulation is the preparation's peak memory).
    let index = |i: usize| u32::try_from(i).map_err(|_| too_many(i));
    index(points.len())?;
    let n = cdt.num_inner_faces();
    index(n)?;
    let number = |f: FixedFaceHandle<InnerTag>| f.index() - 1;
    // A triangle's three edges: (from vertex, inner face across, is a constraint).
    let sides = |f: FixedFaceHandle<InnerTag>| {
        cdt.face(f).adjacent_edges().map(|e| {
            (
                e.from().fix().index() as u32,
                e.rev().face().as_inner().map(|g| g.fix()),
                e.as_undirected().data().is_constraint_edge(),
            )
        })
    };
    // Even-odd parity from the outside: crossing a constraint edge flips free / blocked.
    const UNSEEN: u8 = 0;
    const BLOCKED: u8 = 1;
    const FREE: u8 = 2;
    let flip = |here: u8, is_constraint: bool| {
        if (here == FREE) ^ is_constraint {
            FREE
        } else {
            BLOCKED
        }
    };
    let mut parity: Vec<u8> = vec![UNSEEN; n];
    let mut queue = std::collections::VecDeque::new();
    for f in cdt.fixed_inner_faces() {
        for (_, across, is_constraint) in sides(f) {
            if across.is_none() && parity[number(f)] == UNSEEN {
                parity[number(f)] = flip(BLOCKED, is_constraint);
                queue.push_back(f);
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        let here = parity[number(f)];
        for (_, across, is_constraint) in sides(f) {
            if let Some(g) = across
                && parity[number(g)] == UNSEEN
            {
                parity[number(g)] = flip(here, is_constraint);
                queue.push_back(g);
            }
        }
    }
    drop(queue);
    let free_faces = FreeFaces::new(parity.iter().map(|&p| p == FREE));
    drop(parity);
    let free = || {
        cdt.fixed_inner_faces()
            .filter(|&f| free_faces.id(number(f)) != FreeMesh::NONE)
    };
    let triangles: Vec<[u32; 3]> = free().map(|f| sides(f).map(|(v, _, _)| v)).collect();
    let neighbours: Vec<[u32; 3]> = free()
        .map(|f| {
            sides(f).map(|(_, across, is_constraint)| match across {
                Some(g) if !is_constraint => free_faces.id(number(g)),
                _ => FreeMesh::NONE,
            })
        })
        .collect();
    drop(cdt);
    Ok(FreeMesh {
        points,
        triangles,
        neighbours,
    })
}

/// The free faces' numbers, in face order, as bits and a count per 64 faces (a rank index):
/// 1.2 bits a face instead of a u32, beside the triangulation at its peak.
struct FreeFaces {
    /// Bit `t % 64` of word `t / 64`: whether face t is free.
    bits: Vec<u64>,
    /// The free faces before word k.
    before: Vec<u32>,
}

impl FreeFaces {
    fn new(free: impl Iterator<Item = bool>) -> Self {
        let mut bits = Vec::new();
        for (t, is_free) in free.enumerate() {
            if t % 64 == 0 {
                bits.push(0u64);
            }
            if let (true, Some(word)) = (is_free, bits.last_mut()) {
                *word |= 1 << (t % 64);
            }
        }
        let before = bits
            .iter()
            .scan(0u32, |count, w| {
                let here = *count;
                *count += w.count_ones();
                Some(here)
            })
            .collect();
        Self { bits, before }
    }

    /// Face t's number among the free faces, or [`FreeMesh::NONE`] when it is not free.
    fn id(&self, t: usize) -> u32 {
        let word = self.bits[t / 64];
        if word >> (t % 64) & 1 == 0 {
            return FreeMesh::NONE;
        }
        let below = word & ((1u64 << (t % 64)) - 1);
        self.before[t / 64] + below.count_ones()
    }
}

/// The feet of the free perpendicular drops to each wall, as coordinates along the wall, sorted:
/// `[bottom (x), top (x), left (y), right (y)]`. A vertex's drop is free when no free-space
/// boundary edge other than its own meets it before the wall; edges are looked up in a
/// [`SegmentGrid`], walking away from the vertex and stopping at the first hit, so a vertex deep
/// among obstacles costs only a few cells.
fn wall_feet(free: &[Polygon], ws: &Rect, params: &MaklinkParams) -> [Vec<f64>; 4] {
    let rings: Vec<&Vec<Point>> = free
        .iter()
        .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
        .collect();
    let edges: Vec<(Point, Point)> = rings
        .iter()
        .flat_map(|r| crate::geometry::ring_edges(r))
        .collect();
    let grid = SegmentGrid::new(edges, ws);
    let vertices: Vec<Point> = rings
        .iter()
        .flat_map(|r| r.iter())
        .copied()
        .filter(|&p| !on_wall(p, ws, params.wall))
        .collect();
    // Each vertex's four drops are independent: tested in parallel, then sorted (so the
    // result does not depend on the order they finish in).
    let grid = &grid;
    let free_drops: Vec<(usize, f64)> = vertices
        .par_iter()
        .flat_map_iter(|&v| {
            [
                (Point::new(v.x, ws.min.y), 0, v.x),
                (Point::new(v.x, ws.max.y), 1, v.x),
                (Point::new(ws.min.x, v.y), 2, v.y),
                (Point::new(ws.max.x, v.y), 3, v.y),
            ]
            .into_iter()
            .filter(move |&(foot, _, _)| !drop_blocked(grid, v, foot, params))
            .map(|(_, wall, t)| (wall, t))
        })
        .collect();
    let mut feet: [Vec<f64>; 4] = Default::default();
    for (wall, t) in free_drops {
        feet[wall].push(t);
    }
    for v in &mut feet {
        v.sort_by(f64::total_cmp);
        v.dedup_by(|x, y| (*x - *y).abs() < params.wall);
    }
    feet
}

/// Whether a boundary edge not incident to `v` meets the segment from `v` to the wall point
/// `foot` anywhere but at `foot` (within `params.wall`).
fn drop_blocked(grid: &SegmentGrid, v: Point, foot: Point, params: &MaklinkParams) -> bool {
    use crate::geometry::{SegmentIntersection, segment_intersection};
    let at_foot = |x: Point| x.distance(foot) <= params.wall;
    grid.any_near(v, foot, |k| {
        let (a, b) = grid.segments[k];
        if a == v || b == v {
            return false;
        }
        match segment_intersection(v, foot, a, b, params.drop_touch) {
            None => false,
            Some(SegmentIntersection::Point(x)) => !at_foot(x),
            Some(SegmentIntersection::Overlap(x, y)) => !(at_foot(x) && at_foot(y)),
        }
    })
}

/// Whether `p` lies within `wall` of one of the workspace's walls.
fn on_wall(p: Point, ws: &Rect, wall: f64) -> bool {
    (p.x - ws.min.x).abs() < wall
        || (p.x - ws.max.x).abs() < wall
        || (p.y - ws.min.y).abs() < wall
        || (p.y - ws.max.y).abs() < wall
}

/// Appends the ring to `out` with the feet (see [`wall_feet`]) inserted into its edges that
/// lie on a wall (within `wall_tol`).
fn with_wall_feet(
    ring: &[Point],
    feet: &[Vec<f64>; 4],
    ws: &Rect,
    wall_tol: f64,
    out: &mut Vec<Point>,
) {
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        out.push(a);
        let level = |u: f64, w: f64| (u - w).abs() < wall_tol;
        let (axis, wall) = if level(a.y, b.y) && level(a.y, ws.min.y) {
            (0, 0)
        } else if level(a.y, b.y) && level(a.y, ws.max.y) {
            (0, 1)
        } else if level(a.x, b.x) && level(a.x, ws.min.x) {
            (1, 2)
        } else if level(a.x, b.x) && level(a.x, ws.max.x) {
            (1, 3)
        } else {
            continue;
        };
        let (lo, hi) = (a[axis].min(b[axis]), a[axis].max(b[axis]));
        let along = &feet[wall];
        let start = along.partition_point(|&t| t <= lo + wall_tol);
        let end = along.partition_point(|&t| t < hi - wall_tol);
        let mut inner: Vec<f64> = along[start..end.max(start)].to_vec();
        if a[axis] > b[axis] {
            inner.reverse();
        }
        for t in inner {
            let mut p = a;
            p[axis] = t;
            out.push(p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_faces_are_numbered_in_face_order_and_blocked_ones_have_none() {
        for n in [0usize, 1, 63, 64, 65, 200, 1000] {
            let free: Vec<bool> = (0..n).map(|t| (t * 7919 + t / 3) % 5 < 2).collect();
            let faces = FreeFaces::new(free.iter().copied());
            let mut next = 0u32;
            for (t, &is_free) in free.iter().enumerate() {
                if is_free {
                    assert_eq!(faces.id(t), next, "face {t} of {n}");
                    next += 1;
                } else {
                    assert_eq!(faces.id(t), FreeMesh::NONE, "face {t} of {n}");
                }
            }
        }
    }
}
