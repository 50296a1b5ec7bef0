//! The baselines on map_s1's first query (110 m × 70 m, R = 0.5 m): grid A* at 1 m cells
//! (target: well under 1 ms median) and at 0.1 m cells (the honest competitor for path
//! quality), the grid building itself, and D* Lite's repair after a box appears near the robot
//! against D* Lite from scratch.

use criterion::{Criterion, criterion_group, criterion_main};
use gullpath::baselines::Grid;
use gullpath::baselines::astar::astar;
use gullpath::baselines::dstar_lite::DStarLite;
use gullpath::geometry::{Point, Polygon, Rect};
use gullpath::map::Scenario;

fn bench(c: &mut Criterion) {
    let s = Scenario::builtin();
    let map = s.load_map(&s.load_options()).expect("the map decodes");
    let (q, r) = (&s.queries[0], s.robot_radius);
    let mut group = c.benchmark_group("baselines");
    for cell in [1.0, 0.1] {
        let grid = Grid::from_map(&map, cell, r);
        let (a, b) = (
            grid.cell_of(q.start).unwrap(),
            grid.cell_of(q.goal).unwrap(),
        );
        group.bench_function(format!("grid_build_{cell}m"), |bench| {
            bench.iter(|| Grid::from_map(&map, cell, r))
        });
        group.bench_function(format!("astar_{cell}m"), |bench| {
            bench.iter(|| astar(&grid, a, b))
        });
        // A box on the path, 10 % along it from the robot.
        let first = astar(&grid, a, b).cells.expect("a path");
        let p = grid.centre(first[(first.len() - 1) / 10]);
        let boxed = Polygon::new(
            Rect::new(p - Point::splat(0.8), p + Point::splat(0.8)).ring(),
            vec![],
        );
        let mut d0 = DStarLite::new(grid.clone(), a, b);
        d0.plan();
        group.bench_function(format!("dstar_repair_{cell}m"), |bench| {
            bench.iter_batched(
                || d0.clone(),
                |mut d| {
                    let changed = d.grid.block_polygon(&boxed, r);
                    d.cells_blocked(&changed);
                    d.plan()
                },
                criterion::BatchSize::LargeInput,
            )
        });
        let mut blocked = grid.clone();
        blocked.block_polygon(&boxed, r);
        group.bench_function(format!("dstar_scratch_{cell}m"), |bench| {
            bench.iter(|| DStarLite::new(blocked.clone(), a, b).plan())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
