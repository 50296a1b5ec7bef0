//! The paper's path objective (§4.3, Eqs. 8–9) as a function of γ ∈ [0, 1]^d, ready for an
//! optimiser: each waypoint W_i(γ_i) = W_i¹ + (W_i² − W_i¹)·γ_i slides along its Maklink line
//! L_i, and the value is the length of S → W_1 … W_d → T.
//!
//! Clamping γ to [0, 1] is what keeps the path off the obstacle corners: a line end is either
//! a configuration-space polygon vertex or a foot on a polygon edge, both already at distance
//! ≥ R from the obstacle, and consecutive waypoints lie in the closure of one convex cell, so
//! every segment of the path stays in the free space whatever γ the optimiser tries.

use std::ops::Range;

use super::Objective;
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

/// [`PathObjective::length`] as an [`Objective`], with the shortcut the mutation operator
/// uses: for a γ that differs from the base only in γ_lo..γ_hi, only the segments from W_lo to
/// W_hi+1 are measured again (a block mutant moves a few waypoints of a hundred).
#[derive(Debug, Clone)]
pub struct PathLength<'a> {
    f: &'a PathObjective,
    /// The base's segment lengths: S → W_1, W_1 → W_2, …, W_d → T.
    segments: Vec<f64>,
    /// The base's length.
    total: f64,
}

impl<'a> PathLength<'a> {
    pub fn new(f: &'a PathObjective) -> Self {
        Self {
            f,
            segments: Vec::with_capacity(f.dim() + 1),
            total: f64::NAN,
        }
    }
}

/// P_0 = S, P_i = W_i(γ_i), P_(d+1) = T.
fn point(f: &PathObjective, gammas: &[f64], i: usize) -> Point {
    match i {
        0 => f.start,
        _ if i > gammas.len() => f.goal,
        _ => f.waypoint(i - 1, gammas[i - 1]),
    }
}

impl Objective for PathLength<'_> {
    fn value(&mut self, x: &[f64]) -> f64 {
        self.f.length(x)
    }

    fn set_base(&mut self, x: &[f64]) {
        let f = self.f;
        self.segments.clear();
        self.segments
            .extend((0..=x.len()).map(|i| point(f, x, i).distance(point(f, x, i + 1))));
        self.total = self.f.length(x);
    }

    fn value_near(&mut self, x: &[f64], changed: Range<usize>) -> f64 {
        // Segment j joins P_j and P_(j+1); γ_i is P_(i+1): segments lo..=hi change.
        if self.segments.len() != x.len() + 1 {
            return self.f.length(x);
        }
        if changed.is_empty() {
            return self.total;
        }
        let (lo, hi) = (changed.start, changed.end.min(x.len()));
        let mut sum = self.total;
        let mut prev = point(self.f, x, lo);
        for j in lo..=hi {
            let next = point(self.f, x, j + 1);
            sum += prev.distance(next) - self.segments[j];
            prev = next;
        }
        sum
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
            cells: Default::default(),
            cell_index: crate::maklink::CellIndex::new(&Default::default()),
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
    fn lengths_near_the_base_match_the_full_length() {
        let (m, c) = corridor();
        let f = PathObjective::new(&m, &c);
        let mut p = PathLength::new(&f);
        let base = [0.3, 0.8];
        p.set_base(&base);
        assert_eq!(p.value_near(&base, 0..0), f.length(&base));
        for (x, changed) in [
            ([0.9, 0.8], 0..1),
            ([0.3, 0.1], 1..2),
            ([0.0, 1.0], 0..2),
            ([0.9, 0.8], 0..2),
        ] {
            let near = p.value_near(&x, changed.clone());
            assert!((near - f.length(&x)).abs() < 1e-12, "{x:?} {changed:?}");
        }
        p.set_base(&[0.0, 1.0]);
        assert!((p.value_near(&[0.0, 0.5], 1..2) - f.length(&[0.0, 0.5])).abs() < 1e-12);
    }

    #[test]
    fn lengths_near_the_base_match_on_a_long_corridor() {
        // 40 vertical lines at x = 1..40, from y = −1 to y = 2 + (i mod 3).
        let lines: Vec<MaklinkLine> = (0..40)
            .map(|i| MaklinkLine {
                a: Point::new(1.0 + i as f64, -1.0),
                b: Point::new(1.0 + i as f64, 2.0 + (i % 3) as f64),
                cells: [i, i + 1],
            })
            .collect();
        let mut waypoints = vec![Point::ZERO];
        waypoints.extend(lines.iter().map(|l| l.midpoint()));
        waypoints.push(Point::new(41.0, 0.5));
        let c = Corridor {
            lines: (0..40).collect(),
            waypoints,
            length: 0.0,
        };
        let (mut m, _) = corridor();
        m.lines = lines;
        let f = PathObjective::new(&m, &c);
        let mut p = PathLength::new(&f);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut base: Vec<f64> = (0..40).map(|_| next()).collect();
        for round in 0..200 {
            p.set_base(&base);
            let lo = (next() * 40.0) as usize;
            let hi = (lo + 1 + (next() * 10.0) as usize).min(40);
            let mut x = base.clone();
            x[lo..hi].iter_mut().for_each(|g| *g = next());
            let near = p.value_near(&x, lo..hi);
            assert!(
                (near - f.length(&x)).abs() < 1e-12,
                "round {round}: {lo}..{hi}"
            );
            if round % 3 == 0 {
                base = x;
            }
        }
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
