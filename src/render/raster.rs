//! The raster layer of a map panel: the occupancy map as grey pixels, box-filtered to the
//! panel's resolution (a 1100 × 700 px map becomes the ~940 × 600 px panel in a few ms),
//! with the filled regions of a figure (mDP areas, cells, expanded grid cells) blended in.
//!
//! One image per panel keeps both back ends fast and the SVG small: the SVG embeds it as one
//! PNG instead of one `<rect>` per pixel or per grid cell.

use super::frame::PixelFrame;
use crate::geometry::Point;
use crate::map::OccupancyMap;

/// Grey of a fully occupied map pixel (lighter than the recording's 70, so that the lines
/// drawn over obstacles stay visible in print).
pub const OBSTACLE_GREY: u8 = 105;
/// Panel pixels outside the map.
pub const OUTSIDE_GREY: u8 = 235;

/// An RGB image the size of a panel, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
    /// Free share of the map under each pixel (1 free, 0 obstacle).
    pub free: Vec<f32>,
}

/// Map pixels `[start, end)` under one panel pixel spanning `[lo, hi)` map pixels along one
/// axis; empty outside the map, except that a panel pixel just past the map's edge (plotters
/// shows half a pixel beyond the last value) takes the edge pixel.
fn footprint(lo: f64, hi: f64, n: usize) -> (usize, usize) {
    let start = lo.floor().clamp(0.0, n as f64) as usize;
    let end = (hi.ceil().clamp(0.0, n as f64) as usize).max(start);
    let step = hi - lo;
    match (start, end) {
        (s, e) if s < e => (s, e),
        (s, _) if s == n && n > 0 && lo < n as f64 + step => (n - 1, n),
        (0, _) if n > 0 && hi > -step => (0, 1),
        (s, _) => (s, s),
    }
}

impl Raster {
    /// The map seen through `frame`: each panel pixel is the mean occupancy of the map pixels
    /// it overlaps, as a grey between white (free) and [`OBSTACLE_GREY`].
    pub fn of_map(map: &OccupancyMap, frame: &PixelFrame) -> Raster {
        let (w, h) = (frame.pixels.w, frame.pixels.h);
        let (mw, mh) = (map.width(), map.height());
        let res = map.resolution();
        let o = map.origin();
        let top = o.y + map.height_m();
        let k = frame.scale();
        let x0 = frame.view.min.x;
        let cols: Vec<(usize, usize)> = (0..w)
            .map(|c| {
                let a = x0 + c as f64 / k.x;
                let b = x0 + (c + 1) as f64 / k.x;
                footprint((a - o.x) / res, (b - o.x) / res, mw)
            })
            .collect();
        let occ = map.occupancy();
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        let mut free = vec![1.0f32; (w * h) as usize];
        for r in 0..h {
            // Row r spans y from the world at Y = r + 1 (lower) to Y = r (upper).
            let y_hi = frame.to_world(Point::new(0.0, r as f64)).y;
            let y_lo = frame.to_world(Point::new(0.0, (r + 1) as f64)).y;
            let (r0, r1) = footprint((top - y_hi) / res, (top - y_lo) / res, mh);
            for (c, &(c0, c1)) in cols.iter().enumerate() {
                let grey = if r0 == r1 || c0 == c1 {
                    OUTSIDE_GREY
                } else {
                    let mut n = 0usize;
                    for row in r0..r1 {
                        n += occ.ones_in_row(row, c0, c1 - 1).count();
                    }
                    let frac = n as f64 / ((r1 - r0) * (c1 - c0)) as f64;
                    free[(r * w) as usize + c] = (1.0 - frac) as f32;
                    (255.0 - frac * (255.0 - OBSTACLE_GREY as f64)).round() as u8
                };
                let i = ((r * w + c as u32) * 3) as usize;
                rgb[i..i + 3].fill(grey);
            }
        }
        Raster {
            width: w,
            height: h,
            rgb,
            free,
        }
    }

    /// Blends `rgb` with opacity `alpha` into every pixel of `mask`.
    pub fn blend(&mut self, mask: &Mask, rgb: [u8; 3], alpha: f64) {
        let a = alpha.clamp(0.0, 1.0);
        for (i, _) in mask.bits.iter().enumerate().filter(|(_, b)| **b) {
            for (ch, &c) in self.rgb[i * 3..i * 3 + 3].iter_mut().zip(&rgb) {
                *ch = (*ch as f64 * (1.0 - a) + c as f64 * a).round() as u8;
            }
        }
    }

    /// Like [`Raster::blend`], with the opacity scaled by each pixel's free share: obstacle
    /// pixels stay grey, as if the layer lay under the map.
    pub fn blend_under_map(&mut self, mask: &Mask, rgb: [u8; 3], alpha: f64) {
        let a = alpha.clamp(0.0, 1.0);
        for (i, _) in mask.bits.iter().enumerate().filter(|(_, b)| **b) {
            let a = a * self.free[i] as f64;
            for (ch, &c) in self.rgb[i * 3..i * 3 + 3].iter_mut().zip(&rgb) {
                *ch = (*ch as f64 * (1.0 - a) + c as f64 * a).round() as u8;
            }
        }
    }

