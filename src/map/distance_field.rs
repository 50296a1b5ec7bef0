//! The Euclidean distance from every pixel centre to the nearest occupied pixel centre
//! (Felzenszwalb & Huttenlocher 2012, "Distance transforms of sampled functions": two passes
//! of the 1D lower envelope of parabolas, O(pixels)). It is *not* the obstacle model of
//! design.md §1 (that measures to pixel squares), but it bounds it from below, cheaply:
//! for a point p in the pixel with centre c, the distance from p to the nearest occupied
//! square is at least `field(c) − √2·res` ([`DistanceField::lower_bound`]). The certifier uses
//! this to skip the exact computation where it cannot matter.
//!
//! Its readers need it exact only near the obstacles (a robot radius plus a few pixels), so a
//! field can be [`DistanceField::capped`]: exact below a distance, "at least that" beyond. The
//! transform then sees only the columns whose nearest occupied pixel is nearer than the cap,
//! which on a map of wide open space is a small part of them.

use super::OccupancyMap;
use crate::geometry::{Point, Rect, floor_index};
use rayon::prelude::*;

/// Squared distances, in pixels², from each pixel centre to the nearest occupied centre: whole
/// numbers (dx² + dy²), kept as `u32` (4 bytes a pixel; half the memory and bandwidth of f64).
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    /// Row-major like the map (row 0 at the top); [`NONE`] when nothing is occupied, at most
    /// `cap`.
    squared: Squared,
    /// From this squared distance on, px², a value is only a lower bound: the cap's square,
    /// or [`SATURATED`] for an uncapped field (a map more than 65,535 px from corner to
    /// corner).
    cap: u32,
}

/// The squared distances, in 1 or 2 bytes a pixel when every one fits (no pixel 256 px or
/// more from the nearest occupied one, or a cap below that: an 8000 × 8000 px speckled map is
/// then 64 or 128 MB, not 256), else in 4. The values are the same either way.
#[derive(Debug, Clone, PartialEq)]
enum Squared {
    /// At most [`DistanceField::BYTE_CAP`]; `u8::MAX` for [`NONE`].
    Byte(Vec<u8>),
    /// `u16::MAX` for [`NONE`].
    Narrow(Vec<u16>),
    Wide(Vec<u32>),
}

impl Squared {
    /// `wide` in 1 or 2 bytes a pixel if `max`, its largest finite value, fits.
    fn from_wide(wide: Vec<u32>, max: u32) -> Self {
        if max >= u32::from(u16::MAX) {
            return Squared::Wide(wide);
        }
        if max <= DistanceField::BYTE_CAP {
            return Squared::Byte(wide.into_iter().map(u8::put).collect());
        }
        Squared::Narrow(wide.into_iter().map(u16::put).collect())
    }

    /// The squared distance, or a lower bound of it where [`DistanceField::is_capped`].
    fn get(&self, i: usize) -> u32 {
        match self {
            Squared::Byte(v) => v[i].get(),
            Squared::Narrow(v) => v[i].get(),
            Squared::Wide(v) => v[i],
        }
    }
}

/// "Nothing occupied" in [`DistanceField::squared`].
const NONE: u32 = u32::MAX;
/// The largest squared distance kept; larger ones are stored as this (a lower bound).
const SATURATED: u32 = u32::MAX - 1;

/// A pixel's value in memory while the field is built and after: `u8`, `u16` or `u32`, its
/// largest value meaning [`NONE`]. Phase 1's sweeps in bytes are a saturating add and a
/// minimum that SSE2 does 16 at a time.
trait Cell: Copy + Ord + Send + Sync {
    const NONE: Self;
    /// The cell of a value below [`Cell::NONE`] (the caller's promise) or of [`NONE`].
    fn put(v: u32) -> Self;
    /// The cell of a value below [`Cell::NONE`], unchecked (the caller's promise).
    fn put_finite(v: u32) -> Self;
    /// The value as `u32`, [`NONE`] for `NONE`.
    fn get(self) -> u32;
    /// One more, saturating at `NONE`.
    fn next(self) -> Self;
}

