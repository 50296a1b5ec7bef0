//! How many corridors K the optimiser needs: for every query of the generated maps, the exact
//! optimum of the best of the first K corridors (Yen's order) against the visibility-graph
//! optimum in the same configuration space, for K = 1 … 10, and which corridor wins.
//!
//! `cargo run --release --example corridor_count`

use std::path::Path;

use gullpath::map::Scenario;
use gullpath::pipeline::{plan_routes, prepare};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    const K: usize = 10;
    let mut worst = [0.0f64; K];
    println!("map query  visibility_m  gap_% for K = 1..{K}  winner");
    for k in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml")))?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let mut prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        for (qi, q) in s.queries.iter().enumerate() {
            let planned = plan_routes(&mut prepared, Some((q.start, q.goal)), K)?;
            let vis = planned.reference.as_ref().map_or(f64::NAN, |p| p.length);
            let mut best = f64::INFINITY;
            let mut winner = 0;
            let mut gaps = Vec::new();
            for kk in 0..K {
                if let Some(o) = planned.optima.get(kk)
                    && o.length < best
                {
                    best = o.length;
                    winner = kk + 1;
                }
                let gap = (best / vis - 1.0) * 100.0;
                worst[kk] = worst[kk].max(gap);
                gaps.push(format!("{gap:5.2}"));
            }
            println!("{k:>3} {qi:>5} {vis:>13.3}  {}  {winner}", gaps.join(" "));
        }
    }
    let w: Vec<String> = worst.iter().map(|g| format!("{g:5.2}")).collect();
    println!("worst gap %, K = 1..{K}: {}", w.join(" "));
    Ok(())
}
