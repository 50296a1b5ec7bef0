//! Where things go on a figure: the world → pixel mapping of a map panel, the layout that keeps
//! a map undistorted (equal aspect), and clipping of lines to a panel's view.
//!
//! The mapping reproduces plotters' Cartesian mapping exactly (value `v` of a range
//! `[lo, hi]` shown on `n` pixels goes to pixel `⌊(n − 1)·(v − lo)/(hi − lo)⌋`, y counted up
//! from the bottom row), so the axes plotters draws, the raster we draw under them and the
//! lines we draw over them agree to the pixel.

use crate::geometry::{Point, Rect};

/// A rectangle of the figure in backend pixels: columns `x .. x + w`, rows `y .. y + h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    pub x: i32,
    pub y: i32,
    pub w: u32,
    pub h: u32,
}

impl PixelRect {
    pub fn right(&self) -> i32 {
        self.x + self.w as i32
    }
    pub fn bottom(&self) -> i32 {
        self.y + self.h as i32
    }
}

/// A figure's size in pixels (PNG pixels; the SVG's width and height).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureSize {
    pub width: u32,
    pub height: u32,
}

/// A world rectangle `view` (metres) shown in the pixel rectangle `pixels`.
///
/// Continuous pixel coordinates (relative to `pixels`): `X = (x − x_min)·kx`,
/// `Y = h − (y − y_min)·ky` with `k = (n − 1)/extent` pixels per metre. Raster pixel
/// `(c, r)` has its centre at `(c + ½, r + ½)`; a line point goes to plotters' pixel for the
/// same value (column `⌊X⌋`, row `⌈Y⌉ − 1` up to plotters' rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelFrame {
    pub view: Rect,
    pub pixels: PixelRect,
}

impl PixelFrame {
    pub fn new(view: Rect, pixels: PixelRect) -> Self {
        Self { view, pixels }
    }

    /// Pixels per metre along x and y (equal when the layout kept the aspect).
    pub fn scale(&self) -> Point {
        Point::new(
            (self.pixels.w.max(2) - 1) as f64 / self.view.width(),
            (self.pixels.h.max(2) - 1) as f64 / self.view.height(),
        )
    }

    /// Continuous pixel coordinates of world point `p`, relative to the panel.
    pub fn to_continuous(&self, p: Point) -> Point {
        let k = self.scale();
        Point::new(
            (p.x - self.view.min.x) * k.x,
            self.pixels.h as f64 - (p.y - self.view.min.y) * k.y,
        )
    }

    /// The world point at continuous pixel coordinates `q` (relative to the panel).
    pub fn to_world(&self, q: Point) -> Point {
        let k = self.scale();
        Point::new(
            self.view.min.x + q.x / k.x,
            self.view.min.y + (self.pixels.h as f64 - q.y) / k.y,
        )
    }

    /// The world centre of raster pixel (column `c`, row `r`).
    pub fn pixel_centre(&self, c: u32, r: u32) -> Point {
        self.to_world(Point::new(c as f64 + 0.5, r as f64 + 0.5))
    }

    /// The backend pixel (absolute figure coordinates) that plotters would use for `p`.
    pub fn to_backend(&self, p: Point) -> (i32, i32) {
        self.continuous_to_backend(self.to_continuous(p))
    }

    /// The backend pixel of continuous pixel coordinates `q` (see [`PixelFrame::to_backend`]).
    pub fn continuous_to_backend(&self, q: Point) -> (i32, i32) {
        // plotters: column ⌊u + 10⁻³⌋ and row (h − 1) − ⌊v + 10⁻³⌋ for u = (n − 1)·t along x
        // and v = (n − 1)·t along y (v = h − Y here).
        let col = (q.x + 1e-3).floor();
        let row = (self.pixels.h as f64 - 1.0) - (self.pixels.h as f64 - q.y + 1e-3).floor();
        let clamp = |v: f64| v.clamp(-1e6, 1e6) as i32;
        (self.pixels.x + clamp(col), self.pixels.y + clamp(row))
    }
}

/// Figure-wide layout constants, px.
pub mod px {
    pub const MARGIN: u32 = 12;
    /// The title band at the top.
    pub const TITLE: u32 = 44;
    /// Left of a map panel: tick labels and "y (m)".
    pub const Y_LABELS: u32 = 66;
    /// Below a map panel: tick labels and "x (m)".
    pub const X_LABELS: u32 = 50;
    pub const GAP: u32 = 26;
    /// The legend column right of the map.
    pub const SIDE: u32 = 350;
    /// Largest main panel.
    pub const MAX_PLOT_W: u32 = 940;
    pub const MAX_PLOT_H: u32 = 700;
    /// Width of a plain chart (convergence, bars).
    pub const CHART_W: u32 = 1200;
    pub const CHART_H: u32 = 700;
}

/// A map figure: the title band, the main panel (equal aspect) and the legend column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapLayout {
    pub size: FigureSize,
    pub main: PixelFrame,
    /// The legend column (and room for an inset below the legend).
    pub side: PixelRect,
}