    /// The colour of pixel (column `c`, row `r`).
    pub fn pixel(&self, c: u32, r: u32) -> [u8; 3] {
        let i = ((r * self.width + c) * 3) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The image as PNG bytes (for the SVG).
    pub fn png(&self) -> Result<Vec<u8>, String> {
        encode_png(&self.rgb, self.width, self.height)
    }
}

/// RGB8 pixels as a PNG, compressed hard (figures are written once, read often).
pub fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, String> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Best, FilterType::Adaptive)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| e.to_string())?;
    Ok(out)
}

/// Which panel pixels a filled layer covers (several shapes of one layer blend once).
#[derive(Debug, Clone, PartialEq)]
pub struct Mask {
    width: u32,
    height: u32,
    bits: Vec<bool>,
}

impl Mask {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            bits: vec![false; (width * height) as usize],
        }
    }

    pub fn count(&self) -> usize {
        self.bits.iter().filter(|&&b| b).count()
    }

    pub fn get(&self, c: u32, r: u32) -> bool {
        c < self.width && r < self.height && self.bits[(r * self.width + c) as usize]
    }

    fn set_span(&mut self, r: i64, c0: i64, c1: i64) {
        if r < 0 || r >= self.height as i64 {
            return;
        }
        let (a, b) = (c0.max(0), c1.min(self.width as i64));
        if a < b {
            let row = (r as u32 * self.width) as usize;
            self.bits[row + a as usize..row + b as usize].fill(true);
        }
    }

    /// Adds the pixels whose centres lie inside the polygon bounded by `rings` (even–odd:
    /// an exterior and its holes), in world metres.
    pub fn fill_polygon(&mut self, frame: &PixelFrame, rings: &[&[Point]]) {
        let rings: Vec<Vec<Point>> = rings
            .iter()
            .map(|r| r.iter().map(|&p| frame.to_continuous(p)).collect())
            .collect();
        let ys = rings.iter().flatten().map(|p| p.y);
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            return;
        }
        let r0 = (lo - 0.5).ceil().max(0.0) as i64;
        let r1 = ((hi - 0.5).floor() as i64).min(self.height as i64 - 1);
        let mut xs = Vec::new();
        for r in r0..=r1 {
            let yc = r as f64 + 0.5;
            xs.clear();
            for ring in &rings {
                for (i, &p) in ring.iter().enumerate() {
                    let q = ring[(i + 1) % ring.len()];
                    if (p.y <= yc) != (q.y <= yc) {
                        xs.push(p.x + (yc - p.y) * (q.x - p.x) / (q.y - p.y));
                    }
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                // Columns whose centre c + ½ lies in [x0, x1).
                let c0 = (pair[0] - 0.5).ceil() as i64;
                let c1 = (pair[1] - 0.5).ceil() as i64;
                self.set_span(r, c0, c1);
            }
        }
    }

    /// Adds the axis-aligned square of side `side` (m) centred at `centre`; a square smaller
    /// than a pixel still marks the pixel under its centre, so a search range never vanishes.
    pub fn fill_square(&mut self, frame: &PixelFrame, centre: Point, side: f64) {
        let half = Point::splat(side / 2.0);
        let a = frame.to_continuous(centre - half);
        let b = frame.to_continuous(centre + half);
        let span = |lo: f64, hi: f64, mid: f64| {
            let (s, e) = ((lo - 0.5).ceil() as i64, (hi - 0.5).ceil() as i64);
            if s < e {
                (s, e)
            } else {
                (mid.floor() as i64, mid.floor() as i64 + 1)
            }
        };
        let m = frame.to_continuous(centre);
        let (c0, c1) = span(a.x, b.x, m.x);
        // Continuous Y grows downwards: the square's top is b.y.
        let (r0, r1) = span(b.y, a.y, m.y);
        for r in r0..r1 {
            self.set_span(r, c0, c1);
        }
    }
}

