//! The exact reference (src/reference) on maps/generated/map_s1..3 (1100×700 px, R = 0.5 m):
//! the per-map build (pixel boundary, both approximations) and each map's five queries
//! (budget of issue 13: ≤ 20 ms per map, ≤ 5 ms per query).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gullpath::map::Scenario;
use gullpath::reference::ExactReference;

fn reference(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
    for k in 1..=3 {
        let s = Scenario::load(&dir.join(format!("map_s{k}.toml"))).expect("scenario loads");
        let map = s.load_map(&s.load_options()).expect("map loads");
        let r = s.robot_radius;
        c.bench_function(&format!("reference_build_map_s{k}"), |b| {
            b.iter(|| ExactReference::new(&map, r).unwrap())
        });
        let reference = ExactReference::new(&map, r).unwrap();
        for (qi, q) in s.queries.iter().enumerate() {
            c.bench_function(&format!("reference_query_map_s{k}_q{qi}"), |b| {
                b.iter(|| reference.query(q.start, q.goal).unwrap())
            });
        }
    }
}

/// Tightening of the method's optimized path on scenarios 1–3 (budget of issue 13: ≤ 0.3 ms
/// median per query).
fn tighten(c: &mut Criterion) {
    use gullpath::pipeline::{MethodConfig, NoObserver, plan, prepare};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let mut group = c.benchmark_group("tighten");
    for k in 1..=3 {
        let s = Scenario::load(&dir.join(format!("scenario{k}.toml"))).expect("scenario loads");
        let map = s.load_map(&s.load_options()).expect("map loads");
        let r = s.robot_radius;
        let reference = ExactReference::new(&map, r).unwrap();
        let prepared = prepare(&map, s.epsilon.resolve(r), r).unwrap();
        let mut config = MethodConfig::new(r);
        config.epsilon = s.epsilon;
        for (qi, &q) in s.queries.iter().enumerate() {
            let run = plan(&prepared, &map, q, &config, &mut NoObserver).unwrap();
            let path = run.best().points.clone();
            group.bench_function(format!("scenario{k}_q{qi}"), |b| {
                b.iter(|| gullpath::reference::tighten(&reference, &path).unwrap())
            });
        }
    }
    group.finish();
}

/// Stage 2b on scenarios 1–3 beside the paper's whole per-map preparation (contours, mDP,
/// c-space, Maklink, free-space index, distance field; no exact reference): issue 13's budget
/// is refinement ≤ 30 % of it.
fn refinement(c: &mut Criterion) {
    use criterion::BatchSize;
    use gullpath::approx::{InflateParams, refine};
    use gullpath::pipeline::{PrepareOptions, prepare_with};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let mut group = c.benchmark_group("refine");
    for k in 1..=3 {
        let s = Scenario::load(&dir.join(format!("scenario{k}.toml"))).expect("scenario loads");
        let map = s.load_map(&s.load_options()).expect("map loads");
        let (r, eps) = (s.robot_radius, s.epsilon.resolve(s.robot_radius));
        let paper = PrepareOptions {
            paper: true,
            ..PrepareOptions::default()
        };
        group.bench_function(format!("scenario{k}_paper_prepare"), |b| {
            b.iter(|| prepare_with(&map, eps, r, &paper).unwrap())
        });
        let base = prepare_with(&map, eps, r, &paper).unwrap();
        let params = InflateParams::new(r);
        group.bench_function(format!("scenario{k}_refine"), |b| {
            b.iter_batched(
                || base.approx.clone(),
                |mut approx| {
                    let obstacles = &base.obstacles;
                    refine(&map, &base.field, obstacles, &mut approx, eps, &params, &[]).unwrap()
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = reference, tighten, refinement
}
criterion_main!(benches);
