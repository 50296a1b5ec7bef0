//! The plain-text summary of `plan`: each stage with its time and result, the lengths against
//! the reference, and the certificate — rendered from the [`PlanReport`], so the summary and
//! the JSON can never disagree.

use std::path::Path;

use crate::pipeline::gap_percent;
use crate::report::PlanReport;

/// One row of the stage table: name, time (blank when `None`), result.
fn row(stage: &str, ms: Option<f64>, result: impl std::fmt::Display) {
    match ms {
        Some(ms) => println!("{stage:<12} {ms:>10.2} {:>12}", result.to_string()),
        None => println!("{stage:<12} {:>10} {:>12}", "", result.to_string()),
    }
}

/// Prints `report` (and where the recording went).
pub(super) fn print(report: &PlanReport, rrd: Option<&Path>) {
    let m = &report.map;
    let t = &report.timing_ms;
    let totals = &report.totals;
    println!(
        "gullpath {} — scenario '{}': {}×{} px, {:.1} × {:.1} m at {} m/px",
        report.version,
        report.scenario,
        m.width_px,
        m.height_px,
        m.width_m,
        m.height_m,
        m.resolution
    );
    if let (Some(s), Some(g)) = (report.start, report.goal) {
        println!(
            "query: start ({}, {}) → goal ({}, {})",
            s[0], s[1], g[0], g[1]
        );
    }
    println!(
        "robot radius {} m, ε = {} m{}",
        report.robot_radius,
        report.epsilon,
        if (report.epsilon - 2.0 * report.robot_radius).abs() < 1e-12 {
            " (robot diameter)"
        } else {
            ""
        }
    );
    println!("{:<12} {:>10} {:>12}", "stage", "time (ms)", "result");
    row("load", Some(t.load), format!("{} px", m.occupied_px));
    row(
        "contours",
        Some(t.contours),
        format!("{} obst.", totals.obstacles),
    );
    row("", None, format!("{} points", totals.contour_points));
    row(
        "approx",
        Some(t.approx),
        format!("{} vert.", totals.mdp_vertices),
    );
    row("", None, format!("DP {} vert.", totals.dp_vertices));
    row(
        "",
        None,
        format!("+{:.1} % area", totals.redundant_area_ratio * 100.0),
    );
    row(
        "inflate",
        Some(t.inflate),
        format!("{} c-obst.", totals.cspace_obstacles),
    );
    if let Some(mk) = &report.maklink {
        row(
            "maklink",
            Some(t.maklink.unwrap_or(0.0)),
            format!("{} lines", mk.lines.len()),
        );
        row("", None, format!("{} cells", mk.cells));
        if let Some(ms) = t.index {
            row("index", Some(ms), "free space");
        }
    }
    if report.start.is_some() {
        let result = match &report.route {
            Some(c) => format!("{:.2} m", c.length_m),
            None => "no path".to_string(),
        };
        row("route", Some(t.route.unwrap_or(0.0)), result);
        for (k, c) in report.alternatives.iter().enumerate() {
            row(
                &format!("  corridor {}", k + 1),
                None,
                format!("{:.2} m", c.length_m),
            );
        }
    }
    if let Some(o) = &report.optimized {
        row(
            "optimize",
            Some(t.optimize.unwrap_or(0.0)),
            format!("{:.2} m", o.length_m),
        );
        row("", None, format!("{} corridor {}", o.optimizer, o.corridor));
        row(
            "",
            None,
            format!("+{:.3} % vs exact", o.gap_to_corridor_optimum_percent),
        );
    }
    if let Some(tt) = &report.tightened {
        row(
            "tighten",
            Some(t.tighten.unwrap_or(0.0)),
            format!("{:.2} m", tt.length_m),
        );
    }
    if let Some(tr) = &report.trajectory {
        row(
            "smooth",
            Some(t.smooth.unwrap_or(0.0)),
            format!("{:.2} m", tr.length_m),
        );
        row("", None, format!("{} pieces", tr.control_points.len()));
        row(
            "",
            None,
            format!("κ ≤ {:.3} /m", tr.max_curvature.unwrap_or(0.0)),
        );
        row("", None, format!("{} straight", tr.fallbacks.len()));
        row(
            "certify",
            Some(t.certify.unwrap_or(0.0)),
            if tr.certified { "ok" } else { "FAILED" },
        );
    }
    println!("{:<12} {:>10.2}", "total", t.total);
    print_reference(report);
    if let (Some(c), Some(o)) = (&report.route, &report.optimized) {
        let lengths = [("route", c.length_m), ("optimized", o.length_m)]
            .into_iter()
            .chain(report.tightened.as_ref().map(|t| ("tightened", t.length_m)))
            .chain(
                report
                    .trajectory
                    .as_ref()
                    .map(|tr| ("trajectory", tr.length_m)),
            );
        print_lengths(report, lengths);
        if let Some(tr) = &report.trajectory {
            print_clearance(&tr.certificate);
        }
    }
    if let Some(path) = rrd {
        println!(
            "recording: {} (open with `rerun {}`)",
            path.display(),
            path.display()
        );
    }
}