macro_rules! cell {
    ($t:ty) => {
        impl Cell for $t {
            const NONE: Self = <$t>::MAX;
            #[inline]
            fn put(v: u32) -> Self {
                if v == NONE { Self::NONE } else { v as $t }
            }
            #[inline]
            fn put_finite(v: u32) -> Self {
                v as $t
            }
            #[inline]
            fn get(self) -> u32 {
                if self == Self::NONE {
                    NONE
                } else {
                    u32::from(self)
                }
            }
            #[inline]
            fn next(self) -> Self {
                self.saturating_add(1)
            }
        }
    };
}
cell!(u8);
cell!(u16);
cell!(u32);

/// One parabola of a row's lower envelope ([`Envelope`]): column `col`'s (x − col)² + g²,
/// kept as `g2` = g² and `h` = col² + g², the lowest from x = `start_num / start_den` on (a
/// fraction, `start_den` > 0, so that every comparison is exact in integers; −∞ for the
/// envelope's first, never read).
#[derive(Debug, Clone, Copy, Default)]
struct Parabola {
    col: i64,
    g2: i64,
    h: i64,
    start_num: i64,
    start_den: i64,
}

/// A row's lower envelope of parabolas (Felzenszwalb & Huttenlocher), built left to right:
/// its first `len` slots, one slot a column, allocated once for the whole field.
#[derive(Debug, Default)]
struct Envelope {
    len: usize,
    slots: Vec<Parabola>,
}

impl Envelope {
    fn with_capacity(n: usize) -> Self {
        Self {
            len: 0,
            slots: vec![Parabola::default(); n],
        }
    }

    /// Only column `col` at height 0 (an occupied pixel).
    fn reset_to(&mut self, col: usize) {
        let col = col as i64;
        self.slots[0] = Parabola {
            col,
            h: col * col,
            ..Parabola::default()
        };
        self.len = 1;
    }

    /// Adds column `col`'s parabola at height `g` (right of every one so far), dropping those
    /// it hides: the new one meets the top one at x = (h − top.h) / 2(col − top.col), and the
    /// top is hidden when that is no later than where the top starts.
    #[inline]
    fn push(&mut self, col: usize, g: u32) {
        let (col, g2) = (col as i64, i64::from(g) * i64::from(g));
        let mut new = Parabola {
            col,
            g2,
            h: col * col + g2,
            start_num: 0,
            start_den: 1,
        };
        let mut len = self.len;
        while len > 0 {
            let top = self.slots[len - 1];
            (new.start_num, new.start_den) = (new.h - top.h, 2 * (col - top.col));
            if len == 1 || new.start_num * top.start_den > top.start_num * new.start_den {
                break;
            }
            len -= 1;
        }
        self.slots[len] = new;
        self.len = len + 1;
    }

    /// Writes the envelope's value at every x of `xs` (increasing) into `row`, px², where it
    /// is below `cap`, and `cap` elsewhere; returns the largest value written. Slot by slot:
    /// each is the lowest from the first whole x at or after its start, and over its run the
    /// values are (x − col)² + g², below `cap` on the stretch |x − col| ≤ reach, the square
    /// kept up to date by additions there. Being convex, the run's largest value is at an end.
    fn write<T: Cell>(&self, row: &mut [T], xs: std::ops::Range<usize>, cap: u32) -> u32 {
        let slots = &self.slots[..self.len];
        let (mut x, mut max) = (xs.start, 0u32);
        let cap_i = i64::from(cap);
        for (k, p) in slots.iter().enumerate() {
            if x >= xs.end {
                break;
            }
            let stop = slots.get(k + 1).map_or(xs.end, |next| {
                next.first_x().clamp(x as i64, xs.end as i64) as usize
            });
            if stop == x {
                continue;
            }
            let (first, last) = (x as i64 - p.col, (stop - 1) as i64 - p.col);
            let ends = (first * first).max(last * last) + p.g2;
            if ends < cap_i {
                // Convex, so below the cap all the way.
                fill_run(&mut row[x..stop], first, p.g2);
                max = max.max(ends as u32);
            } else {
                // The whole x with (x − col)² + g² < cap: |x − col| ≤ reach.
                let (lo, hi) = match whole_sqrt(cap_i - 1 - p.g2) {
                    Some(reach) => (
                        (p.col - reach).clamp(x as i64, stop as i64) as usize,
                        (p.col + reach + 1).clamp(x as i64, stop as i64) as usize,
                    ),
                    None => (stop, stop),
                };
                row[x..lo].fill(T::put(cap));
                fill_run(&mut row[lo..hi], lo as i64 - p.col, p.g2);
                row[hi..stop].fill(T::put(cap));
                max = cap;
            }
            x = stop;
        }
        max
    }
}

