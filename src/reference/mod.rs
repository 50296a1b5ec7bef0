//! The exact reference in the obstacle model of design.md §1: a certified bracket
//! `lower ≤ true optimum ≤ upper` on the length of the shortest collision-free path of a disc of
//! radius R among the occupied pixel squares and the border wall, with a collision-free path of
//! length `upper` (design.md §5: `reference.exact_lower_m`, `exact_upper_m`, `exact_points`).
//!
//! The true configuration-space obstacle is the pixels grown by R: edges offset by R and
//! circular arcs at convex pixel corners. Both bounds replace the arcs by polygons
//! ([`arcs`]): an *enclosing* one (circumscribed arcs, upper bound, path certified in the true
//! model) and an *inscribed* one (arc chords, lower bound). Each is searched as a bitangent
//! visibility graph over its corners ([`bitangent`]); the obstacle boundary and the clearance
//! tests come from the pixels themselves ([`pixel_cspace`]).
//!
//! **Arc segmentation.** With `m` polygon steps per quarter turn, φ = (π/2)/m. Along an arc of
//! radius R turned by angle Θ, the enclosing path is at most R⁺·2·tan(φ/2)/φ·Θ long (its corners
//! sit at R⁺/cos(φ/2)) and the inscribed graph's at least R·cos(φ/2)·Θ (its segments keep that
//! clearance), against the true RΘ: the relative gap on arcs is tan(φ/2)/(φ/2)/cos(φ/2) − 1
//! ≈ φ²/12 + φ²/8 = 5φ²/24 (the radial error R(1/cos(φ/2) − 1) ≈ Rφ²/8 of each side, plus
//! the polygon-vs-arc length tan(x)/x − 1 ≈ φ²/12). Straight segments carry (to first order) no
//! gap, so the bracket's relative width is at most 5φ²/24 times the path's arc share R·Θ/L ≤ 1.
//! For a target relative width w the default takes φ = √(24w/5), i.e. m = ⌈(π/2)/√(24w/5)⌉:
//! w = 0.2 % gives m = 17 (φ ≈ 5.3°), so even a path that is all arc meets the target. Real
//! paths are mostly straight (R·Θ/L of a few percent on the generated maps), so their width is
//! far below it; what the bound cannot cover is a passage whose width lies between the two
//! approximations' (open for the inscribed, closed for the enclosing one): then the upper path
//! takes a detour, and the width says so.
//!
//! **Adaptive levels.** Since real paths are mostly straight, a query is first answered with a
//! coarse segmentation (4 steps per quarter turn, its enclosing corners built with the map and
//! its inscribed ones on the first bracket: ~3k corners per side on the generated maps
//! instead of ~10k) and only refined to the full m when that bracket is wider than the target
//! (the full level is then built once, on first use). Both levels'
//! brackets are certified; the coarse one is looser (on the 15 generated queries ≤ 0.044 %
//! wide against ≤ 0.0024 % at m = 17, its upper ≤ 0.04 % longer).
//!
//! **Search.** Bitangent candidates come from a per-class wedge index ([`arcs::ClassIndex`]),
//! a conservative prefilter before the same exact tangency test; a segment is rejected
//! cheaply when a sample of it lies in an occupied pixel, else tested exactly. The upper search
//! also drops non-taut turns (only removes paths; every path left is checked). [`tighten()`]
//! reuses the first level's enclosing corners.

pub mod arcs;
pub mod bitangent;
pub mod pixel_cspace;
pub mod tighten;

use arcs::{ArcNodes, MARGIN, Side};
use pixel_cspace::PixelObstacles;
pub use tighten::{Tightened, tighten};

use std::sync::OnceLock;

use crate::geometry::Point;
use crate::map::OccupancyMap;

/// How finely the arcs are approximated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceParams {
    /// Target relative bracket width (upper − lower) / upper for a path that is all arc; the
    /// number of polygon steps per quarter turn follows from it (see the module docs).
    pub rel_width: f64,
    /// Overrides the steps per quarter turn derived from `rel_width` (one fixed level, no
    /// adaptive refinement).
    pub steps: Option<usize>,
    /// Steps per quarter turn of the first, coarse level; a query is answered there and only
    /// refined to the full level when its bracket is wider than `rel_width`. `None` (or a
    /// value ≥ the full level's) answers every query at the full level.
    pub coarse_steps: Option<usize>,
}

impl Default for ReferenceParams {
    fn default() -> Self {
        Self {
            rel_width: 0.002,
            steps: None,
            coarse_steps: Some(4),
        }
    }
}

