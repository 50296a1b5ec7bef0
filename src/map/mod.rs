//! Stage 0: map files → [`OccupancyMap`] (paper §6.2; design.md §1).
//!
//! Pixels live only here: every other stage sees world metres. Pixel (row r, col c) of an
//! H-row image covers the square `[c·res, (c+1)·res] × [(H−r−1)·res, (H−r)·res]` plus the origin.
//! The obstacle model is the union of the closed squares of occupied pixels, and the map's
//! outer border is a wall.

pub mod contours;
mod distance_field;
mod image_file;
mod input;
mod movingai;
mod occupancy;
mod ros;
pub mod scenario;
pub mod speckle;

use std::path::{Path, PathBuf};

use crate::geometry::{Point, Rect, floor_index};
use crate::units::fmt_num;

pub use contours::{TracedObstacle, trace_contours};
pub use distance_field::DistanceField;
pub use image_file::{image_map_from_bytes, image_map_from_bytes_with};
pub use input::{
    DEFAULT_MAX_INPUT_BYTES, DEFAULT_MAX_NESTING, DEFAULT_MAX_PIXELS, DEFAULT_MAX_TEXT_BYTES,
    InputLimits, TextFormat, check_nesting, file_kind, read_input,
};
pub use movingai::movingai_map_from_bytes;
pub use occupancy::Occupancy;
pub use ros::ros_map_from_yaml;
pub use scenario::{Epsilon, MapSource, Query, Scenario};

/// Grey value below which a plain image pixel is an obstacle (design.md §1).
pub const DEFAULT_THRESHOLD: u8 = 128;
/// Resolution of a plain image without a scenario or `--resolution`, m/px.
pub const DEFAULT_IMAGE_RESOLUTION: f64 = 0.1;
/// Resolution of a Moving AI `.map` cell unless given, m.
pub const DEFAULT_MOVINGAI_RESOLUTION: f64 = 1.0;
/// [`OccupancyMap::segment_is_clear`]'s stretch for the exact test, in pixels: where the
/// distance field's bound cannot step this far (nor to the segment's end), this much is
/// tested pixel by pixel.
const CLEAR_STEP_PX: f64 = 2.0;

/// Why a map could not be loaded. Every message names the file and the problem.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path} is not a readable PNG, JPEG or PGM image: {reason}")]
    Image { path: PathBuf, reason: String },
    #[error("{path}: a map needs at least 2×2 pixels, this one has {width}×{height}")]
    TooSmall {
        path: PathBuf,
        width: usize,
        height: usize,
    },
    #[error(
        "{path}: unknown map format (expected .png, .jpg, .jpeg, .pgm, a ROS .yaml, a Moving AI .map, or a scenario .toml)"
    )]
    UnknownFormat { path: PathBuf },
    #[error("{path}: bad ROS map YAML: {reason}")]
    Ros { path: PathBuf, reason: String },
    #[error("{path}:{line}: bad Moving AI map: {reason}")]
    MovingAi {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error("{path}: bad scenario: {reason}")]
    Scenario { path: PathBuf, reason: String },
    #[error("{path}: the map has no obstacle pixel, there is nothing to plan around")]
    NoObstacles { path: PathBuf },
    #[error("{path}: every pixel of the map is an obstacle, there is no free space")]
    NoFreeSpace { path: PathBuf },
    #[error("{path} is {kind}, not a regular file: only regular files are read as inputs")]
    NotRegular { path: PathBuf, kind: &'static str },
    #[error("{path} has {bytes} bytes, more than the {max} read at most")]
    TooLarge { path: PathBuf, bytes: u64, max: u64 },
    #[error(
        "{path}: the image is {width}×{height} = {} pixels, more than the {max} decoded at most (--max-pixels raises the limit)",
        u64::from(*.width) * u64::from(*.height)
    )]
    TooManyPixels {
        path: PathBuf,
        width: u32,
        height: u32,
        max: u64,
    },
    #[error("{path}:{line}: nested more than {max} levels deep; not parsed")]
    TooDeep {
        path: PathBuf,
        line: usize,
        max: usize,
    },
    #[error("{path}: the field '{field}' is empty: {hint}")]
    EmptyField {
        path: PathBuf,
        field: &'static str,
        hint: &'static str,
    },
    #[error("{path}: {name} must be {expected}, got {value}")]
    BadValue {
        path: PathBuf,
        name: &'static str,
        expected: &'static str,
        value: String,
    },
}

/// How a ROS map's unknown cells (between `free_thresh` and `occupied_thresh`) count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum UnknownCells {
    /// Unknown is an obstacle (the safe default).
    #[default]
    Obstacle,
    /// Unknown is free space.
    Free,
}