/// Writes (d + i)² + g2 at `run[i]`, the square kept up to date by additions (every value
/// below the cell's [`Cell::NONE`]).
#[inline]
fn fill_run<T: Cell>(run: &mut [T], d: i64, g2: i64) {
    let (mut value, mut step) = (d * d + g2, 2 * d + 1);
    for out in run {
        *out = T::put_finite(value as u32);
        value += step;
        step += 2;
    }
}

/// ⌊√v⌋ for v ≥ 0 (an f64 guess settled in integers), `None` for v < 0.
fn whole_sqrt(v: i64) -> Option<i64> {
    if v < 0 {
        return None;
    }
    let mut r = (v as f64).sqrt() as i64;
    while r * r > v {
        r -= 1;
    }
    while (r + 1) * (r + 1) <= v {
        r += 1;
    }
    Some(r)
}

impl Parabola {
    /// The first whole x at which this parabola is the envelope's: ⌈start_num / start_den⌉,
    /// guessed in f64 and settled in integers.
    #[inline]
    fn first_x(&self) -> i64 {
        let (num, den) = (self.start_num, self.start_den);
        // (Truncated, one off at most: the loops settle it.)
        let mut x = (num as f64 / den as f64) as i64;
        while x * den < num {
            x += 1;
        }
        while (x - 1) * den >= num {
            x -= 1;
        }
        x
    }
}

/// Phase 2 of the transform on one row, in place: `row[x]` holds the vertical distance g(x)
/// of column x, px (`far` or more where the column has no occupied pixel nearer than the
/// cap), and becomes min over columns u of (x − u)² + g(u)², px², where that is below `cap`
/// (the cap's square), `cap` elsewhere, and `empty` when no column has a g below `far`.
/// Exact: the envelope compares fractions by cross-multiplying, and a column at `far` or more
/// adds only values of at least `cap`. An occupied pixel u (g = 0) hides every parabola left
/// of it at x ≥ u and every one right of it at x ≤ u, so the envelope so far is final up to u
/// and starts afresh from u: runs of occupied pixels cost next to nothing. Returns the largest
/// value written but `empty`.
fn lower_envelope<T: Cell>(
    row: &mut [T],
    envelope: &mut Envelope,
    far: u32,
    cap: u32,
    empty: u32,
) -> u32 {
    envelope.len = 0;
    // Every x < `done` is written (the g it held already read).
    let (mut done, mut max) = (0usize, 0u32);
    let (far, zero) = (T::put(far), T::put(0));
    for u in 0..row.len() {
        match row[u] {
            g if g >= far => {}
            g if g == zero => {
                if done < u {
                    envelope.push(u, 0);
                    max = max.max(envelope.write(row, done..u, cap));
                }
                done = u + 1;
                envelope.reset_to(u);
            }
            g => envelope.push(u, g.get()),
        }
    }
    if envelope.len == 0 {
        row.fill(T::put(empty));
        return if empty == NONE { 0 } else { empty };
    }
    max.max(envelope.write(row, done..row.len(), cap))
}