/// The panel size (w, h) in pixels that shows `view` at the same scale along x and y within
/// `max_w × max_h`: the largest k with k·width ≤ max_w − 1 and k·height ≤ max_h − 1.
pub fn fit(view: Rect, max_w: u32, max_h: u32) -> (u32, u32) {
    let k = ((max_w - 1) as f64 / view.width()).min((max_h - 1) as f64 / view.height());
    let w = (k * view.width()).round() as u32 + 1;
    let h = (k * view.height()).round() as u32 + 1;
    (w.clamp(2, max_w), h.clamp(2, max_h))
}

/// Lays out a map figure for `view`, the side column at least `side_height` px tall.
pub fn map_layout(view: Rect, side_height: u32) -> MapLayout {
    let (w, h) = fit(view, px::MAX_PLOT_W, px::MAX_PLOT_H);
    let main = PixelRect {
        x: (px::MARGIN + px::Y_LABELS) as i32,
        y: px::TITLE as i32,
        w,
        h,
    };
    let side = PixelRect {
        x: main.right() + px::GAP as i32,
        y: px::TITLE as i32,
        w: px::SIDE,
        h: (h + px::X_LABELS).max(side_height),
    };
    let size = FigureSize {
        width: side.right() as u32 + px::MARGIN,
        height: px::TITLE + (h + px::X_LABELS).max(side_height) + px::MARGIN,
    };
    MapLayout {
        size,
        main: PixelFrame::new(view, main),
        side,
    }
}

/// A view of aspect `w : h` around `focus` (grown by `pad` on every side, at least `min`
/// wide), kept inside `bounds` where it fits.
pub fn zoom_view(focus: Rect, pad: f64, min: f64, aspect: f64, bounds: Rect) -> Rect {
    let c = (focus.min + focus.max) / 2.0;
    let mut w = (focus.width() + 2.0 * pad).max(min);
    let mut h = (focus.height() + 2.0 * pad).max(min / aspect);
    if w / h < aspect {
        w = h * aspect;
    } else {
        h = w / aspect;
    }
    if w > bounds.width() || h > bounds.height() {
        let s = (bounds.width() / w).min(bounds.height() / h);
        w *= s;
        h *= s;
    }
    let lo = |c: f64, half: f64, min: f64, max: f64| (c - half).clamp(min, max - 2.0 * half);
    let x0 = lo(c.x, w / 2.0, bounds.min.x, bounds.max.x);
    let y0 = lo(c.y, h / 2.0, bounds.min.y, bounds.max.y);
    Rect::new(Point::new(x0, y0), Point::new(x0 + w, y0 + h))
}

/// The part of segment `a → b` inside `r` (Liang–Barsky), or `None`.
pub use crate::geometry::clip_segment;

/// The visible runs of polyline `points` inside `r`: each a connected piece.
pub fn clip_polyline(points: &[Point], r: Rect) -> Vec<Vec<Point>> {
    let mut runs: Vec<Vec<Point>> = Vec::new();
    let mut open = false;
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((a, b)) => {
                let joined = open && runs.last().and_then(|run| run.last()) == Some(&a);
                if !joined {
                    runs.push(vec![a]);
                }
                if let Some(run) = runs.last_mut() {
                    run.push(b);
                }
                // The run continues only if the segment left the view at its own end.
                open = b == w[1];
            }
            None => open = false,
        }
    }
    runs
}

