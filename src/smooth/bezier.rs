//! The cubic Bezier curve B(t) = (1−t)³T0 + 3(1−t)²t T1 + 3(1−t)t² T2 + t³T3, t ∈ [0, 1], its
//! derivatives, its analytic curvature, and the paper's three-point curvature estimate (§5).

use crate::geometry::{Point, cross};

/// Samples checked together by [`CubicBezier::curvature_within`] before it may stop.
const BLOCK: usize = 8;

/// |B'|² below this is a stop (|B'| < 10⁻¹², where [`CubicBezier::curvature`] says ∞).
const STOPPED: f64 = 1e-24;

/// How far below the screened maximum [`CubicBezier::max_curvature`] still evaluates the
/// analytic formula (relative, on κ²). The power basis differs from the Bernstein form by a few
/// units in the 16th digit where the speed is not tiny against the control polygon (the
/// smoother's arms are at least 10⁻⁴ of their segment), so 10⁻⁶ leaves orders to spare.
const SCREEN_MARGIN: f64 = 1e-6;

/// B'(t) and B'(t) × B''(t) in the power basis: B' = v0 + v1·t + v2·t², B' × B'' = k0 + k1·t
/// + k2·t² (the cubic term cancels), for evaluating the curvature at many t cheaply.
struct PowerTerms {
    v: [Point; 3],
    k: [f64; 3],
}

impl PowerTerms {
    fn new(c: &CubicBezier) -> Self {
        let [a, b, c, d] = c.control;
        let (p0, p1, p2) = ((b - a) * 3.0, (c - b) * 3.0, (d - c) * 3.0);
        let (v0, v1, v2) = (p0, (p1 - p0) * 2.0, p0 - p1 * 2.0 + p2);
        Self {
            v: [v0, v1, v2],
            k: [cross(v0, v1), 2.0 * cross(v0, v2), cross(v1, v2)],
        }
    }

    /// (B' × B'', |B'|²) at t.
    #[inline]
    fn at(&self, t: f64) -> (f64, f64) {
        let [v0, v1, v2] = self.v;
        let [k0, k1, k2] = self.k;
        let v = v0 + (v1 + v2 * t) * t;
        (k0 + (k1 + k2 * t) * t, v.length_squared())
    }

    /// κ(t)² (∞ where the curve stops).
    fn squared_curvature(&self, t: f64) -> f64 {
        let (k, s2) = self.at(t);
        if s2 < STOPPED {
            f64::INFINITY
        } else {
            k * k / (s2 * s2 * s2)
        }
    }
}

/// A cubic Bezier curve by its four control points T0 … T3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicBezier {
    pub control: [Point; 4],
}

impl CubicBezier {
    pub fn new(t0: Point, t1: Point, t2: Point, t3: Point) -> Self {
        Self {
            control: [t0, t1, t2, t3],
        }
    }

    /// B(t).
    pub fn point(&self, t: f64) -> Point {
        let [a, b, c, d] = self.control;
        let s = 1.0 - t;
        a * (s * s * s) + b * (3.0 * s * s * t) + c * (3.0 * s * t * t) + d * (t * t * t)
    }

    /// B'(t).
    pub fn velocity(&self, t: f64) -> Point {
        let [a, b, c, d] = self.control;
        let s = 1.0 - t;
        (b - a) * (3.0 * s * s) + (c - b) * (6.0 * s * t) + (d - c) * (3.0 * t * t)
    }

    /// B''(t).
    pub fn acceleration(&self, t: f64) -> Point {
        let [a, b, c, d] = self.control;
        (c - b * 2.0 + a) * (6.0 * (1.0 - t)) + (d - c * 2.0 + b) * (6.0 * t)
    }

    /// The analytic curvature |x'y'' − y'x''| / |B'|³ at t (∞ where the curve stops).
    pub fn curvature(&self, t: f64) -> f64 {
        let v = self.velocity(t);
        let speed = v.length();
        if speed < 1e-12 {
            return f64::INFINITY;
        }
        cross(v, self.acceleration(t)).abs() / (speed * speed * speed)
    }

