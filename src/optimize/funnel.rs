//! The exact corridor optimum: the shortest path from S to T that crosses the corridor's lines
//! L1..Ld in order, i.e. the global minimum of the paper's Eq. (9) over γ ∈ [0,1]^d.
//!
//! The objective is convex (a sum of norms of affine maps of γ), and for a corridor that enters
//! each cell through one line and leaves through the next, the minimum is the string-pulled
//! path through the lines as portals: the simple stupid funnel algorithm (Mononen 2010, after
//! Lee & Preparata 1984), O(d). Corridors that touch a line without crossing into its other
//! cell (possible for Yen's alternatives) are solved by exact coordinate descent instead: each
//! γ_i in turn moves to the point of L_i minimising the distance to its two neighbours
//! (reflection), until no waypoint moves by more than 1e-12 m.

use crate::geometry::{Point, cross, line_intersection, orient, signed_area};
use crate::maklink::{EndCells, Maklink};
use crate::route::Corridor;

/// The optimum of Eq. (9) for one corridor.
#[derive(Debug, Clone, PartialEq)]
pub struct CorridorOptimum {
    /// γ_i ∈ [0, 1] for each line of the corridor (0 at its first end point `a`).
    pub gammas: Vec<f64>,
    /// S, W1(γ1) … Wd(γd), T.
    pub points: Vec<Point>,
    pub length: f64,
    /// Whether the funnel applied (`false`: coordinate descent).
    pub funnel: bool,
}

/// W_i(γ_i) = W_i¹ + (W_i² − W_i¹)·γ_i (Eq. 8) on each line, with S and T at the ends.
pub fn waypoints(maklink: &Maklink, corridor: &Corridor, gammas: &[f64]) -> Vec<Point> {
    let (s, t) = ends(corridor);
    let mut pts = Vec::with_capacity(gammas.len() + 2);
    pts.push(s);
    for (&i, &g) in corridor.lines.iter().zip(gammas) {
        let l = &maklink.lines[i];
        pts.push(l.a + (l.b - l.a) * g);
    }
    pts.push(t);
    pts
}

/// The length of the path S → W1 … Wd → T (Eq. 9).
pub fn path_length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

fn ends(c: &Corridor) -> (Point, Point) {
    let s = c.waypoints.first().copied().unwrap_or_default();
    let t = c.waypoints.last().copied().unwrap_or(s);
    (s, t)
}

/// The exact minimum of Eq. (9) over the corridor's lines.
pub fn corridor_optimum(maklink: &Maklink, corridor: &Corridor) -> CorridorOptimum {
    let (s, t) = ends(corridor);
    corridor_optimum_in(maklink, corridor, &maklink.end_cells(s, t))
}

/// [`corridor_optimum`] with the query's end cells looked up already
/// ([`Maklink::end_cells`]; a query's corridors all share them).
pub fn corridor_optimum_in(
    maklink: &Maklink,
    corridor: &Corridor,
    end_cells: &EndCells,
) -> CorridorOptimum {
    let (s, t) = ends(corridor);
    if corridor.lines.is_empty() {
        return CorridorOptimum {
            gammas: vec![],
            points: vec![s, t],
            length: s.distance(t),
            funnel: true,
        };
    }
    match portals(maklink, corridor, end_cells) {
        Some(portals) => {
            let gammas = funnel(s, t, &portals, maklink, corridor);
            let points = waypoints(maklink, corridor, &gammas);
            CorridorOptimum {
                length: path_length(&points),
                gammas,
                points,
                funnel: true,
            }
        }
        None => coordinate_descent(maklink, corridor, vec![0.5; corridor.lines.len()]),
    }
}

/// Each line as (left, right) end points seen in the direction of travel; `None` when the
/// corridor does not cross each line into its other cell, from S's cell to T's.
fn portals(
    maklink: &Maklink,
    corridor: &Corridor,
    end_cells: &EndCells,
) -> Option<Vec<(Point, Point)>> {
    let (s, t) = ends(corridor);
    let first = &maklink.lines[corridor.lines[0]];
    let start_cells = end_cells.at(maklink, s);
    let mut cell = *first.cells.iter().find(|c| start_cells.contains(c))?;
    let mut out = Vec::with_capacity(corridor.lines.len());
    for &i in &corridor.lines {
        let l = &maklink.lines[i];
        let next = match l.cells {
            [a, b] if a == cell => b,
            [a, b] if b == cell => a,
            _ => return None,
        };
        let viewer = centroid(maklink.cells.get(cell).ring);
        out.push(if orient(viewer, l.b, l.a) > 0.0 {
            (l.a, l.b)
        } else {
            (l.b, l.a)
        });
        cell = next;
    }
    // The corridor must end in a cell containing T (not cross the last line and come back).
    end_cells.at(maklink, t).contains(&cell).then_some(out)
}

