//! Classic Douglas–Peucker simplification of a closed contour (paper §3, Eqs. 1–2).
//!
//! The ring is split at its two farthest-apart points; each of the two chains is simplified
//! recursively, keeping a chain as one edge when no point deviates from the line through its
//! end points by more than ε (perpendicular distance to the *line*, Eq. 2).

use crate::geometry::{
    EPS, Point, SegmentIntersection, cross, farthest_pair, segment_intersection,
};

/// The DP tolerance: one ε for the whole ring (the paper's), or one per contour point (stage
/// 2b refines a ring only near where it closed a passage). A chain is kept as one edge when
/// no point deviates by more than its own tolerance; otherwise it is split at its farthest
/// point (as the paper has it) when that one exceeds its tolerance, else at the point that
/// exceeds its tolerance most, so a finer stretch adds vertices only near itself.
#[derive(Debug, Clone, Copy)]
pub enum Tolerance<'a> {
    Uniform(f64),
    PerPoint(&'a [f64]),
}

/// Indices (ascending, starting at the first split point) of the contour points the closed
/// Douglas–Peucker simplification keeps. At least two for any ring of two or more points;
/// exactly two means the whole ring lies within ε of one line.
pub fn douglas_peucker_closed(ring: &[Point], epsilon: f64) -> Vec<usize> {
    douglas_peucker_closed_with(ring, Tolerance::Uniform(epsilon))
}

/// [`douglas_peucker_closed`] with a per-point tolerance (`PerPoint` has one per ring point).
pub fn douglas_peucker_closed_with(ring: &[Point], epsilon: Tolerance<'_>) -> Vec<usize> {
    let n = ring.len();
    let Some((i, j)) = farthest_pair(ring) else {
        return (0..n).collect();
    };
    let mut kept = vec![i];
    simplify_chain(ring, i, j, epsilon, &mut kept);
    kept.push(j);
    simplify_chain(ring, j, i + n, epsilon, &mut kept);
    kept
}

/// [`douglas_peucker_closed`], refined until the kept points form a simple ring: while two
/// simplified edges cross (thin curved obstacles, where the two sides are simplified apart), each
/// crossing edge is split at its farthest contour point, as DP would at a smaller ε (the
/// topology-preserving variant of Saalfeld 1999). Ends with the plain result if no split helps.
pub fn douglas_peucker_closed_simple(ring: &[Point], epsilon: f64) -> Vec<usize> {
    douglas_peucker_closed_simple_with(ring, Tolerance::Uniform(epsilon))
}

/// [`douglas_peucker_closed_simple`] with a per-point tolerance.
pub fn douglas_peucker_closed_simple_with(ring: &[Point], epsilon: Tolerance<'_>) -> Vec<usize> {
    make_simple(ring, douglas_peucker_closed_with(ring, epsilon))
}

/// The splits of [`douglas_peucker_closed_simple`] applied to `kept`, the plain closed DP of
/// `ring` (so a caller that needs both runs DP once).
pub fn make_simple(ring: &[Point], mut kept: Vec<usize>) -> Vec<usize> {
    let n = ring.len();
    for _ in 0..n {
        let m = kept.len();
        if m < 3 {
            return kept;
        }
        let poly: Vec<Point> = kept.iter().map(|&k| ring[k]).collect();
        let edges: Vec<(Point, Point)> = crate::geometry::ring_edges(&poly).collect();
        let mut crossing = vec![false; m];
        // Only edges whose boxes overlap can meet.
        crate::geometry::overlapping_pairs(&edges, EPS, |i, j| {
            let adjacent = j == i + 1 || (i == 0 && j == m - 1);
            let ((a, b), (c, d)) = (edges[i], edges[j]);
            let meets = if adjacent {
                segment_intersection(a, b, c, d, EPS).is_some_and(
                    |x| !matches!(x, SegmentIntersection::Point(p) if p == b || p == a),
                )
            } else {
                segment_intersection(a, b, c, d, EPS).is_some()
            };
            if meets {
                crossing[i] = true;
                crossing[j] = true;
            }
            false
        });
        if !crossing.contains(&true) {
            return kept;
        }
        let mut splits: Vec<usize> = Vec::new();
        for (e, _) in crossing.iter().enumerate().filter(|(_, c)| **c) {
            let (from, to) = (kept[e], kept[(e + 1) % m]);
            let span = (to + n - from) % n;
            let (pa, pb) = (ring[from], ring[to]);
            let far = (1..span).map(|s| (from + s) % n).max_by(|&x, &y| {
                line_distance(ring[x], pa, pb).total_cmp(&line_distance(ring[y], pa, pb))
            });
            splits.extend(far);
        }
        if splits.is_empty() {
            return kept;
        }
        kept.extend(splits);
        let start = kept[0];
        kept.sort_unstable_by_key(|&k| (k + n - start) % n);
        kept.dedup();
    }
    kept
}