/// The yardsticks' line: the exact bracket in the pixel model and the configuration-space
/// optimum (evaluation, not in the method's total).
pub(super) fn print_reference(report: &PlanReport) {
    let Some(r) = &report.reference else {
        return;
    };
    let ms = report.timing_ms.reference.unwrap_or(0.0);
    match (r.exact_lower_m, r.exact_upper_m) {
        (Some(lo), Some(up)) => println!(
            "{:<12} {ms:>10.2} {:>12}   (true optimum in [{lo:.3}, {up:.3}] m, pixel model; not part of the method, not in total)",
            "reference",
            format!("{up:.2} m"),
        ),
        _ => {
            if let Some(why) = &r.exact_unavailable {
                println!(
                    "{:<12} {ms:>10.2} {:>12}   (no exact bracket: {why})",
                    "reference", "-"
                );
            }
        }
    }
    if let Some(v) = r.visibility_optimum_m {
        println!(
            "{:<12} {:>10} {:>12}   (the optimum inside the method's configuration space)",
            "c-space opt.",
            "",
            format!("{v:.2} m")
        );
    }
}

/// Each length with its gap to the exact optimum's upper bound (the truth) and, as an extra
/// column, to the configuration-space optimum.
pub(super) fn print_lengths<'a>(
    report: &PlanReport,
    lengths: impl Iterator<Item = (&'a str, f64)>,
) {
    let r = report.reference.as_ref();
    let exact = r.and_then(|r| r.exact_upper_m);
    let cspace = r.and_then(|r| r.visibility_optimum_m);
    let gap = |l: f64, reference: Option<f64>| {
        reference.map_or(String::new(), |x| format!("{:+.2} %", gap_percent(l, x)))
    };
    println!(
        "lengths vs {}:{}",
        if exact.is_some() {
            "the exact optimum (upper bound, pixel model)"
        } else {
            "the configuration-space optimum"
        },
        if exact.is_some() && cspace.is_some() {
            "    (vs c-space optimum)"
        } else {
            ""
        }
    );
    for (name, l) in lengths {
        let first = gap(l, exact.or(cspace));
        let second = if exact.is_some() {
            gap(l, cspace)
        } else {
            String::new()
        };
        println!("  {name:<11} {l:>9.3} m {first:>9} {second:>12}");
    }
}

/// The certificate's line.
pub(super) fn print_clearance(cert: &crate::certify::Certificate) {
    println!(
        "clearance: min {:.4} m for R = {} m over {} samples ≤ {:.3} m apart — {}",
        cert.min_clearance_m,
        cert.robot_radius,
        cert.samples,
        cert.spacing_m,
        if cert.certified {
            "certified"
        } else {
            "NOT certified"
        }
    );
}
