//! Stage 6 end to end, as `gullpath plan` runs it (iSOA on 4 corridors, κ_max = 2.5 /m), on
//! the generated maps and on maps the method was not tuned on (Moving AI street and room maps,
//! nav2's smoother world): every trajectory is certified (no sample within R of an obstacle
//! pixel square), at most 2 % longer than the exact optimum's upper bound (and never below its lower bound), curved pieces keep
//! κ ≤ κ_max, and curved neighbours meet with one tangent (G1).

use std::path::Path;

use gullpath::geometry::cross;
use gullpath::map::Scenario;
use gullpath::pipeline::{MethodConfig, NoObserver, plan, prepare};

/// [`check_within`] 2 % of the exact upper bound (issue 13's bound for every query).
fn check(scenario: &str) -> usize {
    check_within(scenario, 1.02)
}

/// Checks every query of `scenario`; the trajectory may exceed the exact upper bound by the
/// factor `within` at most.
fn check_within(scenario: &str, within: f64) -> usize {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(scenario);
    let s = Scenario::load(&path).unwrap();
    let map = s.load_map(&s.load_options()).unwrap();
    let r = s.robot_radius;
    let mut config = MethodConfig::new(r);
    config.epsilon = s.epsilon;
    let prepared = prepare(&map, config.epsilon_m(), r).unwrap();
    let params = config.smooth;
    let mut checked = 0;
    for (qi, q) in s.queries.iter().enumerate() {
        let exact = prepared
            .exact
            .as_ref()
            .unwrap()
            .query(q.start, q.goal)
            .unwrap();
        let run = plan(&prepared, &map, *q, &config, &mut NoObserver).unwrap();
        let sm = &run.smoothed;
        let (t, c) = (&sm.trajectory, &sm.certificate);
        let at = format!("{scenario} query {qi}");
        assert!(c.certified, "{at}: {c:?}");
        assert!(c.min_clearance_m >= r, "{at}");
        assert!(c.spacing_m <= map.resolution() / 4.0 + 1e-12, "{at}");
        // Against the exact bracket of the pixel model: never below the true optimum's lower
        // bound, and within 2 % of its upper bound (the default pipeline tightens the path).
        let (lo, up) = (exact.lower_m, exact.upper_m);
        assert!(t.length() <= within * up, "{at}: {} vs {up}", t.length());
        assert!(
            t.length() >= lo,
            "{at}: {} below the exact lower bound {lo}",
            t.length()
        );
        for (k, piece) in t.pieces.iter().enumerate() {
            if piece.fallback.is_none() {
                assert!(
                    piece.max_curvature <= params.max_curvature + 1e-12,
                    "{at} piece {k}"
                );
            }
        }
        for (k, w) in t.pieces.windows(2).enumerate() {
            if w[0].fallback.is_none() && w[1].fallback.is_none() {
                let (a, b) = (w[0].curve.velocity(1.0), w[1].curve.velocity(0.0));
                let jump = cross(a, b).atan2(a.dot(b)).abs();
                assert!(jump < 1e-6, "{at}: joint {k} turns by {jump} rad");
            }
        }
        let pts = t.sample(0.1);
        assert_eq!(pts.first(), Some(&q.start));
        assert_eq!(pts.last(), Some(&q.goal));
        checked += 1;
    }
    checked
}

#[test]
fn certified_on_the_generated_maps() {
    let n: usize = (1..=3)
        .map(|k| check(&format!("maps/generated/map_s{k}.toml")))
        .sum();
    assert_eq!(n, 15);
}

#[test]
fn certified_on_the_paper_scenarios_and_real_robot_maps() {
    // depot query 0 squeezes between a wall and a box corner through a bottleneck 8 mm wider
    // than 2R, less than a pixel: stage 2b's saddle test keeps it open (it was +6.0 % before).
    let n = check("maps/scenario1.toml")
        + check("maps/scenario2.toml")
        + check("maps/ros/tb3_sandbox.toml")
        + check("maps/ros/depot.toml")
        + check("maps/ros/willow.toml");
    assert_eq!(n, 25);
}

#[test]
fn certified_on_unseen_maps() {
    let n = check("maps/movingai/Berlin_0_256.toml")
        + check("maps/movingai/64room_000.toml")
        + check("maps/ros/smoothers_world.toml");
    assert_eq!(n, 15);
}
