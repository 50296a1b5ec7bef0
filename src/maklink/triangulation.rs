//! Constrained Delaunay triangulation of the free space (crate `spade`): its edges are the
//! candidate free lines. Every edge of a constrained triangulation is free by construction — it
//! crosses no constraint (obstacle or wall edge) — and no two edges cross, so the lines chosen
//! from it need no free-ness or crossing tests at all.
//!
//! Besides the polygon vertices, the foot of every obstacle vertex's perpendicular on each wall
//! is inserted into the wall edges it falls on, so perpendicular drops to the walls (the
//! paper's second kind of Maklink line, §2) are available as candidates.

use std::collections::HashMap;

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::geometry::{Point, Polygon, Rect};

/// A triangle mesh of the free space.
#[derive(Debug, Clone)]
pub struct FreeMesh {
    pub points: Vec<Point>,
    /// Counter-clockwise vertex indices of the free triangles.
    pub triangles: Vec<[usize; 3]>,
    /// Across edge k (from vertex k to k+1): the neighbouring free triangle, if the edge is not
    /// on the free-space boundary.
    pub neighbours: Vec<[Option<usize>; 3]>,
}

/// Why the free space could not be triangulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TriangulationError {
    #[error("cannot triangulate the free space: {0}")]
    Insertion(String),
}

const WALL_TOL: f64 = 1e-6;

/// Triangulates the free components inside `workspace`.
pub fn triangulate(free: &[Polygon], workspace: &Rect) -> Result<FreeMesh, TriangulationError> {
    let rings: Vec<Vec<Point>> = free
        .iter()
        .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
        .map(|r| with_wall_feet(r, free, workspace))
        .collect();
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut handles = Vec::with_capacity(rings.len());
    for ring in &rings {
        let mut hs = Vec::with_capacity(ring.len());
        for p in ring {
            let h = cdt
                .insert(Point2::new(p.x, p.y))
                .map_err(|e| TriangulationError::Insertion(format!("{e:?}")))?;
            hs.push(h);
        }
        handles.push(hs);
    }
    for hs in &handles {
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

    let points: Vec<Point> = cdt
        .vertices()
        .map(|v| {
            let p = v.position();
            Point::new(p.x, p.y)
        })
        .collect();
    // Inner faces, and for each directed edge whether it is a constraint and who is across.
    let mut index_of_face: HashMap<usize, usize> = HashMap::new();
    let mut all_tris = Vec::new();
    for (i, f) in cdt.inner_faces().enumerate() {
        index_of_face.insert(f.fix().index(), i);
        all_tris.push(f);
    }
    let mut tris = Vec::with_capacity(all_tris.len());
    let mut across: Vec<[Option<usize>; 3]> = Vec::with_capacity(all_tris.len());
    let mut constraint: Vec<[bool; 3]> = Vec::with_capacity(all_tris.len());
    for f in &all_tris {
        let edges = f.adjacent_edges();
        tris.push(edges.map(|e| e.from().fix().index()));
        across.push(edges.map(|e| {
            e.rev()
                .face()
                .as_inner()
                .and_then(|g| index_of_face.get(&g.fix().index()).copied())
        }));
        constraint.push(edges.map(|e| e.as_undirected().data().is_constraint_edge()));
    }

    // Even-odd parity from the outside: crossing a constraint edge flips free / blocked.
    let n = tris.len();
    let mut parity: Vec<Option<bool>> = vec![None; n];
    let mut queue = std::collections::VecDeque::new();
    for t in 0..n {
        for k in 0..3 {
            if across[t][k].is_none() && parity[t].is_none() {
                parity[t] = Some(constraint[t][k]);
                queue.push_back(t);
            }
        }
    }
    while let Some(t) = queue.pop_front() {
        let here = parity[t].unwrap_or(false);
        for k in 0..3 {
            if let Some(u) = across[t][k]
                && parity[u].is_none()
            {
                parity[u] = Some(here ^ constraint[t][k]);
                queue.push_back(u);
            }
        }
    }
    let free_ids: Vec<usize> = (0..n).filter(|&t| parity[t] == Some(true)).collect();
    let mut new_id = vec![usize::MAX; n];
    for (i, &t) in free_ids.iter().enumerate() {
        new_id[t] = i;
    }
    let triangles = free_ids.iter().map(|&t| tris[t]).collect();
    let neighbours = free_ids
        .iter()
        .map(|&t| {
            let mut nb = [None; 3];
            for k in 0..3 {
                if !constraint[t][k]
                    && let Some(u) = across[t][k]
                    && new_id[u] != usize::MAX
                {
                    nb[k] = Some(new_id[u]);
                }
            }
            nb
        })
        .collect();
    Ok(FreeMesh {
        points,
        triangles,
        neighbours,
    })
}

/// The ring with the perpendicular feet of all free-space vertices inserted into its wall edges.
fn with_wall_feet(ring: &[Point], free: &[Polygon], ws: &Rect) -> Vec<Point> {
    let on_wall = |p: Point| {
        (p.x - ws.min.x).abs() < WALL_TOL
            || (p.x - ws.max.x).abs() < WALL_TOL
            || (p.y - ws.min.y).abs() < WALL_TOL
            || (p.y - ws.max.y).abs() < WALL_TOL
    };
    let vertices: Vec<Point> = free
        .iter()
        .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
        .flatten()
        .copied()
        .filter(|&p| !on_wall(p))
        .collect();
    let mut out = Vec::with_capacity(ring.len());
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        out.push(a);
        // Which wall, if any, the edge lies on: (axis along the wall, fixed coordinate).
        let wall = if (a.x - b.x).abs() < WALL_TOL
            && ((a.x - ws.min.x).abs() < WALL_TOL || (a.x - ws.max.x).abs() < WALL_TOL)
        {
            Some(1)
        } else if (a.y - b.y).abs() < WALL_TOL
            && ((a.y - ws.min.y).abs() < WALL_TOL || (a.y - ws.max.y).abs() < WALL_TOL)
        {
            Some(0)
        } else {
            None
        };
        let Some(axis) = wall else { continue };
        let (lo, hi) = (a[axis].min(b[axis]), a[axis].max(b[axis]));
        let mut feet: Vec<f64> = vertices
            .iter()
            .map(|v| v[axis])
            .filter(|&t| t > lo + WALL_TOL && t < hi - WALL_TOL)
            .collect();
        feet.sort_by(f64::total_cmp);
        feet.dedup_by(|x, y| (*x - *y).abs() < WALL_TOL);
        if a[axis] > b[axis] {
            feet.reverse();
        }
        for t in feet {
            let mut p = a;
            p[axis] = t;
            out.push(p);
        }
    }
    out
}
