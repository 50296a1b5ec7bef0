//! Sort-and-sweep over segment bounding boxes: the pairs of segments that may meet, without
//! testing all n² pairs. The simplicity and crossing checks of the mDP polygons need it: where
//! the refinement follows an outline pixel by pixel, a ring has thousands of edges.

use super::Point;

/// One segment's box, grown by the tolerance, and where it came from.
struct Entry {
    min: Point,
    max: Point,
    set: u8,
    index: usize,
}

/// Calls `visit(i, j)` (i < j) for every pair of `segments` whose bounding boxes, grown by
/// `tol`, overlap, until `visit` returns true; returns whether it did. Pairs whose boxes are
/// apart are never visited, so any test that needs the segments within `tol` of each other
/// sees every pair it could accept.
pub fn overlapping_pairs(
    segments: &[(Point, Point)],
    tol: f64,
    mut visit: impl FnMut(usize, usize) -> bool,
) -> bool {
    sweep(&[segments], tol, false, |a, b| {
        visit(a.1.min(b.1), a.1.max(b.1))
    })
}

/// Calls `visit(i, j)` for every segment `i` of `a` and `j` of `b` whose bounding boxes, grown
/// by `tol`, overlap, until `visit` returns true; returns whether it did. Pairs within one set
/// are never looked at, so a long contour against a few long edges costs about what the
/// overlapping pairs do.
pub fn overlapping_pairs_between(
    a: &[(Point, Point)],
    b: &[(Point, Point)],
    tol: f64,
    mut visit: impl FnMut(usize, usize) -> bool,
) -> bool {
    sweep(&[a, b], tol, true, |x, y| {
        let (from_a, from_b) = if x.0 == 0 { (x, y) } else { (y, x) };
        visit(from_a.1, from_b.1)
    })
}

/// The sweep over all sets' boxes by their left side; `visit((set, index), (set, index))`,
/// only for pairs from different sets when `across`. Each set keeps its own active list.
fn sweep(
    sets: &[&[(Point, Point)]],
    tol: f64,
    across: bool,
    mut visit: impl FnMut((u8, usize), (u8, usize)) -> bool,
) -> bool {
    let grow = Point::splat(tol);
    let mut entries: Vec<Entry> = sets
        .iter()
        .enumerate()
        .flat_map(|(set, segments)| {
            segments
                .iter()
                .enumerate()
                .map(move |(index, &(p, q))| Entry {
                    min: p.min(q) - grow,
                    max: p.max(q) + grow,
                    set: set as u8,
                    index,
                })
        })
        .collect();
    entries.sort_by(|x, y| x.min.x.total_cmp(&y.min.x));
    let mut active: Vec<Vec<usize>> = vec![Vec::new(); sets.len()];
    for (k, e) in entries.iter().enumerate() {
        for (set, list) in active.iter_mut().enumerate() {
            if across && set == usize::from(e.set) {
                continue;
            }
            list.retain(|&j| entries[j].max.x >= e.min.x);
            for &j in list.iter() {
                let o = &entries[j];
                if o.max.y >= e.min.y
                    && o.min.y <= e.max.y
                    && visit((o.set, o.index), (e.set, e.index))
                {
                    return true;
                }
            }
        }
        active[usize::from(e.set)].push(k);
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(a: &[(Point, Point)], b: &[(Point, Point)], tol: f64) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (i, &(p, q)) in a.iter().enumerate() {
            for (j, &(r, s)) in b.iter().enumerate() {
                let apart = p.x.max(q.x) + tol < r.x.min(s.x) - tol
                    || r.x.max(s.x) + tol < p.x.min(q.x) - tol
                    || p.y.max(q.y) + tol < r.y.min(s.y) - tol
                    || r.y.max(s.y) + tol < p.y.min(q.y) - tol;
                if !apart {
                    out.push((i, j));
                }
            }
        }
        out
    }

    fn segments(seed: u64, n: usize) -> Vec<(Point, Point)> {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let p = Point::new(rng.random_range(0.0..10.0), rng.random_range(0.0..10.0));
                let d = Point::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                (p, p + d)
            })
            .collect()
    }

    #[test]
    fn the_sweep_finds_exactly_the_overlapping_boxes() {
        for seed in 0..5 {
            let (a, b) = (segments(seed, 60), segments(seed + 100, 40));
            let mut got = Vec::new();
            assert!(!overlapping_pairs_between(&a, &b, 0.01, |i, j| {
                got.push((i, j));
                false
            }));
            got.sort_unstable();
            assert_eq!(got, brute(&a, &b, 0.01));
            let mut own = Vec::new();
            overlapping_pairs(&a, 0.01, |i, j| {
                own.push((i, j));
                false
            });
            own.sort_unstable();
            let want: Vec<_> = brute(&a, &a, 0.01)
                .into_iter()
                .filter(|&(i, j)| i < j)
                .collect();
            assert_eq!(own, want);
        }
    }

    #[test]
    fn the_sweep_stops_when_asked() {
        let a = segments(7, 50);
        let mut calls = 0;
        assert!(overlapping_pairs(&a, 0.0, |_, _| {
            calls += 1;
            true
        }));
        assert_eq!(calls, 1);
    }
}