/// The transform of `map` in cells of type `T`: the squared distances below `cap`, `cap`
/// elsewhere ([`NONE`] everywhere when nothing is occupied), and the largest value written
/// but `NONE`. Columns' vertical distances from `far` on (far² ≥ cap) are not followed
/// (`far` is [`NONE`] for a field capped only at [`SATURATED`]).
fn transform<T: Cell>(map: &OccupancyMap, far: u32, cap: u32) -> (Vec<T>, u32) {
    let (w, h) = (map.width(), map.height());
    let occ = map.occupancy();
    // Phase 1 (Meijster et al. 2000): the vertical distance to the nearest occupied pixel
    // of each column, px (at most `far`), by a downward and an upward sweep over whole
    // rows (each row a plain loop over the row above or below, then its occupied pixels
    // set to 0).
    let far_cell = T::put(far);
    let mut squared = vec![far_cell; w * h];
    let zero = T::put(0);
    let mut any_occupied = false;
    for r in 0..h {
        if r > 0 {
            let (done, rest) = squared.split_at_mut(r * w);
            for (d, &above) in rest[..w].iter_mut().zip(&done[(r - 1) * w..]) {
                *d = above.next().min(far_cell);
            }
        }
        for c in occ.ones_in_row(r, 0, w) {
            squared[r * w + c] = zero;
            any_occupied = true;
        }
    }
    for r in (0..h.saturating_sub(1)).rev() {
        let (upper, lower) = squared.split_at_mut((r + 1) * w);
        for (d, &below) in upper[r * w..].iter_mut().zip(&lower[..w]) {
            *d = (*d).min(below.next());
        }
    }
    // With nothing occupied every pixel is infinitely far.
    let empty = if any_occupied { cap } else { NONE };
    // Phase 2: each row's lower envelope of parabolas, in place; the rows are independent,
    // so they are shared out between rayon's threads (a few dozen rows a job).
    let max = if w == 0 {
        0
    } else {
        squared
            .par_chunks_exact_mut(w)
            .with_min_len(32)
            .map_init(
                || Envelope::with_capacity(w),
                |envelope, row| lower_envelope(row, envelope, far, cap, empty),
            )
            .max()
            .unwrap_or(0)
    };
    (squared, max)
}

impl DistanceField {
    /// The largest squared distance, px², kept in a byte: the largest cap of a field kept in
    /// 1 byte a pixel (15.9 px).
    pub const BYTE_CAP: u32 = u8::MAX as u32 - 1;

    /// The field of `map` (a few ns per pixel).
    pub fn new(map: &OccupancyMap) -> DistanceField {
        Self::build(map, None)
    }

    /// The field of `map` exact where the squared distance is below `cap` px²; a pixel at
    /// least that far from every occupied centre reads as `cap` (a lower bound:
    /// [`Self::lower_bound`] stays one there, [`Self::upper_bound`] says ∞). Cheaper than
    /// [`Self::new`] by about the share of the map's columns that are farther than the cap
    /// from the obstacles, and in 1 byte a pixel when `cap` fits one (≤ 254 px², 15.9 px).
    pub fn capped(map: &OccupancyMap, cap: u32) -> DistanceField {
        Self::build(map, Some(cap.clamp(1, SATURATED)))
    }

    /// The exact squared distances, px², are those below this; from it on, lower bounds.
    pub fn exact_below(&self) -> f64 {
        f64::from(self.cap)
    }

    fn build(map: &OccupancyMap, cap: Option<u32>) -> DistanceField {
        let squared = match cap {
            None => {
                let (wide, max) = transform::<u32>(map, NONE, SATURATED);
                Squared::from_wide(wide, max)
            }
            Some(cap) => {
                // A column's vertical distance from `far` on (far² ≥ cap) adds nothing below
                // the cap.
                let far = whole_sqrt(i64::from(cap) - 1).map_or(0, |r| r as u32 + 1);
                if cap <= DistanceField::BYTE_CAP {
                    Squared::Byte(transform::<u8>(map, far, cap).0)
                } else if cap < u32::from(u16::MAX) {
                    Squared::Narrow(transform::<u16>(map, far, cap).0)
                } else {
                    Squared::Wide(transform::<u32>(map, far, cap).0)
                }
            }
        };
        DistanceField {
            width: map.width(),
            height: map.height(),
            resolution: map.resolution(),
            origin: map.origin(),
            squared,
            cap: cap.unwrap_or(SATURATED),
        }
    }

    /// Whether pixel `i`'s value is only a lower bound.
    fn is_capped(&self, i: usize) -> bool {
        let d = self.squared.get(i);
        d != NONE && d >= self.cap
    }

