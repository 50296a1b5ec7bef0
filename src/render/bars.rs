//! Path length and per-query planning time per planner (the paper's Table 3 as a chart):
//! two panels, length with its standard deviation over runs, and time on a log axis (the
//! planners differ by orders of magnitude). `gullpath bench` calls [`planner_bars`] with its
//! aggregated rows; `gullpath render` with the single runs of one query.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::canvas::{Ctx, RasterSink, chart_page, length_tick, text_style};
use super::frame::{FigureSize, px};
use super::style::{self, FONT, Rgb};
use super::{Figure, RenderError, Target, write};

/// One planner's bar.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerBar {
    /// A baseline's name (`astar`, `rrt`, …; drawn in its colour) or the method's.
    pub planner: String,
    /// Mean path length, m.
    pub length_m: f64,
    /// Standard deviation of the length over runs, m (0 for one run).
    pub length_std_m: f64,
    /// Mean per-query planning time, ms.
    pub plan_ms: f64,
}

/// The reference's colour for "visibility-graph", a planner's own for a planner name
/// ([`crate::palette::planner_colour`]), else the method's (e.g. "isoa+bezier").
fn colour(planner: &str) -> Rgb {
    if planner == "visibility-graph" {
        return style::REFERENCE;
    }
    planner
        .parse::<crate::planner::PlannerSpec>()
        .map_or(style::METHOD, |p| crate::palette::planner_colour(&p))
}

/// The log axis range `[lo, hi]` around positive `values`, whole decades.
pub(crate) fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (1e-3, 1.0);
    }
    let lo = 10f64.powf((lo.log10() - 0.3).floor());
    let hi = 10f64.powf((hi.log10() + 0.3).ceil());
    (lo, hi.max(lo * 10.0))
}

struct BarsFigure<'a> {
    rows: &'a [PlannerBar],
    title: &'a str,
}

impl Figure for BarsFigure<'_> {
    fn size(&self) -> FigureSize {
        FigureSize {
            width: px::CHART_W,
            height: 900,
        }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _: &mut RasterSink,
    ) -> Result<(), String> {
        let size = self.size();
        let body = chart_page(root, self.title, size)?;
        let (left, right) = body.split_vertically((size.height - px::TITLE) / 2);
        let n = self.rows.len();
        // Bars on a plain axis 0..n (bar i spans [i, i + 1]) with the names written under
        // their centres: plotters' segmented axis misplaces a single segment.
        let name_style = text_style(
            style::size::TICKS,
            style::TEXT,
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        );
        let nf = n as f64;
        let centre = |i: usize| i as f64 + 0.5;
        let (b0, b1) = (|i: usize| i as f64 + 0.12, |i: usize| i as f64 + 0.88);
        let label = (FONT, style::size::TICKS as f64).into_font();
        let axis = (FONT, style::size::AXIS as f64).into_font();
        let value = text_style(
            style::size::NOTE - 1,
            style::TEXT,
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Bottom,
        );

        // Left: length, m, from a little below the shortest (the differences are the point).
        let finite = |v: f64| v.is_finite() && v > 0.0;
        let lows = self
            .rows
            .iter()
            .filter(|r| finite(r.length_m))
            .map(|r| r.length_m - r.length_std_m.max(0.0));
        let highs = self
            .rows
            .iter()
            .filter(|r| finite(r.length_m))
            .map(|r| r.length_m + r.length_std_m.max(0.0));
        let lo = lows.fold(f64::INFINITY, f64::min);
        let hi = highs.fold(f64::NEG_INFINITY, f64::max);
        let (y0, y1) = if lo.is_finite() && hi.is_finite() {
            let pad = ((hi - lo) * 0.25).max(0.02 * hi.abs()).max(0.1);
            ((lo - pad).max(0.0), hi + pad)
        } else {
            (0.0, 1.0)
        };
        let mut chart = ChartBuilder::on(&left)
            .margin(14)
            .caption("path length", (FONT, 17.0))
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..nf, y0..y1)
            .ctx()?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("length (m)")
            .label_style(label.clone())
            .axis_desc_style(axis.clone())
            .light_line_style(RGBColor(235, 235, 235))
            .y_label_formatter(&length_tick)
            .draw()
            .ctx()?;
        for (i, r) in self.rows.iter().enumerate() {
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((centre(i), y0))
                        + Text::new(r.planner.clone(), (0, 8), name_style.clone()),
                ))
                .ctx()?;
            if !finite(r.length_m) {
                continue;
            }
            let [cr, cg, cb] = colour(&r.planner);
            let bar = Rectangle::new(
                [(b0(i), y0), (b1(i), r.length_m)],
                RGBColor(cr, cg, cb).mix(0.85).filled(),
            );
            chart.draw_series(std::iter::once(bar)).ctx()?;
            let std = r.length_std_m.max(0.0);
            if std > 0.0 {
                let c = || centre(i);
                let s = BLACK.stroke_width(2);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(c(), r.length_m - std), (c(), r.length_m + std)],
                        s,
                    )))
                    .ctx()?;
                for y in [r.length_m - std, r.length_m + std] {
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((c(), y)) + PathElement::new(vec![(-7, 0), (7, 0)], s),
                        ))
                        .ctx()?;
                }
            }
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((centre(i), r.length_m + std))
                        + Text::new(format!("{:.2}", r.length_m), (0, -4), value.clone()),
                ))
                .ctx()?;
        }

        // Right: per-query time, ms, log axis.
        let (t0, t1) = log_range(self.rows.iter().map(|r| r.plan_ms));
        let mut chart = ChartBuilder::on(&right)
            .margin(14)
            .caption("per-query planning time (log axis)", (FONT, 17.0))
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..nf, (t0..t1).log_scale())
            .ctx()?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("time (ms)")
            .label_style(label)
            .axis_desc_style(axis)
            .light_line_style(RGBColor(235, 235, 235))
            .y_label_formatter(&tick_ms)
            .draw()
            .ctx()?;
        for (i, r) in self.rows.iter().enumerate() {
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((centre(i), t0))
                        + Text::new(r.planner.clone(), (0, 8), name_style.clone()),
                ))
                .ctx()?;
            if !finite(r.plan_ms) {
                continue;
            }
            let [cr, cg, cb] = colour(&r.planner);
            let bar = Rectangle::new(
                [(b0(i), t0), (b1(i), r.plan_ms)],
                RGBColor(cr, cg, cb).mix(0.85).filled(),
            );
            chart.draw_series(std::iter::once(bar)).ctx()?;
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((centre(i), r.plan_ms))
                        + Text::new(milliseconds(&r.plan_ms), (0, -4), value.clone()),
                ))
                .ctx()?;
        }
        Ok(())
    }
}

