//! Colours, line widths and the font of the figures. The colours are those of the Rerun
//! recording (`record.rs`), so a figure and a recording of the same run read alike; the
//! baselines take [`crate::record::baseline_colour`].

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

pub type Rgb = [u8; 3];

pub const CONTOUR: Rgb = [40, 40, 40];
pub const DP: Rgb = [170, 60, 200];
pub const MDP: Rgb = [0, 170, 220];
pub const CSPACE: Rgb = [240, 140, 20];
pub const LINES: Rgb = [40, 170, 60];
pub const GRAPH: Rgb = [90, 120, 230];
pub const ROUTE: Rgb = [20, 60, 220];
/// The other corridors' routes (the recording's light green would vanish among the lines).
pub const ALTERNATIVE: Rgb = [130, 90, 160];
pub const REFERENCE: Rgb = [230, 120, 0];
pub const OPTIMIZED: Rgb = [200, 0, 40];
pub const TRAJECTORY: Rgb = [0, 150, 60];
pub const CONTROL: Rgb = [110, 110, 220];
pub const BOUNDS: Rgb = [200, 160, 0];
pub const FALLBACK: Rgb = [255, 0, 0];
pub const START: Rgb = [0, 160, 0];
pub const GOAL: Rgb = [220, 0, 0];
/// A baseline's path (dark, over its translucent search range), as in the recording.
pub const BASELINE_PATH: Rgb = [20, 20, 20];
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
