//! The whole `plan` on the 1100×700 px map at 0.1 m/px (the built-in scenario: map_s1 and its
//! first query), load → certified trajectory, release (target: under 50 ms median), and the
//! stages after the route on their own: iSOA over 4 corridors, smoothing, certification.
//! Before the timed runs it prints each stage's median over 30 runs from the pipeline's own
//! timings.

use criterion::{Criterion, criterion_group, criterion_main};
use gullpath::map::Scenario;
use gullpath::optimize::seagull::SeagullParams;
use gullpath::optimize::{Optimizer, optimize_corridors};
use gullpath::pipeline::{Timing, optimize, plan_routes, prepare, smooth_and_certify};
use gullpath::smooth::SmoothParams;

const CORRIDORS: usize = 4;

/// One whole plan, from decoding the (embedded) PNG on; returns the stage timings.
fn plan_once(s: &Scenario) -> Timing {
    let t = std::time::Instant::now();
    let map = s.load_map(&s.load_options()).expect("the map decodes");
    let load = t.elapsed().as_secs_f64() * 1e3;
    let r = s.robot_radius;
    let mut prepared = prepare(&map, s.epsilon.resolve(r), r).expect("prepares");
    prepared.timing.load = load;
    prepared.timing.total += load;
    let q = &s.queries[0];
    let planned = plan_routes(&mut prepared, Some((q.start, q.goal)), CORRIDORS).expect("routes");
    let o = optimize(
        &mut prepared,
        &planned,
        &Optimizer::Isoa(SeagullParams::isoa()),
        1,
    );
    let best = o.best_run().expect("a path");
    let sm = smooth_and_certify(
        &mut prepared,
        &map,
        &best.points,
        &SmoothParams::new(SmoothParams::DEFAULT_MAX_CURVATURE),
    );
    assert!(sm.certificate.certified);
    prepared.timing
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
    let r = s.robot_radius;
    let mut prepared = prepare(&map, s.epsilon.resolve(r), r).unwrap();
    let q = &s.queries[0];
    let planned = plan_routes(&mut prepared, Some((q.start, q.goal)), CORRIDORS).unwrap();
    let opt = Optimizer::Isoa(SeagullParams::isoa());
    let o = optimize_corridors(&planned.maklink, &planned.routes, &opt, 1, false);
    let best = o.best_run().unwrap().points.clone();
    let params = SmoothParams::new(SmoothParams::DEFAULT_MAX_CURVATURE);
    c.bench_function("plan/smooth_and_certify", |b| {
        b.iter(|| smooth_and_certify(&mut prepared, &map, &best, &params))
    });
    // The certifier with the map's distance field (built once per map, as `gullpath bench`
    // does): the same certificate, fewer exact distance computations.
    c.bench_function("plan/distance_field", |b| {
        b.iter(|| gullpath::map::DistanceField::new(&map))
    });
    let field = gullpath::map::DistanceField::new(&map);
    let trajectory = smooth_and_certify(&mut prepared, &map, &best, &params).trajectory;
    c.bench_function("plan/certify", |b| {
        b.iter(|| gullpath::certify::certify(&trajectory, &map, r))
    });
    c.bench_function("plan/certify_with_field", |b| {
        b.iter(|| gullpath::certify::certify_with_field(&trajectory, &map, &field, r))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