    /// The largest analytic curvature over `n` + 1 evenly spaced values of t.
    ///
    /// The samples are screened with the squared curvature in the power basis (see
    /// [`Self::curvature_within`]; no root), and [`Self::curvature`] is evaluated only at those
    /// within [`SCREEN_MARGIN`] of the screened maximum: the same value as evaluating it at
    /// every sample, as the two agree far closer than the margin.
    pub fn max_curvature(&self, n: usize) -> f64 {
        let terms = PowerTerms::new(self);
        let screened: Vec<f64> = (0..=n)
            .map(|i| terms.squared_curvature(i as f64 / n as f64))
            .collect();
        if screened.iter().any(|s| !s.is_finite()) {
            // A stop (κ = ∞) or a NaN: every sample, as written.
            return self.max_curvature_everywhere(n);
        }
        let top = screened.iter().fold(0.0f64, |m, &s| m.max(s));
        let floor = top * (1.0 - SCREEN_MARGIN);
        (0..=n)
            .filter(|&i| screened[i] >= floor)
            .map(|i| self.curvature(i as f64 / n as f64))
            .fold(0.0, f64::max)
    }

    /// [`Self::max_curvature`] by evaluating [`Self::curvature`] at every sample.
    fn max_curvature_everywhere(&self, n: usize) -> f64 {
        (0..=n)
            .map(|i| self.curvature(i as f64 / n as f64))
            .fold(0.0, f64::max)
    }

    /// Whether `max_curvature(n) <= kappa` (to rounding), stopping at the first block of samples
    /// with one over `kappa`.
    ///
    /// The smoother asks this for every arm length it tries, so it is computed without a square
    /// root or a division: in the power basis B'(t) = v0 + v1·t + v2·t² and
    /// B'(t) × B''(t) = k0 + k1·t + k2·t², and κ(t) > κ_max ⇔ (B' × B'')² > κ_max²·|B'|⁶. The
    /// samples go in blocks of [`BLOCK`] with no exit inside a block, so that they vectorise.
    pub fn curvature_within(&self, n: usize, kappa: f64) -> bool {
        // A negative or NaN bound holds nowhere.
        if kappa.is_nan() || kappa < 0.0 {
            return false;
        }
        let terms = PowerTerms::new(self);
        let kappa2 = kappa * kappa;
        // Where the curve stops, κ is ∞: over any finite bound (as [`Self::curvature`] says).
        let stopped_is_over = kappa.is_finite();
        let over = |i: usize| {
            let (k, s2) = terms.at(i as f64 / n as f64);
            if s2 < STOPPED {
                stopped_is_over
            } else {
                k * k > kappa2 * (s2 * s2 * s2)
            }
        };
        // The two ends first: κ there grows as 1/s² as the arms (s) shorten, so most of the
        // arms the smoother tries, too short, are over κ at an end. The verdict is the same
        // (whether any sample is over).
        if over(0) || over(n) {
            return false;
        }
        let mut i = 0;
        while i <= n {
            let end = (i + BLOCK).min(n + 1);
            if (i..end).fold(false, |any, j| any | over(j)) {
                return false;
            }
            i = end;
        }
        true
    }

    /// Points along the curve at most `spacing` apart, from T0 to T3: t ∈ [0, 1] is cut into 8
    /// parts, and each part evenly into as many steps as its own speed bound needs. On a part
    /// [a, b] the velocity is a quadratic Bezier whose control points are the blossom values
    /// D(a, a), D(a, b), D(b, b) of B'; |B'| stays below the largest of their lengths (the
    /// norm is convex), so the bound is rigorous and much tighter than one for the whole curve.
    pub fn sample(&self, spacing: f64) -> Vec<Point> {
        const PARTS: usize = 8;
        let [a, b, c, d] = self.control;
        let (p0, p1, p2) = ((b - a) * 3.0, (c - b) * 3.0, (d - c) * 3.0);
        let blossom = |u: f64, v: f64| {
            p0 * ((1.0 - u) * (1.0 - v)) + p1 * ((1.0 - u) * v + u * (1.0 - v)) + p2 * (u * v)
        };
        let part = |k: usize| (k as f64 / PARTS as f64, (k + 1) as f64 / PARTS as f64);
        let counts: [usize; PARTS] = std::array::from_fn(|k| {
            let (t0, t1) = part(k);
            let bound = blossom(t0, t0)
                .length()
                .max(blossom(t0, t1).length())
                .max(blossom(t1, t1).length());
            ((bound * (t1 - t0) / spacing).ceil() as usize).max(1)
        });
        // Reserved once (a hint only: capped, and saturating for a degenerate spacing).
        let total = counts.iter().fold(1usize, |sum, &n| sum.saturating_add(n));
        let mut out = Vec::with_capacity(total.min(1 << 20));
        out.push(a);
        for (k, &n) in counts.iter().enumerate() {
            let (t0, t1) = part(k);
            out.extend((1..=n).map(|i| self.point(t0 + (t1 - t0) * i as f64 / n as f64)));
        }
        if let Some(last) = out.last_mut() {
            *last = d;
        }
        out
    }

