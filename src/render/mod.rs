//! Figures of the paper's evaluation (§6, Figs. 8–13) as PNG and SVG, headless: one figure
//! kind per file, each a function from the pipeline's typed results to files.
//!
//! - [`polygons`]: the map with contours, DP and mDP polygons for one ε (Figs. 8–10);
//! - [`maklink()`]: the Maklink lines, convex cells and midpoint graph with the Dijkstra route
//!   and the optimized path (Fig. 11(a)) — the main figure, also `plan --figure`;
//! - [`trajectory`]: the smoothed trajectory over the configuration space (Fig. 11(b));
//! - [`convergence`]: iSOA and SOA best length per iteration against the exact corridor
//!   optimum (Fig. 12(c));
//! - [`baseline`]: a baseline's path with its search range (Fig. 11(c)–(h));
//! - [`planner_bars`]: path length and per-query time per planner (Table 3 as a chart).
//!
//! Pure apart from writing the files (atomically: a temporary file beside each, renamed);
//! no Rerun. Map figures use world metres (origin bottom-left, x right, y up) at one scale on
//! both axes, over the occupancy map drawn as grey pixels. Text uses the bundled DejaVu Sans.

mod bars;
mod baseline;
mod canvas;
mod convergence;
pub mod frame;
mod maklink;
mod map_figure;
mod polygons;
pub mod raster;
mod style;
mod text;
mod trajectory;

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

pub use bars::{PlannerBar, planner_bars, planner_bars_to};
pub use baseline::baseline;
pub use convergence::{Convergence, convergence};
pub use frame::FigureSize;
pub use maklink::maklink;
pub use polygons::polygons;
pub use trajectory::trajectory;

use crate::map::OccupancyMap;
use crate::map::Query;
use crate::optimize::Optimized;
use crate::pipeline::{Evaluation, Prepared};
use crate::route::Corridor;

/// How an optimiser is named in figures: "iSOA", "SOA", "exact".
pub fn optimizer_label(name: &str) -> String {
    match name {
        "isoa" => "iSOA".into(),
        "soa" => "SOA".into(),
        other => other.to_string(),
    }
}

/// The title of the main figure (`render`'s and `plan --figure`'s).
pub fn main_title(scenario: &str, optimizer: &str) -> String {
    format!(
        "{scenario}: Maklink model, Dijkstra route and {} path (Fig. 11(a))",
        optimizer_label(optimizer)
    )
}

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("{path}: a figure must end in .png or .svg")]
    BadExtension { path: PathBuf },
    #[error("cannot draw {path}: {reason}")]
    Draw { path: PathBuf, reason: String },
    #[error("cannot write {path}: {reason}")]
    Write { path: PathBuf, reason: String },
    #[error(transparent)]
    Output(crate::output::OutputError),
    #[error("the bundled font assets/fonts/DejaVuSans.ttf cannot be loaded")]
    Font,
    #[error("nothing to draw: {0}")]
    Empty(String),
}

/// An output file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

impl Format {
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// Where a figure goes: a stem written as `STEM.png` and `STEM.svg`, or one file (optionally
/// a claimed output, written through it: see [`crate::output`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Target {
    files: Vec<(Format, PathBuf)>,
    claimed: Option<crate::output::OutputTarget>,
}

impl Target {
    /// `STEM.png` and `STEM.svg` (the extension is appended, so `polygons_eps1.0` works).
    pub fn both(stem: &Path) -> Target {
        let with = |f: Format| {
            let mut s = stem.as_os_str().to_owned();
            s.push(".");
            s.push(f.extension());
            (f, PathBuf::from(s))
        };
        Target {
            files: vec![with(Format::Png), with(Format::Svg)],
            claimed: None,
        }
    }

