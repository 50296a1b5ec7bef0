//! Stages 0–2 on a 1100×700 px map at 0.1 m/px (maps/generated/map_s1.png): load, contours,
//! mDP, inflation, and the whole load → configuration-space path (target: < 20 ms median).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gullpath::approx::{InflateParams, approximate, inflate};
use gullpath::map::{LoadOptions, load_map, trace_contours};
use gullpath::pipeline::prepare;

fn stages(c: &mut Criterion) {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/maps/generated/map_s1.png"
    ));
    let opts = LoadOptions::default();
    let map = load_map(path, &opts).expect("map loads");
    let obstacles = trace_contours(&map);
    let approx = approximate(&obstacles, 1.0, &map.bounds()).expect("approximates");
    let mdp: Vec<_> = approx.iter().map(|a| a.mdp.clone()).collect();

    c.bench_function("load_png_1100x700", |b| {
        b.iter(|| load_map(path, &opts).unwrap())
    });
    c.bench_function("contours_1100x700", |b| b.iter(|| trace_contours(&map)));
    c.bench_function("mdp_eps1", |b| {
        b.iter(|| approximate(&obstacles, 1.0, &map.bounds()).unwrap())
    });
    c.bench_function("inflate_r0.5", |b| {
        b.iter(|| inflate(&mdp, map.bounds(), &InflateParams::new(0.5)).unwrap())
    });
    c.bench_function("load_to_cspace_1100x700", |b| {
        b.iter(|| {
            let m = load_map(path, &opts).unwrap();
            prepare(&m, 1.0, 0.5).unwrap()
        })
    });
}

criterion_group!(benches, stages);
criterion_main!(benches);