/// A time in ms with about three significant digits.
fn milliseconds(v: &f64) -> String {
    let v = *v;
    if v >= 100.0 || (v >= 1.0 && (v - v.round()).abs() < 1e-9) {
        format!("{v:.0}")
    } else if v >= 1.0 {
        format!("{v:.1}")
    } else if v >= 0.01 {
        format!("{v:.3}")
    } else {
        format!("{v:.1e}")
    }
}

/// A log-axis tick, ms: "0.1", "1", "10".
fn tick_ms(v: &f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Writes the bar chart of `rows` as `STEM.png` and `STEM.svg`; returns the files written.
pub fn planner_bars(
    rows: &[PlannerBar],
    title: &str,
    stem: &Path,
) -> Result<Vec<PathBuf>, RenderError> {
    planner_bars_to(rows, title, &Target::both(stem))
}

/// [`planner_bars`] to any target (one file for `--figure`-style paths).
pub fn planner_bars_to(
    rows: &[PlannerBar],
    title: &str,
    target: &Target,
) -> Result<Vec<PathBuf>, RenderError> {
    if rows.is_empty() {
        return Err(RenderError::Empty("no planner rows".into()));
    }
    write(&BarsFigure { rows, title }, target)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ranges_cover_whole_decades() {
        assert_eq!(log_range([0.3, 35.0].into_iter()), (0.1, 100.0));
        assert_eq!(log_range([0.15, 35.0].into_iter()), (0.01, 100.0));
        assert_eq!(log_range([5.0].into_iter()), (1.0, 10.0));
        assert_eq!(log_range([0.0, f64::NAN].into_iter()), (1e-3, 1.0));
    }

    #[test]
    fn colours_by_name() {
        let astar = crate::palette::baseline_colour(crate::baselines::Baseline::Astar);
        assert_eq!(colour("astar"), astar);
        assert_eq!(colour("astar@0.1"), astar.map(|c| c / 2));
        assert_eq!(colour("isoa"), style::METHOD);
        assert_eq!(colour("isoa+bezier"), style::METHOD);
        assert_ne!(colour("exact"), colour("isoa"));
        assert_eq!(milliseconds(&1234.5), "1234");
        assert_eq!(milliseconds(&0.0042), "4.2e-3");
        assert_eq!(tick_ms(&0.1), "0.1");
        assert_eq!(tick_ms(&100.0), "100");
    }
}
