//! Stage 3: the Maklink free-space model (paper §2, §4.1): free Maklink lines, the convex cells
//! they cut the free space into, and the graph of their midpoints.
//!
//! Construction (provably complete, not approximately):
//! 1. The free space: the robot centre's workspace minus the configuration-space obstacles
//!    ([`Cspace::free`]).
//! 2. [`triangulation`]: a constrained Delaunay triangulation of it, with the walls' feet of
//!    every vertex's perpendicular inserted, so every candidate line is free and none cross.
//! 3. [`convex_cells`]: candidate lines are removed longest first while the cells stay convex;
//!    the survivors are the free Maklink lines, shortest first, splitting every vertex's free
//!    angle into angles ≤ 180°.
//!
//! "Adjacent" lines (§2, step 3) are the lines on the boundary of the same cell; the graph joins
//! their midpoints, weighted by Euclidean length.

pub mod cell_index;
pub mod cells;
pub mod convex_cells;
pub mod triangulation;
pub mod update;

use crate::approx::Cspace;
use crate::geometry::{Point, Polygon, cross, signed_area};

pub use cell_index::CellIndex;
pub use cells::{CellRef, Cells};
pub use triangulation::TriangulationError;
pub use update::UpdateStats;

/// The tolerances of the decomposition and of its local update, m (one is a ratio), in one
/// value. [`MaklinkParams::default`] is what every stage uses; [`decompose`] and
/// [`Maklink::insert_obstacle`] take it, and [`decompose_with`] and
/// [`Maklink::insert_obstacle_with`] take any other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaklinkParams {
    /// A vertex (or a perpendicular drop's foot) within this distance of a wall lies on it,
    /// and wall feet closer than this are one ([`crate::geometry::tol::WALL`]).
    pub wall: f64,
    /// Tolerance of the test whether a perpendicular drop to a wall crosses a free-space
    /// boundary edge ([`crate::geometry::tol::TOUCH`]).
    pub drop_touch: f64,
    /// Largest |sin| of a reflex turn still counted as straight when two cells merge
    /// (round-off on collinear points): a ratio, 1e-12.
    pub straight: f64,
    /// Local update: a re-triangulated vertex this close to a kept cell's vertex is moved onto
    /// it, so the kept lines and the new cells share their ends exactly
    /// ([`crate::geometry::tol::SAME_POINT`]).
    pub snap: f64,
    /// Local update: a kept line bounds a new cell when its midpoint is within this distance
    /// of the cell's boundary (the boolean operations move vertices by up to ~1e-7 m): 1e-7.
    pub on_boundary: f64,
}

impl Default for MaklinkParams {
    fn default() -> Self {
        use crate::geometry::tol;
        Self {
            wall: tol::WALL,
            drop_touch: tol::TOUCH,
            straight: 1e-12,
            snap: tol::SAME_POINT,
            on_boundary: 1e-7,
        }
    }
}

/// A free Maklink line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaklinkLine {
    pub a: Point,
    pub b: Point,
    /// The two cells it separates.
    pub cells: [usize; 2],
}

impl MaklinkLine {
    /// The paper's node V_i.
    pub fn midpoint(&self) -> Point {
        (self.a + self.b) / 2.0
    }
    pub fn length(&self) -> f64 {
        self.a.distance(self.b)
    }
}

/// A convex free cell, owned (as a decomposition is built; [`Maklink::cells`] keeps them
/// packed, and [`CellRef::to_cell`] gives one back).
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Counter-clockwise; may contain collinear vertices (line ends on its sides).
    pub ring: Vec<Point>,
    /// Indices of the lines on its boundary.
    pub lines: Vec<usize>,
}

/// The decomposition and its midpoint graph.
#[derive(Debug, Clone)]
pub struct Maklink {
    /// The free space it decomposes (before any added obstacle).
    pub free: std::sync::Arc<Vec<Polygon>>,
    /// Obstacles inserted later by [`Maklink::insert_obstacle`].
    pub added: Vec<Polygon>,
    pub lines: Vec<MaklinkLine>,
    /// The convex free cells, packed ([`Cells::get`] gives cell k's ring and lines).
    pub cells: Cells,
    /// The cells on a grid, for [`Maklink::cells_at`] (`CellIndex::new(&cells)`).
    pub cell_index: CellIndex,
    /// The midpoint graph: each line's neighbours, built from the pairs of lines on each
    /// cell's boundary; [`Maklink::edges`] lists its edges.
    pub adjacency: Adjacency,
    /// One point inside each hole of `free` and each of `added`, sorted by x
    /// ([`crate::route::homotopy::winding_points`]): where the homotopy signature's rays start.
    /// Kept in step with `free` and `added` by [`decompose`] and [`Maklink::insert_obstacle`],
    /// so a query does not recompute them.
    pub winding_points: Vec<Point>,
}

