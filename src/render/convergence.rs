//! Convergence curves (paper Fig. 12(c)): the best path length after each iteration of iSOA
//! and SOA on the same corridor, against that corridor's exact optimum (string pulling) as a
//! horizontal line; a second panel shows the gap to the optimum on a log axis, where the
//! last per-mille of convergence (invisible on the first) can be read.

use std::path::PathBuf;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::canvas::{Ctx, RasterSink, chart_page, length_tick};
use super::frame::{FigureSize, px};
use super::style::{self, FONT, Rgb};
use super::{Figure, RenderError, Target, write};
use crate::optimize::CorridorRun;

/// One optimiser's run on the corridor.
#[derive(Debug, Clone, Copy)]
pub struct Convergence<'a> {
    /// "isoa", "soa", … (as [`crate::optimize::Optimizer::name`]).
    pub optimizer: &'a str,
    pub run: &'a CorridorRun,
}

fn colour(name: &str, i: usize) -> Rgb {
    match name {
        "isoa" => style::OPTIMIZED,
        "soa" => style::ROUTE,
        _ => [[0, 150, 60], [120, 60, 0], [150, 40, 160]][i % 3],
    }
}

/// The smallest gap drawn on the log axis, % (a curve that reaches the optimum ends there).
const MIN_GAP: f64 = 1e-4;

struct ConvergenceFigure<'a> {
    title: &'a str,
    curves: &'a [Convergence<'a>],
    optimum: f64,
}

impl Figure for ConvergenceFigure<'_> {
    fn size(&self) -> FigureSize {
        FigureSize {
            width: px::CHART_W,
            height: px::CHART_H - 100,
        }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _: &mut RasterSink,
    ) -> Result<(), String> {
        let size = self.size();
        let body = chart_page(root, self.title, size)?;
        let (left, right) = body.split_horizontally(size.width / 2);
        let iterations = self
            .curves
            .iter()
            .map(|c| c.run.best_per_iteration.len())
            .max()
            .unwrap_or(1)
            .max(2);
        let top = self
            .curves
            .iter()
            .filter_map(|c| c.run.best_per_iteration.first())
            .fold(self.optimum, |a, &b| a.max(b));
        let span = (top - self.optimum).max(1e-3 * self.optimum.max(1.0));
        let label = (FONT, style::size::TICKS as f64).into_font();
        let axis = (FONT, style::size::AXIS as f64).into_font();
        let legend = (FONT, style::size::LEGEND as f64).into_font();
        let x_max = (iterations - 1) as f64;

        // Left: length, m.
        let mut chart = ChartBuilder::on(&left)
            .margin(14)
            .caption("best path length", (FONT, 17.0))
            .x_label_area_size(48)
            .y_label_area_size(76)
            .build_cartesian_2d(
                0.0..x_max,
                (self.optimum - 0.05 * span)..(top + 0.05 * span),
            )
            .ctx()?;
        chart
            .configure_mesh()
            .x_desc("iteration")
            .y_desc("length (m)")
            .x_label_formatter(&whole)
            .y_label_formatter(&length_tick)
            .label_style(label.clone())
            .axis_desc_style(axis.clone())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .ctx()?;
        let opt = self.optimum;
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.0, opt), (x_max, opt)],
                10,
                6,
                BLACK.stroke_width(2),
            ))
            .ctx()?
            .label(format!("exact corridor optimum: {opt:.3} m"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], BLACK.stroke_width(2)));
        draw_curves(
            &mut chart,
            self.curves,
            |v| v,
            |name, last| format!("{name}: {last:.3} m"),
        )?;
        chart
            .configure_series_labels()
            .label_font(legend.clone())
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(150, 150, 150))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .ctx()?;

        // Right: gap to the optimum, %, log axis.
        let gap = |v: f64| ((v / self.optimum - 1.0) * 100.0).max(MIN_GAP);
        let g_top = self
            .curves
            .iter()
            .filter_map(|c| c.run.best_per_iteration.first())
            .map(|&v| gap(v))
            .fold(MIN_GAP * 10.0, f64::max);
        let mut chart = ChartBuilder::on(&right)
            .margin(14)
            .caption("gap to the exact corridor optimum", (FONT, 17.0))
            .x_label_area_size(48)
            .y_label_area_size(76)
            .build_cartesian_2d(0.0..x_max, (MIN_GAP..g_top * 2.0).log_scale())
            .ctx()?;
        chart
            .configure_mesh()
            .x_desc("iteration")
            .y_desc("gap (%)")
            .x_label_formatter(&whole)
            .label_style(label)
            .axis_desc_style(axis)
            .light_line_style(RGBColor(235, 235, 235))
            .y_label_formatter(&percent)
            .draw()
            .ctx()?;
        draw_curves(&mut chart, self.curves, gap, |name, last| {
            format!("{name}: {:+.4} %", (last / self.optimum - 1.0) * 100.0)
        })?;
        chart
            .configure_series_labels()
            .label_font(legend)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(150, 150, 150))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .ctx()
    }
}

/// An iteration tick.
fn whole(v: &f64) -> String {
    format!("{v:.0}")
}

/// A log-axis tick in per cent, without trailing zeros.
fn percent(v: &f64) -> String {
    if *v >= 1.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.6}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

/// Writes the convergence curves of `curves` (runs on one corridor) to `target`.
pub fn convergence(
    curves: &[Convergence],
    title: &str,
    target: &Target,
) -> Result<Vec<PathBuf>, RenderError> {
    let optimum = curves
        .first()
        .map(|c| c.run.corridor_optimum)
        .filter(|o| o.is_finite() && *o > 0.0)
        .ok_or_else(|| RenderError::Empty("no convergence curve".into()))?;
    if curves.iter().all(|c| c.run.best_per_iteration.is_empty()) {
        return Err(RenderError::Empty(
            "the optimisers kept no best length per iteration (the exact optimiser has none)"
                .into(),
        ));
    }
    write(
        &ConvergenceFigure {
            title,
            curves,
            optimum,
        },
        target,
    )
}

/// Each optimiser's curve (best length per iteration, mapped by `y`) on `chart`, in its
/// colour, with the legend entry `label(name, last length)`; both panels draw them so.
fn draw_curves<DB: DrawingBackend, CT: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    curves: &[Convergence<'_>],
    y: impl Fn(f64) -> f64,
    label: impl Fn(&str, f64) -> String,
) -> Result<(), String> {
    for (i, c) in curves.iter().enumerate() {
        let [r, g, b] = colour(c.optimizer, i);
        let rgb = RGBColor(r, g, b);
        let name = super::optimizer_label(c.optimizer);
        let last = c.run.best_per_iteration.last().copied().unwrap_or(f64::NAN);
        chart
            .draw_series(LineSeries::new(
                c.run
                    .best_per_iteration
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| (k as f64, y(v))),
                rgb.stroke_width(3),
            ))
            .ctx()?
            .label(label(&name, last))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], rgb.stroke_width(3)));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn percent_ticks() {
        assert_eq!(super::percent(&10.0), "10");
        assert_eq!(super::percent(&0.01), "0.01");
        assert_eq!(super::percent(&0.0001), "0.0001");
    }
}
