use gullpath::map::Scenario;
use gullpath::optimize::seagull::SeagullParams;
use gullpath::optimize::{Optimizer, PathObjective, optimize_corridors};
use gullpath::pipeline::{plan_routes, prepare};
use std::path::Path;
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let m: usize = std::env::args().nth(1).unwrap().parse()?;
    let qi: usize = std::env::args().nth(2).unwrap().parse()?;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
    let s = Scenario::load(&dir.join(format!("map_s{m}.toml")))?;
    let map = s.load_map(&s.load_options())?;
    let r = s.robot_radius;
    let mut prepared = prepare(&map, s.epsilon.resolve(r), r)?;
    let q = &s.queries[qi];
    let p = plan_routes(&mut prepared, Some((q.start, q.goal)), 4)?;
    let opt = Optimizer::Isoa(SeagullParams::isoa());
    for c in 0..p.routes.len() {
        let mut gaps = vec![];
        for seed in 0..20 {
            let o = optimize_corridors(&p.maklink, &p.routes[c..c + 1], &opt, seed, false);
            gaps.push((o.runs[0].length / o.runs[0].corridor_optimum - 1.0) * 100.0);
        }
        gaps.sort_by(f64::total_cmp);
        println!(
            "corridor {c}: d = {}, route {:.2}, optimum {:.2}, gaps median {:.3} max {:.3}",
            p.routes[c].lines.len(),
            p.routes[c].length,
            p.optima[c].length,
            gaps[10],
            gaps[19]
        );
    }
    let c = 3.min(p.routes.len() - 1);
    let o = optimize_corridors(&p.maklink, &p.routes[c..c + 1], &opt, 0, false);
    let f = PathObjective::new(&p.maklink, &p.routes[c]);
    let _ = f;
    for (i, (&g, &gs)) in o.runs[0].gammas.iter().zip(&p.optima[c].gammas).enumerate() {
        let l = &p.maklink.lines[p.routes[c].lines[i]];
        println!(
            "  {i:2} len {:6.2} γ {:.4} γ* {:.4} a=({:.2},{:.2}) b=({:.2},{:.2})",
            l.length(),
            g,
            gs,
            l.a.x,
            l.a.y,
            l.b.x,
            l.b.y
        );
    }
    Ok(())
}
