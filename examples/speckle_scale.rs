//! Issue 14's scaling maps: square maps with 0.4 % random speckle (a fixed seed), R = 0.05 m at
//! 0.05 m/px, ε auto. Prints, per size, the obstacles, each preparation stage's time, the
//! Maklink lines, the peak memory so far, and the log-log slope of preparation time against
//! the obstacle count between consecutive sizes. Then, per preparation step, the peak resident
//! memory while it ran (Linux: the peak is reset at each step through /proc/self/clear_refs;
//! the exact model is built on a second thread, so its memory shows in the steps beside it).
//!
//! `cargo run --release --example speckle_scale -- 1000 2000` (sizes in pixels; default 1000 2000)

use std::time::Instant;

use gullpath::map::OccupancyMap;
use gullpath::pipeline::MethodConfig;

/// A `size` × `size` px map at 0.05 m/px with 0.4 % of its pixels occupied (seed 1).
fn speckle(size: usize, seed: u64) -> OccupancyMap {
    gullpath::map::speckle::speckle(size, 0.05, 0.004, seed)
}

/// A line of /proc/self/status in MiB (Linux; 0 elsewhere): `VmHWM:` the peak resident
/// memory, `VmRSS:` the current.
fn status_mib(key: &str) -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(key))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kib| kib / 1024.0)
}

fn peak_rss_mib() -> f64 {
    status_mib("VmHWM:")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let sizes = if sizes.is_empty() {
        vec![1000, 2000]
    } else {
        sizes
    };
    let config = MethodConfig::new(0.05);
    gullpath::outln!(
        "{:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>7}",
        "px",
        "obstacles",
        "contours",
        "approx",
        "inflate",
        "refine",
        "maklink",
        "index",
        "total_ms",
        "lines",
        "rss_MiB"
    );
    let mut last: Option<(f64, f64)> = None;
    for size in sizes {
        let map = speckle(size, 1);
        // Per step: its name and the peak memory while it ran (reset as each step starts).
        let mut steps: Vec<(&'static str, f64)> = Vec::new();
        let mut running: Option<&'static str> = None;
        let mut peak_of_overall = peak_rss_mib();
        let mut step_done = |running: &mut Option<&'static str>, next: Option<&'static str>| {
            let peak = peak_rss_mib();
            peak_of_overall = peak_of_overall.max(peak);
            if let Some(name) = running.take() {
                steps.push((name, peak));
            }
            let _ = std::fs::write("/proc/self/clear_refs", "5");
            *running = next;
        };
        let t = Instant::now();
        let prepared = gullpath::pipeline::prepare_observed(
            &map,
            config.epsilon_m(),
            config.robot_radius,
            &config.prepare_options(),
            &mut |step| step_done(&mut running, Some(step.describe())),
        )?;
        let wall = t.elapsed().as_secs_f64() * 1e3;
        step_done(&mut running, None);
        let p = &prepared.timing;
        let n = prepared.obstacles.len() as f64;
        gullpath::outln!(
            "{size:>6} {n:>9} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {wall:>9.1} {:>8} {:>7.0}",
            p.contours,
            p.approx,
            p.inflate,
            p.refine,
            p.maklink,
            p.index,
            prepared.maklink.lines.len(),
            peak_of_overall
        );
        for (name, peak) in &steps {
            gullpath::outln!("       peak {peak:>7.0} MiB  {name}");
        }
        gullpath::outln!(
            "       resident after the preparation: {:.0} MiB",
            status_mib("VmRSS:")
        );
        if std::env::var_os("RETAINED").is_some() {
            unsafe extern "C" {
                fn malloc_trim(pad: usize) -> i32;
            }
            let mut prepared = prepared;
            let rss = || {
                unsafe { malloc_trim(0) };
                status_mib("VmRSS:")
            };
            let mut before = rss();
            let step = |name: &str, before: &mut f64| {
                let now = rss();
                gullpath::outln!("       drop {name}: {:.0} MiB", *before - now);
                *before = now;
            };
            drop(std::mem::take(&mut prepared.obstacles));
            step("contours", &mut before);
            drop(std::mem::take(&mut prepared.approx));
            step("approx", &mut before);
            drop(std::mem::take(&mut prepared.refinement));
            step("refinement", &mut before);
            drop(std::mem::take(&mut prepared.cspace.obstacles));
            step("cspace obstacles", &mut before);
            drop(std::mem::take(&mut prepared.cspace.free));
            step("cspace free", &mut before);
            drop(std::mem::take(&mut prepared.maklink.free));
            step("maklink free", &mut before);
            drop(std::mem::take(&mut prepared.maklink.cells));
            step("maklink cells", &mut before);
            drop(std::mem::take(&mut prepared.maklink.lines));
            step("maklink lines", &mut before);
            drop(std::mem::take(&mut prepared.maklink.adjacency));
            step("maklink adjacency", &mut before);
            drop(std::mem::take(&mut prepared.exact));
            step("exact", &mut before);
            drop(prepared);
            step("rest (index, field, cell index)", &mut before);
        }
        if let Some((n0, t0)) = last {
            gullpath::outln!(
                "       slope of log(time) over log(obstacles): {:.2}",
                (wall / t0).ln() / (n / n0).ln()
            );
        }
        last = Some((n, wall));
    }
    Ok(())
}
