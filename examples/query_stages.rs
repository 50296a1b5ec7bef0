//! Where a query's time goes: each scenario is prepared once, then each of its queries is
//! planned `REPEATS` times (env, default 31) with the default method and with `--optimizer
//! exact`, and the medians of the whole `pipeline::plan` and of its stages are printed, per
//! query and over all queries. In-process and warm, as the `anchors` bench times a query.
//!
//! `cargo run --release --example query_stages -- maps/scenario1.toml maps/scenario2.toml`

use std::path::Path;
use std::time::Instant;

use gullpath::map::Scenario;
use gullpath::optimize::Optimizer;
use gullpath::pipeline::{MethodConfig, NoObserver, QueryTiming, plan, prepare};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Per-stage medians of one query and method: total, route, optimize, tighten, smooth, certify.
type Row = [f64; 6];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats: usize = std::env::var("REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(31)
        .max(1);
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        return Err("usage: query_stages SCENARIO.toml...".into());
    }
    gullpath::outln!(
        "{:<22} {:<8} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "query",
        "method",
        "total_ms",
        "route",
        "optimize",
        "tighten",
        "smooth",
        "certify"
    );
    let mut all: [Vec<Row>; 2] = [Vec::new(), Vec::new()];
    for path in &paths {
        let s = Scenario::load(Path::new(path))?;
        let map = s.load_map(&s.load_options())?;
        let r = s.robot_radius;
        let mut default = MethodConfig::new(r);
        default.epsilon = s.epsilon;
        let prepared = prepare(&map, default.epsilon_m(), r)?;
        let mut exact = default;
        exact.optimizer = Optimizer::Exact;
        for (qi, &q) in s.queries.iter().enumerate() {
            for (m, (name, config)) in [("default", &default), ("exact", &exact)]
                .into_iter()
                .enumerate()
            {
                let (mut walls, mut stages) = (Vec::new(), Vec::<QueryTiming>::new());
                for _ in 0..repeats {
                    let t = Instant::now();
                    let run = plan(&prepared, &map, q, config, &mut NoObserver)?;
                    walls.push(t.elapsed().as_secs_f64() * 1e3);
                    stages.push(run.timing);
                }
                let m_of = |f: fn(&QueryTiming) -> f64| median(stages.iter().map(f).collect());
                let row: Row = [
                    median(walls),
                    m_of(|t| t.route),
                    m_of(|t| t.optimize),
                    m_of(|t| t.tighten),
                    m_of(|t| t.smooth),
                    m_of(|t| t.certify),
                ];
                print_row(&format!("{}_q{qi}", s.name), name, &row);
                all[m].push(row);
            }
        }
    }
    for (m, name) in ["default", "exact"].into_iter().enumerate() {
        let row: Row = std::array::from_fn(|k| median(all[m].iter().map(|r| r[k]).collect()));
        print_row("median over queries", name, &row);
    }
    Ok(())
}

fn print_row(query: &str, method: &str, r: &Row) {
    gullpath::outln!(
        "{query:<22} {method:<8} {:>9.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3}",
        r[0],
        r[1],
        r[2],
        r[3],
        r[4],
        r[5]
    );
}