/// Douglas–Peucker on an open polyline: the points that keep every dropped point within
/// `tol` of the simplified line (used in pixel space with `tol` below a pixel, so the drawing
/// does not change, but thick lines get no spikes at hundreds of tiny joints).
pub fn simplify(points: &[Point], tol: f64) -> Vec<Point> {
    let n = points.len();
    if n <= 2 {
        return points.to_vec();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0, n - 1)];
    while let Some((a, b)) = stack.pop() {
        let (pa, pb) = (points[a], points[b]);
        let mut worst = (0.0, a);
        for (i, &p) in points.iter().enumerate().take(b).skip(a + 1) {
            let d = crate::geometry::distance_point_segment(p, pa, pb);
            if d > worst.0 {
                worst = (d, i);
            }
        }
        if worst.0 > tol {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    points
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::CoordTranslate;
    use plotters::coord::types::RangedCoordf64;
    use plotters::prelude::Cartesian2d;

    fn frame() -> PixelFrame {
        PixelFrame::new(
            Rect::new(Point::new(-3.0, 2.0), Point::new(107.0, 72.0)),
            PixelRect {
                x: 78,
                y: 44,
                w: 941,
                h: 599,
            },
        )
    }

    #[test]
    fn the_mapping_is_plotters_own() {
        let f = frame();
        let v = f.view;
        let p = f.pixels;
        let chart = Cartesian2d::<RangedCoordf64, RangedCoordf64>::new(
            v.min.x..v.max.x,
            v.min.y..v.max.y,
            (p.x..p.right() - 1, p.bottom() - 1..p.y),
        );
        let mut worst = 0;
        for i in 0..=200 {
            for j in 0..=100 {
                let w = Point::new(
                    v.min.x + v.width() * i as f64 / 200.0 + 0.0137,
                    v.min.y + v.height() * j as f64 / 100.0 - 0.0071,
                );
                let ours = f.to_backend(w);
                let theirs = chart.translate(&(w.x, w.y));
                worst = worst.max((ours.0 - theirs.0).abs() + (ours.1 - theirs.1).abs());
            }
        }
        assert_eq!(worst, 0, "world → pixel differs from plotters'");
        // The corners of the view are the corner pixels of the panel.
        assert_eq!(f.to_backend(v.min), (p.x, p.bottom() - 1));
        assert_eq!(f.to_backend(v.max), (p.right() - 1, p.y));
    }

    #[test]
    fn pixel_centres_map_back_to_their_pixels() {
        let f = frame();
        for (c, r) in [(0, 0), (10, 598), (940, 0), (470, 300)] {
            let w = f.pixel_centre(c, r);
            assert_eq!(
                f.to_backend(w),
                (f.pixels.x + c as i32, f.pixels.y + r as i32)
            );
            let q = f.to_continuous(w);
            assert!((q.x - c as f64 - 0.5).abs() < 1e-9 && (q.y - r as f64 - 0.5).abs() < 1e-9);
        }
        // y goes up: the top row is the largest y.
        assert!(f.pixel_centre(0, 0).y > f.pixel_centre(0, 598).y);
    }

    #[test]
    fn fit_keeps_the_aspect() {
        let view = Rect::new(Point::ZERO, Point::new(110.0, 70.0));
        let (w, h) = fit(view, 940, 700);
        assert_eq!(w, 940);
        let k = (w - 1) as f64 / 110.0;
        assert!(((h - 1) as f64 / 70.0 - k).abs() / k < 0.003, "{w}×{h}");
        // A tall map is limited by the height.
        let tall = Rect::new(Point::ZERO, Point::new(20.0, 100.0));
        let (w, h) = fit(tall, 940, 700);
        assert_eq!(h, 700);
        assert_eq!(w, (699.0 * 0.2_f64).round() as u32 + 1);
        let l = map_layout(view, 300);
        assert_eq!(l.size.width, l.side.right() as u32 + px::MARGIN);
        assert!(l.side.x > l.main.pixels.right());
    }

    #[test]
    fn zoom_views_have_the_aspect_and_stay_inside() {
        let b = Rect::new(Point::ZERO, Point::new(110.0, 70.0));
        let z = zoom_view(
            Rect::new(Point::new(100.0, 60.0), Point::new(109.0, 69.0)),
            2.0,
            5.0,
            1.0,
            b,
        );
        assert!((z.width() - z.height()).abs() < 1e-9);
        assert!(z.min.x >= 0.0 && z.max.x <= 110.0 + 1e-9 && z.max.y <= 70.0 + 1e-9);
        assert!((z.width() - 13.0).abs() < 1e-9);
    }

    #[test]
    fn simplify_drops_only_what_does_not_show() {
        let arc: Vec<Point> = (0..=1000)
            .map(|i| {
                let t = i as f64 / 1000.0 * std::f64::consts::FRAC_PI_2;
                Point::new(100.0 * t.cos(), 100.0 * t.sin())
            })
            .collect();
        let s = simplify(&arc, 0.4);
        assert!(s.len() < 40, "{}", s.len());
        assert_eq!((s[0], s[s.len() - 1]), (arc[0], arc[1000]));
        for p in &arc {
            let d = s
                .windows(2)
                .map(|w| crate::geometry::distance_point_segment(*p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 0.4 + 1e-9);
        }
    }

    #[test]
    fn clipping() {
        let r = Rect::new(Point::ZERO, Point::new(10.0, 10.0));
        let (a, b) = clip_segment(Point::new(-5.0, 5.0), Point::new(15.0, 5.0), r).unwrap();
        assert_eq!((a, b), (Point::new(0.0, 5.0), Point::new(10.0, 5.0)));
        assert!(clip_segment(Point::new(-5.0, -1.0), Point::new(15.0, -1.0), r).is_none());
        assert!(clip_segment(Point::new(-1.0, 5.0), Point::new(5.0, 16.0), r).is_some());
        // In, out, in again: two runs; fully inside: one run with every point.
        let runs = clip_polyline(
            &[
                Point::new(1.0, 1.0),
                Point::new(20.0, 1.0),
                Point::new(20.0, 9.0),
                Point::new(1.0, 9.0),
                Point::new(1.0, 5.0),
            ],
            r,
        );
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[1].len(), 3);
        let inside = [
            Point::new(1.0, 1.0),
            Point::new(2.0, 3.0),
            Point::new(4.0, 1.0),
        ];
        assert_eq!(clip_polyline(&inside, r), vec![inside.to_vec()]);
    }
}
