//! The whole `plan` on the 1100×700 px map at 0.1 m/px (the built-in scenario: map_s1 and its
//! first query), load → certified trajectory, release (target: under 50 ms median), and the
//! stages after the route on their own: iSOA over 4 corridors, smoothing, certification.
//! Before the timed runs it prints each stage's median over 30 runs from the pipeline's own
//! timings.

use criterion::{Criterion, criterion_group, criterion_main};
use gullpath::map::Scenario;
use gullpath::pipeline::{MethodConfig, NoObserver, Timing, plan, prepare, smooth_certified};

/// One whole plan, from decoding the (embedded) PNG on; returns the stage timings.
fn plan_once(s: &Scenario) -> Timing {
    let t = std::time::Instant::now();
    let map = s.load_map(&s.load_options()).expect("the map decodes");
    let load = t.elapsed().as_secs_f64() * 1e3;
    let config = config(s);
    let prepared = prepare(&map, config.epsilon_m(), config.robot_radius).expect("prepares");
    let run = plan(&prepared, &map, s.queries[0], &config, &mut NoObserver).expect("a path");
    assert!(run.smoothed.certificate.certified);
    Timing::method(load, &prepared.timing, Some(&run.timing))
}

/// The default run's configuration for scenario `s`.
fn config(s: &Scenario) -> MethodConfig {
    let mut c = MethodConfig::new(s.robot_radius);
    c.epsilon = s.epsilon;
    c
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let s = Scenario::builtin();
    let runs: Vec<Timing> = (0..30).map(|_| plan_once(&s)).collect();
    let stage = |f: fn(&Timing) -> f64| median(runs.iter().map(f).collect());
    eprintln!(
        "per-stage medians over 30 runs (ms): load {:.2}, contours {:.2}, approx {:.2}, inflate {:.2}, maklink {:.2}, route {:.2}, optimize {:.2}, smooth {:.2}, certify {:.2}; total {:.2}",
        stage(|t| t.load),
        stage(|t| t.contours),
        stage(|t| t.approx),
        stage(|t| t.inflate),
        stage(|t| t.maklink.unwrap_or(0.0)),
        stage(|t| t.route.unwrap_or(0.0)),
        stage(|t| t.optimize.unwrap_or(0.0)),
        stage(|t| t.smooth.unwrap_or(0.0)),
        stage(|t| t.certify.unwrap_or(0.0)),
        stage(|t| t.total),
    );
    c.bench_function("plan/whole", |b| b.iter(|| plan_once(&s)));

    let map = s.load_map(&s.load_options()).unwrap();
    let config = config(&s);
    let r = config.robot_radius;
    let prepared = prepare(&map, config.epsilon_m(), r).unwrap();
    let run = plan(&prepared, &map, s.queries[0], &config, &mut NoObserver).unwrap();
    let best = run.best().points.clone();
    let params = config.smooth;
    let smooth = || {
        smooth_certified(&map, Some(&prepared.field), r, &best, &params, |a, b| {
            prepared.free.segment_is_free(a, b)
        })
        .0
    };
    c.bench_function("plan/smooth_and_certify", |b| b.iter(smooth));
    // The certifier with the map's distance field (built once per map, as `gullpath bench`
    // does): the same certificate, fewer exact distance computations.
    c.bench_function("plan/distance_field", |b| {
        b.iter(|| gullpath::map::DistanceField::new(&map))
    });
    let field = &prepared.field;
    let trajectory = smooth().trajectory;
    c.bench_function("plan/certify", |b| {
        b.iter(|| gullpath::certify::certify(&trajectory, &map, r))
    });
    c.bench_function("plan/certify_with_field", |b| {
        b.iter(|| gullpath::certify::certify_with_field(&trajectory, &map, field, r))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
