//! What every map figure is made of: layers of world geometry (areas and grid cells go into
//! the panel's raster, lines and dots are drawn over it), a panel that shows them over the
//! occupancy map with metre axes, a legend built from the layers, and the title.
//!
//! Geometry is mapped to pixels by [`PixelFrame`] and clipped to the panel's view here, not by
//! plotters, so that a zoomed inset never draws over its neighbours and the raster, the lines
//! and plotters' axes share one mapping.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::frame::{PixelFrame, PixelRect, clip_polyline, simplify};
use super::raster::{Mask, Raster, encode_png};
use super::style::{self, FONT, Rgb};
use crate::approx::Cspace;
use crate::geometry::{Point, Polygon};
use crate::map::{OccupancyMap, Query};

/// Turns a drawing error of any back end into text.
pub(crate) trait Ctx<T> {
    fn ctx(self) -> Result<T, String>;
}

impl<T, E: std::fmt::Display> Ctx<T> for Result<T, E> {
    fn ctx(self) -> Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

/// The geometry of a layer, in world metres.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Shape {
    /// Filled polygons (each even–odd over its exterior and holes), rasterised.
    Areas(Vec<Polygon>),
    /// Axis-aligned squares of one side (expanded grid cells), rasterised.
    Squares { centres: Vec<Point>, side: f64 },
    /// Open polylines.
    Lines(Vec<Vec<Point>>),
    /// Closed rings.
    Rings(Vec<Vec<Point>>),
    /// Dots of `radius` px, labelled when `labels` has an entry for them.
    Dots {
        points: Vec<Point>,
        radius: u32,
        labels: Vec<String>,
    },
}

/// One kind of thing on a map, in one style, with its legend entry.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layer {
    pub shape: Shape,
    pub rgb: Rgb,
    /// Opacity, 0–1.
    pub alpha: f64,
    /// Line width, px.
    pub width: u32,
    pub dashed: bool,
    /// Areas and squares only: tint the free pixels and leave the obstacle pixels grey, as if
    /// the layer lay under the map (mDP and configuration-space areas around the obstacles).
    pub under_map: bool,
    pub legend: Option<String>,
}

impl Layer {
    fn new(shape: Shape, rgb: Rgb) -> Self {
        Self {
            shape,
            rgb,
            alpha: 1.0,
            width: 1,
            dashed: false,
            under_map: false,
            legend: None,
        }
    }
    pub fn areas(polygons: Vec<Polygon>, rgb: Rgb, alpha: f64) -> Self {
        Self::new(Shape::Areas(polygons), rgb).alpha(alpha)
    }
    pub fn squares(centres: Vec<Point>, side: f64, rgb: Rgb, alpha: f64) -> Self {
        Self::new(Shape::Squares { centres, side }, rgb).alpha(alpha)
    }
    pub fn lines(lines: Vec<Vec<Point>>, rgb: Rgb, width: u32) -> Self {
        Self::new(Shape::Lines(lines), rgb).width(width)
    }
    pub fn rings(rings: Vec<Vec<Point>>, rgb: Rgb, width: u32) -> Self {
        Self::new(Shape::Rings(rings), rgb).width(width)
    }
    pub fn dots(points: Vec<Point>, radius: u32, rgb: Rgb) -> Self {
        Self::new(
            Shape::Dots {
                points,
                radius,
                labels: Vec::new(),
            },
            rgb,
        )
    }
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
    pub fn under_map(mut self) -> Self {
        self.under_map = true;
        self
    }
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    pub fn legend(mut self, text: impl Into<String>) -> Self {
        self.legend = Some(text.into());
        self
    }
    pub fn labelled(mut self, texts: Vec<String>) -> Self {
        if let Shape::Dots { labels, .. } = &mut self.shape {
            *labels = texts;
        }
        self
    }
    fn colour(&self) -> RGBAColor {
        RGBColor(self.rgb[0], self.rgb[1], self.rgb[2]).mix(self.alpha)
    }
    fn rasterised(&self) -> bool {
        matches!(self.shape, Shape::Areas(_) | Shape::Squares { .. })
    }
}

