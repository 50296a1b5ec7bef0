//! Stage 5 for one query (target: under 5 ms median with the default parameters): iSOA, SOA and
//! the exact optimiser over the default number of corridors, on the built-in scenario's query
//! and on the generated map_s2's query 4 (the one whose best corridor is Yen's fourth), and
//! one iSOA run on the Dijkstra corridor alone.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gullpath::maklink::Maklink;
use gullpath::map::Scenario;
use gullpath::optimize::seagull::SeagullParams;
use gullpath::optimize::{Optimizer, optimize_corridors};
use gullpath::pipeline::{MethodConfig, prepare};
use gullpath::route::{Corridor, homotopy_routes};

/// A query's Maklink model and its default number of corridors.
struct Planned {
    maklink: Maklink,
    routes: Vec<Corridor>,
}

fn planned(scenario: &Scenario, query: usize) -> Planned {
    let map = scenario
        .load_map(&scenario.load_options())
        .expect("the scenario's map loads");
    let r = scenario.robot_radius;
    let prepared = prepare(&map, scenario.epsilon.resolve(r), r).expect("prepares");
    let q = &scenario.queries[query];
    let routes = homotopy_routes(
        &prepared.maklink,
        q.start,
        q.goal,
        MethodConfig::DEFAULT_CORRIDORS,
    )
    .expect("routes");
    Planned {
        maklink: prepared.maklink,
        routes,
    }
}

fn bench(c: &mut Criterion) {
    let s2 = Scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/maps/generated/map_s2.toml"
    )))
    .expect("map_s2.toml loads");
    let cases = [
        ("default", planned(&Scenario::builtin(), 0)),
        ("map_s2_q4", planned(&s2, 4)),
    ];
    let mut group = c.benchmark_group("optimize");
    for (name, p) in &cases {
        for (label, opt) in [
            ("isoa", Optimizer::Isoa(SeagullParams::isoa())),
            ("soa", Optimizer::Soa(SeagullParams::soa())),
            ("exact", Optimizer::Exact),
        ] {
            group.bench_with_input(BenchmarkId::new(label, name), p, |b, p| {
                b.iter(|| optimize_corridors(&p.maklink, &p.routes, &opt, 1, false))
            });
        }
        group.bench_with_input(BenchmarkId::new("isoa_dijkstra_only", name), p, |b, p| {
            let opt = Optimizer::Isoa(SeagullParams::isoa());
            b.iter(|| optimize_corridors(&p.maklink, &p.routes[..1], &opt, 1, false))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