/// Options for reading a map file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadOptions {
    /// Plain images: a pixel with grey < threshold is an obstacle.
    pub threshold: u8,
    /// ROS maps: how unknown cells count.
    pub unknown: UnknownCells,
    /// m/px for plain images and Moving AI maps; ROS maps carry their own.
    pub resolution: Option<f64>,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            threshold: DEFAULT_THRESHOLD,
            unknown: UnknownCells::Obstacle,
            resolution: None,
        }
    }
}

/// An occupancy bitmap placed in the world: `width × height` pixels of `resolution` metres,
/// the bottom-left corner at `origin`. Row 0 is the top row of the image.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyMap {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    /// Shared: a clone of the map (the exact pixel model keeps one) shares the pixels until it
    /// is changed ([`OccupancyMap::with_polygons`]). One bit a pixel.
    occupied: std::sync::Arc<Occupancy>,
}

impl OccupancyMap {
    /// Builds a map from row-major occupancy (row 0 at the top). `path` only labels errors.
    pub fn new(
        path: &Path,
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point,
        occupied: Vec<bool>,
    ) -> Result<Self, MapError> {
        if width < 2 || height < 2 {
            return Err(MapError::TooSmall {
                path: path.to_path_buf(),
                width,
                height,
            });
        }
        check_resolution(path, resolution)?;
        check_origin(path, origin, width, height, resolution)?;
        assert_eq!(occupied.len(), width * height, "occupancy size mismatch");
        Ok(Self {
            width,
            height,
            resolution,
            origin,
            occupied: std::sync::Arc::new(Occupancy::from_bools(width, height, &occupied)),
        })
    }

    /// A map of `width × height` pixels at `resolution` m/px, origin (0, 0), where pixel
    /// (column, row) is occupied iff `occupied(column, row)` (row 0 at the top): for tests,
    /// examples and generated maps.
    ///
    /// # Panics
    /// When the size is below 2 × 2 px or the resolution is not a positive finite number.
    pub fn from_fn(
        width: usize,
        height: usize,
        resolution: f64,
        occupied: impl Fn(usize, usize) -> bool,
    ) -> Self {
        let cells = (0..height)
            .flat_map(|r| (0..width).map(move |c| (c, r)))
            .map(|(c, r)| occupied(c, r))
            .collect();
        Self::new(
            Path::new("<generated>"),
            width,
            height,
            resolution,
            Point::ZERO,
            cells,
        )
        .expect("a generated map of at least 2 × 2 px with a positive resolution")
    }

    pub fn width(&self) -> usize {
        self.width
    }
    pub fn height(&self) -> usize {
        self.height
    }
    /// Metres per pixel.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
    /// World position of the image's bottom-left corner.
    pub fn origin(&self) -> Point {
        self.origin
    }
    pub fn width_m(&self) -> f64 {
        self.width as f64 * self.resolution
    }
    pub fn height_m(&self) -> f64 {
        self.height as f64 * self.resolution
    }

    /// The workspace rectangle in world metres.
    pub fn bounds(&self) -> Rect {
        Rect::new(
            self.origin,
            self.origin + Point::new(self.width_m(), self.height_m()),
        )
    }

    /// The occupancy bits, row 0 at the top.
    pub fn occupancy(&self) -> &Occupancy {
        &self.occupied
    }

    /// Whether pixel (row, col) is an obstacle; outside the image counts as free (the border
    /// wall is modelled separately, by [`OccupancyMap::bounds`]).
    pub fn is_occupied(&self, row: isize, col: isize) -> bool {
        row >= 0
            && col >= 0
            && (row as usize) < self.height
            && (col as usize) < self.width
            && self.occupied.get(row as usize, col as usize)
    }

    pub fn occupied_count(&self) -> usize {
        self.occupied.count()
    }

