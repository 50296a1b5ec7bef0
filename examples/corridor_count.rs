//! How many corridors K the optimiser needs, and from which generator: for every query of the
//! generated maps, the exact optimum of the best of the first K corridors against the
//! visibility-graph optimum in the same configuration space, for K = 1 … 10, with corridors
//! from Yen's k shortest routes and from the homotopy-distinct search.
//!
//! `cargo run --release --example corridor_count`

use std::path::Path;
use std::time::Instant;

use gullpath::map::Scenario;
use gullpath::optimize::corridor_optimum;
use gullpath::pipeline::{cspace_optimum, prepare};
use gullpath::route::{homotopy_routes, k_best_routes};

const K: usize = 10;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut worst = [[0.0f64; K]; 2];
    let mut ms = [Vec::new(), Vec::new()];
    gullpath::outln!("map query  visibility_m  generator  gap_% for K = 1..{K}  (corridors found)");
    for k in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml")))?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        for (qi, q) in s.queries.iter().enumerate() {
            let m = &prepared.maklink;
            let vis = cspace_optimum(&prepared, *q)
                .ok()
                .flatten()
                .map_or(f64::NAN, |p| p.length);
            for (g, name) in ["yen", "homotopy"].iter().enumerate() {
                let t = Instant::now();
                let routes = if g == 0 {
                    k_best_routes(m, q.start, q.goal, K)?
                } else {
                    homotopy_routes(m, q.start, q.goal, K)?
                };
                ms[g].push(t.elapsed().as_secs_f64() * 1e3);
                let mut best = f64::INFINITY;
                let mut gaps = Vec::new();
                for (kk, w) in worst[g].iter_mut().enumerate() {
                    if let Some(c) = routes.get(kk) {
                        best = best.min(corridor_optimum(m, c).length);
                    }
                    let gap = (best / vis - 1.0) * 100.0;
                    *w = w.max(gap);
                    gaps.push(format!("{gap:5.2}"));
                }
                gullpath::outln!(
                    "{k:>3} {qi:>5} {vis:>13.3}  {name:<9}  {}  ({})",
                    gaps.join(" "),
                    routes.len()
                );
            }
        }
    }
    for (g, name) in ["yen", "homotopy"].iter().enumerate() {
        let w: Vec<String> = worst[g].iter().map(|x| format!("{x:5.2}")).collect();
        let mut t = ms[g].clone();
        t.sort_by(f64::total_cmp);
        gullpath::outln!(
            "{name:<9} worst gap %, K = 1..{K}: {}   time for K = {K}: median {:.2} ms, max {:.2} ms",
            w.join(" "),
            t[t.len() / 2],
            t[t.len() - 1]
        );
    }
    Ok(())
}
