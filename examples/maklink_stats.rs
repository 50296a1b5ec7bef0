//! Builds the Maklink decomposition of a map and prints its size, build time and checks.
//!
//! `cargo run --release --example maklink_stats -- maps/generated/map_s1.png 1.0 0.5`

use std::time::Instant;

use gullpath::maklink::decompose;
use gullpath::map::{LoadOptions, load_map};
use gullpath::pipeline::prepare;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or("maps/generated/map_s1.png".into());
    let eps: f64 = args.next().and_then(|v| v.parse().ok()).unwrap_or(1.0);
    let r: f64 = args.next().and_then(|v| v.parse().ok()).unwrap_or(0.5);
    let map = load_map(path.as_ref(), &LoadOptions::default())?;
    let prepared = prepare(&map, eps, r)?;
    let t = Instant::now();
    let m = decompose(&prepared.cspace)?;
    let ms = t.elapsed().as_secs_f64() * 1e3;
    gullpath::outln!(
        "{path}: {} c-space obstacles → {} lines, {} cells, {} graph edges in {ms:.2} ms; check: {:?}",
        prepared.cspace.obstacles.len(),
        m.lines.len(),
        m.cells.len(),
        m.edge_count(),
        m.check(1e-9, 1e-6)
    );
    Ok(())
}