/// The start and goal markers (S green, T red), as in the recording.
pub(crate) fn query_layers(query: Query) -> Vec<Layer> {
    let Query { start, goal } = query;
    vec![
        Layer::dots(vec![start], 7, style::START)
            .labelled(vec!["S".into()])
            .legend(format!("start S ({:.1}, {:.1}) m", start.x, start.y)),
        Layer::dots(vec![goal], 7, style::GOAL)
            .labelled(vec!["T".into()])
            .legend(format!("goal T ({:.1}, {:.1}) m", goal.x, goal.y)),
    ]
}

/// The configuration-space obstacles' outlines (exteriors and holes), `width` px, in the
/// configuration-space colour, without a legend entry (see [`cspace_legend`]).
pub(crate) fn cspace_outlines(cs: &Cspace, width: u32) -> Layer {
    Layer::rings(
        cs.obstacles
            .iter()
            .flat_map(|o| polygon_rings(&o.polygon))
            .collect(),
        style::CSPACE,
        width,
    )
}

/// The legend entry of the configuration-space obstacles, naming the robot radius they were
/// grown by (the same words in every figure).
pub(crate) fn cspace_legend(cs: &Cspace) -> String {
    format!("configuration-space obstacles (R = {} m)", cs.robot_radius)
}

/// Where the rasters of a figure go: blitted into the bitmap, or (SVG) marked by a
/// placeholder rectangle that [`RasterSink::embed_into`] replaces by the PNG.
pub(crate) enum RasterSink {
    Blit,
    Embed(Vec<Embedded>),
}

pub(crate) struct Embedded {
    /// The placeholder's fill, as the SVG back end writes it.
    key: String,
    rect: PixelRect,
    png: Vec<u8>,
}

impl RasterSink {
    pub fn put<DB: DrawingBackend>(
        &mut self,
        root: &DrawingArea<DB, Shift>,
        rect: PixelRect,
        raster: Raster,
    ) -> Result<(), String> {
        match self {
            RasterSink::Blit => {
                let element = BitMapElement::<(i32, i32)>::with_owned_buffer(
                    (rect.x, rect.y),
                    (raster.width, raster.height),
                    raster.rgb,
                )
                .ok_or("raster of the wrong size")?;
                root.draw(&element).ctx()
            }
            RasterSink::Embed(list) => {
                let n = u8::try_from(list.len()).map_err(|_| "too many rasters")?;
                let key = RGBColor(1, 254, n);
                root.draw(&Rectangle::new(
                    [(rect.x, rect.y), (rect.right(), rect.bottom())],
                    key.filled(),
                ))
                .ctx()?;
                list.push(Embedded {
                    key: format!("fill=\"#01FE{n:02X}\""),
                    rect,
                    png: raster.png()?,
                });
                Ok(())
            }
        }
    }

    /// Replaces each placeholder rectangle of `svg` by its image.
    pub fn embed_into(self, svg: &mut String) -> Result<(), String> {
        let RasterSink::Embed(list) = self else {
            return Ok(());
        };
        for e in list {
            let at = svg.find(&e.key).ok_or("raster placeholder missing")?;
            let start = svg[..at]
                .rfind("<rect")
                .ok_or("raster placeholder malformed")?;
            let end = at + svg[at..].find("/>").ok_or("raster placeholder malformed")? + 2;
            let image = format!(
                "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" href=\"data:image/png;base64,{}\"/>",
                e.rect.x,
                e.rect.y,
                e.rect.w,
                e.rect.h,
                super::raster::base64(&e.png)
            );
            svg.replace_range(start..end, &image);
        }
        Ok(())
    }
}

pub(crate) fn text_style(size: u32, rgb: Rgb, h: HPos, v: VPos) -> TextStyle<'static> {
    (FONT, size as f64)
        .into_font()
        .color(&RGBColor(rgb[0], rgb[1], rgb[2]))
        .pos(Pos::new(h, v))
}

