//! Local update for an obstacle discovered after the first plan (paper §6.2, Scenario 3):
//! only the cells the new obstacle touches are cancelled, with the lines between them; the
//! region they covered, minus the obstacle, is decomposed again the same way, and the lines on
//! its boundary stay, now bounding the new cells.

use geo::Intersects;

use super::triangulation::triangulate_with;
use super::{Cell, Maklink, MaklinkError, MaklinkLine, MaklinkParams, convex_cells, graph_edges};
use crate::geometry::geo_bridge::{from_geo, to_geo};
use crate::geometry::{Containment, EPS, Polygon, Rect, point_in_ring};

/// What a local update changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct UpdateStats {
    pub cancelled_cells: usize,
    pub cancelled_lines: usize,
    pub new_cells: usize,
    pub new_lines: usize,
}

impl Maklink {
    /// The decomposition with `obstacle` (a configuration-space polygon, already grown by the
    /// robot radius) added, touching only the cells it meets. `workspace` is the robot centre's
    /// workspace (for the perpendicular drops to the walls).
    pub fn insert_obstacle(
        &self,
        obstacle: &Polygon,
        workspace: &Rect,
    ) -> Result<(Maklink, UpdateStats), MaklinkError> {
        self.insert_obstacle_with(obstacle, workspace, &MaklinkParams::default())
    }

    /// [`Maklink::insert_obstacle`] with the tolerances given (the decomposition's, and
    /// `params.snap`, `params.on_boundary` of the update itself).
    pub fn insert_obstacle_with(
        &self,
        obstacle: &Polygon,
        workspace: &Rect,
        params: &MaklinkParams,
    ) -> Result<(Maklink, UpdateStats), MaklinkError> {
        let ob = to_geo(obstacle);
        let bbox = obstacle.bounding_box();
        let affected: Vec<bool> = self
            .cells
            .iter()
            .map(|c| {
                let near = match (bbox, crate::geometry::bounding_box(c.ring)) {
                    (Some(a), Some(b)) => {
                        a.min.x <= b.max.x
                            && b.min.x <= a.max.x
                            && a.min.y <= b.max.y
                            && b.min.y <= a.max.y
                    }
                    _ => false,
                };
                near && to_geo(&Polygon::new(c.ring.to_vec(), vec![])).intersects(&ob)
            })
            .collect();
        let cancelled_cells = affected.iter().filter(|&&a| a).count();
        let mut added = self.added.clone();
        added.push(obstacle.clone());
        if cancelled_cells == 0 {
            let mut m = self.clone();
            m.winding_points = crate::route::homotopy::winding_points(&m.free, &added);
            m.added = added;
            return Ok((m, UpdateStats::default()));
        }
        // The cancelled region minus the obstacle.
        let region: Vec<geo::Polygon<f64>> = self
            .cells
            .iter()
            .zip(&affected)
            .filter(|(_, a)| **a)
            .map(|(c, _)| to_geo(&Polygon::new(c.ring.to_vec(), vec![])))
            .collect();
        let region = geo::unary_union(&region);
        let free: Vec<Polygon> = geo::BooleanOps::difference(&region, &ob)
            .0
            .iter()
            .map(from_geo)
            .filter(|p| p.area() > EPS)
            .collect();

        // Old cells that stay, renumbered.
        let mut number = vec![usize::MAX; self.cells.len()];
        let mut cells: Vec<Cell> = Vec::new();
        for (k, c) in self.cells.iter().enumerate() {
            if !affected[k] {
                number[k] = cells.len();
                cells.push(Cell {
                    ring: c.ring.to_vec(),
                    lines: Vec::new(),
                });
            }
        }
        let first_new = cells.len();
        let mut lines: Vec<MaklinkLine> = Vec::new();
        let mut new_lines = 0;
        if !free.is_empty() {
            let mut mesh = triangulate_with(&free, workspace, params)?;
            // The boolean operations move vertices by up to ~1e-7 m: put the region's boundary
            // vertices back exactly where the kept cells and lines have them.
            let old: Vec<crate::geometry::Point> = self
                .cells
                .iter()
                .zip(&affected)
                .filter(|(_, a)| **a)
                .flat_map(|(c, _)| c.ring.iter().copied())
                .collect();
            for p in &mut mesh.points {
                if let Some(q) = old.iter().find(|q| q.distance(*p) < params.snap) {
                    *p = *q;
                }
            }
            let cc = convex_cells::convex_cells_with(&mesh, params);
            for r in cc.rings() {
                cells.push(Cell {
                    ring: r.map(|v| mesh.points[v]).collect(),
                    lines: Vec::new(),
                });
            }
            for l in &cc.lines {
                lines.push(MaklinkLine {
                    a: mesh.points[l.a],
                    b: mesh.points[l.b],
                    cells: [first_new + l.cells[0], first_new + l.cells[1]],
                });
            }
            new_lines = cc.lines.len();
        }
        let new_cells = cells.len() - first_new;
        // Old lines: kept between two kept cells; on the region's boundary they now bound the
        // new cell on whose boundary they lie; between two cancelled cells they go.
        let mut cancelled_lines = 0;
        for l in &self.lines {
            let [c1, c2] = l.cells;
            let side = |c: usize| -> Option<usize> {
                if !affected[c] {
                    return Some(number[c]);
                }
                let mid = l.midpoint();
                (first_new..cells.len()).find(|&k| {
                    point_in_ring(mid, &cells[k].ring, params.on_boundary) == Containment::Boundary
                })
            };
            match (affected[c1] && affected[c2], side(c1), side(c2)) {
                (false, Some(a), Some(b)) => lines.push(MaklinkLine {
                    a: l.a,
                    b: l.b,
                    cells: [a, b],
                }),
                _ => cancelled_lines += 1,
            }
        }
        for (i, l) in lines.iter().enumerate() {
            for &c in &l.cells {
                cells[c].lines.push(i);
            }
        }
        let cells = super::Cells::from_cells(&cells);
        let adjacency = super::Adjacency::new(lines.len(), || graph_edges(&cells));
        let winding_points = crate::route::homotopy::winding_points(&self.free, &added);
        Ok((
            Maklink {
                free: self.free.clone(),
                winding_points,
                added,
                lines,
                cell_index: super::CellIndex::new(&cells),
                adjacency,
                cells,
            },
            UpdateStats {
                cancelled_cells,
                cancelled_lines,
                new_cells,
                new_lines,
            },
        ))
    }
}