/// The midpoint graph's adjacency lists, packed (u32 line numbers: a noisy 8000 × 8000 px
/// map has 1.7 M lines and 17 M neighbour entries): line i's neighbours in the order of the
/// edges given. Built once per decomposition, so a query does not rebuild them.
#[derive(Debug, Clone, Default)]
pub struct Adjacency {
    offsets: Vec<usize>,
    targets: Vec<u32>,
}

impl Adjacency {
    /// From the edges (i, j) between lines, listed twice by `edges()` (to count, then to
    /// fill: a noisy 8000² map has 8.5 M of them, not worth holding); each edge is listed at
    /// both ends.
    ///
    /// # Panics
    /// If a line number does not fit in 32 bits (over 4 billion lines).
    pub fn new<I: IntoIterator<Item = (usize, usize)>>(
        lines: usize,
        edges: impl Fn() -> I,
    ) -> Self {
        let mut offsets = vec![0usize; lines + 1];
        for (i, j) in edges() {
            offsets[i + 1] += 1;
            offsets[j + 1] += 1;
        }
        for k in 0..lines {
            offsets[k + 1] += offsets[k];
        }
        let mut fill = offsets.clone();
        let mut targets = vec![0u32; offsets[lines]];
        let id = |i: usize| u32::try_from(i).expect("over 2^32 Maklink lines");
        for (i, j) in edges() {
            targets[fill[i]] = id(j);
            fill[i] += 1;
            targets[fill[j]] = id(i);
            fill[j] += 1;
        }
        Self { offsets, targets }
    }

    /// The lines adjacent to line `i`.
    pub fn of(&self, i: usize) -> impl ExactSizeIterator<Item = usize> + '_ {
        self.targets[self.offsets[i]..self.offsets[i + 1]]
            .iter()
            .map(|&j| j as usize)
    }

    /// The number of edges (each listed at both ends).
    pub fn edge_count(&self) -> usize {
        self.targets.len() / 2
    }
}

/// Why the decomposition failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaklinkError {
    #[error(transparent)]
    Triangulation(#[from] TriangulationError),
    #[error("the configuration space has no free space")]
    NoFreeSpace,
}

/// Builds the Maklink decomposition of the configuration space.
///
/// ```
/// use gullpath::approx::{InflateParams, inflate};
/// use gullpath::geometry::{Point, Polygon, Rect};
/// use gullpath::maklink::decompose;
/// // One 2 m × 2 m square in a 10 m × 6 m room, robot radius 0.3 m.
/// let room = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
/// let square = Polygon::new(Rect::new(Point::new(4.0, 2.0), Point::new(6.0, 4.0)).ring(), vec![]);
/// let cspace = inflate(&[square], room, &InflateParams::new(0.3)).unwrap();
/// let m = decompose(&cspace).unwrap();
/// // Free lines join the grown square to the walls; the cells tile the free space.
/// assert!(m.lines.len() >= 4);
/// let free: f64 = cspace.free.iter().map(|p| p.area()).sum();
/// assert!((m.free_area() - free).abs() < 1e-6 * free);
/// ```
pub fn decompose(cspace: &Cspace) -> Result<Maklink, MaklinkError> {
    decompose_with(cspace, &MaklinkParams::default())
}

/// [`decompose`] with the tolerances given.
pub fn decompose_with(cspace: &Cspace, params: &MaklinkParams) -> Result<Maklink, MaklinkError> {
    let mesh = triangulate_free(cspace, params)?;
    Ok(decompose_mesh(cspace, mesh, params))
}

/// The first half of [`decompose_with`]: the constrained triangulation of the free space (the
/// decomposition's peak memory; a caller may start other work once it returns).
pub fn triangulate_free(
    cspace: &Cspace,
    params: &MaklinkParams,
) -> Result<triangulation::FreeMesh, MaklinkError> {
    if cspace.free.is_empty() {
        return Err(MaklinkError::NoFreeSpace);
    }
    Ok(triangulation::triangulate_with(
        &cspace.free,
        &cspace.workspace,
        params,
    )?)
}

