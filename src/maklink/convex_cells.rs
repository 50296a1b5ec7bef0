//! Convex cells from the free triangles (Hertel & Mehlhorn 1983): the triangulation's inner
//! edges are removed longest first whenever the two cells they separate merge into a convex
//! cell. What stays are the shortest lines that split every vertex's free angle into angles
//! ≤ 180° — the paper's free Maklink lines (§2) — and the cells are convex by construction.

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

/// Convex cells (counter-clockwise rings of mesh vertex indices) and the lines between them.
#[derive(Debug, Clone)]
pub struct ConvexCells {
    pub cells: Vec<Vec<usize>>,
    pub lines: Vec<CellBoundary>,
}

/// Merges the mesh's triangles into convex cells.
pub fn convex_cells(mesh: &FreeMesh) -> ConvexCells {
    convex_cells_with(mesh, &MaklinkParams::default())
}

/// [`convex_cells`] with the tolerances given (`params.straight`).
pub fn convex_cells_with(mesh: &FreeMesh, params: &MaklinkParams) -> ConvexCells {
    let n = mesh.triangle_count();
    let mut cell_ring: Vec<Option<Vec<usize>>> =
        (0..n).map(|t| Some(mesh.triangle(t).to_vec())).collect();
    let mut parent: Vec<usize> = (0..n).collect();
    // Inner edges once each: (a, b, t1, t2), as u32 (the mesh's indices fit).
    let mut inner: Vec<[u32; 4]> = Vec::new();
    for t in 0..n {
        let tri = mesh.triangle(t);
        for k in 0..3 {
            if let Some(u) = mesh.neighbour(t, k)
                && t < u
            {
                inner.push([tri[k], tri[(k + 1) % 3], t, u].map(|i| i as u32));
            }
        }
    }
    // Longest first, ties in the order found: each length computed once, and the sort needs
    // no stability (the index breaks ties).
    let mut order: Vec<(f64, usize)> = inner
        .iter()
        .enumerate()
        .map(|(k, e)| {
            (
                mesh.points[e[0] as usize].distance_squared(mesh.points[e[1] as usize]),
                k,
            )
        })
        .collect();
    order.par_sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut kept = Vec::new();
    for e in order
        .into_iter()
        .map(|(_, k)| inner[k].map(|i| i as usize))
        .map(|e| (e[0], e[1], e[2], e[3]))
    {
        let (c1, c2) = (find(&mut parent, e.2), find(&mut parent, e.3));
        if c1 == c2 {
            continue;
        }
        let (Some(r1), Some(r2)) = (&cell_ring[c1], &cell_ring[c2]) else {
            continue;
        };
        match merge_if_convex(r1, r2, e.0, e.1, &mesh.points, params.straight) {
            Some(merged) => {
                cell_ring[c1] = Some(merged);
                cell_ring[c2] = None;
                parent[c2] = c1;
            }
            None => kept.push(e),
        }
    }
    // Number the surviving cells.
    let mut number = vec![usize::MAX; n];
    let mut cells = Vec::new();
    for (c, ring) in cell_ring.into_iter().enumerate() {
        if let Some(r) = ring {
            number[c] = cells.len();
            cells.push(r);
        }
    }
    let lines = kept
        .into_iter()
        .map(|(a, b, t1, t2)| {
            let c1 = number[find(&mut parent, t1)];
            let c2 = number[find(&mut parent, t2)];
            CellBoundary {
                a,
                b,
                cells: [c1, c2],
            }
        })
        .collect();
    ConvexCells { cells, lines }
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// The union of two cells sharing the edge {a, b}, if it is convex at a and b (the only
/// vertices whose angles change); a reflex turn of |sin| ≤ `straight` counts as straight.
fn merge_if_convex(
    r1: &[usize],
    r2: &[usize],
    a: usize,
    b: usize,
    pts: &[Point],
    straight: f64,
) -> Option<Vec<usize>> {
    // Orient the shared edge as x → y in r1 (then y → x in r2).
    let pos = |r: &[usize], v: usize| r.iter().position(|&w| w == v);
    let (i1a, i1b) = (pos(r1, a)?, pos(r1, b)?);
    let n1 = r1.len();
    let (x, y) = if (i1a + 1) % n1 == i1b {
        (a, b)
    } else {
        (b, a)
    };
    let ix = pos(r1, x)?;
    let iy = (ix + 1) % n1;
    let n2 = r2.len();
    let jy = pos(r2, y)?;
    let jx = (jy + 1) % n2;
    if r2[jx] != x {
        return None;
    }
    let convex = |p: usize, v: usize, q: usize| {
        let (u, w) = (pts[v] - pts[p], pts[q] - pts[v]);
        cross(u, w) >= -straight * u.length() * w.length()
    };
    // At x: predecessor in r1, successor in r2. At y: predecessor in r2, successor in r1.
    let ok_x = convex(r1[(ix + n1 - 1) % n1], x, r2[(jx + 1) % n2]);
    let ok_y = convex(r2[(jy + n2 - 1) % n2], y, r1[(iy + 1) % n1]);
    if !(ok_x && ok_y) {
        return None;
    }
    // r1 from y forward to x, then r2 strictly between x and y.
    let mut merged = Vec::with_capacity(n1 + n2 - 2);
    for s in 0..n1 {
        merged.push(r1[(iy + s) % n1]);
    }
    for s in 1..n2 - 1 {
        merged.push(r2[(jx + s) % n2]);
    }
    Some(merged)
}
