//! Maklink decomposition at scale: 10, 100 and 1000 random obstacles at constant density
//! (targets: ≤ 50 ms for 100, ≤ 2 s for 1000, growth exponent < 1.5), and the local update of
//! one added obstacle among 200 against a full rebuild (target: ≥ 20× faster).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gullpath::approx::{Cspace, InflateParams, inflate};
use gullpath::geometry::{Point, Polygon, Rect};
use gullpath::maklink::decompose;

/// `n` random convex and concave obstacles on a jittered grid with 10 m spacing, seeded.
fn field(n: usize, seed: u64) -> (Vec<Polygon>, Rect) {
    let side = (n as f64).sqrt().ceil() as usize;
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut polys = Vec::with_capacity(n);
    for k in 0..n {
        let (gx, gy) = ((k % side) as f64 * 10.0, (k / side) as f64 * 10.0);
        let c = Point::new(gx + 3.0 + 4.0 * rnd(), gy + 3.0 + 4.0 * rnd());
        let sides = 3 + (rnd() * 5.0) as usize;
        let ring: Vec<Point> = (0..sides)
            .map(|j| {
                let a = j as f64 / sides as f64 * std::f64::consts::TAU + rnd() * 0.5;
                let r = 1.0 + 1.5 * rnd();
                c + Point::new(a.cos(), a.sin()) * r
            })
            .collect();
        polys.push(Polygon::new(ring, vec![]));
    }
    let size = side as f64 * 10.0;
    (polys, Rect::new(Point::ZERO, Point::splat(size)))
}

fn cspace(n: usize) -> Cspace {
    let (polys, ws) = field(n, 7);
    inflate(&polys, ws, &InflateParams::new(0.3)).expect("inflates")
}

fn scale(c: &mut Criterion) {
    let mut group = c.benchmark_group("maklink_decompose");
    group.sample_size(10);
    for n in [10, 100, 1000] {
        let cs = cspace(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &cs, |b, cs| {
            b.iter(|| decompose(cs).unwrap())
        });
    }
    group.finish();
}

fn local_update(c: &mut Criterion) {
    let (mut polys, ws) = field(200, 11);
    let params = InflateParams::new(0.3);
    let cs = inflate(&polys, ws, &params).unwrap();
    let before = decompose(&cs).unwrap();
    // A new box in a gap of the grid, grown by the robot radius like the others.
    let extra = Polygon::new(
        Rect::new(Point::new(48.5, 48.5), Point::new(50.5, 50.5)).ring(),
        vec![],
    );
    let grown = inflate(std::slice::from_ref(&extra), ws, &params).unwrap();
    let grown = grown.obstacles[0].polygon.clone();
    let mut group = c.benchmark_group("maklink_add_obstacle_200");
    group.sample_size(20);
    group.bench_function("local_update", |b| {
        b.iter(|| before.insert_obstacle(&grown, &cs.workspace).unwrap())
    });
    polys.push(extra);
    group.bench_function("full_rebuild", |b| {
        b.iter(|| decompose(&inflate(&polys, ws, &params).unwrap()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, scale, local_update);
criterion_main!(benches);