    /// This map with `polygons` (world metres) drawn in as obstacles: every pixel whose square
    /// shares area with a polygon becomes occupied, so the obstacle model (design.md §1)
    /// covers each polygon; exact for polygons on pixel edges. Used when obstacles appear
    /// later (paper §6.2, Scenario 3) and a planner starts again from scratch.
    pub fn with_polygons(&self, polygons: &[crate::geometry::Polygon]) -> OccupancyMap {
        use crate::geometry::Containment;
        let mut out = self.clone();
        let occupied = std::sync::Arc::make_mut(&mut out.occupied);
        for poly in polygons {
            let Some(bb) = poly.bounding_box() else {
                continue;
            };
            let (Some((r_top, c_lo)), Some((r_bot, c_hi))) = (
                self.pixel_at(
                    Point::new(bb.min.x, bb.max.y).clamp(self.bounds().min, self.bounds().max),
                ),
                self.pixel_at(
                    Point::new(bb.max.x, bb.min.y).clamp(self.bounds().min, self.bounds().max),
                ),
            ) else {
                continue;
            };
            for row in r_top..=r_bot {
                for col in c_lo..=c_hi {
                    let sq = self.pixel_square(row, col);
                    let centre = (sq.min + sq.max) * 0.5;
                    // Strictly inside, by more than rounding (38.4 m / 0.1 m is not 384).
                    let t = 1e-6 * self.resolution;
                    let inside = |p: Point| {
                        p.x > sq.min.x + t
                            && p.x < sq.max.x - t
                            && p.y > sq.min.y + t
                            && p.y < sq.max.y - t
                    };
                    let overlaps = poly.containment(centre, 0.0) == Containment::Inside
                        || poly.exterior.iter().any(|&v| inside(v))
                        || poly.edges().any(|(a, b)| {
                            crate::geometry::clip_segment(a, b, sq)
                                .is_some_and(|(p, q)| inside((p + q) * 0.5))
                        });
                    if overlaps {
                        occupied.set(row, col);
                    }
                }
            }
        }
        out
    }

    /// The closed square of pixel (row, col) in world metres.
    pub fn pixel_square(&self, row: usize, col: usize) -> Rect {
        let res = self.resolution;
        let min = self.origin + Point::new(col as f64 * res, (self.height - row - 1) as f64 * res);
        Rect::new(min, min + Point::splat(res))
    }

    /// World position of pixel corner (col, row-line), row-line 0 being the image's top edge.
    pub fn corner(&self, col: usize, row_line: usize) -> Point {
        self.origin
            + Point::new(
                col as f64 * self.resolution,
                (self.height - row_line) as f64 * self.resolution,
            )
    }

    /// The (row, col) of the pixel containing `p`, or `None` outside the map.
    pub fn pixel_at(&self, p: Point) -> Option<(usize, usize)> {
        let q = (p - self.origin) / self.resolution;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let col = floor_index(q.x, self.width);
        let from_bottom = floor_index(q.y, self.height);
        (q.x <= self.width as f64 && q.y <= self.height as f64)
            .then(|| (self.height - 1 - from_bottom, col))
    }

    /// Exact clearance of `p` (design.md §1): the Euclidean distance to the nearest occupied
    /// pixel square or to the border wall, capped at `max`. 0 outside the map or inside an
    /// obstacle.
    pub fn clearance(&self, p: Point, max: f64) -> f64 {
        let wall = self.bounds().inner_distance(p).min(max);
        if wall <= 0.0 {
            return 0.0;
        }
        self.distance_to_occupied(p, wall)
    }

    /// Euclidean distance from `p` (anywhere, also outside the map) to the nearest occupied
    /// pixel square, capped at `max`; only pixels within `max` are examined, so the cost is
    /// O((max/res)²).
    pub fn distance_to_occupied(&self, p: Point, max: f64) -> f64 {
        let q = (p - self.origin) / self.resolution;
        self.nearest_square(q, q, max, |lo| {
            (lo - q)
                .max(q - (lo + Point::ONE))
                .max(Point::ZERO)
                .length()
        })
    }

    /// Exact clearance of the segment a → b (design.md §1): the smallest distance from any of
    /// its points to an occupied pixel square or the border wall, capped at `max`; only the
    /// pixels within `max` of the segment's bounding box are examined.
    pub fn segment_clearance(&self, a: Point, b: Point, max: f64) -> f64 {
        let bounds = self.bounds();
        if !bounds.contains(a) || !bounds.contains(b) {
            return 0.0;
        }
        let wall = bounds
            .inner_distance(a)
            .min(bounds.inner_distance(b))
            .min(max);
        let res = self.resolution;
        let (qa, qb) = ((a - self.origin) / res, (b - self.origin) / res);
        self.nearest_square(qa.min(qb), qa.max(qb), wall, |lo| {
            segment_square_distance(qa, qb, lo, lo + Point::ONE)
        })
    }