impl ReferenceParams {
    /// Steps per quarter turn of the full level: m = ⌈(π/2)/√(24·w/5)⌉ (at least 1).
    pub fn steps_per_quarter(&self) -> usize {
        self.steps.unwrap_or_else(|| {
            let phi = (24.0 * self.rel_width.max(1e-12) / 5.0).sqrt();
            ((std::f64::consts::FRAC_PI_2 / phi).ceil() as usize).clamp(1, 1024)
        })
    }

    /// The levels a query may use, coarse to fine (the last one is the full level).
    pub fn levels(&self) -> Vec<usize> {
        let full = self.steps_per_quarter();
        match (self.steps, self.coarse_steps) {
            (None, Some(c)) if c.max(1) < full => vec![c.max(1), full],
            _ => vec![full],
        }
    }
}

/// Why no reference can be built for a map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    #[error("robot radius must be a finite number > 0 m, got {0}")]
    BadRadius(f64),
    #[error("robot radius {radius} m leaves no room in the {width} × {height} m map")]
    NoRoom {
        radius: f64,
        width: f64,
        height: f64,
    },
}

/// Why a query has no bracket.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QueryError {
    #[error("{which} {point} is not free: clearance {clearance} m < robot radius {radius} m")]
    NotFree {
        which: &'static str,
        point: Point,
        clearance: f64,
        radius: f64,
    },
    /// Not even the inscribed approximation, whose free space contains the true one,
    /// connects them: there is provably no path.
    #[error("start and goal are not connected (not even in the inscribed approximation)")]
    Disconnected,
    /// The lower bound exists but the enclosing approximation finds no path (a passage that
    /// is open in truth narrower than the enclosing margin, or an end within that margin of an
    /// obstacle); no upper bound is claimed.
    #[error("no certified path found (lower bound {lower_m} m): {reason}")]
    UpperUnavailable { lower_m: f64, reason: &'static str },
    /// The searches gave up at their work budget ([`ExactReference::query_within`]).
    #[error(
        "not computed: the exact search gave up after {checks} segment checks and {queued} queued edges (far more work than the plan; --reference off skips it)"
    )]
    BudgetSpent { checks: usize, queued: usize },
}

/// The certified bracket of one query.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactBracket {
    /// ≤ the true optimum, m.
    pub lower_m: f64,
    /// ≥ the true optimum: the length of `points`, m.
    pub upper_m: f64,
    /// A collision-free polyline from start to goal (clearance ≥ R in the pixel model).
    pub points: Vec<Point>,
    /// Candidate segments checked by the searches (work done, over every level tried).
    pub checked_edges: usize,
    /// Polygon steps per quarter turn of the level that gave the bracket.
    pub steps_per_quarter: usize,
}

impl ExactBracket {
    pub fn width_m(&self) -> f64 {
        self.upper_m - self.lower_m
    }
    /// (upper − lower) / upper (0 for a zero-length query).
    pub fn rel_width(&self) -> f64 {
        if self.upper_m > 0.0 {
            self.width_m() / self.upper_m
        } else {
            0.0
        }
    }
}

/// Slack subtracted from the lower bound, m: the f64 round-off of summing a path's segment
/// lengths (≪ the 1e-4 m that matters).
const LENGTH_SLACK: f64 = 1e-9;

/// One segmentation of the arcs: the free corners of both approximations. The inscribed
/// one is built when a bracket first asks for it: tightening (stage 5b) bends only at the
/// enclosing corners, and on a noisy 8000 × 8000 px map each set is hundreds of megabytes.
#[derive(Debug, Clone)]
struct Level {
    steps: usize,
    upper: ArcNodes,
    lower: OnceLock<ArcNodes>,
}

impl Level {
    fn new(obstacles: &PixelObstacles, r: f64, steps: usize) -> Self {
        Self {
            steps,
            upper: ArcNodes::new(obstacles, r, steps, Side::Enclosing),
            lower: OnceLock::new(),
        }
    }

    fn lower(&self, obstacles: &PixelObstacles, r: f64) -> &ArcNodes {
        self.lower
            .get_or_init(|| ArcNodes::new(obstacles, r, self.steps, Side::Inscribed))
    }
}

/// The per-map part: the pixel obstacle boundary, indexed, and the free corners of both
/// approximations at each level (the first built at once, finer ones when a query needs them).
#[derive(Debug)]
pub struct ExactReference {
    obstacles: PixelObstacles,
    levels: Vec<(usize, OnceLock<Level>)>,
    /// The first level's enclosing corners on a grid, for [`tighten()`].
    tube_grid: tighten::NodeGrid,
    robot_radius: f64,
    rel_width: f64,
}

