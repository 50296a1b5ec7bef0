//! Convex cells from the free triangles (Hertel & Mehlhorn 1983): the triangulation's inner
//! edges are removed longest first whenever the two cells they separate merge into a convex
//! cell. What stays are the shortest lines that split every vertex's free angle into angles
//! ≤ 180° — the paper's free Maklink lines (§2) — and the cells are convex by construction.
//!
//! Each cell's ring is a circular list of the triangles' half-edges (`next`/`prev`), so a
//! merge relinks four entries and allocates nothing: on a noisy 8000 × 8000 px map there are
//! millions of triangles, and a ring `Vec` per triangle was the decomposition's peak memory.

use rayon::slice::ParallelSliceMut;

use super::MaklinkParams;
use super::triangulation::FreeMesh;
use crate::geometry::{Point, cross};

/// A line of the decomposition: mesh vertex indices of its ends, and the two cells it bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellBoundary {
    pub a: usize,
    pub b: usize,
    pub cells: [usize; 2],
}

/// Convex cells (counter-clockwise rings of mesh vertex indices, packed) and the lines
/// between them.
#[derive(Debug, Clone, Default)]
pub struct ConvexCells {
    /// Cell k's ring is `vertices[ring_start[k]..ring_start[k + 1]]`.
    ring_start: Vec<u32>,
    vertices: Vec<u32>,
    pub lines: Vec<CellBoundary>,
}

impl ConvexCells {
    /// The number of cells.
    pub fn len(&self) -> usize {
        self.ring_start.len().saturating_sub(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell k's ring: mesh vertex indices, counter-clockwise.
    pub fn ring(&self, k: usize) -> impl ExactSizeIterator<Item = usize> + '_ {
        let range = self.ring_start[k] as usize..self.ring_start[k + 1] as usize;
        self.vertices[range].iter().map(|&v| v as usize)
    }

    /// Every cell's ring, in cell order.
    pub fn rings(
        &self,
    ) -> impl Iterator<Item = impl ExactSizeIterator<Item = usize> + '_> + Clone + '_ {
        (0..self.len()).map(|k| self.ring(k))
    }
}

/// Merges the mesh's triangles into convex cells.
pub fn convex_cells(mesh: &FreeMesh) -> ConvexCells {
    convex_cells_with(mesh, &MaklinkParams::default())
}

/// The triangles' half-edges as circular lists, one per cell: half-edge 3t + k runs from
/// triangle t's vertex k to its vertex k + 1 (its ends never change; only the links do).
struct HalfEdges<'a> {
    mesh: &'a FreeMesh,
    next: Vec<u32>,
    prev: Vec<u32>,
}

impl HalfEdges<'_> {
    fn origin(&self, h: usize) -> usize {
        self.mesh.triangle(h / 3)[h % 3]
    }

    fn target(&self, h: usize) -> usize {
        self.mesh.triangle(h / 3)[(h % 3 + 1) % 3]
    }

    fn next(&self, h: usize) -> usize {
        self.next[h] as usize
    }

    fn prev(&self, h: usize) -> usize {
        self.prev[h] as usize
    }
}