    /// Whether the segment a → b keeps clearance ≥ `need` from every occupied pixel square and
    /// the border wall: the verdict of `segment_clearance(a, b, need) >= need`, at a cost that
    /// grows with the segment's length, not its bounding box's area.
    ///
    /// It walks the segment with `field` (the distance to occupied squares is 1-Lipschitz, so a
    /// point whose lower bound is ℓ > need clears every point within ℓ − need of it) and asks
    /// the exact pixel test only on the short stretches where that bound is too weak to take a
    /// step of [`CLEAR_STEP_PX`] pixels or to reach the segment's end. `field` must be this
    /// map's.
    pub fn segment_is_clear(&self, field: &DistanceField, a: Point, b: Point, need: f64) -> bool {
        let bounds = self.bounds();
        if bounds.inner_distance(a) < need || bounds.inner_distance(b) < need {
            // The wall's distance along a segment is smallest at an end (the box is convex).
            return false;
        }
        let length = a.distance(b);
        let chunk = CLEAR_STEP_PX * self.resolution;
        let mut t = 0.0;
        while t < length {
            let p = a.lerp(b, t / length);
            let step = field.lower_bound(p) - need;
            // A bound that clears a chunk, or all that is left of the segment, is a step.
            if step >= chunk.min(length - t) {
                t += step;
                continue;
            }
            let end = (t + chunk).min(length);
            if self.segment_clearance(p, a.lerp(b, end / length), need) < need {
                return false;
            }
            t = end;
        }
        // A segment of length 0 (or one whose walk did not start): its one point.
        length > 0.0 || self.segment_clearance(a, b, need) >= need
    }

    /// Whether every segment of the polyline `points` keeps clearance ≥ `need`: the verdict of
    /// [`OccupancyMap::segment_is_clear`] on each, at once. A run of consecutive segments
    /// within [`CLEAR_STEP_PX`] pixels is bounded together with `field` (the bound at its box's
    /// centre less half the box's diagonal) and, when that is too weak, tested in one pixel
    /// scan for all of them: the smoother's dense polylines have segments of a fraction of a
    /// pixel, whose scans would cover the same pixels again and again. `field` must be this
    /// map's.
    pub fn polyline_is_clear(&self, field: &DistanceField, points: &[Point], need: f64) -> bool {
        /// Segments tested together at most (a bound on one scan's work).
        const MAX_RUN: usize = 64;
        let bounds = self.bounds();
        // The wall's distance along a segment is smallest at an end (the box is convex).
        if points.len() < 2 || points.iter().any(|&p| bounds.inner_distance(p) < need) {
            return points.len() < 2;
        }
        let res = self.resolution;
        let chunk = CLEAR_STEP_PX * res;
        let pixel = |p: Point| (p - self.origin) / res;
        let mut first = 0;
        while first + 1 < points.len() {
            // The run: segments first → first + 1, … while the box stays within a chunk.
            let (mut lo, mut hi) = (
                points[first].min(points[first + 1]),
                points[first].max(points[first + 1]),
            );
            let mut end = first + 1;
            while end + 1 < points.len() && end - first < MAX_RUN {
                let (l, h) = (lo.min(points[end + 1]), hi.max(points[end + 1]));
                if (h - l).length() > chunk {
                    break;
                }
                (lo, hi, end) = (l, h, end + 1);
            }
            let run = &points[first..=end];
            first = end;
            if field.box_lower_bound(&Rect::new(lo, hi)) >= need {
                continue;
            }
            let nearest = self.nearest_square(pixel(lo), pixel(hi), need, |sq| {
                run.windows(2)
                    .map(|w| segment_square_distance(pixel(w[0]), pixel(w[1]), sq, sq + Point::ONE))
                    .fold(f64::INFINITY, f64::min)
            });
            if nearest < need {
                return false;
            }
        }
        true
    }