/// The second half of [`decompose_with`]: convex cells, lines and the midpoint graph from
/// the triangulation of `cspace`'s free space ([`triangulate_free`]). The mesh is dropped
/// as soon as the cells are built.
pub fn decompose_mesh(
    cspace: &Cspace,
    mesh: triangulation::FreeMesh,
    params: &MaklinkParams,
) -> Maklink {
    let free = cspace.free.clone();
    let cc = convex_cells::convex_cells_with(&mesh, params);
    let lines: Vec<MaklinkLine> = cc
        .lines
        .iter()
        .map(|l| MaklinkLine {
            a: mesh.points[l.a],
            b: mesh.points[l.b],
            cells: l.cells,
        })
        .collect();
    // Each cell lists its lines in line order (packed: 1.4 M cells on a noisy 8000² map).
    let cells = Cells::from_rings(
        cc.rings().map(|r| r.map(|v| mesh.points[v])),
        lines.iter().map(|l| l.cells),
    );
    drop((cc, mesh));
    let adjacency = Adjacency::new(lines.len(), || graph_edges(&cells));
    let winding_points = crate::route::homotopy::winding_points(&free, &[]);
    Maklink {
        free,
        added: Vec::new(),
        lines,
        cell_index: CellIndex::new(&cells),
        adjacency,
        cells,
        winding_points,
    }
}

/// The cells containing a query's start and goal, within [`crate::geometry::tol::TOUCH`]
/// ([`Maklink::end_cells`]): the route, every candidate corridor and every corridor optimum of
/// one query ask for them, each lookup a walk of the cell index and point-in-ring tests.
#[derive(Debug, Clone, PartialEq)]
pub struct EndCells {
    start: Point,
    goal: Point,
    start_cells: Vec<usize>,
    goal_cells: Vec<usize>,
}

impl EndCells {
    pub fn start(&self) -> Point {
        self.start
    }

    pub fn goal(&self) -> Point {
        self.goal
    }

    /// `maklink.cells_at(p, TOUCH)`: kept for the start and the goal (the same point to the
    /// bit), looked up for any other `p`. `maklink` must be the one the cells came from.
    pub fn at<'a>(&'a self, maklink: &Maklink, p: Point) -> std::borrow::Cow<'a, [usize]> {
        let same = |q: Point| q.x.to_bits() == p.x.to_bits() && q.y.to_bits() == p.y.to_bits();
        if same(self.start) {
            (&self.start_cells[..]).into()
        } else if same(self.goal) {
            (&self.goal_cells[..]).into()
        } else {
            maklink.cells_at(p, crate::geometry::tol::TOUCH).into()
        }
    }
}

/// The midpoint graph: an edge between every two lines on the boundary of the same cell.
fn graph_edges(cells: &Cells) -> impl Iterator<Item = (usize, usize)> + '_ {
    cells.iter().flat_map(|cell| {
        cell.lines()
            .enumerate()
            .flat_map(move |(x, i)| cell.lines().skip(x + 1).map(move |j| (i.min(j), i.max(j))))
    })
}

impl Maklink {
    /// The midpoint graph's edges (line i < line j, the distance between their midpoints),
    /// line by line.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.lines.len()).flat_map(move |i| {
            self.adjacency.of(i).filter(move |&j| i < j).map(move |j| {
                let d = self.lines[i].midpoint().distance(self.lines[j].midpoint());
                (i, j, d)
            })
        })
    }

    /// The number of edges of the midpoint graph.
    pub fn edge_count(&self) -> usize {
        self.adjacency.edge_count()
    }

    /// The cells containing `p` (several when `p` is on a line or at a vertex); empty when `p`
    /// is not in the free space.
    pub fn cells_at(&self, p: Point, tol: f64) -> Vec<usize> {
        self.cell_index.cells_at(&self.cells, p, tol)
    }

    /// The cells containing a query's start and goal, looked up once ([`EndCells`]).
    pub fn end_cells(&self, start: Point, goal: Point) -> EndCells {
        let tol = crate::geometry::tol::TOUCH;
        EndCells {
            start,
            goal,
            start_cells: self.cells_at(start, tol),
            goal_cells: self.cells_at(goal, tol),
        }
    }

    /// Area of the free space, m², less what the added obstacles cover.
    pub fn free_area(&self) -> f64 {
        use crate::geometry::geo_bridge::to_geo;
        if self.added.is_empty() {
            return self.free.iter().map(Polygon::area).sum();
        }
        let free = geo::MultiPolygon::new(self.free.iter().map(to_geo).collect());
        let added = geo::MultiPolygon::new(self.added.iter().map(to_geo).collect());
        let left = geo::BooleanOps::difference(&free, &added);
        geo::Area::unsigned_area(&left)
    }

    /// Checks the invariants: every cell convex (counter-clockwise, no reflex turn beyond
    /// `tol`), and the cells' areas summing to the free area within `rel_tol`. Returns the first
    /// violation found.
    pub fn check(&self, tol: f64, rel_tol: f64) -> Result<(), String> {
        for (k, c) in self.cells.iter().enumerate() {
            let n = c.ring.len();
            if n < 3 || signed_area(c.ring) <= 0.0 {
                return Err(format!("cell {k} is degenerate or clockwise"));
            }
            for i in 0..n {
                let (p, v, q) = (c.ring[(i + n - 1) % n], c.ring[i], c.ring[(i + 1) % n]);
                let (u, w) = (v - p, q - v);
                if cross(u, w) < -tol * u.length() * w.length() {
                    return Err(format!("cell {k} is not convex at {v:?}"));
                }
            }
        }
        let cells: f64 = self.cells.iter().map(|c| signed_area(c.ring)).sum();
        let free = self.free_area();
        if (cells - free).abs() > rel_tol * free {
            return Err(format!("cells cover {cells} m² of {free} m² free space"));
        }
        Ok(())
    }
}