impl Clone for ExactReference {
    fn clone(&self) -> Self {
        Self {
            obstacles: self.obstacles.clone(),
            levels: self
                .levels
                .iter()
                .map(|(m, l)| {
                    let cell = OnceLock::new();
                    if let Some(l) = l.get() {
                        let _ = cell.set(l.clone());
                    }
                    (*m, cell)
                })
                .collect(),
            tube_grid: self.tube_grid.clone(),
            robot_radius: self.robot_radius,
            rel_width: self.rel_width,
        }
    }
}

impl ExactReference {
    /// Builds both approximations for a disc of `robot_radius` with the default 0.2 % target
    /// (coarse level of 4 steps per quarter turn, refined to 17 where a query needs it).
    pub fn new(map: &OccupancyMap, robot_radius: f64) -> Result<Self, ReferenceError> {
        Self::with_params(map, robot_radius, &ReferenceParams::default())
    }

    pub fn with_params(
        map: &OccupancyMap,
        robot_radius: f64,
        params: &ReferenceParams,
    ) -> Result<Self, ReferenceError> {
        let r = robot_radius;
        if !(r.is_finite() && r > 0.0) {
            return Err(ReferenceError::BadRadius(r));
        }
        if map.bounds().shrunk(r + MARGIN).is_none() {
            return Err(ReferenceError::NoRoom {
                radius: r,
                width: map.width_m(),
                height: map.height_m(),
            });
        }
        let steps = params.levels();
        // The coarsest level reaches farthest.
        let phi = std::f64::consts::FRAC_PI_2 / steps[0] as f64;
        let reach = (r + MARGIN) / (phi / 2.0).cos() + MARGIN;
        let obstacles = PixelObstacles::new(map, reach);
        let levels: Vec<(usize, OnceLock<Level>)> =
            steps.iter().map(|&m| (m, OnceLock::new())).collect();
        let first = Level::new(&obstacles, r, steps[0]);
        let bounds = map.bounds();
        let tube_grid = tighten::NodeGrid::new(&first.upper.points, bounds.min, bounds.max, 1.0);
        let _ = levels[0].1.set(first);
        Ok(Self {
            obstacles,
            levels,
            tube_grid,
            robot_radius: r,
            rel_width: params.rel_width,
        })
    }