    /// The squared distance from the centre of pixel (row, col) to the nearest occupied
    /// centre, in pixels² (∞ when nothing is occupied; in a capped field, at most the cap,
    /// [`Self::exact_below`]).
    pub fn squared_centre_distance(&self, row: usize, col: usize) -> f64 {
        match self.squared.get(row * self.width + col) {
            NONE => f64::INFINITY,
            d => f64::from(d),
        }
    }

    /// Row `row`'s squared centre distances, pixels² (column 0 first; `u32::MAX` when nothing
    /// is occupied, so every comparison "at least" holds): the field's own row, or `buf`
    /// filled with it when the field keeps 2 bytes a pixel.
    pub fn squared_row<'a>(&'a self, row: usize, buf: &'a mut Vec<u32>) -> &'a [u32] {
        let range = row * self.width..(row + 1) * self.width;
        buf.clear();
        match &self.squared {
            Squared::Wide(v) => return &v[range],
            Squared::Narrow(v) => buf.extend(v[range].iter().map(|&d| d.get())),
            Squared::Byte(v) => buf.extend(v[range].iter().map(|&d| d.get())),
        }
        buf
    }

    /// Distance from the centre of pixel (row, col) to the nearest occupied centre, m.
    pub fn centre_distance(&self, row: usize, col: usize) -> f64 {
        self.squared_centre_distance(row, col).sqrt() * self.resolution
    }

    /// A lower bound of the distance from `p` (inside the map) to the nearest occupied pixel
    /// square, m: the centre distance of p's pixel less the way from p to that centre (the
    /// distance is 1-Lipschitz) and less half a diagonal (from the nearest centre to its
    /// square). At most √2·res below the true distance, about 1.1·res on average. 0 outside
    /// the map.
    pub fn lower_bound(&self, p: Point) -> f64 {
        let q = (p - self.origin) / self.resolution;
        if !(q.x >= 0.0 && q.y >= 0.0 && q.x <= self.width as f64 && q.y <= self.height as f64) {
            return 0.0;
        }
        let col = floor_index(q.x, self.width);
        let from_bottom = floor_index(q.y, self.height);
        let row = self.height - 1 - from_bottom;
        // p's offset from its pixel's centre, pixels (≤ √2/2).
        let off = q - Point::new(col as f64 + 0.5, from_bottom as f64 + 0.5);
        let slack = off.length() + std::f64::consts::FRAC_1_SQRT_2;
        ((self.squared_centre_distance(row, col).sqrt() - slack) * self.resolution).max(0.0)
    }

    /// A lower bound of the same distance as [`Self::lower_bound`]'s, never below it (on the
    /// random maps of the tests its mean slack is 0.28 px against 0.48 px): the best over the
    /// four pixel centres around `p` (p's own among them) of the centre distance less the way
    /// from p to that centre, less half a diagonal. Four reads instead of one, for the
    /// callers that need the bound only when the cheap one falls short.
    pub fn near_lower_bound(&self, p: Point) -> f64 {
        let q = (p - self.origin) / self.resolution;
        if !(q.x >= 0.0 && q.y >= 0.0 && q.x <= self.width as f64 && q.y <= self.height as f64) {
            return 0.0;
        }
        // The centres around q are at (c + 0.5, b + 0.5) for c ∈ {c0, c0 + 1}, b ∈ {b0, b0 + 1}
        // (⌊x⌋ for x ≥ −0.5, without a call to floor).
        let below = |x: f64| if x < 0.0 { -1 } else { x as isize };
        let (c0, b0) = (below(q.x - 0.5), below(q.y - 0.5));
        let (w, h) = (self.width as isize, self.height as isize);
        let mut best = 0.0f64;
        for (c, b) in [(c0, b0), (c0 + 1, b0), (c0, b0 + 1), (c0 + 1, b0 + 1)] {
            if c < 0 || b < 0 || c >= w || b >= h {
                continue;
            }
            let (col, row) = (c as usize, (h - 1 - b) as usize);
            let way = (q - Point::new(c as f64 + 0.5, b as f64 + 0.5)).length();
            best = best.max(self.squared_centre_distance(row, col).sqrt() - way);
        }
        ((best - std::f64::consts::FRAC_1_SQRT_2) * self.resolution).max(0.0)
    }

