//! Traces a map's obstacles and prints, for a range of ε, the mDP vertex count, the
//! redundant-area ratio and how each polygon was built (paper §3, Tables 1–2).
//!
//! `cargo run --release --example mdp_sweep -- maps/generated/map_s1.png 0.2 3.0 0.2`

use std::path::PathBuf;

use gullpath::approx::{Construction, approximate, totals};
use gullpath::geometry::{EPS, region_within, ring_is_simple};
use gullpath::map::{LoadOptions, load_map, trace_contours};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = PathBuf::from(args.next().unwrap_or("maps/generated/map_s1.png".into()));
    let num = |v: Option<String>, d: f64| v.and_then(|s| s.parse().ok()).unwrap_or(d);
    let (from, to, step) = (
        num(args.next(), 0.2),
        num(args.next(), 3.0),
        num(args.next(), 0.2),
    );
    let map = load_map(&path, &LoadOptions::default())?;
    let obstacles = trace_contours(&map);
    gullpath::outln!("{}: {} obstacles", path.display(), obstacles.len());
    gullpath::outln!(
        "{:>6} {:>9} {:>9} {:>8} {:>7} {:>6} {:>5} {:>6} {:>4} {:>9}",
        "eps",
        "dp_verts",
        "mdp_verts",
        "ratio",
        "shifted",
        "repair",
        "union",
        "resolv",
        "box",
        "encloses"
    );
    let mut eps = from;
    while eps <= to + 1e-9 {
        let approx = approximate(&obstacles, eps, &map.bounds())?;
        let (verts, ratio) = totals(&approx);
        let dp: usize = approx.iter().map(|a| a.dp_vertices()).sum();
        let count =
            |f: fn(&Construction) -> bool| approx.iter().filter(|a| f(&a.construction)).count();
        let ok = approx.iter().zip(&obstacles).all(|(a, o)| {
            ring_is_simple(&a.mdp.exterior, EPS) && region_within(&o.outer, &a.mdp.exterior, EPS)
        });
        let dp_le = approx.iter().all(|a| a.dp_vertices() <= a.mdp_vertices());
        gullpath::outln!(
            "{eps:>6.2} {dp:>9} {verts:>9} {ratio:>8.4} {:>7} {:>6} {:>5} {:>6} {:>4} {:>9}{}",
            count(|c| *c == Construction::ShiftedEdges),
            count(|c| matches!(c, Construction::Repaired { .. })),
            count(|c| *c == Construction::Union),
            count(|c| *c == Construction::Resolved),
            count(|c| *c == Construction::Box),
            ok,
            if dp_le { "" } else { "  (dp > mdp somewhere)" }
        );
        eps += step;
    }
    Ok(())
}
