//! Issue 14's large-map queries: a 3600 × 2400 px map (0.05 m/px, 180 m × 120 m) with random
//! rectangles and discs (`gullpath::map::speckle::blobs`, seed 1), R = 0.25 m, ε auto. It is
//! prepared once with the queries' ends kept free, then each of the seeded queries (ends with
//! clearance ≥ R, at least 60 m apart) is planned `REPEATS` times with the default method and
//! with `--optimizer exact`; the medians of the whole `pipeline::plan` and of its stages are
//! printed.
//!
//! `cargo run --release --example large_map -- 3600 2400 1000` (width, height, obstacles to
//! draw; these are the defaults)

use std::time::Instant;

use gullpath::geometry::Point;
use gullpath::map::Query;
use gullpath::optimize::Optimizer;
use gullpath::pipeline::{MethodConfig, NoObserver, QueryTiming, plan, prepare_with};
use rand::{Rng, SeedableRng};

const REPEATS: usize = 7;
const QUERIES: usize = 5;
const R: f64 = 0.25;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let (w, h, count) = (
        args.first().copied().unwrap_or(3600),
        args.get(1).copied().unwrap_or(2400),
        args.get(2).copied().unwrap_or(1000),
    );
    let map = gullpath::map::speckle::blobs(w, h, 0.05, count, 1);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut free_point = || loop {
        let p = Point::new(
            rng.random_range(0.0..map.width_m()),
            rng.random_range(0.0..map.height_m()),
        );
        if map.clearance(p, R + 1.0) >= R + 0.05 {
            return p;
        }
    };
    let mut queries = Vec::new();
    while queries.len() < QUERIES {
        let (start, goal) = (free_point(), free_point());
        if start.distance(goal) >= 60.0 {
            queries.push(Query { start, goal });
        }
    }
    let default = MethodConfig::new(R);
    let mut exact = default;
    exact.optimizer = Optimizer::Exact;
    let mut options = default.prepare_options();
    options.keep_free = queries.iter().flat_map(|q| [q.start, q.goal]).collect();
    let t = Instant::now();
    let prepared = prepare_with(&map, default.epsilon_m(), R, &options)?;
    let prep = t.elapsed().as_secs_f64() * 1e3;
    gullpath::outln!(
        "{w} × {h} px: {} obstacles, {} Maklink lines, {} cells; preparation {prep:.0} ms",
        prepared.obstacles.len(),
        prepared.maklink.lines.len(),
        prepared.maklink.cells.len()
    );
    gullpath::outln!(
        "{:<3} {:<8} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}",
        "q",
        "method",
        "total_ms",
        "route",
        "optimize",
        "tighten",
        "smooth",
        "certify",
        "length_m"
    );
    let mut totals = (Vec::new(), Vec::new());
    for (qi, &q) in queries.iter().enumerate() {
        for (name, config) in [("default", &default), ("exact", &exact)] {
            let mut walls = Vec::new();
            let mut stages: Vec<QueryTiming> = Vec::new();
            let mut length = f64::NAN;
            for _ in 0..REPEATS {
                let t = Instant::now();
                match plan(&prepared, &map, q, config, &mut NoObserver) {
                    Ok(run) => {
                        walls.push(t.elapsed().as_secs_f64() * 1e3);
                        length = run.smoothed.trajectory.length();
                        assert!(run.smoothed.certificate.certified, "q{qi} not certified");
                        stages.push(run.timing);
                    }
                    Err(e) => {
                        gullpath::outln!("q{qi} {name}: {e}");
                        break;
                    }
                }
            }
            if walls.is_empty() {
                continue;
            }
            let m = |f: fn(&QueryTiming) -> f64| median(stages.iter().map(f).collect());
            let total = median(walls);
            if name == "default" {
                totals.0.push(total);
            } else {
                totals.1.push(total);
            }
            gullpath::outln!(
                "{qi:<3} {name:<8} {total:>9.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {length:>9.3}",
                m(|t| t.route),
                m(|t| t.optimize),
                m(|t| t.tighten),
                m(|t| t.smooth),
                m(|t| t.certify),
            );
        }
    }
    if !totals.0.is_empty() && !totals.1.is_empty() {
        gullpath::outln!(
            "median over the queries: default {:.2} ms, exact {:.2} ms per query",
            median(totals.0),
            median(totals.1)
        );
    }
    Ok(())
}
