//! A first look at SOA and iSOA on the paper's path objective (Eq. 9) over the Dijkstra
//! corridors of the generated maps, against the exact corridor optimum: mean and worst gap over
//! seeded runs, for iSOA and for iSOA with each ingredient switched off. Not yet the tuned
//! measurement the optimisation issue asks for.
//!
//! `cargo run --release --example isoa_probe -- 10`

use std::path::Path;

use gullpath::map::Scenario;
use gullpath::optimize::seagull::{BoundHandling, SeagullParams, minimize};
use gullpath::optimize::{corridor_optimum, path_length, waypoints};
use gullpath::pipeline::{plan_routes, prepare};
use rand::SeedableRng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let runs: u64 = std::env::args()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(10);
    let isoa = SeagullParams::isoa();
    let variants: Vec<(&str, SeagullParams)> = vec![
        ("SOA", SeagullParams::soa()),
        (
            "SOA reflect",
            SeagullParams {
                bounds: BoundHandling::Reflect,
                ..SeagullParams::soa()
            },
        ),
        ("iSOA", isoa),
        (
            "iSOA −nonlinear",
            SeagullParams {
                control: gullpath::optimize::seagull::ControlFactor::Linear,
                ..isoa
            },
        ),
        (
            "iSOA −memory",
            SeagullParams {
                memory: false,
                ..isoa
            },
        ),
        (
            "iSOA −inertia",
            SeagullParams {
                inertia: None,
                ..isoa
            },
        ),
        (
            "iSOA −mutation",
            SeagullParams {
                mutation: None,
                ..isoa
            },
        ),
    ];
    let mut gaps = vec![Vec::new(); variants.len()];
    for k in 1..=3 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml")))?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let mut prepared = prepare(&map, s.epsilon.resolve(r), r)?;
        for q in &s.queries {
            let planned = plan_routes(&mut prepared, Some((q.start, q.goal)), 1)?;
            let (m, c) = (&planned.maklink, &planned.routes[0]);
            let best = corridor_optimum(m, c).length;
            for (v, (_, params)) in variants.iter().enumerate() {
                for seed in 0..runs {
                    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                    let o = minimize(
                        c.lines.len(),
                        |g| path_length(&waypoints(m, c, g)),
                        params,
                        &mut rng,
                        |_| {},
                    );
                    gaps[v].push((o.value / best - 1.0) * 100.0);
                }
            }
        }
    }
    println!(
        "{:<18} {:>10} {:>10} {:>12}",
        "variant", "mean gap %", "max gap %", "≤ 0.5 % runs"
    );
    for ((name, _), g) in variants.iter().zip(&gaps) {
        let mean = g.iter().sum::<f64>() / g.len() as f64;
        let max = g.iter().copied().fold(0.0, f64::max);
        let within = g.iter().filter(|&&x| x <= 0.5).count() as f64 / g.len() as f64 * 100.0;
        println!("{name:<18} {mean:>10.3} {max:>10.3} {within:>11.1}%");
    }
    Ok(())
}