    /// The arc length, by Gauss–Legendre quadrature (5 points) on 16 sub-intervals.
    pub fn length(&self) -> f64 {
        const X: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let m = 16;
        let h = 1.0 / m as f64;
        (0..m)
            .map(|k| {
                let mid = (k as f64 + 0.5) * h;
                X.iter()
                    .zip(W)
                    .map(|(&x, w)| w * self.velocity(mid + x * h / 2.0).length())
                    .sum::<f64>()
                    * h
                    / 2.0
            })
            .sum()
    }
}

/// The paper's curvature estimate (§5, Eq. 12): the inverse radius of the circle through three
/// consecutive points a1, a2, a3 of the sampled curve. With G = a1 − a2 and Z = a3 − a2 and
/// U = x² + y², P = 2·|x_G y_Z − x_Z y_G| / |(U_G x_Z − U_Z x_G, U_G y_Z − U_Z y_G)|
/// (0 for collinear points).
pub fn three_point_curvature(a1: Point, a2: Point, a3: Point) -> f64 {
    let (g, z) = (a1 - a2, a3 - a2);
    let (ug, uz) = (g.length_squared(), z.length_squared());
    let denominator = Point::new(ug * z.x - uz * g.x, ug * z.y - uz * g.y).length();
    if denominator < 1e-300 {
        return 0.0;
    }
    2.0 * cross(g, z).abs() / denominator
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_interpolates_its_ends_with_tangents_along_the_control_polygon() {
        let b = CubicBezier::new(
            Point::ZERO,
            Point::new(1.0, 0.0),
            Point::new(2.0, 1.0),
            Point::new(2.0, 2.0),
        );
        assert_eq!(b.point(0.0), Point::ZERO);
        assert_eq!(b.point(1.0), Point::new(2.0, 2.0));
        assert_eq!(b.velocity(0.0), Point::new(3.0, 0.0));
        assert_eq!(b.velocity(1.0), Point::new(0.0, 3.0));
        // B(1/2) = (T0 + 3T1 + 3T2 + T3) / 8.
        assert!(b.point(0.5).distance(Point::new(11.0 / 8.0, 5.0 / 8.0)) < 1e-15);
        // κ(0) = (2/3)·|(T1 − T0) × (T2 − T1)| / |T1 − T0|³ = 2/3.
        assert!((b.curvature(0.0) - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_fast_curvature_check_gives_the_sampled_maximums_verdict() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
        let mut point = || Point::new(rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0));
        for _ in 0..2000 {
            let b = CubicBezier::new(point(), point(), point(), point());
            let max = b.max_curvature(256);
            // Away from the maximum by more than rounding: the same verdict as the maximum's.
            for kappa in [0.0, max * 0.999, max * 1.001, max * 10.0, f64::INFINITY] {
                assert_eq!(
                    b.curvature_within(256, kappa),
                    max <= kappa,
                    "{b:?} {kappa}"
                );
            }
            assert!(!b.curvature_within(256, -1.0) && !b.curvature_within(256, f64::NAN));
        }
        // A curve that stops (T0 = T1 = T2): κ is ∞ there, over every finite bound.
        let stops = CubicBezier::new(Point::ZERO, Point::ZERO, Point::ZERO, Point::new(1.0, 1.0));
        assert!(!stops.curvature_within(16, 1e9));
        assert!(stops.curvature_within(16, f64::INFINITY));
    }

    #[test]
    fn the_screened_maximum_is_the_maximum_of_every_sample() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
        for i in 0..3000 {
            // Random curves, and the smoother's: short arms (down to 10⁻⁴ of the segment).
            let b = if i % 2 == 0 {
                let mut p =
                    || Point::new(rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0));
                CubicBezier::new(p(), p(), p(), p())
            } else {
                let (a, e) = (Point::ZERO, Point::new(rng.random_range(0.1..30.0), 0.0));
                let turn = |r: f64| Point::new(r.cos(), r.sin());
                let s = 10f64.powf(rng.random_range(-4.0..-0.3)) * e.x;
                let (ta, tb) = (
                    turn(rng.random_range(-1.5..1.5)),
                    turn(rng.random_range(-1.5..1.5)),
                );
                CubicBezier::new(a, a + ta * s, e - tb * s, e)
            };
            for n in [8, 64, 256] {
                assert_eq!(
                    b.max_curvature(n),
                    b.max_curvature_everywhere(n),
                    "{b:?} {n}"
                );
            }
        }
        let stops = CubicBezier::new(Point::ZERO, Point::ZERO, Point::ZERO, Point::new(1.0, 1.0));
        assert_eq!(stops.max_curvature(16), f64::INFINITY);
    }

    #[test]
    fn a_quarter_circle_has_curvature_near_one_over_its_radius() {
        // The classic approximation: arms of 0.5523·r.
        let (r, k) = (2.0, 0.552_284_749_831);
        let b = CubicBezier::new(
            Point::new(r, 0.0),
            Point::new(r, k * r),
            Point::new(k * r, r),
            Point::new(0.0, r),
        );
        let max = b.max_curvature(200);
        assert!((max - 1.0 / r).abs() < 0.01, "{max}");
        assert!((b.length() - std::f64::consts::FRAC_PI_2 * r).abs() < 1e-3);
        // The three-point estimate on close samples agrees with the analytic curvature.
        let pts = b.sample(0.01);
        let mid = pts.len() / 2;
        let est = three_point_curvature(pts[mid - 1], pts[mid], pts[mid + 1]);
        assert!((est - b.curvature(0.5)).abs() < 1e-3, "{est}");
    }

    #[test]
    fn three_points_on_a_circle_give_its_inverse_radius() {
        let r = 3.0;
        let at = |a: f64| Point::new(r * a.cos(), r * a.sin());
        let k = three_point_curvature(at(0.1), at(0.5), at(1.3));
        assert!((k - 1.0 / r).abs() < 1e-12, "{k}");
        assert_eq!(
            three_point_curvature(Point::ZERO, Point::new(1.0, 1.0), Point::new(2.0, 2.0)),
            0.0
        );
    }

    #[test]
    fn samples_are_dense_enough_and_not_wasteful() {
        // A tight turn with short arms: the whole-curve speed bound would oversample ~3×.
        let b = CubicBezier::new(
            Point::ZERO,
            Point::new(0.3, 0.0),
            Point::new(9.7, 0.2),
            Point::new(10.0, 3.0),
        );
        let pts = b.sample(0.05);
        assert!(pts.windows(2).all(|w| w[0].distance(w[1]) <= 0.05 + 1e-12));
        let needed = (b.length() / 0.05).ceil() as usize;
        assert!(pts.len() < 2 * needed, "{} samples for {needed}", pts.len());
        assert!(
            pts.len() > needed,
            "spacing ≤ 0.05 needs more than length / 0.05 points"
        );
    }

    #[test]
    fn samples_are_dense_enough() {
        let b = CubicBezier::new(
            Point::ZERO,
            Point::new(5.0, 3.0),
            Point::new(-2.0, 4.0),
            Point::new(3.0, 3.0),
        );
        let pts = b.sample(0.1);
        assert!(pts.windows(2).all(|w| w[0].distance(w[1]) <= 0.1 + 1e-12));
        assert_eq!(pts.first(), Some(&Point::ZERO));
        assert_eq!(pts.last(), Some(&Point::new(3.0, 3.0)));
    }
}