/// The figure's title, centred in the top band.
pub(crate) fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    width: u32,
) -> Result<(), String> {
    let s = text_style(style::size::TITLE, style::TEXT, HPos::Center, VPos::Center);
    root.draw(&Text::new(
        title.to_string(),
        ((width / 2) as i32, (super::frame::px::TITLE / 2) as i32),
        s,
    ))
    .ctx()
}

/// A chart figure's page: white, with `title` on top; returns the area below the title, where
/// the charts go (`size`: the whole figure's).
pub(crate) fn chart_page<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    size: super::frame::FigureSize,
) -> Result<DrawingArea<DB, Shift>, String> {
    use super::frame::px;
    root.fill(&WHITE).ctx()?;
    draw_title(root, title, size.width)?;
    Ok(root
        .clone()
        .shrink((0, px::TITLE as i32), (size.width, size.height - px::TITLE)))
}

/// A chart's length tick, m: whole metres without decimals, else one decimal (the charts'
/// length axes; the map panels' metre axes have their own, [`metres`]).
pub(crate) fn length_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// Options of a map panel.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PanelStyle {
    pub x_labels: u32,
    pub y_labels: u32,
    pub ticks: usize,
    /// Whether to write "x (m)" and "y (m)" (insets are small; their ticks are in metres).
    pub axis_names: bool,
}

impl PanelStyle {
    pub const MAIN: PanelStyle = PanelStyle {
        x_labels: super::frame::px::X_LABELS,
        y_labels: super::frame::px::Y_LABELS,
        ticks: 12,
        axis_names: true,
    };
    pub const INSET: PanelStyle = PanelStyle {
        x_labels: 26,
        y_labels: 44,
        ticks: 5,
        axis_names: false,
    };
}

/// Draws `layers` over `map` in `frame`: the raster (map, areas, squares), the metre axes,
/// a frame, then the lines and dots in order.
pub(crate) fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sink: &mut RasterSink,
    frame: &PixelFrame,
    map: &OccupancyMap,
    layers: &[Layer],
    panel: PanelStyle,
) -> Result<(), String> {
    let p = frame.pixels;
    let mut raster = Raster::of_map(map, frame);
    for l in layers.iter().filter(|l| l.rasterised()) {
        let mut mask = Mask::new(p.w, p.h);
        match &l.shape {
            Shape::Areas(polys) => {
                for poly in polys {
                    let rings: Vec<&[Point]> = std::iter::once(poly.exterior.as_slice())
                        .chain(poly.holes.iter().map(Vec::as_slice))
                        .collect();
                    mask.fill_polygon(frame, &rings);
                }
            }
            Shape::Squares { centres, side } => {
                for &c in centres {
                    mask.fill_square(frame, c, *side);
                }
            }
            _ => {}
        }
        if l.under_map {
            raster.blend_under_map(&mask, l.rgb, l.alpha);
        } else {
            raster.blend(&mask, l.rgb, l.alpha);
        }
    }
    sink.put(root, p, raster)?;
    draw_axes(root, frame, panel)?;
    for l in layers.iter().filter(|l| !l.rasterised()) {
        draw_vector(root, frame, l)?;
    }
    Ok(())
}

fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PixelFrame,
    panel: PanelStyle,
) -> Result<(), String> {
    let p = frame.pixels;
    let area = root.clone().shrink(
        (p.x - panel.y_labels as i32, p.y),
        (p.w + panel.y_labels, p.h + panel.x_labels),
    );
    let v = frame.view;
    let mut chart = ChartBuilder::on(&area)
        .x_label_area_size(panel.x_labels)
        .y_label_area_size(panel.y_labels)
        .build_cartesian_2d(v.min.x..v.max.x, v.min.y..v.max.y)
        .ctx()?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    if (xr.start, yr.start, xr.end, yr.end) != (p.x, p.y, p.right(), p.bottom()) {
        return Err(format!(
            "panel layout mismatch: plotters {xr:?} × {yr:?}, ours {p:?}"
        ));
    }
    let ticks = (FONT, style::size::TICKS as f64).into_font();
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_labels(panel.ticks)
        .y_labels(panel.ticks * p.h as usize / p.w.max(1) as usize + 2)
        .label_style(ticks.clone())
        .axis_desc_style((FONT, style::size::AXIS as f64).into_font())
        .x_label_formatter(&metres)
        .y_label_formatter(&metres);
    if panel.axis_names {
        mesh.x_desc("x (m)").y_desc("y (m)");
    }
    mesh.draw().ctx()?;
    // Close the frame (plotters draws the left and bottom axes only).
    let grey = RGBColor(90, 90, 90);
    root.draw(&PathElement::new(
        vec![
            (p.x, p.y),
            (p.right() - 1, p.y),
            (p.right() - 1, p.bottom() - 1),
        ],
        grey.stroke_width(1),
    ))
    .ctx()
}

/// A tick label in metres: integers without decimals.
fn metres(v: &f64) -> String {
    let v = *v;
    if (v - v.round()).abs() < 1e-6 {
        format!("{}", v.round())
    } else {
        format!("{v:.1}")
    }
}

fn draw_vector<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PixelFrame,
    l: &Layer,
) -> Result<(), String> {
    let stroke = ShapeStyle {
        color: l.colour(),
        filled: false,
        stroke_width: l.width,
    };
    let strip = |pts: &[Point]| -> Result<(), String> {
        for run in clip_polyline(pts, frame.view) {
            let run: Vec<Point> = run.iter().map(|&p| frame.to_continuous(p)).collect();
            let mut px: Vec<(i32, i32)> = simplify(&run, 0.4)
                .into_iter()
                .map(|q| frame.continuous_to_backend(q))
                .collect();
            px.dedup();
            if px.len() < 2 {
                continue;
            }
            if l.dashed {
                root.draw(&DashedPathElement::new(px, 9, 6, stroke)).ctx()?;
            } else {
                root.draw(&PathElement::new(px, stroke)).ctx()?;
            }
        }
        Ok(())
    };
    match &l.shape {
        Shape::Lines(lines) => {
            for line in lines {
                strip(line)?;
            }
        }
        Shape::Rings(rings) => {
            for ring in rings {
                let closed: Vec<Point> = ring.iter().chain(ring.first()).copied().collect();
                strip(&closed)?;
            }
        }
        Shape::Dots {
            points,
            radius,
            labels,
        } => {
            for (i, &p) in points.iter().enumerate() {
                if !frame.view.contains(p) {
                    continue;
                }
                let c = frame.to_backend(p);
                root.draw(&Circle::new(c, *radius, l.colour().filled()))
                    .ctx()?;
                if *radius >= 4 {
                    root.draw(&Circle::new(c, *radius, BLACK.stroke_width(1)))
                        .ctx()?;
                }
                if let Some(text) = labels.get(i) {
                    let s = text_style(style::size::LEGEND + 2, l.rgb, HPos::Left, VPos::Bottom);
                    let at = (c.0 + *radius as i32 + 2, c.1 - *radius as i32);
                    root.draw(&Text::new(text.clone(), at, s)).ctx()?;
                }
            }
        }
        Shape::Areas(_) | Shape::Squares { .. } => {}
    }
    Ok(())
}

/// Height of one legend row, px.
const ROW: u32 = 22;
/// Width of a legend swatch, px.
const SWATCH: u32 = 34;