/// Standard base64 (RFC 4648, with padding), for the PNG embedded in an SVG.
pub fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(T[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Rect;
    use crate::render::frame::{PixelRect, fit};
    use std::path::Path;

    /// A 100 × 60 px map at 0.1 m/px with one 10 × 10 px block, bottom-left at (2, 1) m.
    fn map() -> OccupancyMap {
        let (w, h) = (100, 60);
        let mut occ = vec![false; w * h];
        for row in 40..50 {
            for col in 20..30 {
                occ[row * w + col] = true;
            }
        }
        OccupancyMap::new(Path::new("t"), w, h, 0.1, Point::ZERO, occ).unwrap()
    }

    fn frame_for(map: &OccupancyMap, max_w: u32) -> PixelFrame {
        let view = map.bounds();
        let (w, h) = fit(view, max_w, 1000);
        PixelFrame::new(view, PixelRect { x: 0, y: 0, w, h })
    }

    #[test]
    fn the_block_lands_where_the_map_has_it_up_or_down_sampled() {
        let m = map();
        // Block: x ∈ [2, 3] m, y ∈ [1, 2] m (rows 40..50 from the top of 60 rows).
        for max_w in [41, 100, 301] {
            let f = frame_for(&m, max_w);
            let r = Raster::of_map(&m, &f);
            assert_eq!((r.width, r.height), (f.pixels.w, f.pixels.h));
            for (c, row) in (0..r.width).flat_map(|c| (0..r.height).map(move |row| (c, row))) {
                let p = f.pixel_centre(c, row);
                let g = r.pixel(c, row)[0];
                let inside = p.x > 2.0 && p.x < 3.0 && p.y > 1.0 && p.y < 2.0;
                let margin = 1.5 / f.scale().x;
                let near = p.x > 2.0 - margin
                    && p.x < 3.0 + margin
                    && p.y > 1.0 - margin
                    && p.y < 2.0 + margin;
                if inside && !near_edge(p, margin) {
                    assert_eq!(g, OBSTACLE_GREY, "{max_w}: ({c},{row}) at {p}");
                } else if !near {
                    assert!(
                        g >= 250 || g == OUTSIDE_GREY,
                        "{max_w}: ({c},{row}) at {p}: {g}"
                    );
                }
            }
        }
    }

    fn near_edge(p: Point, m: f64) -> bool {
        (p.x - 2.0).abs() < m
            || (p.x - 3.0).abs() < m
            || (p.y - 1.0).abs() < m
            || (p.y - 2.0).abs() < m
    }

    #[test]
    fn downsampling_keeps_the_occupied_share() {
        let m = map();
        let f = frame_for(&m, 26);
        let r = Raster::of_map(&m, &f);
        // Σ darkness ∝ occupied area: 100 of 6000 map pixels are occupied.
        let dark: f64 = r
            .rgb
            .chunks(3)
            .map(|p| (255.0 - p[0] as f64) / (255.0 - OBSTACLE_GREY as f64))
            .sum();
        let share = dark / (r.width * r.height) as f64;
        assert!((share - 100.0 / 6000.0).abs() < 0.01, "{share}");
    }

    #[test]
    fn a_large_map_renders_fast() {
        let (w, h) = (1100, 700);
        let occ: Vec<bool> = (0..w * h).map(|i| (i / w + i % w) % 7 == 0).collect();
        let m = OccupancyMap::new(Path::new("t"), w, h, 0.1, Point::ZERO, occ).unwrap();
        let f = frame_for(&m, 940);
        let t = std::time::Instant::now();
        let r = Raster::of_map(&m, &f);
        let ms = t.elapsed().as_secs_f64() * 1e3;
        assert_eq!(r.width, 940);
        // Generous for debug builds; release takes a few ms.
        assert!(ms < 2000.0, "{ms} ms");
    }

    #[test]
    fn polygons_fill_even_odd_and_squares_never_vanish() {
        let f = PixelFrame::new(
            Rect::new(Point::ZERO, Point::new(10.0, 10.0)),
            PixelRect {
                x: 0,
                y: 0,
                w: 101,
                h: 101,
            },
        );
        let outer = [
            Point::new(1.0, 1.0),
            Point::new(9.0, 1.0),
            Point::new(9.0, 9.0),
            Point::new(1.0, 9.0),
        ];
        let hole = [
            Point::new(4.0, 4.0),
            Point::new(4.0, 6.0),
            Point::new(6.0, 6.0),
            Point::new(6.0, 4.0),
        ];
        let mut m = Mask::new(101, 101);
        m.fill_polygon(&f, &[&outer, &hole]);
        // 8 × 8 m minus 2 × 2 m at 10 px/m.
        assert_eq!(m.count(), 80 * 80 - 20 * 20);
        let at = |p: Point| {
            let (c, r) = f.to_backend(p);
            m.get(c as u32, r as u32)
        };
        assert!(at(Point::new(2.0, 2.0)));
        assert!(!at(Point::new(5.0, 5.0)));
        assert!(!at(Point::new(0.5, 0.5)));
        let mut s = Mask::new(101, 101);
        s.fill_square(&f, Point::new(5.0, 5.0), 1.0);
        assert_eq!(s.count(), 100);
        let mut tiny = Mask::new(101, 101);
        tiny.fill_square(&f, Point::new(5.03, 5.03), 0.01);
        assert_eq!(tiny.count(), 1);
    }

    #[test]
    fn blending_mixes_colours() {
        let mut r = Raster {
            width: 2,
            height: 1,
            rgb: vec![255, 255, 255, 100, 100, 100],
            free: vec![1.0, 0.0],
        };
        let mut m = Mask::new(2, 1);
        m.set_span(0, 0, 2);
        let mut under = r.clone();
        r.blend(&m, [0, 0, 255], 0.5);
        assert_eq!(r.pixel(0, 0), [128, 128, 255]);
        assert_eq!(r.pixel(1, 0), [50, 50, 178]);
        // Under the map: the obstacle pixel keeps its grey.
        under.blend_under_map(&m, [0, 0, 255], 0.5);
        assert_eq!(under.pixel(0, 0), [128, 128, 255]);
        assert_eq!(under.pixel(1, 0), [100, 100, 100]);
    }

    #[test]
    fn base64_matches_rfc_4648() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }
}