fn line_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = b - a;
    let len = d.length();
    if len > 0.0 {
        cross(d, p - a).abs() / len
    } else {
        p.distance(a)
    }
}

/// The contour's DP polygon: the kept points in ring order.
pub fn douglas_peucker_ring(ring: &[Point], epsilon: f64) -> Vec<Point> {
    douglas_peucker_ring_with(ring, Tolerance::Uniform(epsilon))
}

/// [`douglas_peucker_ring`] with a per-point tolerance.
pub fn douglas_peucker_ring_with(ring: &[Point], epsilon: Tolerance<'_>) -> Vec<Point> {
    douglas_peucker_closed_with(ring, epsilon)
        .into_iter()
        .map(|k| ring[k])
        .collect()
}

/// Pushes the interior points kept on the chain `from..to` (indices modulo the ring length,
/// `to > from`), in order, excluding both end points.
fn simplify_chain(
    ring: &[Point],
    from: usize,
    to: usize,
    epsilon: Tolerance<'_>,
    kept: &mut Vec<usize>,
) {
    let n = ring.len();
    // Explicit stack: contours of large obstacles can be thousands of points long.
    let mut stack = vec![(from, to)];
    let mut found = Vec::new();
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = (ring[a % n], ring[b % n]);
        let dir = pb - pa;
        let len = dir.length();
        let deviation = |k: usize| {
            if len > 0.0 {
                cross(dir, ring[k % n] - pa).abs() / len
            } else {
                ring[k % n].distance(pa)
            }
        };
        // The farthest point, as the paper has it; with a tolerance per point, where it is
        // within its own tolerance, the point exceeding its tolerance most (if any). So a
        // chain the one-ε DP would split is split where that DP splits it, and the extra
        // vertices of a finer stretch stay within the chains that hold it: refining one
        // stretch leaves the rest of the outline as it was.
        let (mut far, mut dmax) = (a, f64::NEG_INFINITY);
        let (mut over, mut excess) = (a, 0.0);
        for k in a + 1..b {
            let d = deviation(k);
            if d > dmax {
                (far, dmax) = (k, d);
            }
            if let Tolerance::PerPoint(t) = epsilon
                && d - t[k % n] > excess
            {
                (over, excess) = (k, d - t[k % n]);
            }
        }
        let split = match epsilon {
            Tolerance::Uniform(e) => Some(far).filter(|_| dmax > e),
            Tolerance::PerPoint(t) if dmax > t[far % n] => Some(far),
            Tolerance::PerPoint(_) => Some(over).filter(|_| excess > 0.0),
        };
        if let Some(far) = split {
            found.push(far);
            stack.push((a, far));
            stack.push((far, b));
        }
    }
    found.sort_unstable();
    kept.extend(found.into_iter().map(|k| k % n));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 square with a 0.3 bump on its right side.
    fn square_with_a_bump() -> Vec<Point> {
        vec![
            Point::new(0., 0.),
            Point::new(2., 0.),
            Point::new(2., 0.9),
            Point::new(2.3, 1.0),
            Point::new(2., 1.1),
            Point::new(2., 2.),
            Point::new(0., 2.),
        ]
    }

    #[test]
    fn square_with_a_bump_keeps_the_bump_only_for_small_epsilon() {
        let ring = square_with_a_bump();
        assert_eq!(douglas_peucker_ring(&ring, 0.1).len(), 7);
        assert_eq!(douglas_peucker_ring(&ring, 0.28).len(), 5);
        assert_eq!(douglas_peucker_ring(&ring, 0.5).len(), 4);
    }

    #[test]
    fn per_point_tolerance_refines_only_where_it_is_fine() {
        // Two bumps of 0.3 on a 2 × 2 square: at ε = 0.5 neither is kept; with 0.1 at the
        // right bump's points only, that bump alone is kept.
        let mut ring = square_with_a_bump();
        ring.extend([
            Point::new(0., 1.1),
            Point::new(-0.3, 1.0),
            Point::new(0., 0.9),
        ]);
        let coarse = douglas_peucker_ring(&ring, 0.5);
        let uniform = vec![0.5; ring.len()];
        assert_eq!(
            douglas_peucker_ring_with(&ring, Tolerance::PerPoint(&uniform)),
            coarse
        );
        let mut local = uniform.clone();
        for t in &mut local[2..5] {
            *t = 0.1;
        }
        let fine = douglas_peucker_ring_with(&ring, Tolerance::PerPoint(&local));
        assert!(fine.contains(&Point::new(2.3, 1.0)), "{fine:?}");
        assert!(!fine.contains(&Point::new(-0.3, 1.0)), "{fine:?}");
        assert!(!coarse.contains(&Point::new(2.3, 1.0)), "{coarse:?}");
    }

    #[test]
    fn a_finer_stretch_keeps_every_vertex_of_the_coarse_simplification() {
        // A wobbly ring of 400 points: lowering the tolerance on 20 of them keeps every
        // vertex the one-ε DP keeps and adds vertices only in the chains holding the stretch.
        let ring: Vec<Point> = (0..400)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 400.0;
                let r = 10.0 + 0.4 * (7.0 * a).sin() + 0.15 * (23.0 * a).cos();
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let coarse = douglas_peucker_closed(&ring, 0.5);
        let mut local = vec![0.5; ring.len()];
        for t in &mut local[100..120] {
            *t = 0.01;
        }
        let fine = douglas_peucker_closed_with(&ring, Tolerance::PerPoint(&local));
        assert!(
            coarse.iter().all(|k| fine.contains(k)),
            "{coarse:?} ⊄ {fine:?}"
        );
        assert!(
            fine.len() > coarse.len() + 5,
            "{} vs {}",
            fine.len(),
            coarse.len()
        );
        // The added vertices lie between the coarse vertices around the stretch.
        let (lo, hi) = (
            coarse
                .iter()
                .copied()
                .filter(|&k| k <= 100)
                .max()
                .unwrap_or(0),
            coarse
                .iter()
                .copied()
                .filter(|&k| k >= 119)
                .min()
                .unwrap_or(400),
        );
        for k in fine.iter().filter(|k| !coarse.contains(k)) {
            assert!((lo..=hi).contains(k), "vertex {k} outside {lo}..={hi}");
        }
    }
    #[test]
    fn thin_ring_collapses_to_two_points() {
        let ring = vec![
            Point::new(0., 0.),
            Point::new(5., 0.),
            Point::new(5., 0.1),
            Point::new(0., 0.1),
        ];
        assert_eq!(douglas_peucker_closed(&ring, 0.5).len(), 2);
    }

    #[test]
    fn thin_hook_is_refined_until_simple() {
        // A thin crescent: classic DP at a large ε crosses its own sides.
        let outer: Vec<Point> = (0..=60)
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / 60.0;
                Point::new(10.0 * a.cos(), 4.0 * a.sin())
            })
            .collect();
        let inner: Vec<Point> = (0..=60)
            .rev()
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / 60.0;
                Point::new(9.6 * a.cos(), 3.3 * a.sin())
            })
            .collect();
        let mut ring: Vec<Point> = outer;
        ring.extend(inner);
        ring.reverse(); // counter-clockwise
        let simple = douglas_peucker_closed_simple(&ring, 2.0);
        let poly: Vec<Point> = simple.iter().map(|&k| ring[k]).collect();
        assert!(crate::geometry::ring_is_simple(&poly, EPS), "{poly:?}");
        assert!(simple.len() >= douglas_peucker_closed(&ring, 2.0).len());
    }

    #[test]
    fn indices_are_in_ring_order() {
        let ring: Vec<Point> = (0..40)
            .map(|k| {
                let a = k as f64 / 40.0 * std::f64::consts::TAU;
                Point::new(a.cos(), a.sin()) * (1.0 + 0.3 * (3.0 * a).sin())
            })
            .collect();
        let idx = douglas_peucker_closed(&ring, 0.05);
        let n = ring.len();
        let steps: usize = (0..idx.len())
            .map(|k| (idx[(k + 1) % idx.len()] + n - idx[k]) % n)
            .sum();
        assert_eq!(
            steps, n,
            "kept indices must go once around the ring: {idx:?}"
        );
    }
}
