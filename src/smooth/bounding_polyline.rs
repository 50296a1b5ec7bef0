//! Algorithm 3's bounding polyline of a cubic Bezier piece (§5, Fig. 7): T0, the midpoints
//! A1 = (T0 + T1)/2, A2 = (T1 + T2)/2, A3 = (T2 + T3)/2, and T3. A1 is kept only when T1 lies
//! on the side of the chord T0T3 the curve bulges to, and A3 only when T2 does; otherwise
//! ("beneath the curve", Figs. 7(c)–(d)) the polyline goes straight to A2 or from A2 to T3.
//! The paper checks this polyline, instead of the control points' convex hull, against the
//! obstacles.

use super::bezier::CubicBezier;
use crate::geometry::{Point, cross};

/// {T0, (A1), A2, (A3), T3}.
pub fn bounding_polyline(curve: &CubicBezier) -> Vec<Point> {
    let [t0, t1, t2, t3] = curve.control;
    let chord = t3 - t0;
    let side = |p: Point| cross(chord, p - t0);
    let bulge = side(curve.point(0.5));
    let mut out = vec![t0];
    if side(t1) * bulge >= 0.0 {
        out.push((t0 + t1) / 2.0);
    }
    out.push((t1 + t2) / 2.0);
    if side(t2) * bulge >= 0.0 {
        out.push((t2 + t3) / 2.0);
    }
    out.push(t3);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arch_keeps_all_three_midpoints_and_an_s_curve_drops_one() {
        let arch = CubicBezier::new(
            Point::ZERO,
            Point::new(1.0, 1.0),
            Point::new(3.0, 1.0),
            Point::new(4.0, 0.0),
        );
        assert_eq!(
            bounding_polyline(&arch),
            vec![
                Point::ZERO,
                Point::new(0.5, 0.5),
                Point::new(2.0, 1.0),
                Point::new(3.5, 0.5),
                Point::new(4.0, 0.0)
            ]
        );
        // T1 above, T2 below the chord, bulging up at t = 1/2 (T1 further out): A3 is dropped.
        let s = CubicBezier::new(
            Point::ZERO,
            Point::new(1.0, 2.0),
            Point::new(3.0, -1.0),
            Point::new(4.0, 0.0),
        );
        let p = bounding_polyline(&s);
        assert_eq!(p.len(), 4);
        assert_eq!(p[2], Point::new(2.0, 0.5));
        assert_eq!(p[3], Point::new(4.0, 0.0));
    }
}
