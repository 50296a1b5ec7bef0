//! D* Lite's repair after an obstacle appears, against planning from scratch (A* and D* Lite on
//! the updated grid): for the obstacle of `maps/generated/map_s2_added.toml` and for a 1.6 m
//! box placed at 10 … 90 % along the first path, at 1 m and 0.1 m cells. Medians of 5 runs.
//!
//! `cargo run --release --example dstar_replan`

use gullpath::baselines::Limits;
use gullpath::baselines::planner::dstar_replan;
use gullpath::geometry::{Point, Polygon, Rect};
use gullpath::map::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated/map_s2_added.toml");
    let s = Scenario::load(&path)?;
    let map = s.load_map(&s.load_options())?;
    let (q, r) = (&s.queries[0], s.robot_radius);
    let scenario: Vec<Polygon> = s
        .added_obstacles
        .iter()
        .map(|ring| Polygon::new(ring.clone(), vec![]))
        .collect();
    gullpath::outln!(
        "{:<22} {:>5} | {:>10} {:>10} {:>12} | {:>12} {:>12}",
        "obstacle",
        "cell",
        "repair ms",
        "A* ms",
        "D* new ms",
        "repair exp.",
        "blocked"
    );
    for cell in [1.0, 0.1] {
        let limits = Limits {
            cell,
            ..Limits::default()
        };
        let first = dstar_replan(&map, r, *q, &[], &limits)
            .and_then(|d| d.first.path)
            .ok_or("no first path")?;
        let mut cases = vec![("the scenario's".to_string(), scenario.clone())];
        for frac in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let p = first[((first.len() - 1) as f64 * frac) as usize];
            let b = Rect::new(p - Point::splat(0.8), p + Point::splat(0.8)).ring();
            cases.push((
                format!("box at {:.0} % of path", frac * 100.0),
                vec![Polygon::new(b, vec![])],
            ));
        }
        for (name, added) in cases {
            let mut runs: Vec<_> = (0..5)
                .filter_map(|_| dstar_replan(&map, r, *q, &added, &limits))
                .collect();
            if runs.is_empty() {
                gullpath::outln!("{name:<22} {cell:>5} | start or goal blocked");
                continue;
            }
            let med =
                |f: &dyn Fn(&gullpath::baselines::planner::DstarReplan) -> f64,
                 runs: &mut Vec<gullpath::baselines::planner::DstarReplan>| {
                    runs.sort_by(|a, b| f(a).total_cmp(&f(b)));
                    f(&runs[runs.len() / 2])
                };
            let repair = med(&|d| d.replan_ms, &mut runs);
            let astar = med(&|d| d.astar_scratch_ms, &mut runs);
            let dnew = med(&|d| d.dstar_scratch_ms, &mut runs);
            let d = &runs[0];
            gullpath::outln!(
                "{name:<22} {cell:>5} | {repair:>10.3} {astar:>10.3} {dnew:>12.3} | {:>12} {:>12}",
                d.replanned.work,
                d.blocked_cells
            );
        }
    }
    Ok(())
}