/// Splits `text` into lines no wider than `width` px in `style`.
fn wrap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
    width: u32,
) -> Vec<String> {
    let fits = |s: &str| {
        root.estimate_text_size(s, style)
            .map_or(s.chars().count() as u32 * 9, |(w, _)| w)
            <= width
    };
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if fits(&candidate) || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Rows a legend of `layers` and `notes` needs (an estimate for the layout: long entries wrap
/// into two rows).
pub(crate) fn legend_height(layers: &[Layer], notes: &[String]) -> u32 {
    let rows = |t: &str| 1 + (t.chars().count() / 34) as u32;
    let entries: u32 = layers
        .iter()
        .filter_map(|l| l.legend.as_deref())
        .map(rows)
        .sum();
    let notes: u32 = notes.iter().map(|t| rows(t)).sum();
    entries * ROW + notes * (ROW - 3) + 3 * ROW
}

/// Draws the legend of `layers` (those with an entry) and then `notes` (plain lines of text)
/// at the top of `rect`; returns the height used.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rect: PixelRect,
    layers: &[Layer],
    notes: &[String],
) -> Result<u32, String> {
    let label = text_style(style::size::LEGEND, style::TEXT, HPos::Left, VPos::Center);
    let note = text_style(style::size::NOTE, style::NOTE, HPos::Left, VPos::Center);
    let text_x = rect.x + SWATCH as i32 + 10;
    let text_w = rect.w - SWATCH - 10;
    let mut y = rect.y + 4;
    for l in layers {
        let Some(text) = &l.legend else { continue };
        let cy = y + ROW as i32 / 2;
        draw_swatch(root, (rect.x, cy), l)?;
        for (k, line) in wrap(root, text, &label, text_w).into_iter().enumerate() {
            root.draw(&Text::new(
                line,
                (text_x, cy + k as i32 * ROW as i32),
                label.clone(),
            ))
            .ctx()?;
            y += ROW as i32;
        }
    }
    if !notes.is_empty() {
        y += ROW as i32 / 2;
    }
    for n in notes {
        for line in wrap(root, n, &note, rect.w) {
            root.draw(&Text::new(
                line,
                (rect.x, y + (ROW as i32 - 3) / 2),
                note.clone(),
            ))
            .ctx()?;
            y += ROW as i32 - 3;
        }
    }
    Ok((y - rect.y) as u32)
}

fn draw_swatch<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (x, cy): (i32, i32),
    l: &Layer,
) -> Result<(), String> {
    let c = l.colour();
    match &l.shape {
        Shape::Areas(_) | Shape::Squares { .. } => {
            let r = [(x + 2, cy - 7), (x + SWATCH as i32 - 2, cy + 7)];
            root.draw(&Rectangle::new(r, c.filled())).ctx()?;
            let edge = RGBColor(l.rgb[0], l.rgb[1], l.rgb[2]);
            root.draw(&Rectangle::new(r, edge.stroke_width(1))).ctx()
        }
        Shape::Lines(_) | Shape::Rings(_) => {
            let style = ShapeStyle {
                color: c,
                filled: false,
                stroke_width: l.width.max(1),
            };
            let pts = vec![(x + 2, cy), (x + SWATCH as i32 - 2, cy)];
            if l.dashed {
                root.draw(&DashedPathElement::new(pts, 9, 6, style)).ctx()
            } else {
                root.draw(&PathElement::new(pts, style)).ctx()
            }
        }
        Shape::Dots { radius, .. } => {
            let centre = (x + SWATCH as i32 / 2, cy);
            root.draw(&Circle::new(centre, (*radius).min(8), c.filled()))
                .ctx()?;
            if *radius >= 4 {
                root.draw(&Circle::new(
                    centre,
                    (*radius).min(8),
                    BLACK.stroke_width(1),
                ))
                .ctx()?;
            }
            Ok(())
        }
    }
}

/// The closed rings of a polygon (exterior and holes), for outlines.
pub(crate) fn polygon_rings(p: &Polygon) -> impl Iterator<Item = Vec<Point>> + '_ {
    std::iter::once(p.exterior.clone()).chain(p.holes.iter().cloned())
}

/// PNG bytes of an RGB buffer (re-exported for the writer).
pub(crate) fn png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    encode_png(rgb, w, h)
}
