//! The common frame of every map figure: title, the main panel over the whole map, and the
//! side column with the legend and, optionally, a zoomed inset of a region of interest (the
//! paper's Fig. 8 shows one obstacle up close; an inset does that beside the whole map).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Figure;
use super::canvas::{
    Ctx, Layer, PanelStyle, RasterSink, draw_legend, draw_panel, draw_title, legend_height,
    text_style,
};
use super::frame::{FigureSize, MapLayout, PixelFrame, PixelRect, map_layout, zoom_view};
use super::style;
use crate::geometry::Rect;
use crate::map::OccupancyMap;

/// A zoomed view in the side column.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Inset {
    /// What to show (grown a little, squared, kept inside the map).
    pub focus: Rect,
    /// Smallest side of the view, m.
    pub min_side: f64,
    pub caption: String,
    /// The inset's own layers; `None` shows the main layers.
    pub layers: Option<Vec<Layer>>,
}

/// Side length of the inset panel, px.
const INSET: u32 = 300;
/// Height of the inset's caption line, px.
const CAPTION: u32 = 24;

pub(crate) struct MapFigure<'a> {
    pub title: String,
    pub map: &'a OccupancyMap,
    pub layers: Vec<Layer>,
    pub notes: Vec<String>,
    inset: Option<(Inset, PixelFrame)>,
    layout: MapLayout,
}

impl<'a> MapFigure<'a> {
    pub fn new(
        title: String,
        map: &'a OccupancyMap,
        layers: Vec<Layer>,
        notes: Vec<String>,
        inset: Option<Inset>,
    ) -> Self {
        let inset_h = PanelStyle::INSET.x_labels + INSET + CAPTION + 16;
        let side_h = legend_height(&layers, &notes) + if inset.is_some() { inset_h } else { 0 };
        let layout = map_layout(map.bounds(), side_h);
        let inset = inset.map(|i| {
            let s = layout.side;
            let pixels = PixelRect {
                x: s.x + PanelStyle::INSET.y_labels as i32,
                y: s.bottom() - (PanelStyle::INSET.x_labels + INSET) as i32,
                w: s.w - PanelStyle::INSET.y_labels,
                h: INSET,
            };
            let aspect = pixels.w as f64 / pixels.h as f64;
            let pad = 0.12 * i.focus.width().max(i.focus.height());
            let view = zoom_view(i.focus, pad, i.min_side, aspect, map.bounds());
            (i, PixelFrame::new(view, pixels))
        });
        MapFigure {
            title,
            map,
            layers,
            notes,
            inset,
            layout,
        }
    }
}

impl Figure for MapFigure<'_> {
    fn size(&self) -> FigureSize {
        self.layout.size
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        sink: &mut RasterSink,
    ) -> Result<(), String> {
        draw_title(root, &self.title, self.layout.size.width)?;
        let mut main = self.layers.clone();
        if let Some((_, f)) = &self.inset {
            // Mark the zoomed region on the whole map.
            main.push(Layer::rings(vec![f.view.ring()], [0, 0, 0], 1).dashed());
        }
        draw_panel(
            root,
            sink,
            &self.layout.main,
            self.map,
            &main,
            PanelStyle::MAIN,
        )?;
        draw_legend(root, self.layout.side, &self.layers, &self.notes)?;
        if let Some((inset, f)) = &self.inset {
            let layers = inset.layers.as_ref().unwrap_or(&self.layers);
            let caption = text_style(style::size::NOTE, style::TEXT, HPos::Left, VPos::Bottom);
            root.draw(&Text::new(
                inset.caption.clone(),
                (self.layout.side.x, f.pixels.y - 6),
                caption,
            ))
            .ctx()?;
            draw_panel(root, sink, f, self.map, layers, PanelStyle::INSET)?;
        }
        Ok(())
    }
}
