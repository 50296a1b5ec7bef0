//! Stage 6 over every query of the given scenarios (default: the generated maps): for each
//! curvature bound κ_max, the smoothed iSOA path's fallbacks, analytic maximum curvature,
//! length against the visibility-graph optimum, and the certified minimum clearance.
//!
//! `cargo run --release --example trajectory_stats -- 1,2.5,5 [SCENARIO.toml ...]`

use std::path::PathBuf;
use std::time::Instant;

use gullpath::map::Scenario;
use gullpath::optimize::seagull::SeagullParams;
use gullpath::optimize::{Optimizer, optimize_corridors};
use gullpath::pipeline::{cspace_optimum, prepare, smooth_certified};
use gullpath::route::homotopy_routes;
use gullpath::smooth::SmoothParams;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let kappas: Vec<f64> = args
        .next()
        .unwrap_or_else(|| "1,2.5,5".into())
        .split(',')
        .map(|k| k.parse())
        .collect::<Result<_, _>>()?;
    let mut scenarios: Vec<PathBuf> = args.map(PathBuf::from).collect();
    if scenarios.is_empty() {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        scenarios = (1..=3)
            .map(|k| dir.join(format!("map_s{k}.toml")))
            .collect();
    }
    gullpath::outln!(
        "{:<14} {:>5} {:>6} | {:>6} {:>9} {:>9} {:>9} {:>8} {:>8} {:>7}",
        "scenario",
        "query",
        "κ_max",
        "pieces",
        "fallbacks",
        "max κ",
        "traj/ref",
        "clear m",
        "certif.",
        "ms"
    );
    let mut worst_ratio: f64 = 0.0;
    for path in &scenarios {
        let s = Scenario::load(path)?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        for (qi, q) in s.queries.iter().enumerate() {
            let routes = homotopy_routes(&prepared.maklink, q.start, q.goal, 4)?;
            let vis = cspace_optimum(&prepared, *q)
                .ok()
                .flatten()
                .map_or(f64::NAN, |p| p.length);
            let o = optimize_corridors(
                &prepared.maklink,
                &routes,
                &Optimizer::Isoa(SeagullParams::isoa()),
                1,
                false,
            );
            let Some(best) = o.best_run() else { continue };
            for &k in &kappas {
                let t = Instant::now();
                let (sm, _, _) = smooth_certified(
                    &map,
                    Some(&prepared.field),
                    r,
                    &best.points,
                    &SmoothParams::new(k),
                    |a, b| prepared.free.segment_is_free(a, b),
                );
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let ratio = sm.trajectory.length() / vis;
                worst_ratio = worst_ratio.max(ratio);
                if std::env::var_os("VERBOSE").is_some() {
                    for (i, p) in sm.trajectory.pieces.iter().enumerate() {
                        if let Some(reason) = p.fallback {
                            let (a, b) =
                                (sm.trajectory.waypoints[i], sm.trajectory.waypoints[i + 1]);
                            eprintln!("    piece {i}: {reason:?}, {:.3} m", a.distance(b));
                        }
                    }
                }
                gullpath::outln!(
                    "{:<14} {qi:>5} {k:>6.2} | {:>6} {:>9} {:>9.3} {:>9.4} {:>8.4} {:>8} {ms:>7.2}",
                    s.name,
                    sm.trajectory.pieces.len(),
                    sm.trajectory.fallbacks().len(),
                    sm.trajectory.max_curvature(),
                    ratio,
                    sm.certificate.min_clearance_m,
                    sm.certificate.certified,
                );
            }
        }
    }
    gullpath::outln!("worst trajectory / reference length: {worst_ratio:.4}");
    Ok(())
}
