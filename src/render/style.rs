//! Colours, line widths and the font of the figures. The colours come from
//! [`crate::palette`], shared with the Rerun recording, so a figure and a recording of the same
//! run read alike.

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The one font family every text uses: DejaVu Sans, bundled (headless machines have none).
pub const FONT: &str = "DejaVu Sans";

static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font with plotters, once per process, under [`FONT`] and under
/// plotters' default "sans-serif" (so no text can fall back to a missing system font).
/// Returns whether the font is usable.
pub fn ensure_font() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| {
        [FONT, "sans-serif"]
            .iter()
            .all(|name| plotters::style::register_font(name, FontStyle::Normal, FONT_BYTES).is_ok())
    })
}

/// The bundled font for [`super::text::GlyphText`].
pub fn font_ref() -> Option<ab_glyph::FontRef<'static>> {
    static FONT_REF: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FONT_REF
        .get_or_init(|| ab_glyph::FontRef::try_from_slice(FONT_BYTES).ok())
        .clone()
}

pub use crate::palette::{
    BASELINE_PATH, BOUNDS, CONTOUR, CONTROL, CSPACE, DP, FALLBACK, GOAL, GRAPH, LINES, MDP,
    OPTIMIZED, REFERENCE, ROUTE, Rgb, START, TRAJECTORY,
};
/// The other corridors' routes.
pub const ALTERNATIVE: Rgb = crate::palette::ALTERNATIVE_FIGURE;
pub const TEXT: Rgb = [20, 20, 20];
pub const NOTE: Rgb = [70, 70, 70];

/// Pastel fills for the convex cells: neighbouring cells get different ones, so the cells
/// read as a decomposition rather than one green blob.
pub const CELL_FILLS: [Rgb; 6] = [
    [190, 225, 190],
    [200, 215, 240],
    [240, 225, 180],
    [225, 200, 235],
    [180, 225, 225],
    [235, 205, 195],
];

/// The paper's method in the planner bar chart.
pub const METHOD: Rgb = OPTIMIZED;

/// Font sizes, px.
pub mod size {
    pub const TITLE: u32 = 22;
    pub const LEGEND: u32 = 15;
    pub const NOTE: u32 = 14;
    pub const TICKS: u32 = 14;
    pub const AXIS: u32 = 16;
}