    fn level(&self, i: usize) -> &Level {
        let (m, cell) = &self.levels[i];
        cell.get_or_init(|| Level::new(&self.obstacles, self.robot_radius, *m))
    }

    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }

    /// Polygon steps per quarter turn of the full (finest) level.
    pub fn steps_per_quarter(&self) -> usize {
        self.levels[self.levels.len() - 1].0
    }

    /// The enclosing corners [`tighten()`] bends at (the first level's).
    pub(crate) fn tube_nodes(&self) -> &ArcNodes {
        &self.level(0).upper
    }

    pub(crate) fn tube_grid(&self) -> &tighten::NodeGrid {
        &self.tube_grid
    }

    /// The pixel obstacles (crack edges, convex corners, exact clearances).
    pub fn obstacles(&self) -> &PixelObstacles {
        &self.obstacles
    }

    /// (corners of the enclosing, of the inscribed approximation at the first level, crack
    /// edges, convex corners).
    pub fn sizes(&self) -> (usize, usize, usize, usize) {
        let l = self.level(0);
        (
            l.upper.len(),
            l.lower(&self.obstacles, self.robot_radius).len(),
            self.obstacles.edge_count(),
            self.obstacles.corners().len(),
        )
    }

    /// The bracket for one query. Start and goal may be anywhere with clearance ≥ R; an end in
    /// the thin shell between the true and the enclosing obstacle is joined by segments checked
    /// against the true model, like every other segment of the upper path.
    pub fn query(&self, start: Point, goal: Point) -> Result<ExactBracket, QueryError> {
        self.query_within(start, goal, crate::baselines::Budget::UNLIMITED)
    }

    /// [`Self::query`] with at most `budget` of work over all its searches (segment checks,
    /// queued edges); [`QueryError::BudgetSpent`] past it.
    pub fn query_within(
        &self,
        start: Point,
        goal: Point,
        budget: crate::baselines::Budget,
    ) -> Result<ExactBracket, QueryError> {
        let mut left = budget;
        let spent = |a: &crate::baselines::Budget| QueryError::BudgetSpent {
            checks: budget.checks - a.checks,
            queued: budget.queued - a.queued,
        };
        let r = self.robot_radius;
        let map = self.obstacles.map();
        for (which, p) in [("start", start), ("goal", goal)] {
            let clearance = if p.is_finite() {
                map.clearance(p, r + 1.0)
            } else {
                0.0
            };
            if clearance < r {
                return Err(QueryError::NotFree {
                    which,
                    point: p,
                    clearance,
                    radius: r,
                });
            }
        }
        let mut checked = 0usize;
        let last = self.levels.len() - 1;
        for i in 0..=last {
            let level = self.level(i);
            let low = bitangent::shortest_path_within(
                &self.obstacles,
                level.lower(&self.obstacles, r),
                start,
                goal,
                &mut left,
            )
            .map_err(|_| spent(&left))?
            .ok_or(QueryError::Disconnected)?;
            checked += low.checked_edges;
            let lower_m = (low.length - LENGTH_SLACK).max(0.0);
            let Some(up) = bitangent::shortest_path_within(
                &self.obstacles,
                &level.upper,
                start,
                goal,
                &mut left,
            )
            .map_err(|_| spent(&left))?
            else {
                if i < last {
                    continue;
                }
                let near_limit = [start, goal]
                    .iter()
                    .any(|&p| map.clearance(p, r + 1.0) < level.upper.accept);
                return Err(QueryError::UpperUnavailable {
                    lower_m,
                    reason: if near_limit {
                        "start or goal closer than R + 5e-8 m to an obstacle"
                    } else {
                        "the enclosing approximation closes every way (a passage within its margin)"
                    },
                });
            };
            checked += up.checked_edges;
            let bracket = ExactBracket {
                lower_m,
                upper_m: up.length,
                points: up.points,
                checked_edges: checked,
                steps_per_quarter: level.steps,
            };
            if i == last || bracket.rel_width() <= self.rel_width {
                return Ok(bracket);
            }
        }
        unreachable!("the last level always returns")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certify::certify;
    use crate::smooth::Trajectory;
    use std::path::Path;

    /// A `size`² map at 1 m/px with the pixel blocks `[c0, c1) × [r0, r1)` (columns, rows from
    /// the bottom) occupied.
    fn blocks(size: usize, blocks: &[(usize, usize, usize, usize)]) -> OccupancyMap {
        let occ = (0..size * size)
            .map(|i| {
                let (row, col) = (i / size, i % size);
                let y = size - 1 - row;
                blocks
                    .iter()
                    .any(|&(c0, c1, r0, r1)| (c0..c1).contains(&col) && (r0..r1).contains(&y))
            })
            .collect();
        OccupancyMap::new(Path::new("blocks"), size, size, 1.0, Point::ZERO, occ).unwrap()
    }

    fn certified(map: &OccupancyMap, b: &ExactBracket, r: f64) -> bool {
        certify(&Trajectory::polyline(&b.points), map, r).certified
    }

    #[test]
    fn a_query_past_its_budget_says_so_and_one_within_it_is_unchanged() {
        use crate::baselines::Budget;
        let map = blocks(40, &[(8, 12, 8, 12), (20, 24, 14, 30), (28, 32, 4, 20)]);
        let reference = ExactReference::new(&map, 1.0).unwrap();
        let (s, g) = (Point::new(3.0, 12.0), Point::new(37.0, 15.0));
        let full = reference.query(s, g).unwrap();
        assert!(full.checked_edges > 2, "{full:?}");
        let within = reference.query_within(s, g, crate::pipeline::EXACT_BUDGET);
        assert_eq!(within.as_ref(), Ok(&full));
        for budget in [
            Budget {
                checks: 1,
                queued: usize::MAX,
            },
            Budget {
                checks: usize::MAX,
                queued: 3,
            },
        ] {
            match reference.query_within(s, g, budget) {
                Err(QueryError::BudgetSpent { checks, queued }) => {
                    assert!(checks <= budget.checks && queued <= budget.queued);
                    assert!(checks == budget.checks || queued == budget.queued);
                }
                other => panic!("{budget:?}: {other:?}"),
            }
        }
    }

    /// Around the square [8, 12]² grown by R = 1 from (4, 10) to (16, 10): two tangents of
    /// length √(|s − c|² − R²) to the corner circles at (8, 12) and (12, 12), two arcs from the
    /// tangent points up to the top side, and the top side itself (4 m).
    #[test]
    fn around_one_block_matches_the_hand_computed_optimum() {
        let map = blocks(20, &[(8, 12, 8, 12)]);
        let (s, g) = (Point::new(4.0, 10.0), Point::new(16.0, 10.0));
        let c = Point::new(8.0, 12.0);
        let d = s.distance(c);
        let to_s = (s - c).y.atan2((s - c).x).rem_euclid(std::f64::consts::TAU);
        let touch = to_s - (1.0 / d).acos();
        let exact = 2.0 * ((d * d - 1.0).sqrt() + (touch - std::f64::consts::FRAC_PI_2)) + 4.0;
        assert!((exact - 14.0960).abs() < 1e-3, "{exact}");
        for steps in [None, Some(3)] {
            let params = ReferenceParams {
                steps,
                ..ReferenceParams::default()
            };
            let reference = ExactReference::with_params(&map, 1.0, &params).unwrap();
            let b = reference.query(s, g).unwrap();
            assert!(b.lower_m <= exact && exact <= b.upper_m, "{b:?} vs {exact}");
            // The width bound of the module docs (here the arcs are only 1.38 m of 14.1 m).
            let phi = std::f64::consts::FRAC_PI_2 / b.steps_per_quarter as f64;
            assert!(b.rel_width() <= 5.0 * phi * phi / 24.0, "{b:?}");
            assert!(certified(&map, &b, 1.0));
        }
    }

    #[test]
    fn nothing_in_the_way_is_a_straight_line() {
        let map = blocks(20, &[(8, 12, 8, 12)]);
        let reference = ExactReference::new(&map, 1.0).unwrap();
        let (s, g) = (Point::new(2.0, 3.0), Point::new(18.0, 4.0));
        let b = reference.query(s, g).unwrap();
        assert_eq!(b.points, vec![s, g]);
        assert!(b.lower_m <= b.upper_m && b.width_m() < 1e-8);
    }

    #[test]
    fn a_gap_narrower_than_the_robot_is_closed_and_a_wider_one_open() {
        // Two walls with a gap between columns 10 and 12 (2 m): open for R = 0.99, closed for
        // R = 1.01 (then the way round the walls' ends is much longer).
        let map = blocks(24, &[(0, 10, 11, 13), (12, 24, 11, 13)]);
        let (s, g) = (Point::new(11.0, 5.0), Point::new(11.0, 19.0));
        let open = ExactReference::new(&map, 0.99)
            .unwrap()
            .query(s, g)
            .unwrap();
        assert!((open.upper_m - 14.0).abs() < 1e-6, "{open:?}");
        assert!(certified(&map, &open, 0.99));
        assert_eq!(
            ExactReference::new(&map, 1.01).unwrap().query(s, g),
            Err(QueryError::Disconnected)
        );
    }

    #[test]
    fn an_end_in_the_enclosing_shell_is_still_honest() {
        // The start 0.1 mm outside the corner circle at (8, 12), halfway between two enclosing
        // corners (where the shell is thickest), and one exactly on the circle's clearance.
        let map = blocks(20, &[(8, 12, 8, 12)]);
        let reference = ExactReference::with_params(
            &map,
            1.0,
            &ReferenceParams {
                steps: Some(2),
                ..ReferenceParams::default()
            },
        )
        .unwrap();
        let c = Point::new(8.0, 12.0);
        let g = Point::new(16.0, 10.0);
        for a in [2.0f64, 2.2, 2.6] {
            let s = c + Point::new(a.cos(), a.sin()) * 1.0001;
            match reference.query(s, g) {
                Ok(b) => {
                    assert!(b.lower_m <= b.upper_m);
                    assert!(certified(&map, &b, 1.0), "{b:?}");
                }
                Err(QueryError::UpperUnavailable { .. }) => {}
                Err(e) => panic!("{e}"),
            }
        }
        let inside = c + Point::new(-0.5, 0.5);
        assert!(matches!(
            reference.query(inside, g),
            Err(QueryError::NotFree { which: "start", .. })
        ));
    }

    #[test]
    fn bad_radii_are_rejected() {
        let map = blocks(10, &[]);
        assert!(ExactReference::new(&map, 0.0).is_err());
        assert!(ExactReference::new(&map, f64::NAN).is_err());
        assert!(matches!(
            ExactReference::new(&map, 5.0),
            Err(ReferenceError::NoRoom { .. })
        ));
    }

    #[test]
    fn the_default_segmentation_meets_the_target_on_pure_arcs() {
        let m = ReferenceParams::default().steps_per_quarter();
        assert_eq!(m, 17);
        let phi = std::f64::consts::FRAC_PI_2 / m as f64;
        let x = phi / 2.0;
        assert!(x.tan() / x / x.cos() - 1.0 <= 0.002);
    }
}