    /// A lower bound of the same distance for every point of the box `b`, m: the bound at its
    /// centre less half its diagonal (the distance is 1-Lipschitz), the diagonal taken a hair
    /// longer so that rounding cannot make the bound too high.
    pub fn box_lower_bound(&self, b: &Rect) -> f64 {
        let centre = (b.min + b.max) * 0.5;
        let scale = 1.0 + centre.x.abs().max(centre.y.abs());
        self.lower_bound(centre) - ((b.max - b.min).length() * 0.5 * (1.0 + 1e-9) + 1e-12 * scale)
    }

    /// An upper bound of the same distance, m: the centre distance plus the way from p to its
    /// pixel's centre (≤ res/√2, rounded up to res); ∞ when nothing is occupied.
    pub fn upper_bound(&self, p: Point) -> f64 {
        let q = ((p - self.origin) / self.resolution).clamp(
            Point::ZERO,
            Point::new(self.width as f64, self.height as f64),
        );
        let col = floor_index(q.x, self.width);
        let row = self.height - 1 - floor_index(q.y, self.height);
        let outside = (p - self.origin) / self.resolution - q;
        if self.is_capped(row * self.width + col) {
            return f64::INFINITY;
        }
        self.centre_distance(row, col) + self.resolution * (1.0 + outside.length())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use std::path::Path;

    fn random_map(seed: u64, w: usize, h: usize) -> OccupancyMap {
        let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        let occ = (0..w * h)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 33).is_multiple_of(17)
            })
            .collect();
        OccupancyMap::new(Path::new("t"), w, h, 0.1, Point::new(-1.0, 2.0), occ).unwrap()
    }

    /// Phase 2 against its definition, min over u of (x − u)² + g(u)², on random rows: sparse
    /// and dense occupied pixels (g = 0), columns with nothing occupied, large heights; and
    /// capped at a random distance c (the columns' g at most c, as phase 1 leaves them), where
    /// it is that minimum where below c², else c².
    #[test]
    fn a_rows_lower_envelope_is_the_minimum_over_its_columns() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut envelope = Envelope::with_capacity(300);
        let (mut capped_values, mut exact_values) = (0, 0);
        let (mut narrow_cases, mut byte_cases) = (0, 0);
        for case in 0..3000 {
            let n = rng.random_range(1..300usize);
            let (p_none, p_zero) = (rng.random::<f64>(), rng.random::<f64>() * 0.3);
            let scale = [3u32, 40, 1000, 70_000][case % 4];
            let g: Vec<u32> = (0..n)
                .map(|_| {
                    if rng.random::<f64>() < p_none {
                        NONE
                    } else if rng.random::<f64>() < p_zero {
                        0
                    } else {
                        rng.random_range(0..scale)
                    }
                })
                .collect();
            let minimum = |x: i64| {
                g.iter()
                    .enumerate()
                    .filter(|&(_, &v)| v != NONE)
                    .map(|(u, &v)| (x - u as i64).pow(2) + i64::from(v).pow(2))
                    .min()
            };
            let brute: Vec<u32> = (0..n as i64)
                .map(|x| minimum(x).map_or(NONE, |d| d.min(i64::from(SATURATED)) as u32))
                .collect();
            let mut row = g.clone();
            let max = lower_envelope(&mut row, &mut envelope, NONE, SATURATED, NONE);
            assert_eq!(row, brute, "case {case}: {g:?}");
            let finite_max = brute.iter().filter(|&&d| d != NONE).max().copied();
            assert_eq!(max, finite_max.unwrap_or(0), "case {case}");

            let c = rng.random_range(1..[4u32, 30, 200, 2000][case % 4]);
            let cap = c * c;
            let brute: Vec<u32> = (0..n as i64)
                .map(|x| minimum(x).map_or(cap, |d| d.min(i64::from(cap)) as u32))
                .collect();
            let mut row: Vec<u32> = g.iter().map(|&v| v.min(c)).collect();
            let max = lower_envelope(&mut row, &mut envelope, c, cap, cap);
            assert_eq!(row, brute, "case {case}, cap {c}: {g:?}");
            assert_eq!(max, brute.iter().copied().max().unwrap_or(0), "case {case}");
            // The same in the narrow cells the field keeps such caps in.
            if cap < u32::from(u16::MAX) {
                let mut narrow: Vec<u16> = g.iter().map(|&v| v.min(c) as u16).collect();
                lower_envelope(&mut narrow, &mut envelope, c, cap, cap);
                assert!(narrow.iter().zip(&brute).all(|(&a, &b)| u32::from(a) == b));
                narrow_cases += 1;
            }
            if cap <= DistanceField::BYTE_CAP {
                let mut bytes: Vec<u8> = g.iter().map(|&v| v.min(c) as u8).collect();
                lower_envelope(&mut bytes, &mut envelope, c, cap, cap);
                assert!(bytes.iter().zip(&brute).all(|(&a, &b)| u32::from(a) == b));
                byte_cases += 1;
            }
            capped_values += brute.iter().filter(|&&d| d == cap).count();
            exact_values += brute.iter().filter(|&&d| d < cap).count();
        }
        assert!(
            capped_values > 10_000 && exact_values > 10_000,
            "{capped_values} {exact_values}"
        );
        assert!(
            narrow_cases > 1000 && byte_cases > 500,
            "{narrow_cases} {byte_cases}"
        );
    }

    #[test]
    fn far_pixels_keep_four_bytes_and_near_ones_two_with_the_same_values() {
        for width in [200usize, 300] {
            // Two rows, occupied at column 0 of both.
            let occ = (0..2 * width).map(|i| i % width == 0).collect();
            let map = OccupancyMap::new(Path::new("t"), width, 2, 0.1, Point::ZERO, occ).unwrap();
            let field = DistanceField::new(&map);
            let narrow = matches!(field.squared, Squared::Narrow(_));
            assert_eq!(narrow, width == 200, "{width}");
            let mut buf = Vec::new();
            let row = field.squared_row(0, &mut buf).to_vec();
            for (c, &d) in row.iter().enumerate() {
                assert_eq!(d as usize, c * c);
                assert_eq!(field.squared_centre_distance(0, c), (c * c) as f64);
            }
        }
    }

    #[test]
    fn matches_brute_force_and_bounds_the_square_distance() {
        for seed in 0..6 {
            let (w, h) = (23 + 13 * seed as usize, 17 + 5 * seed as usize);
            let map = random_map(seed, w, h);
            let field = DistanceField::new(&map);
            let occupied: Vec<(usize, usize)> = (0..h)
                .flat_map(|r| (0..w).map(move |c| (r, c)))
                .filter(|&(r, c)| map.is_occupied(r as isize, c as isize))
                .collect();
            for r in 0..h {
                for c in 0..w {
                    let brute = occupied
                        .iter()
                        .map(|&(a, b)| {
                            let (dr, dc) = (a as f64 - r as f64, b as f64 - c as f64);
                            dr * dr + dc * dc
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert_eq!(
                        field.squared_centre_distance(r, c),
                        brute,
                        "seed {seed} ({r}, {c})"
                    );
                }
            }
            // The lower bound never exceeds the exact distance to the squares, and it is never
            // looser than the centre distance less √2·res (a whole diagonal): on a grid of
            // points and at random ones.
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let (mut slack, mut near_slack, mut n) = (0.0, 0.0, 0);
            for i in 0..800 {
                let (fx, fy) = if i < 400 {
                    ((i % 20) as f64 / 20.0, (i / 20) as f64 / 20.0)
                } else {
                    (rng.random::<f64>(), rng.random::<f64>())
                };
                let p = map.origin() + Point::new(fx * map.width_m(), fy * map.height_m());
                let exact = map.distance_to_occupied(p, 100.0);
                let lower = field.lower_bound(p);
                assert!(lower <= exact + 1e-12, "{p} {exact}");
                let near = field.near_lower_bound(p);
                assert!(
                    near <= exact + 1e-12 && near >= lower - 1e-12,
                    "{p} {exact}"
                );
                assert!(field.upper_bound(p) >= exact - 1e-12, "{p} {exact}");
                let q = (p - map.origin()) / 0.1;
                let (c, r) = (
                    q.x.floor().min(w as f64 - 1.0),
                    q.y.floor().min(h as f64 - 1.0),
                );
                let centre = field.centre_distance(h - 1 - r as usize, c as usize);
                let whole_diagonal = (centre - std::f64::consts::SQRT_2 * 0.1).max(0.0);
                assert!(
                    lower >= whole_diagonal - 1e-12,
                    "{p}: {lower} < {whole_diagonal}"
                );
                if exact > 0.0 {
                    slack += exact - lower;
                    near_slack += exact - near;
                    n += 1;
                }
            }
            // On average well inside the whole diagonal (0.141 m here), and the four centres'
            // bound a quarter tighter.
            let (mean, near_mean) = (slack / f64::from(n), near_slack / f64::from(n));
            assert!(mean < 0.12, "mean slack {mean}");
            assert!(near_mean < 0.75 * mean, "mean slack {near_mean} vs {mean}");
        }
    }

    /// Fields built capped ([`DistanceField::capped`], in 1 and 2 bytes a pixel) keep the full
    /// field's values below their cap and the cap beyond, bound the exact distance, and give
    /// `segment_is_clear` the full field's verdicts.
    #[test]
    fn a_capped_field_keeps_its_near_values_and_bounds_and_gives_the_same_verdicts() {
        // Sparse speckle: many pixels are farther than the caps.
        let map = OccupancyMap::from_fn(300, 200, 0.1, |c, r| {
            (c.wrapping_mul(2654435761) ^ r.wrapping_mul(40503)) % 613 == 0
        });
        let full = DistanceField::new(&map);
        let fields = [
            (DistanceField::capped(&map, 254), 254u32),
            (DistanceField::capped(&map, 50), 50),
            (DistanceField::capped(&map, 1000), 1000),
        ];
        assert!(matches!(fields[0].0.squared, Squared::Byte(_)));
        assert!(matches!(fields[1].0.squared, Squared::Byte(_)));
        assert!(matches!(fields[2].0.squared, Squared::Narrow(_)));
        for (capped, cap) in &fields {
            let cap = f64::from(*cap);
            assert_eq!(capped.exact_below(), cap);
            let mut far = 0;
            for r in 0..200 {
                for c in 0..300 {
                    let d = full.squared_centre_distance(r, c);
                    assert_eq!(
                        capped.squared_centre_distance(r, c),
                        d.min(cap),
                        "cap {cap} ({r}, {c})"
                    );
                    far += usize::from(d >= cap);
                }
            }
            assert!(far > 1000, "{far} pixels beyond the cap {cap}");
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12345);
            let mut point = || Point::new(rng.random::<f64>() * 30.0, rng.random::<f64>() * 20.0);
            let (mut clear, mut blocked) = (0, 0);
            for _ in 0..3000 {
                let (p, q) = (point(), point());
                let exact = map.distance_to_occupied(p, 100.0);
                assert!(capped.lower_bound(p) <= exact + 1e-12, "{p} {exact}");
                assert!(capped.near_lower_bound(p) <= exact + 1e-12, "{p} {exact}");
                assert!(capped.upper_bound(p) >= exact - 1e-12, "{p} {exact}");
                let q = p + (q - p) * 0.1;
                let need = 0.1 + 0.4 * (p.x / 30.0);
                let verdict = map.segment_is_clear(&full, p, q, need);
                assert_eq!(
                    map.segment_is_clear(capped, p, q, need),
                    verdict,
                    "cap {cap}: {p} → {q}, {need}"
                );
                if verdict {
                    clear += 1;
                } else {
                    blocked += 1;
                }
            }
            assert!(
                clear > 100 && blocked > 100,
                "{clear} clear, {blocked} blocked"
            );
        }
    }

    #[test]
    fn an_empty_map_is_infinitely_far_from_everything() {
        let map =
            OccupancyMap::new(Path::new("t"), 4, 3, 1.0, Point::ZERO, vec![false; 12]).unwrap();
        for field in [DistanceField::new(&map), DistanceField::capped(&map, 9)] {
            assert!(field.lower_bound(Point::new(1.5, 1.5)).is_infinite());
        }
    }
}