/// Rooms with box obstacles, shared by the unit tests of the stages that work on a Maklink
/// model (maklink, route, optimize).
#[cfg(test)]
pub(crate) mod fixtures {
    use super::{Maklink, decompose};
    use crate::approx::{InflateParams, inflate};
    use crate::geometry::{Point, Polygon, Rect};

    /// The box obstacle [x0, x1] × [y0, y1].
    pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon::new(
            Rect::new(Point::new(x0, y0), Point::new(x1, y1)).ring(),
            vec![],
        )
    }

    /// The Maklink model of a `w` × `h` m room holding `obstacles` (robot radius 0).
    pub fn room(w: f64, h: f64, obstacles: &[Polygon]) -> Maklink {
        let ws = Rect::new(Point::ZERO, Point::new(w, h));
        decompose(&inflate(obstacles, ws, &InflateParams::new(0.0)).unwrap()).unwrap()
    }

    /// Two boxes [2, 4] × [2, 4] and [6, 8] × [2, 4] in a 10 m × 6 m room.
    pub fn two_boxes() -> Maklink {
        room(10.0, 6.0, &[rect(2., 2., 4., 4.), rect(6., 2., 8., 4.)])
    }

    /// Boxes [2, 4] × [1, 5] and [6, 8] × [3, 7.5] in a 12 m × 8 m room.
    pub fn staggered_boxes() -> [Polygon; 2] {
        [rect(2., 1., 4., 5.), rect(6., 3., 8., 7.5)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::approx::{InflateParams, inflate};
    use crate::geometry::{Rect, segments_cross};

    use super::fixtures::rect;

    fn room(obstacles: &[Polygon]) -> Maklink {
        super::fixtures::room(10.0, 6.0, obstacles)
    }

    #[test]
    fn end_cells_are_the_cells_at_the_ends_and_look_up_any_other_point() {
        let m = super::fixtures::two_boxes();
        let tol = crate::geometry::tol::TOUCH;
        // A line's midpoint lies on two cells; a corner of the room on one.
        let (start, goal) = (m.lines[0].midpoint(), Point::new(0.0, 0.0));
        let ends = m.end_cells(start, goal);
        assert_eq!(
            ends.at(&m, start).as_ref(),
            m.cells_at(start, tol).as_slice()
        );
        assert_eq!(ends.at(&m, goal).as_ref(), m.cells_at(goal, tol).as_slice());
        assert!(m.cells_at(start, tol).len() >= 2);
        for p in [
            Point::new(5.0, 3.0),
            m.lines[1].midpoint(),
            Point::new(-1.0, 2.0),
        ] {
            assert_eq!(
                ends.at(&m, p).as_ref(),
                m.cells_at(p, tol).as_slice(),
                "{p}"
            );
        }
    }

    #[test]
    fn added_obstacle_updates_only_the_cells_it_touches() {
        let ws = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
        let boxes = [rect(2.0, 2.0, 4.0, 4.0), rect(6.0, 2.0, 8.0, 4.0)];
        let cs = inflate(&boxes, ws, &InflateParams::new(0.0)).unwrap();
        let before = decompose(&cs).unwrap();
        let extra = rect(4.6, 0.5, 5.4, 1.5);
        let (after, stats) = before.insert_obstacle(&extra, &cs.workspace).unwrap();
        after.check(1e-9, 1e-9).unwrap();
        assert!((after.free_area() - (52.0 - 0.8)).abs() < 1e-6);
        assert!(stats.cancelled_cells >= 1 && stats.cancelled_cells < before.cells.len());
        assert!(stats.new_cells > stats.cancelled_cells);
        // The same as building from scratch with the obstacle, up to how lines are chosen.
        let all = [boxes[0].clone(), boxes[1].clone(), extra];
        let full = decompose(&inflate(&all, ws, &InflateParams::new(0.0)).unwrap()).unwrap();
        assert!((full.free_area() - after.free_area()).abs() < 1e-6);
        for (i, l) in after.lines.iter().enumerate() {
            for k in &after.lines[i + 1..] {
                assert!(!segments_cross(l.a, l.b, k.a, k.b, 1e-9));
            }
        }
    }

    #[test]
    fn params_default_is_the_plain_call_and_coarser_tolerances_still_decompose() {
        let ws = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
        let boxes = [rect(2.0, 2.0, 4.0, 4.0), rect(6.0, 2.0, 8.0, 4.0)];
        let cs = inflate(&boxes, ws, &InflateParams::new(0.0)).unwrap();
        let plain = decompose(&cs).unwrap();
        let with = decompose_with(&cs, &MaklinkParams::default()).unwrap();
        assert_eq!((&plain.lines, &plain.cells), (&with.lines, &with.cells));
        let coarse = MaklinkParams {
            wall: 1e-4,
            straight: 1e-9,
            snap: 1e-5,
            ..MaklinkParams::default()
        };
        let m = decompose_with(&cs, &coarse).unwrap();
        m.check(1e-9, 1e-9).unwrap();
        assert_eq!((m.lines.len(), m.cells.len()), (8, 7));
        let extra = rect(4.6, 0.5, 5.4, 1.5);
        let (a, _) = plain.insert_obstacle(&extra, &cs.workspace).unwrap();
        let (b, _) = plain
            .insert_obstacle_with(&extra, &cs.workspace, &MaklinkParams::default())
            .unwrap();
        assert_eq!((&a.lines, &a.cells), (&b.lines, &b.cells));
        let (c, _) = m
            .insert_obstacle_with(&extra, &cs.workspace, &coarse)
            .unwrap();
        c.check(1e-9, 1e-9).unwrap();
    }

    #[test]
    fn empty_room_is_one_cell() {
        let m = room(&[]);
        assert_eq!(m.cells.len(), 1);
        assert!(m.lines.is_empty());
        m.check(1e-9, 1e-9).unwrap();
    }

    #[test]
    fn two_rectangles_in_a_room() {
        // A 10 × 6 m room with two 2 × 2 m boxes, 2 m apart and 2 m from the walls. Every box
        // corner has a 270° free angle that one line splits; the shortest lines all have length
        // 2 (to a wall or across the gap), so 8 lines of 2 m cut the room into 7 convex cells.
        let m = room(&[rect(2.0, 2.0, 4.0, 4.0), rect(6.0, 2.0, 8.0, 4.0)]);
        m.check(1e-9, 1e-9).unwrap();
        assert!((m.free_area() - (60.0 - 8.0)).abs() < 1e-6);
        assert_eq!(m.lines.len(), 8);
        assert_eq!(m.cells.len(), 7);
        for l in &m.lines {
            assert!((l.length() - 2.0).abs() < 1e-9, "{l:?}");
            let axis_aligned = (l.a.x - l.b.x).abs() < 1e-9 || (l.a.y - l.b.y).abs() < 1e-9;
            assert!(axis_aligned, "{l:?}");
        }
        for corner in [
            (2., 2.),
            (2., 4.),
            (4., 2.),
            (4., 4.),
            (6., 2.),
            (6., 4.),
            (8., 2.),
            (8., 4.),
        ] {
            let c = Point::new(corner.0, corner.1);
            let touching = m
                .lines
                .iter()
                .filter(|l| l.a.distance(c) < 1e-9 || l.b.distance(c) < 1e-9)
                .count();
            assert_eq!(touching, 1, "corner {corner:?}");
        }
        // Adjacent lines (same cell) are joined in the graph: the middle cell holds 4 lines.
        assert!(m.cells.iter().any(|c| c.lines().len() == 4));
        for (i, l) in m.lines.iter().enumerate() {
            for k in &m.lines[i + 1..] {
                assert!(!segments_cross(l.a, l.b, k.a, k.b, 1e-9));
            }
        }
    }
}
