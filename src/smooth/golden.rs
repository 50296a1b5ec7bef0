//! The golden-section search of §5: the smallest value of a parameter for which a predicate
//! holds, between a value where it fails and one where it holds. Each step tries the point
//! that splits the bracket in the golden ratio (nearer the failing end, since shorter is
//! better); where the predicate holds it becomes the new upper end, otherwise the new lower end.

/// 1/φ, φ = (1 + √5)/2.
const INV_PHI: f64 = 0.618_033_988_749_894_8;

/// Narrows `(fails, holds)` until it is shorter than `tol`; returns the end where `ok` holds.
/// `ok(holds)` is assumed true and `ok(fails)` false (the predicate is not called on them).
pub fn smallest_feasible(
    mut fails: f64,
    mut holds: f64,
    tol: f64,
    mut ok: impl FnMut(f64) -> bool,
) -> f64 {
    // At most 200 steps: enough to reach any tolerance above 1e-40 of the bracket.
    for _ in 0..200 {
        if (holds - fails).abs() <= tol {
            break;
        }
        let x = holds - (holds - fails) * INV_PHI;
        if ok(x) {
            holds = x;
        } else {
            fails = x;
        }
    }
    holds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_threshold_of_a_monotone_predicate() {
        let mut calls = 0;
        let x = smallest_feasible(0.0, 1.0, 1e-9, |s| {
            calls += 1;
            s >= 0.3
        });
        assert!((0.3..0.3 + 1e-9).contains(&x), "{x}");
        // Each step keeps 1/φ or 1/φ² of the bracket: about 45 steps for 1e-9.
        assert!(calls < 60, "{calls}");
    }

    #[test]
    fn the_answer_always_satisfies_the_predicate() {
        let x = smallest_feasible(0.0, 0.5, 1e-6, |s| (s * 37.0).sin() > 0.2 && s > 0.1);
        assert!((x * 37.0).sin() > 0.2 && x > 0.1 || x == 0.5);
    }
}
