//! SOA, iSOA and variants on the paper's path objective (Eq. 9) over the Dijkstra corridor of
//! every query of the generated maps, against the exact corridor optimum: gap statistics over
//! seeded runs. Variants are given as `name:key=value,...` on top of `base=soa|isoa`.
//!
//! `cargo run --release --example optimizer_ablation -- 50 'iSOA:base=isoa' 'SOA:base=soa'`

use std::path::Path;
use std::time::Instant;

use gullpath::map::Scenario;
use gullpath::optimize::PathObjective;
use gullpath::optimize::seagull::{
    Anchor, BoundHandling, ControlFactor, Mutation, SeagullParams, Spiral, minimize,
};
use gullpath::pipeline::{plan_routes, prepare};
use rand::SeedableRng;

fn parse(spec: &str) -> Result<(String, SeagullParams, bool), String> {
    let (name, kv) = spec.split_once(':').unwrap_or((spec, ""));
    let mut p = SeagullParams::isoa();
    let mut seeded = false;
    for item in kv.split(',').filter(|s| !s.is_empty()) {
        let (k, v) = item.split_once('=').ok_or(format!("bad item {item}"))?;
        let f = || v.parse::<f64>().map_err(|e| format!("{k}: {e}"));
        match k {
            "base" => {
                p = match v {
                    "soa" => SeagullParams::soa(),
                    "isoa" => SeagullParams::isoa(),
                    _ => return Err(format!("base {v}")),
                }
            }
            "pop" => p.population = f()? as usize,
            "iter" => p.iterations = f()? as usize,
            "fc" => p.fc = f()?,
            "u" => p.spiral_u = f()?,
            "v" => p.spiral_v = f()?,
            "control" => {
                p.control = if v == "lin" {
                    ControlFactor::Linear
                } else {
                    ControlFactor::Nonlinear
                }
            }
            "memory" => p.memory = v == "1",
            "inertia" => {
                p.inertia = match v.split_once(':') {
                    Some((a, b)) => Some((
                        a.parse().map_err(|_| "inertia")?,
                        b.parse().map_err(|_| "inertia")?,
                    )),
                    None => None,
                }
            }
            "mutation" => {
                p.mutation = if v == "none" {
                    None
                } else {
                    let x: Vec<f64> = v
                        .split(':')
                        .map(|x| x.parse::<f64>().map_err(|e| format!("mutation: {e}")))
                        .collect::<Result<_, _>>()?;
                    Some(Mutation {
                        sigma: x[0],
                        trials: x.get(1).copied().unwrap_or(30.0) as usize,
                        block_share: x.get(2).copied().unwrap_or(0.8),
                    })
                }
            }
            "bounds" => {
                p.bounds = if v == "clamp" {
                    BoundHandling::Clamp
                } else {
                    BoundHandling::Reflect
                }
            }
            "spiral" => {
                p.spiral = if v == "lit" {
                    Spiral::Literal
                } else {
                    Spiral::Normalized
                }
            }
            "anchor" => {
                p.anchor = if v == "g" {
                    Anchor::GlobalBest
                } else {
                    Anchor::PersonalBest
                }
            }
            "init" => seeded = v == "mid",
            _ => return Err(format!("unknown key {k}")),
        }
    }
    Ok((name.to_string(), p, seeded))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let runs: u64 = args.next().and_then(|v| v.parse().ok()).unwrap_or(10);
    let variants = args.map(|a| parse(&a)).collect::<Result<Vec<_>, _>>()?;
    let mut objectives = Vec::new();
    for k in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml")))?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let mut prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        for q in &s.queries {
            let planned = plan_routes(&mut prepared, Some((q.start, q.goal)), 1)?;
            let c = &planned.routes[0];
            objectives.push((
                PathObjective::new(&planned.maklink, c),
                planned.optima[0].length,
            ));
        }
    }
    let dims: Vec<usize> = objectives.iter().map(|(f, _)| f.dim()).collect();
    println!(
        "{} queries, dimensions {dims:?}, {runs} seeds each",
        objectives.len()
    );
    println!(
        "{:<22} {:>9} {:>9} {:>9} {:>9} {:>11} {:>9}",
        "variant", "mean %", "min %", "max %", "≤0.5 %", "worst query", "ms/run"
    );
    for (name, params, seeded) in &variants {
        let mut gaps = Vec::new();
        let mut worst_query: f64 = 100.0;
        let t = Instant::now();
        for (f, best) in &objectives {
            let mid = vec![0.5; f.dim()];
            let mut within = 0;
            for seed in 0..runs {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                let init = seeded.then_some(mid.as_slice());
                let o = minimize(f.dim(), |g| f.length(g), init, params, &mut rng, |_| {});
                let gap = (o.value / best - 1.0) * 100.0;
                within += usize::from(gap <= 0.5);
                gaps.push(gap);
            }
            let share = within as f64 / runs as f64 * 100.0;
            if share < 95.0 && std::env::var_os("VERBOSE").is_some() {
                eprintln!(
                    "  {name}: query of d = {} within 0.5 % in {share:.0} %",
                    f.dim()
                );
            }
            worst_query = worst_query.min(share);
        }
        let ms = t.elapsed().as_secs_f64() * 1e3 / gaps.len() as f64;
        let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
        let min = gaps.iter().copied().fold(f64::MAX, f64::min);
        let max = gaps.iter().copied().fold(0.0, f64::max);
        let within = gaps.iter().filter(|&&x| x <= 0.5).count() as f64 / gaps.len() as f64 * 100.0;
        println!(
            "{name:<22} {mean:>9.3} {min:>9.3} {max:>9.3} {within:>8.1}% {worst_query:>10.1}% {ms:>9.3}"
        );
    }
    Ok(())
}
