//! The baseline planners on every query of the generated maps: length against the visibility
//! optimum, time, expansions or samples, and the exact clearance of each path (segment by
//! segment against the pixel squares), with the map's `lower_bound_m` check for the sampling
//! planners.
//!
//! `cargo run --release --example baselines [-- SEED]`

use std::path::Path;
use std::time::Instant;

use gullpath::baselines::astar::astar;
use gullpath::baselines::bfs::bfs;
use gullpath::baselines::bidirectional_astar::bidirectional_astar;
use gullpath::baselines::bitstar::{BitStarParams, bitstar};
use gullpath::baselines::dstar_lite::DStarLite;
use gullpath::baselines::rrt::{RrtParams, rrt};
use gullpath::baselines::sampling::Robot;
use gullpath::baselines::{Grid, GridSearch};
use gullpath::geometry::Point;
use gullpath::map::Scenario;
use gullpath::pipeline::{cspace_optimum, prepare};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    gullpath::outln!(
        "{:<7} {:>2} {:<16} {:>9} {:>8} {:>9} {:>9} {:>9}",
        "map",
        "q",
        "planner",
        "length",
        "vs vis",
        "ms",
        "work",
        "clear m"
    );
    let mut sums: std::collections::BTreeMap<String, (f64, usize)> = Default::default();
    for k in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml")))?;
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join(format!("map_s{k}.json")))?)?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        let grids: Vec<(f64, Grid)> = [1.0, 0.1]
            .iter()
            .map(|&c| (c, Grid::from_map(&map, c, r)))
            .collect();
        let robot = Robot { map: &map, r };
        for (qi, q) in s.queries.iter().enumerate() {
            let vis = cspace_optimum(&prepared, *q)
                .ok()
                .flatten()
                .map_or(f64::NAN, |p| p.length);
            let lower = json["queries"][qi]["lower_bound_m"].as_f64().unwrap_or(0.0);
            let mut report = |name: String, path: Option<Vec<Point>>, ms: f64, work: usize| {
                let Some(path) = path else {
                    gullpath::outln!("{:<7} {qi:>2} {name:<16} {:>9}", s.name, "no path");
                    return;
                };
                let length: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
                let clear = path
                    .windows(2)
                    .map(|w| map.segment_clearance(w[0], w[1], r + 1.0))
                    .fold(f64::INFINITY, f64::min);
                let flag = if clear < r {
                    " COLLISION"
                } else if length < lower - 1e-9 {
                    " BELOW LOWER BOUND"
                } else {
                    ""
                };
                gullpath::outln!(
                    "{:<7} {qi:>2} {name:<16} {length:>9.3} {:>7.2}% {ms:>9.3} {work:>9} {clear:>9.4}{flag}",
                    s.name,
                    (length / vis - 1.0) * 100.0
                );
                let e = sums.entry(name).or_default();
                e.0 += length / vis - 1.0;
                e.1 += 1;
            };
            for (c, g) in &grids {
                let (Some(a), Some(b)) = (g.cell_of(q.start), g.cell_of(q.goal)) else {
                    continue;
                };
                type Search = fn(&Grid, (usize, usize), (usize, usize)) -> GridSearch;
                let planners: [(&str, Search); 4] = [
                    ("astar", astar),
                    ("bidir-astar", bidirectional_astar),
                    ("dstar-lite", |g, a, b| {
                        DStarLite::new(g.clone(), a, b).plan()
                    }),
                    ("bfs", bfs),
                ];
                for (name, f) in planners {
                    let t = Instant::now();
                    let res = f(g, a, b);
                    let ms = t.elapsed().as_secs_f64() * 1e3;
                    report(
                        format!("{name}@{c}m"),
                        res.world_path(g, q.start, q.goal),
                        ms,
                        res.expansions,
                    );
                }
            }
            let t = Instant::now();
            let res = rrt(&robot, q.start, q.goal, seed, &RrtParams::default());
            report(
                "rrt".into(),
                res.points,
                t.elapsed().as_secs_f64() * 1e3,
                res.samples,
            );
            let t = Instant::now();
            let res = bitstar(&robot, q.start, q.goal, seed, &BitStarParams::default());
            report(
                "bitstar".into(),
                res.points,
                t.elapsed().as_secs_f64() * 1e3,
                res.samples,
            );
        }
    }
    gullpath::outln!("mean gap to the visibility optimum:");
    for (name, (sum, n)) in sums {
        gullpath::outln!("  {name:<16} {:>7.2} % over {n}", sum / n as f64 * 100.0);
    }
    Ok(())
}