    /// The smallest `distance(lower-left corner)` (in pixels, × resolution for metres) over the
    /// occupied pixels within `max` of the pixel-space box [lo, hi], capped at `max`.
    ///
    /// `distance` must be at least the gap between the box and the pixel square (the distance
    /// of a point or a segment inside the box is). The rows are visited from the box outwards,
    /// and in each only the columns whose gap is still below the best distance found: the scan
    /// covers a disc of the shrinking best distance, not the square of `max`. What it leaves
    /// out is farther than the best by more than rounding (a margin of 10⁻⁹), so the minimum
    /// is the one a full scan gives, bit for bit.
    fn nearest_square(
        &self,
        lo: Point,
        hi: Point,
        max: f64,
        distance: impl Fn(Point) -> f64,
    ) -> f64 {
        let mut best = max;
        let res = self.resolution;
        // The best distance in pixels, widened by the margin, that a gap must stay below.
        let limit = |best: f64| best / res * (1.0 + 1e-9) + 1e-9;
        // The box's reach is widened by the same margin: `lo − max/res` can round up onto a
        // pixel edge (611.5 − 5.500000000000002 is 606.0), and the square just below it, at a
        // distance under `max`, would be left out.
        let reach = limit(max);
        let (w, h) = (self.width as f64, self.height as f64);
        if hi.x + reach < 0.0 || hi.y + reach < 0.0 || lo.x - reach > w || lo.y - reach > h {
            return best;
        }
        let c0 = floor_index(lo.x - reach, self.width);
        let c1 = floor_index(hi.x + reach, self.width);
        let b0 = floor_index(lo.y - reach, self.height);
        let b1 = floor_index(hi.y + reach, self.height);
        // Scans row `from_bottom` (its gap to the box `gap_y`); false once the best is 0.
        let scan_row = |from_bottom: usize, gap_y: f64, best: &mut f64| -> bool {
            let l = limit(*best);
            let gap_x = (l * l - gap_y * gap_y).max(0.0).sqrt();
            let (first, last) = (
                floor_index(lo.x - gap_x - 1.0, self.width).max(c0),
                floor_index(hi.x + gap_x + 1.0, self.width).min(c1),
            );
            let row = self.height - 1 - from_bottom;
            for col in self.occupied.ones_in_row(row, first, last) {
                *best = best.min(distance(Point::new(col as f64, from_bottom as f64)) * res);
                if *best == 0.0 {
                    return false;
                }
            }
            true
        };
        // The rows the box spans (gap 0), then outwards on both sides while the gap is below
        // the best.
        let inner = (
            floor_index(lo.y, self.height).clamp(b0, b1),
            floor_index(hi.y, self.height).clamp(b0, b1),
        );
        for r in inner.0..=inner.1 {
            if !scan_row(r, 0.0, &mut best) {
                return 0.0;
            }
        }
        let (mut down, mut up) = (inner.0.checked_sub(1).filter(|&r| r >= b0), inner.1 + 1);
        while down.is_some() || up <= b1 {
            if let Some(r) = down {
                // Row r's squares span [r, r + 1]: their gap below the box is lo.y − (r + 1).
                let gap = (lo.y - (r as f64 + 1.0)).max(0.0);
                if gap > limit(best) {
                    down = None;
                } else if !scan_row(r, gap, &mut best) {
                    return 0.0;
                } else {
                    down = r.checked_sub(1).filter(|&r| r >= b0);
                }
            }
            if up <= b1 {
                let gap = (up as f64 - hi.y).max(0.0);
                if gap > limit(best) {
                    up = b1 + 1;
                } else if !scan_row(up, gap, &mut best) {
                    return 0.0;
                } else {
                    up += 1;
                }
            }
        }
        best
    }

    /// Fails with [`MapError::NoObstacles`] / [`MapError::NoFreeSpace`] for maps on which
    /// planning means nothing.
    pub fn check_plannable(&self, path: &Path) -> Result<(), MapError> {
        match self.occupied_count() {
            0 => Err(MapError::NoObstacles {
                path: path.to_path_buf(),
            }),
            n if n == self.width * self.height => Err(MapError::NoFreeSpace {
                path: path.to_path_buf(),
            }),
            _ => Ok(()),
        }
    }
}

/// The resolutions (m/px) a map may have: the geometry's tolerances (1e-9 … 1e-6 m) stay far
/// below a pixel and far above the rounding of its coordinates.
pub const RESOLUTION_RANGE: (f64, f64) = (1e-3, 1e3);

fn check_resolution(path: &Path, resolution: f64) -> Result<(), MapError> {
    let (lo, hi) = RESOLUTION_RANGE;
    if resolution.is_finite() && (lo..=hi).contains(&resolution) {
        Ok(())
    } else {
        Err(MapError::BadValue {
            path: path.to_path_buf(),
            name: "resolution",
            expected: "a number of metres per pixel within [0.001, 1000]",
            value: fmt_num(resolution),
        })
    }
}

/// Largest |coordinate| of a map corner per metre of resolution: beyond it one f64 ulp exceeds
/// 1e-6 pixel, and the geometry (tolerances of 1e-9 m, pixel squares) stops being exact.
const MAX_COORDINATE_PER_RESOLUTION: f64 = 4e9;

/// The origin must be finite and the map's far corner representable with sub-pixel precision
/// (a ROS `origin: [1e308, …]` would otherwise give a 0 × 0 m map).
fn check_origin(
    path: &Path,
    origin: Point,
    width: usize,
    height: usize,
    resolution: f64,
) -> Result<(), MapError> {
    let bad = |expected: &'static str| MapError::BadValue {
        path: path.to_path_buf(),
        name: "origin",
        expected,
        value: format!("({}, {})", fmt_num(origin.x), fmt_num(origin.y)),
    };
    if !origin.is_finite() {
        return Err(bad("a finite point"));
    }
    let far = origin + Point::new(width as f64, height as f64) * resolution;
    let reach = origin.abs().max(far.abs()).max_element();
    if !far.is_finite() || reach > MAX_COORDINATE_PER_RESOLUTION * resolution {
        return Err(bad(
            "a point whose map corners stay within 4e9 pixels of (0, 0) (coordinates this large lose the pixel precision)",
        ));
    }
    Ok(())
}

