//! SOA, iSOA and variants, run as stage 5 runs them (every corridor of every query of the
//! generated maps, `CORRIDORS` = 4 by default), against the exact answers: the gap to the exact
//! optimum of the Dijkstra corridor (mean, min, max, share of runs within 0.5 %, that share on
//! the worst query), the share within 0.5 % over all corridors, and the final best-of-K length
//! against the visibility-graph optimum (worst gap, runs over 1 %). Variants are given as
//! `name:key=value,...` on top of `base=soa|isoa`; names starting with `SOA` run as SOA.
//!
//! `cargo run --release --example optimizer_ablation -- 50 'iSOA:base=isoa' 'SOA:base=soa'`

use std::path::Path;
use std::time::Instant;

use gullpath::map::Scenario;
use gullpath::optimize::seagull::{
    Anchor, BoundHandling, ControlFactor, Mutation, SeagullParams, Spiral,
};
use gullpath::optimize::{Optimizer, optimize_corridors};
use gullpath::pipeline::{cspace_optimum, prepare};
use gullpath::route::homotopy_routes;

/// One query's Maklink model, corridors and configuration-space optimum.
struct Planned {
    maklink: gullpath::maklink::Maklink,
    routes: Vec<gullpath::route::Corridor>,
    reference: Option<gullpath::baselines::ShortestPath>,
}

fn parse(spec: &str) -> Result<(String, SeagullParams), String> {
    let (name, kv) = spec.split_once(':').unwrap_or((spec, ""));
    let mut p = SeagullParams::isoa();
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
                        multiscale: x.get(3).is_none_or(|&v| v > 0.0),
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
            _ => return Err(format!("unknown key {k}")),
        }
    }
    Ok((name.to_string(), p))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let runs: u64 = args.next().and_then(|v| v.parse().ok()).unwrap_or(10);
    let variants = args.map(|a| parse(&a)).collect::<Result<Vec<_>, _>>()?;
    let k: usize = std::env::var("CORRIDORS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4);
    let mut queries = Vec::new();
    for m in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{m}.toml")))?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        for q in &s.queries {
            let routes = homotopy_routes(&prepared.maklink, q.start, q.goal, k)?;
            let reference = cspace_optimum(&prepared, *q).ok().flatten();
            queries.push(Planned {
                maklink: prepared.maklink.clone(),
                routes,
                reference,
            });
        }
    }
    let dims: Vec<usize> = queries.iter().map(|p| p.routes[0].lines.len()).collect();
    gullpath::outln!(
        "{} queries, Dijkstra-corridor dimensions {dims:?}, up to {k} corridors, {runs} seeds each",
        queries.len()
    );
    gullpath::outln!(
        "{:<16} | {:>7} {:>7} {:>7} {:>7} {:>7} | {:>7} | {:>7} {:>6} | {:>6} {:>7}",
        "variant",
        "mean %",
        "min %",
        "max %",
        "≤0.5 %",
        "worst q",
        "all ≤.5",
        "vs vis",
        ">1 %",
        "evals",
        "ms/qry"
    );
    gullpath::outln!(
        "(then: improvements of the best per Dijkstra-corridor run, by seagull moves / by mutants)"
    );
    for (name, params) in &variants {
        let optimizer = if name.starts_with("SOA") {
            Optimizer::Soa(*params)
        } else {
            Optimizer::Isoa(*params)
        };
        let (mut dijkstra, mut all, mut vis_gaps) = (Vec::new(), Vec::new(), Vec::new());
        let mut worst_query: f64 = 100.0;
        let mut evaluations = 0;
        let (mut swarm, mut mutants) = (0, 0);
        let t = Instant::now();
        for p in &queries {
            let mut within = 0;
            let vis = p.reference.as_ref().map_or(f64::NAN, |r| r.length);
            for seed in 0..runs {
                let o = optimize_corridors(&p.maklink, &p.routes, &optimizer, seed, false);
                let gap = |r: &gullpath::optimize::CorridorRun| {
                    (r.length / r.corridor_optimum - 1.0) * 100.0
                };
                let g0 = gap(&o.runs[0]);
                within += usize::from(g0 <= 0.5);
                dijkstra.push(g0);
                all.extend(o.runs.iter().map(gap));
                evaluations = o.runs[0].evaluations;
                swarm += o.runs[0].swarm_improvements;
                mutants += o.runs[0].mutation_improvements;
                if let Some(b) = o.best_run() {
                    vis_gaps.push((b.length / vis - 1.0) * 100.0);
                }
            }
            let share = within as f64 / runs as f64 * 100.0;
            if share < 95.0 && std::env::var_os("VERBOSE").is_some() {
                eprintln!(
                    "  {name}: query of d = {} within 0.5 % in {share:.0} %",
                    p.routes[0].lines.len()
                );
            }
            worst_query = worst_query.min(share);
        }
        let ms = t.elapsed().as_secs_f64() * 1e3 / (queries.len() as f64 * runs as f64);
        let stats = |g: &[f64]| {
            (
                g.iter().sum::<f64>() / g.len() as f64,
                g.iter().copied().fold(f64::MAX, f64::min),
                g.iter().copied().fold(f64::MIN, f64::max),
                g.iter().filter(|&&x| x <= 0.5).count() as f64 / g.len() as f64 * 100.0,
            )
        };
        let (mean, min, max, within) = stats(&dijkstra);
        let (_, _, _, all_within) = stats(&all);
        let (_, vis_min, vis_max, _) = stats(&vis_gaps);
        let over = vis_gaps.iter().filter(|&&g| g > 1.0).count();
        gullpath::outln!(
            "{name:<16} | {mean:>7.3} {min:>7.3} {max:>7.3} {within:>6.1}% {worst_query:>6.0}% | {all_within:>6.1}% | {vis_max:>7.3} {over:>6} | {evaluations:>6} {ms:>7.3} | {:.1} / {:.1}",
            swarm as f64 / dijkstra.len() as f64,
            mutants as f64 / dijkstra.len() as f64
        );
        if vis_min < -1e-6 {
            gullpath::outln!(
                "  !! {name}: shorter than the visibility-graph optimum by {vis_min:.6} %"
            );
        }
    }
    Ok(())
}