fn centroid(ring: &[Point]) -> Point {
    let a = signed_area(ring);
    if a.abs() < 1e-18 {
        return ring.iter().copied().sum::<Point>() / ring.len() as f64;
    }
    let o = ring[0];
    let mut c = Point::ZERO;
    for k in 1..ring.len() - 1 {
        let (p, q) = (ring[k] - o, ring[k + 1] - o);
        c += (p + q) * cross(p, q);
    }
    o + c / (6.0 * a)
}

/// String pulling through the portals; returns γ for each line of the corridor.
fn funnel(
    s: Point,
    t: Point,
    portals: &[(Point, Point)],
    maklink: &Maklink,
    corridor: &Corridor,
) -> Vec<f64> {
    let mut all = Vec::with_capacity(portals.len() + 2);
    all.push((s, s));
    all.extend_from_slice(portals);
    all.push((t, t));
    // The string's corners, each with the index of the portal it was found at.
    let mut corners: Vec<(Point, usize)> = vec![(s, 0)];
    let (mut apex, mut left, mut right) = (s, s, s);
    let (mut left_i, mut right_i) = (0, 0);
    let mut i = 1;
    while i < all.len() {
        let (l, r) = all[i];
        if orient(apex, right, r) >= 0.0 {
            if apex == right || orient(apex, left, r) < 0.0 {
                right = r;
                right_i = i;
            } else {
                corners.push((left, left_i));
                apex = left;
                (right, right_i) = (apex, left_i);
                i = left_i + 1;
                continue;
            }
        }
        if orient(apex, left, l) <= 0.0 {
            if apex == left || orient(apex, right, l) > 0.0 {
                left = l;
                left_i = i;
            } else {
                corners.push((right, right_i));
                apex = right;
                (left, left_i) = (apex, right_i);
                i = right_i + 1;
                continue;
            }
        }
        i += 1;
    }
    corners.push((t, all.len() - 1));
    // γ of each line: where the string crosses it.
    let mut gammas = vec![0.5; corridor.lines.len()];
    for w in corners.windows(2) {
        let ((p, from), (q, to)) = (w[0], w[1]);
        for k in from.max(1)..to.min(all.len() - 1) + 1 {
            if k == 0 || k > corridor.lines.len() {
                continue;
            }
            let line = &maklink.lines[corridor.lines[k - 1]];
            gammas[k - 1] = crossing_gamma(p, q, line.a, line.b);
        }
    }
    gammas
}

/// γ ∈ [0, 1] of the point where segment p → q meets line a → b (clamped).
fn crossing_gamma(p: Point, q: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return 0.0;
    }
    let x = line_intersection(p, q - p, a, ab).unwrap_or(if (p - a).dot(ab) / len2 <= 0.5 {
        p
    } else {
        q
    });
    ((x - a).dot(ab) / len2).clamp(0.0, 1.0)
}

/// The γ on segment a → b minimising |p − W(γ)| + |W(γ) − q| (reflect q across the line when
/// both are on one side; the convex 1-D minimum is then the clamped crossing).
fn best_gamma(p: Point, q: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return 0.0;
    }
    let (sp, sq) = (cross(ab, p - a), cross(ab, q - a));
    let q = if sp * sq > 0.0 {
        let foot = a + ab * ((q - a).dot(ab) / len2);
        foot * 2.0 - q
    } else {
        q
    };
    if p.distance(q) < 1e-15 {
        return ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    }
    crossing_gamma(p, q, a, b)
}

