//! The paper's path objective (§4.3, Eqs. 8–9) as a function of γ ∈ [0, 1]^d, ready for an
//! optimiser: each waypoint W_i(γ_i) = W_i¹ + (W_i² − W_i¹)·γ_i slides along its Maklink line
//! L_i, and the value is the length of S → W_1 … W_d → T.
//!
//! Clamping γ to [0, 1] is what keeps the path off the obstacle corners: a line end is either
//! a configuration-space polygon vertex or a foot on a polygon edge, both already at distance
//! ≥ R from the obstacle, and consecutive waypoints lie in the closure of one convex cell, so
//! every segment of the path stays in the free space whatever γ the optimiser tries.

use crate::geometry::Point;
use crate::maklink::Maklink;
use crate::route::Corridor;

/// Eq. (9) for one corridor, evaluated without allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct PathObjective {
    start: Point,
    goal: Point,
    /// (W_i¹, W_i² − W_i¹) for each line.
    lines: Vec<(Point, Point)>,
    /// Whether line i runs from its `b` to its `a` here.
    flipped: Vec<bool>,
}

impl PathObjective {
    /// The objective of `corridor`'s lines in `maklink`, from its first to its last waypoint.
    pub fn new(maklink: &Maklink, corridor: &Corridor) -> Self {
        let start = corridor.waypoints.first().copied().unwrap_or_default();
        let goal = corridor.waypoints.last().copied().unwrap_or(start);
        let mut flipped = Vec::with_capacity(corridor.lines.len());
        let lines = corridor
            .lines
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let l = &maklink.lines[i];
                // γ = 0 at the end on the left of the direction of travel (neighbour to
                // neighbour), so that neighbouring lines share one orientation.
                let (before, after) = (
                    corridor.waypoints.get(k).copied().unwrap_or(start),
                    corridor.waypoints.get(k + 2).copied().unwrap_or(goal),
                );
                let flip = crate::geometry::cross(after - before, l.a - l.midpoint()) < 0.0;
                flipped.push(flip);
                if flip {
                    (l.b, l.a - l.b)
                } else {
                    (l.a, l.b - l.a)
                }
            })
            .collect();
        Self {
            start,
            goal,
            lines,
            flipped,
        }
    }

    /// The number of free variables d (lines crossed).
    pub fn dim(&self) -> usize {
        self.lines.len()
    }

    /// W_i(γ_i), Eq. (8), with γ clamped to [0, 1].
    pub fn waypoint(&self, i: usize, gamma: f64) -> Point {
        let (a, ab) = self.lines[i];
        a + ab * gamma.clamp(0.0, 1.0)
    }

    /// γ in the lines' own orientation (0 at [`crate::maklink::MaklinkLine::a`]), clamped.
    pub fn line_gammas(&self, gammas: &[f64]) -> Vec<f64> {
        gammas
            .iter()
            .zip(&self.flipped)
            .map(|(&g, &f)| {
                let g = g.clamp(0.0, 1.0);
                if f { 1.0 - g } else { g }
            })
            .collect()
    }

    /// S, W_1(γ_1) … W_d(γ_d), T.
    pub fn points(&self, gammas: &[f64]) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.lines.len() + 2);
        out.push(self.start);
        out.extend(gammas.iter().enumerate().map(|(i, &g)| self.waypoint(i, g)));
        out.push(self.goal);
        out
    }

    /// The path length L of Eq. (9), m.
    pub fn length(&self, gammas: &[f64]) -> f64 {
        debug_assert_eq!(gammas.len(), self.lines.len());
        let mut prev = self.start;
        let mut sum = 0.0;
        for (i, &g) in gammas.iter().enumerate() {
            let w = self.waypoint(i, g);
            sum += prev.distance(w);
            prev = w;
        }
        sum + prev.distance(self.goal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maklink::MaklinkLine;

    fn corridor() -> (Maklink, Corridor) {
        let line = |a: (f64, f64), b: (f64, f64)| MaklinkLine {
            a: Point::new(a.0, a.1),
            b: Point::new(b.0, b.1),
            cells: [0, 1],
        };
        let m = Maklink {
            free: Default::default(),
            added: vec![],
            lines: vec![line((1.0, -1.0), (1.0, 1.0)), line((2.0, 0.0), (2.0, 4.0))],
            cells: vec![],
            cell_index: crate::maklink::CellIndex::new(&[]),
            adjacency: Default::default(),
            winding_points: vec![],
        };
        let c = Corridor {
            lines: vec![0, 1],
            waypoints: vec![Point::ZERO, Point::new(1.0, 0.0), Point::new(2.0, 2.0), {
                Point::new(3.0, 0.0)
            }],
            length: 0.0,
        };
        (m, c)
    }

    #[test]
    fn length_is_eq_9_at_hand_computed_points() {
        let (m, c) = corridor();
        let f = PathObjective::new(&m, &c);
        assert_eq!(f.dim(), 2);
        // Travel runs left to right: γ = 0 is each line's upper (left-hand) end.
        // γ = (0.5, 1): W1 = (1, 0), W2 = (2, 0): a straight line of length 3.
        assert!((f.length(&[0.5, 1.0]) - 3.0).abs() < 1e-15);
        assert_eq!(f.line_gammas(&[0.5, 1.0]), vec![0.5, 0.0]);
        // γ = (0, 0.5): W1 = (1, 1), W2 = (2, 2): √2 + √2 + √5.
        let expected = 2.0 * 2f64.sqrt() + 5f64.sqrt();
        assert!((f.length(&[0.0, 0.5]) - expected).abs() < 1e-12);
        assert_eq!(f.points(&[0.0, 0.5])[2], Point::new(2.0, 2.0));
        // Out-of-range γ is clamped to the line's end (never beyond the obstacle corner).
        assert_eq!(f.length(&[7.0, -3.0]), f.length(&[1.0, 0.0]));
        assert_eq!(f.points(&[7.0, -3.0])[1], Point::new(1.0, -1.0));
        assert_eq!(f.line_gammas(&[7.0, -3.0]), vec![0.0, 1.0]);
    }
}