/// [`convex_cells`] with the tolerances given (`params.straight`).
///
/// # Panics
/// If the mesh has 2³² / 3 triangles or more (its own indices are u32).
pub fn convex_cells_with(mesh: &FreeMesh, params: &MaklinkParams) -> ConvexCells {
    let n = mesh.triangle_count();
    let id = |i: usize| u32::try_from(i).expect("over 2^32 half-edges");
    let mut links = HalfEdges {
        mesh,
        next: (0..3 * n)
            .map(|h| id(h / 3 * 3 + (h % 3 + 1) % 3))
            .collect(),
        prev: (0..3 * n)
            .map(|h| id(h / 3 * 3 + (h % 3 + 2) % 3))
            .collect(),
    };
    // Each cell (named by its union-find root, a triangle) starts its ring at this half-edge.
    let mut start: Vec<u32> = (0..n).map(|t| id(3 * t)).collect();
    let mut parent: Vec<u32> = (0..n).map(id).collect();
    // Inner edges once each, as the half-edge pair (h in the lower triangle, its twin; the
    // mesh's neighbours are mutual, so the twin is always found).
    let mut inner: Vec<[u32; 2]> = Vec::new();
    for t in 0..n {
        for k in 0..3 {
            if let Some(u) = mesh.neighbour(t, k)
                && t < u
            {
                let h = 3 * t + k;
                let (a, b) = (links.origin(h), links.target(h));
                let twin = (0..3)
                    .map(|j| 3 * u + j)
                    .find(|&g| links.origin(g) == b && links.target(g) == a);
                if let Some(g) = twin {
                    inner.push([id(h), id(g)]);
                }
            }
        }
    }
    // Longest first, ties in the order found: each length computed once, and the sort needs
    // no stability (the index breaks ties).
    let mut order: Vec<(f64, u32)> = inner
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let h = e[0] as usize;
            (
                mesh.points[links.origin(h)].distance_squared(mesh.points[links.target(h)]),
                id(k),
            )
        })
        .collect();
    order.par_sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut kept: Vec<[u32; 2]> = Vec::new();
    for (_, k) in order {
        let [h, g] = inner[k as usize];
        let (h, g) = (h as usize, g as usize);
        let (c1, c2) = (find(&mut parent, h / 3), find(&mut parent, g / 3));
        if c1 == c2 {
            continue;
        }
        if merges_convex(&links, h, g, &mesh.points, params.straight) {
            // The merged ring: c1's from h's end round to its start, then c2's strictly
            // between (h and its twin g leave the lists).
            let (p1, n1, p2, n2) = (links.prev(h), links.next(h), links.prev(g), links.next(g));
            links.next[p1] = id(n2);
            links.prev[n2] = id(p1);
            links.next[p2] = id(n1);
            links.prev[n1] = id(p2);
            start[c1] = id(n1);
            parent[c2] = id(c1);
        } else {
            kept.push([id(h), id(g)]);
        }
    }
    drop(inner);
    // Number the surviving cells (roots, in triangle order) and walk their rings.
    let mut number = vec![u32::MAX; n];
    let mut out = ConvexCells {
        ring_start: vec![0],
        ..ConvexCells::default()
    };
    for c in 0..n {
        if parent[c] as usize != c {
            continue;
        }
        number[c] = id(out.len());
        let first = start[c] as usize;
        let mut h = first;
        loop {
            out.vertices.push(id(links.origin(h)));
            h = links.next(h);
            if h == first {
                break;
            }
        }
        out.ring_start.push(id(out.vertices.len()));
    }
    out.lines = kept
        .into_iter()
        .map(|[h, g]| {
            let (h, g) = (h as usize, g as usize);
            let c1 = number[find(&mut parent, h / 3)] as usize;
            let c2 = number[find(&mut parent, g / 3)] as usize;
            CellBoundary {
                a: links.origin(h),
                b: links.target(h),
                cells: [c1, c2],
            }
        })
        .collect();
    out
}

fn find(parent: &mut [u32], x: usize) -> usize {
    let mut x = x as u32;
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x as usize
}

/// Whether the two cells on either side of half-edge `h` (from x to y) and its twin `g`
/// merge into a convex cell: only the angles at x and y change; a reflex turn of
/// |sin| ≤ `straight` counts as straight.
fn merges_convex(links: &HalfEdges, h: usize, g: usize, pts: &[Point], straight: f64) -> bool {
    let (x, y) = (links.origin(h), links.target(h));
    let convex = |p: usize, v: usize, q: usize| {
        let (u, w) = (pts[v] - pts[p], pts[q] - pts[v]);
        cross(u, w) >= -straight * u.length() * w.length()
    };
    // At x: predecessor in h's cell, successor in g's. At y: predecessor in g's, successor
    // in h's.
    convex(links.origin(links.prev(h)), x, links.target(links.next(g)))
        && convex(links.origin(links.prev(g)), y, links.target(links.next(h)))
}
