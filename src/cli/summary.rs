//! The plain-text summary of `plan`: each stage with its time and result, the lengths against
//! the reference, and the certificate — rendered from the [`PlanReport`], so the summary and
//! the JSON can never disagree.

use std::path::Path;

use crate::pipeline::gap_percent;
use crate::report::PlanReport;

/// One row of the stage table: name, time (blank when `None`), result.
fn row(out: &mut String, stage: &str, ms: Option<f64>, result: impl std::fmt::Display) {
    match ms {
        Some(ms) => say!(out, "{stage:<12} {ms:>10.2} {:>12}", result.to_string()),
        None => say!(out, "{stage:<12} {:>10} {:>12}", "", result.to_string()),
    }
}

/// Writes `report` (and where the recording went) as text into `out`.
pub(super) fn print(out: &mut String, report: &PlanReport, rrd: Option<&Path>) {
    let m = &report.map;
    let t = &report.timing_ms;
    let totals = &report.totals;
    say!(
        out,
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
        say!(
            out,
            "query: start ({}, {}) → goal ({}, {})",
            s[0],
            s[1],
            g[0],
            g[1]
        );
    }
    say!(
        out,
        "robot radius {} m, ε = {} m{}",
        report.robot_radius,
        report.epsilon,
        if (report.epsilon - 2.0 * report.robot_radius).abs() < 1e-12 {
            " (robot diameter)"
        } else {
            ""
        }
    );
    say!(out, "{:<12} {:>10} {:>12}", "stage", "time (ms)", "result");
    row(out, "load", Some(t.load), format!("{} px", m.occupied_px));
    row(
        out,
        "contours",
        Some(t.contours),
        format!("{} obst.", totals.obstacles),
    );
    row(out, "", None, format!("{} points", totals.contour_points));
    row(
        out,
        "approx",
        Some(t.approx),
        format!("{} vert.", totals.mdp_vertices),
    );
    row(out, "", None, format!("DP {} vert.", totals.dp_vertices));
    row(
        out,
        "",
        None,
        format!("+{:.1} % area", totals.redundant_area_ratio * 100.0),
    );
    row(
        out,
        "inflate",
        Some(t.inflate),
        format!("{} c-obst.", totals.cspace_obstacles),
    );
    if let Some(mk) = &report.maklink {
        row(
            out,
            "maklink",
            Some(t.maklink.unwrap_or(0.0)),
            format!("{} lines", mk.line_count),
        );
        row(out, "", None, format!("{} cells", mk.cells));
        if let Some(ms) = t.index {
            row(out, "index", Some(ms), "free space");
        }
    }
    if report.start.is_some() {
        let result = match &report.route {
            Some(c) => format!("{:.2} m", c.length_m),
            None => "no path".to_string(),
        };
        row(out, "route", Some(t.route.unwrap_or(0.0)), result);
        for (k, c) in report.alternatives.iter().enumerate() {
            row(
                out,
                &format!("  corridor {}", k + 1),
                None,
                format!("{:.2} m", c.length_m),
            );
        }
    }
    if let Some(o) = &report.optimized {
        row(
            out,
            "optimize",
            Some(t.optimize.unwrap_or(0.0)),
            format!("{:.2} m", o.length_m),
        );
        row(
            out,
            "",
            None,
            format!("{} corridor {}", o.optimizer, o.corridor),
        );
        row(
            out,
            "",
            None,
            format!("+{:.3} % vs exact", o.gap_to_corridor_optimum_percent),
        );
    }
    if let Some(tt) = &report.tightened {
        row(
            out,
            "tighten",
            Some(t.tighten.unwrap_or(0.0)),
            format!("{:.2} m", tt.length_m),
        );
    }
    if let Some(tr) = &report.trajectory {
        row(
            out,
            "smooth",
            Some(t.smooth.unwrap_or(0.0)),
            format!("{:.2} m", tr.length_m),
        );
        row(out, "", None, format!("{} pieces", tr.control_points.len()));
        row(
            out,
            "",
            None,
            format!("κ ≤ {:.3} /m", tr.max_curvature.unwrap_or(0.0)),
        );
        row(out, "", None, format!("{} straight", tr.fallbacks.len()));
        row(
            out,
            "certify",
            Some(t.certify.unwrap_or(0.0)),
            if tr.certified { "ok" } else { "FAILED" },
        );
    }
    say!(out, "{:<12} {:>10.2}", "total", t.total);
    print_reference(out, report);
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
        print_lengths(out, report, lengths);
        if let Some(tr) = &report.trajectory {
            print_clearance(out, &tr.certificate);
        }
    }
    if let Some(path) = rrd {
        print_recording(out, path);
    }
}

/// The yardsticks' line: the exact bracket in the pixel model and the configuration-space
/// optimum (evaluation, not in the method's total).
/// The line naming the recording written, and how to open it.
pub(super) fn print_recording(out: &mut String, path: &Path) {
    say!(
        out,
        "recording: {} (open with `rerun {}`)",
        path.display(),
        path.display()
    );
}

pub(super) fn print_reference(out: &mut String, report: &PlanReport) {
    let Some(r) = &report.reference else {
        return;
    };
    let ms = report.timing_ms.reference.unwrap_or(0.0);
    match (r.exact_lower_m, r.exact_upper_m) {
        (Some(lo), Some(up)) => say!(
            out,
            "{:<12} {ms:>10.2} {:>12}   (true optimum in [{lo:.3}, {up:.3}] m, pixel model; not part of the method, not in total)",
            "reference",
            format!("{up:.2} m"),
        ),
        _ => {
            if let Some(why) = &r.exact_unavailable {
                say!(
                    out,
                    "{:<12} {ms:>10.2} {:>12}   (no exact bracket: {why})",
                    "reference",
                    "-"
                );
            }
        }
    }
    if let Some(why) = &r.visibility_unavailable {
        say!(
            out,
            "{:<12} {:>10} {:>12}   ({why})",
            "c-space opt.",
            "",
            "-"
        );
    }
    if let Some(v) = r.visibility_optimum_m {
        say!(
            out,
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
    out: &mut String,
    report: &PlanReport,
    lengths: impl Iterator<Item = (&'a str, f64)>,
) {
    let r = report.reference.as_ref();
    let exact = r.and_then(|r| r.exact_upper_m);
    let cspace = r.and_then(|r| r.visibility_optimum_m);
    let gap = |l: f64, reference: Option<f64>| {
        reference.map_or(String::new(), |x| format!("{:+.2} %", gap_percent(l, x)))
    };
    say!(
        out,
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
        say!(out, "  {name:<11} {l:>9.3} m {first:>9} {second:>12}");
    }
}

/// The certificate's line.
pub(super) fn print_clearance(out: &mut String, cert: &crate::certify::Certificate) {
    say!(
        out,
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
