//! The visibility-graph optimum on the configuration space against the generated maps' exact
//! pixel-model optima (`shortest_length_m` in `maps/generated/map_s*.json`), and the Dijkstra
//! midpoint route against both, for every query.
//!
//! `cargo run --release --example reference_gap`

use std::path::Path;
use std::time::Instant;

use gullpath::baselines::VisibilityGraph;
use gullpath::map::Scenario;
use gullpath::pipeline::prepare;
use gullpath::route::homotopy_routes;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    gullpath::outln!("map query  exact_m  visibility_m  gap_%  dijkstra_m  gap_%  vis_ms");
    for k in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml")))?;
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join(format!("map_s{k}.json")))?)?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        let graph = VisibilityGraph::new(&prepared.cspace.free, &prepared.cspace.workspace);
        for (qi, q) in s.queries.iter().enumerate() {
            let exact = json["queries"][qi]["shortest_length_m"]
                .as_f64()
                .unwrap_or(f64::NAN);
            let t = Instant::now();
            let vis = graph
                .shortest_path(q.start, q.goal)
                .map_or(f64::NAN, |p| p.length);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let routes = homotopy_routes(&prepared.maklink, q.start, q.goal, 1)?;
            let dij = routes.first().map_or(f64::NAN, |c| c.length);
            gullpath::outln!(
                "{k:>3} {qi:>5} {exact:>8.3} {vis:>13.3} {:>6.2} {dij:>11.3} {:>6.2} {ms:>7.2}",
                (vis / exact - 1.0) * 100.0,
                (dij / vis - 1.0) * 100.0
            );
        }
    }
    Ok(())
}