    /// One file, its format from its extension (`.png` or `.svg`, any case).
    pub fn file(path: &Path) -> Result<Target, RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let format = match ext.as_deref() {
            Some("png") => Format::Png,
            Some("svg") => Format::Svg,
            _ => {
                return Err(RenderError::BadExtension {
                    path: path.to_path_buf(),
                });
            }
        };
        Ok(Target {
            files: vec![(format, path.to_path_buf())],
            claimed: None,
        })
    }

    /// One claimed output file, its format from its extension as for [`Target::file`].
    pub fn claimed(target: crate::output::OutputTarget) -> Result<Target, RenderError> {
        let mut t = Target::file(target.path())?;
        t.claimed = Some(target);
        Ok(t)
    }

    /// The files this target writes.
    pub fn paths(&self) -> Vec<PathBuf> {
        self.files.iter().map(|(_, p)| p.clone()).collect()
    }
}

/// The paper's method on one query: what Figs. 11(a) and 11(b) show.
#[derive(Debug, Clone, Copy)]
pub struct PlanFigure<'a> {
    pub map: &'a OccupancyMap,
    pub prepared: &'a Prepared,
    pub query: Query,
    /// The routes, the Dijkstra route first.
    pub routes: &'a [Corridor],
    /// The yardsticks (the configuration-space optimum is drawn when there is one).
    pub evaluation: Option<&'a Evaluation>,
    pub optimized: Option<&'a Optimized>,
}

/// A figure that can be drawn on any plotters back end.
pub(crate) trait Figure {
    fn size(&self) -> FigureSize;
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        sink: &mut canvas::RasterSink,
    ) -> Result<(), String>;
}

/// Draws `figure` into every file of `target`; returns the files written.
pub(crate) fn write<F: Figure>(figure: &F, target: &Target) -> Result<Vec<PathBuf>, RenderError> {
    let font = style::font_ref().filter(|_| style::ensure_font());
    let Some(font) = font else {
        return Err(RenderError::Font);
    };
    let FigureSize { width, height } = figure.size();
    let mut written = Vec::new();
    for (format, path) in &target.files {
        let draw_err = |reason: String| RenderError::Draw {
            path: path.clone(),
            reason,
        };
        let bytes = match format {
            Format::Png => {
                let mut buf = vec![255u8; (width * height * 3) as usize];
                {
                    let root = text::GlyphText::new(
                        BitMapBackend::with_buffer(&mut buf, (width, height)),
                        font.clone(),
                    )
                    .into_drawing_area();
                    figure
                        .draw(&root, &mut canvas::RasterSink::Blit)
                        .map_err(draw_err)?;
                    root.present().map_err(|e| draw_err(e.to_string()))?;
                }
                canvas::png(&buf, width, height).map_err(draw_err)?
            }
            Format::Svg => {
                let mut svg = String::new();
                let mut sink = canvas::RasterSink::Embed(Vec::new());
                {
                    let root =
                        SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
                    root.fill(&WHITE).map_err(|e| draw_err(e.to_string()))?;
                    figure.draw(&root, &mut sink).map_err(draw_err)?;
                    root.present().map_err(|e| draw_err(e.to_string()))?;
                }
                sink.embed_into(&mut svg).map_err(draw_err)?;
                svg.into_bytes()
            }
        };
        let write_err = |e: std::io::Error| RenderError::Write {
            path: path.clone(),
            reason: e.to_string(),
        };
        if let Some(claimed) = &target.claimed {
            claimed.write(&bytes).map_err(RenderError::Output)?;
            written.push(path.clone());
            continue;
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(write_err)?;
        }
        crate::report::write_atomic(path, &bytes).map_err(write_err)?;
        written.push(path.clone());
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets() {
        let t = Target::both(Path::new("out/polygons_eps1.0"));
        assert_eq!(
            t.paths(),
            vec![
                PathBuf::from("out/polygons_eps1.0.png"),
                PathBuf::from("out/polygons_eps1.0.svg")
            ]
        );
        assert_eq!(
            Target::file(Path::new("a/b.SVG")).unwrap().files[0].0,
            Format::Svg
        );
        assert!(matches!(
            Target::file(Path::new("fig.jpg")),
            Err(RenderError::BadExtension { .. })
        ));
        assert!(Target::file(Path::new("fig")).is_err());
    }
}
