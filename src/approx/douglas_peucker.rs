//! Classic Douglas–Peucker simplification of a closed contour (paper §3, Eqs. 1–2).
//!
//! The ring is split at its two farthest-apart points; each of the two chains is simplified
//! recursively, keeping a chain as one edge when no point deviates from the line through its
//! end points by more than ε (perpendicular distance to the *line*, Eq. 2).

use crate::geometry::{Point, cross, farthest_pair};

/// Indices (ascending, starting at the first split point) of the contour points the closed
/// Douglas–Peucker simplification keeps. At least two for any ring of two or more points;
/// exactly two means the whole ring lies within ε of one line.
pub fn douglas_peucker_closed(ring: &[Point], epsilon: f64) -> Vec<usize> {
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

/// The contour's DP polygon: the kept points in ring order.
pub fn douglas_peucker_ring(ring: &[Point], epsilon: f64) -> Vec<Point> {
    douglas_peucker_closed(ring, epsilon)
        .into_iter()
        .map(|k| ring[k])
        .collect()
}

/// Pushes the interior points kept on the chain `from..to` (indices modulo the ring length,
/// `to > from`), in order, excluding both end points.
fn simplify_chain(ring: &[Point], from: usize, to: usize, epsilon: f64, kept: &mut Vec<usize>) {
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
        let (far, dmax) = (a + 1..b)
            .map(|k| {
                let d = if len > 0.0 {
                    cross(dir, ring[k % n] - pa).abs() / len
                } else {
                    ring[k % n].distance(pa)
                };
                (k, d)
            })
            .fold(
                (a, -1.0),
                |best, cur| if cur.1 > best.1 { cur } else { best },
            );
        if dmax > epsilon {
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

    #[test]
    fn square_with_a_bump_keeps_the_bump_only_for_small_epsilon() {
        let ring = vec![
            Point::new(0., 0.),
            Point::new(2., 0.),
            Point::new(2., 0.9),
            Point::new(2.3, 1.0),
            Point::new(2., 1.1),
            Point::new(2., 2.),
            Point::new(0., 2.),
        ];
        assert_eq!(douglas_peucker_ring(&ring, 0.1).len(), 7);
        assert_eq!(douglas_peucker_ring(&ring, 0.28).len(), 5);
        assert_eq!(douglas_peucker_ring(&ring, 0.5).len(), 4);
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