/// Reads a map file by its extension: `.png`/`.jpg`/`.jpeg`/`.pgm` images, a ROS map_server
/// `.yaml` (+ its image), or a Moving AI `.map`; with the default [`InputLimits`].
pub fn load_map(path: &Path, opts: &LoadOptions) -> Result<OccupancyMap, MapError> {
    load_map_with(path, opts, &InputLimits::default())
}

/// [`load_map`] with explicit input limits (only regular files; byte, pixel and nesting caps).
pub fn load_map_with(
    path: &Path,
    opts: &LoadOptions,
    limits: &InputLimits,
) -> Result<OccupancyMap, MapError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "png" | "jpg" | "jpeg" | "pgm" => {
            let bytes = read_input(path, limits.max_bytes)?;
            let res = opts.resolution.unwrap_or(DEFAULT_IMAGE_RESOLUTION);
            image_map_from_bytes_with(path, &bytes, res, Point::ZERO, opts.threshold, limits)
        }
        "yaml" | "yml" => ros::load_ros_map(path, opts.unknown, limits),
        "map" => {
            let text = read_input(path, limits.max_bytes)?;
            let res = opts.resolution.unwrap_or(DEFAULT_MOVINGAI_RESOLUTION);
            movingai_map_from_bytes(path, &text, res, limits)
        }
        _ => Err(MapError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// The files a command reads for the input `path` (a scenario `.toml`, a ROS `.yaml` or any map
/// file): `path` itself, the scenario's map, and a ROS YAML's image, as far as they can be
/// found (best effort: a broken file is reported by the loader, not here). An output must be
/// none of them ([`crate::output::OutputSet::new`]).
pub fn input_files(path: &Path) -> Vec<PathBuf> {
    let mut out = vec![path.to_path_buf()];
    let ext = |p: &Path| {
        p.extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default()
    };
    let mut map = path.to_path_buf();
    if ext(path) == "toml" {
        match Scenario::load(path).map(|s| s.map) {
            Ok(MapSource::File(m)) => {
                out.push(m.clone());
                map = m;
            }
            _ => return out,
        }
    }
    if matches!(ext(&map).as_str(), "yaml" | "yml")
        && let Ok(image) = ros::image_path(&map, &InputLimits::default())
    {
        out.push(image);
    }
    out
}

/// Distance between the segment a → b and the closed axis-aligned square [lo, hi] (0 when they
/// meet): the segment is clipped to the square (Liang–Barsky); otherwise the nearest pair lies
/// at a segment end or a square corner.
fn segment_square_distance(a: Point, b: Point, lo: Point, hi: Point) -> f64 {
    if crate::geometry::clip_segment(a, b, Rect::new(lo, hi)).is_some() {
        return 0.0;
    }
    let point_square = |p: Point| (lo - p).max(p - hi).max(Point::ZERO).length();
    let mut best = point_square(a).min(point_square(b));
    for c in [lo, Point::new(hi.x, lo.y), hi, Point::new(lo.x, hi.y)] {
        best = best.min(crate::geometry::distance_point_segment(c, a, b));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map_3x2() -> OccupancyMap {
        // Row 0 (top): X . .   Row 1: . . .
        let occ = vec![true, false, false, false, false, false];
        OccupancyMap::new(Path::new("t"), 3, 2, 0.5, Point::new(1.0, 2.0), occ).unwrap()
    }

    /// The minimum over every occupied pixel of the map, capped at `max`: what the pruned
    /// scan must give.
    fn nearest_square_full(m: &OccupancyMap, max: f64, distance: impl Fn(Point) -> f64) -> f64 {
        let mut best = max;
        for from_bottom in 0..m.height {
            let row = m.height - 1 - from_bottom;
            for col in 0..m.width {
                if m.occupied.get(row, col) {
                    let d = distance(Point::new(col as f64, from_bottom as f64));
                    best = best.min(d * m.resolution);
                }
            }
        }
        best
    }

    #[test]
    fn the_pruned_scan_gives_the_full_scans_minimum_bit_for_bit() {
        // Speckle, and solid blocks (rows of many occupied pixels).
        let blocks = speckle::block_pattern(120, 120, 0.05);
        for map in [speckle::speckle(120, 0.05, 0.02, 5), blocks] {
            pruned_scan_matches_the_full_scan(&map);
        }
    }

    fn pruned_scan_matches_the_full_scan(map: &OccupancyMap) {
        let mut x = 987654321u64;
        let mut next = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut zero = 0;
        for i in 0..4000 {
            // Points and segments in and around the 6 m × 6 m map, caps from 0 to 2 m.
            let a = Point::new(next() * 8.0 - 1.0, next() * 8.0 - 1.0);
            let b = if i % 2 == 0 {
                a
            } else {
                a + Point::new(next() - 0.5, next() - 0.5) * (4.0 * next())
            };
            let max = next() * 2.0;
            let (qa, qb) = (
                (a - map.origin) / map.resolution,
                (b - map.origin) / map.resolution,
            );
            let (lo, hi) = (qa.min(qb), qa.max(qb));
            let seg = |sq: Point| segment_square_distance(qa, qb, sq, sq + Point::ONE);
            let fast = map.nearest_square(lo, hi, max, seg);
            assert_eq!(
                fast,
                nearest_square_full(map, max, seg),
                "{a:?} {b:?} {max}"
            );
            zero += usize::from(fast == 0.0);
            if i % 2 == 0 {
                let d = map.distance_to_occupied(a, max);
                let point = |sq: Point| {
                    (sq - qa)
                        .max(qa - (sq + Point::ONE))
                        .max(Point::ZERO)
                        .length()
                };
                assert_eq!(d, nearest_square_full(map, max, point), "{a:?} {max}");
            }
        }
        assert!(
            zero > 50 && zero < 3000,
            "{zero} of the segments and points touch a pixel"
        );
    }

    #[test]
    fn a_scan_capped_just_above_the_distance_finds_it() {
        // Points on the half-pixel lattice sit at a whole or half number of pixels from many
        // squares: `lo − max/res` then rounds onto a pixel edge. Capped one step above the
        // exact distance, the scan must still return it (the certifier caps its scans so).
        let blocks = speckle::block_pattern(120, 120, 0.1);
        for map in [blocks, speckle::speckle(120, 0.1, 0.02, 6)] {
            let mut found = 0;
            for i in 0..120 {
                for j in 0..120 {
                    let p = Point::new(i as f64 * 0.1 + 0.05 * (j % 2) as f64, j as f64 * 0.1);
                    let d = map.distance_to_occupied(p, 100.0);
                    if d > 0.0 && d < 100.0 {
                        assert_eq!(map.distance_to_occupied(p, d.next_up()), d, "{p:?}");
                        found += 1;
                    }
                }
            }
            assert!(found > 5000, "{found}");
        }
    }

    #[test]
    fn the_field_walk_gives_the_exact_segment_verdict() {
        // 1 % speckle on 200 × 200 px at 0.05 m/px; short and long segments (up to 8 m), needed
        // clearances from 0 to 0.27 m.
        let map = speckle::speckle(200, 0.05, 0.01, 3);
        let field = DistanceField::new(&map);
        let mut x = 12345u64;
        let mut next = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut clear, mut blocked) = (0, 0);
        for i in 0..3000 {
            let a = Point::new(next() * 10.0, next() * 10.0);
            let len = if i % 2 == 0 {
                next() * 0.3
            } else {
                next() * 8.0
            };
            let angle = next() * std::f64::consts::TAU;
            let b = a + Point::new(angle.cos(), angle.sin()) * len;
            let need = [0.0, 0.05, 0.1, 0.25][i % 4] + next() * 0.02;
            let exact = map.segment_clearance(a, b, need) >= need;
            assert_eq!(
                map.segment_is_clear(&field, a, b, need),
                exact,
                "{a:?} → {b:?}, {need}"
            );
            if exact { clear += 1 } else { blocked += 1 }
        }
        // Both verdicts occur often enough for the comparison to mean something.
        assert!(
            clear > 300 && blocked > 300,
            "{clear} clear, {blocked} blocked"
        );
    }

    #[test]
    fn a_polyline_is_clear_exactly_when_each_of_its_segments_is() {
        // Speckle and solid blocks at 0.05 m/px; wiggly polylines of 2–200 steps of 0.1 to
        // 1.5 px (the smoother's dense polylines) and a few long ones, anywhere in and around
        // the map, needed clearances from 0 to 0.3 m.
        use rand::{Rng, SeedableRng};
        let blocks = speckle::block_pattern(200, 160, 0.05);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let (mut clear, mut blocked) = (0, 0);
        for map in [speckle::speckle(200, 0.05, 0.01, 3), blocks] {
            let field = DistanceField::new(&map);
            for i in 0..1500 {
                let n = rng.random_range(2..200);
                let step = if i % 10 == 0 {
                    1.0
                } else {
                    map.resolution() * rng.random_range(0.1..1.5)
                };
                let mut p = Point::new(rng.random_range(-0.5..10.5), rng.random_range(-0.5..8.5));
                let mut heading: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let mut points = vec![p];
                for _ in 1..n {
                    heading += rng.random_range(-0.3..0.3);
                    p += Point::new(heading.cos(), heading.sin()) * step;
                    points.push(p);
                }
                let need = [0.0, 0.05, 0.1, 0.3][i % 4] * rng.random_range(0.5..1.0);
                let each = points
                    .windows(2)
                    .all(|w| map.segment_is_clear(&field, w[0], w[1], need));
                assert_eq!(map.polyline_is_clear(&field, &points, need), each, "{i}");
                if each { clear += 1 } else { blocked += 1 }
            }
            assert!(map.polyline_is_clear(&field, &[Point::new(5.0, 4.0)], 0.1));
            assert!(map.polyline_is_clear(&field, &[], 0.1));
        }
        assert!(
            clear > 300 && blocked > 300,
            "{clear} clear, {blocked} blocked"
        );
    }

    #[test]
    fn pixel_squares_follow_the_design_convention() {
        let m = map_3x2();
        let sq = m.pixel_square(0, 0);
        assert_eq!(sq.min, Point::new(1.0, 2.5));
        assert_eq!(sq.max, Point::new(1.5, 3.0));
        assert_eq!(m.pixel_at(Point::new(1.2, 2.9)), Some((0, 0)));
        assert_eq!(m.pixel_at(Point::new(2.4, 2.1)), Some((1, 2)));
        assert_eq!(m.pixel_at(Point::new(0.9, 2.1)), None);
        assert_eq!(m.corner(0, 0), Point::new(1.0, 3.0));
    }

    #[test]
    fn polygons_are_drawn_in_exactly_on_pixel_edges_and_conservatively_elsewhere() {
        use crate::geometry::Polygon;
        let empty = vec![false; 10 * 10];
        let m = OccupancyMap::new(Path::new("t"), 10, 10, 1.0, Point::ZERO, empty).unwrap();
        let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
            Polygon::new(
                vec![
                    Point::new(x0, y0),
                    Point::new(x1, y0),
                    Point::new(x1, y1),
                    Point::new(x0, y1),
                ],
                vec![],
            )
        };
        // On pixel edges: exactly the 2 × 3 pixels inside, none of the neighbours it touches.
        let a = m.with_polygons(&[rect(2.0, 3.0, 4.0, 6.0)]);
        assert_eq!(a.occupied_count(), 6);
        // Also where the edges are not exact multiples of the resolution in floating point.
        let fine = OccupancyMap::new(
            Path::new("t"),
            600,
            300,
            0.1,
            Point::ZERO,
            vec![false; 180_000],
        )
        .unwrap()
        .with_polygons(&[rect(38.4, 14.4, 41.4, 17.4)]);
        assert_eq!(fine.occupied_count(), 30 * 30);
        for (row, col) in [(4, 2), (4, 3), (5, 2), (6, 3)] {
            assert!(a.is_occupied(row, col), "({row}, {col})");
        }
        assert!(!a.is_occupied(3, 2) && !a.is_occupied(7, 2) && !a.is_occupied(5, 4));
        // Off the edges: every pixel it overlaps, so it covers the polygon.
        let b = m.with_polygons(&[rect(2.5, 3.5, 3.2, 3.6)]);
        assert_eq!(b.occupied_count(), 2);
        // A thin diagonal sliver still marks the pixels its edges pass through.
        let tri = Polygon::new(
            vec![
                Point::new(0.5, 0.5),
                Point::new(5.5, 5.4),
                Point::new(5.5, 5.5),
            ],
            vec![],
        );
        let c = m.with_polygons(&[tri]);
        for k in 0..6 {
            assert!(c.is_occupied(9 - k, k), "diagonal pixel {k}");
        }
    }

    #[test]
    fn clearance_measures_squares_and_walls() {
        let m = map_3x2();
        // Right of the obstacle square by 0.25 m, 0.25 m above the bottom wall is farther.
        let c = m.clearance(Point::new(1.75, 2.75), 10.0);
        assert!((c - 0.25).abs() < 1e-12, "{c}");
        // Near the right wall.
        let c = m.clearance(Point::new(2.4, 2.5), 10.0);
        assert!((c - 0.1).abs() < 1e-12, "{c}");
        assert_eq!(m.clearance(Point::new(1.2, 2.8), 10.0), 0.0);
        assert_eq!(m.clearance(Point::new(0.0, 0.0), 10.0), 0.0);
        // Outside the map, only the squares count.
        let d = m.distance_to_occupied(Point::new(0.5, 2.75), 10.0);
        assert!((d - 0.5).abs() < 1e-12, "{d}");
    }

    #[test]
    fn too_small_and_bad_resolution_are_errors() {
        let e = OccupancyMap::new(Path::new("x"), 1, 1, 0.1, Point::ZERO, vec![false]);
        assert!(matches!(e, Err(MapError::TooSmall { .. })));
        let e = OccupancyMap::new(Path::new("x"), 2, 2, f64::NAN, Point::ZERO, vec![false; 4]);
        assert!(matches!(e, Err(MapError::BadValue { .. })));
    }
}