/// Exact coordinate descent on Eq. (9) from `gammas`.
pub fn coordinate_descent(
    maklink: &Maklink,
    corridor: &Corridor,
    mut gammas: Vec<f64>,
) -> CorridorOptimum {
    let mut points = waypoints(maklink, corridor, &gammas);
    for _ in 0..100_000 {
        let mut moved: f64 = 0.0;
        for k in 0..gammas.len() {
            let line = &maklink.lines[corridor.lines[k]];
            let g = best_gamma(points[k], points[k + 2], line.a, line.b);
            let w = line.a + (line.b - line.a) * g;
            moved = moved.max(w.distance(points[k + 1]));
            gammas[k] = g;
            points[k + 1] = w;
        }
        if moved <= 1e-12 {
            break;
        }
    }
    CorridorOptimum {
        length: path_length(&points),
        gammas,
        points,
        funnel: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::approx::{InflateParams, inflate};
    use crate::geometry::{Polygon, Rect};
    use crate::maklink::decompose;
    use crate::route::k_best_routes;

    fn room() -> Maklink {
        let [a, b] = crate::maklink::fixtures::staggered_boxes();
        let triangle = Polygon::new(
            vec![Point::new(9., 1.), Point::new(11., 2.), Point::new(10., 4.)],
            vec![],
        );
        crate::maklink::fixtures::room(12.0, 8.0, &[a, b, triangle])
    }

    #[test]
    fn funnel_matches_brute_force_descent_on_every_corridor() {
        let m = room();
        let queries = [
            (Point::new(1.0, 1.0), Point::new(11.0, 7.0)),
            (Point::new(0.5, 7.5), Point::new(11.5, 0.5)),
            (Point::new(5.0, 0.5), Point::new(5.0, 7.5)),
        ];
        let mut funnels = 0;
        let mut grids = 0;
        for (s, t) in queries {
            let mut corridors = k_best_routes(&m, s, t, 6).unwrap();
            corridors.extend(crate::route::homotopy_routes(&m, s, t, 6).unwrap());
            for c in corridors {
                let opt = corridor_optimum(&m, &c);
                funnels += usize::from(opt.funnel);
                // Brute force: exact coordinate descent from many starts.
                let mut best = f64::MAX;
                for start in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    let cd = coordinate_descent(&m, &c, vec![start; c.lines.len()]);
                    best = best.min(cd.length);
                }
                assert!(
                    opt.length <= best + 1e-9,
                    "funnel {} > descent {best}",
                    opt.length
                );
                assert!(
                    opt.length >= best - 1e-6,
                    "funnel {} < descent {best}",
                    opt.length
                );
                assert!(
                    opt.length <= c.length + 1e-12,
                    "never longer than the midpoint route"
                );
                if c.lines.len() <= 2 {
                    grids += 1;
                    // Exhaustive grid over γ: nothing beats the funnel, and the grid gets close.
                    let n = 400;
                    let mut grid_best = f64::MAX;
                    for i in 0..=n {
                        for j in 0..=if c.lines.len() == 2 { n } else { 0 } {
                            let g: Vec<f64> = [i, j][..c.lines.len()]
                                .iter()
                                .map(|&k| k as f64 / n as f64)
                                .collect();
                            grid_best = grid_best.min(path_length(&waypoints(&m, &c, &g)));
                        }
                    }
                    assert!(
                        grid_best >= opt.length - 1e-9,
                        "grid {grid_best} < funnel {}",
                        opt.length
                    );
                    assert!(
                        grid_best <= opt.length + 0.05,
                        "grid {grid_best} ≫ funnel {}",
                        opt.length
                    );
                }
                assert!(opt.gammas.iter().all(|g| (0.0..=1.0).contains(g)));
            }
        }
        assert!(
            funnels > 0 && grids > 0,
            "{funnels} funnels, {grids} grid checks"
        );
    }

    #[test]
    fn one_portal_bends_at_its_end_point() {
        // Two cells split by a 1 m line from (5, 0) to (5, 1); S and T far above it: the
        // optimum touches the line's upper end.
        let ws = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
        let wall = Polygon::new(
            Rect::new(Point::new(4.5, 1.0), Point::new(5.5, 6.0)).ring(),
            vec![],
        );
        let m = decompose(&inflate(&[wall], ws, &InflateParams::new(0.0)).unwrap()).unwrap();
        let c = k_best_routes(&m, Point::new(1.0, 5.0), Point::new(9.0, 5.0), 1)
            .unwrap()
            .remove(0);
        let opt = corridor_optimum(&m, &c);
        let expected = 2.0 * (3.5f64 * 3.5 + 4.0 * 4.0).sqrt() + 1.0;
        assert!(
            (opt.length - expected).abs() < 1e-9,
            "{} vs {expected}: {:?}",
            opt.length,
            opt.points
        );
    }
}
