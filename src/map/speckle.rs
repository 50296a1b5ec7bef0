//! Synthetic noise maps: free squares with random single-pixel speckle, the clutter SLAM
//! occupancy grids carry. Issue 14's scaling maps (0.4 % speckle at 0.05 m/px) come from here,
//! for the `speckle_scale` example and the tests.

use rand::{Rng, SeedableRng};

use super::OccupancyMap;

/// A `size` × `size` px map at `resolution` m/px, each pixel occupied with probability
/// `density`, drawn from `seed` (the same arguments give the same map).
///
/// # Panics
/// As [`OccupancyMap::from_fn`]: below 2 × 2 px or a resolution that is not positive and
/// finite; and for a density outside [0, 1].
pub fn speckle(size: usize, resolution: f64, density: f64, seed: u64) -> OccupancyMap {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let occupied: Vec<bool> = (0..size * size).map(|_| rng.random_bool(density)).collect();
    OccupancyMap::from_fn(size, size, resolution, |c, r| occupied[r * size + c])
}

/// A `width` × `height` px map at `resolution` m/px of solid blocks in a diagonal pattern
/// (13 × 17 px cells, one in three occupied, each with a notch): long runs of occupied
/// pixels in every row and column, half-pixel lattices of equal distances, and narrow gaps.
/// The tests of the exact pixel scans use it beside speckle.
///
/// # Panics
/// As [`OccupancyMap::from_fn`].
pub fn block_pattern(width: usize, height: usize, resolution: f64) -> OccupancyMap {
    OccupancyMap::from_fn(width, height, resolution, |c, r| {
        (c / 13 + r / 17) % 3 == 0 && (c % 13 > 2 || r % 17 > 4)
    })
}

/// A `width` × `height` px map at `resolution` m/px with `count` random solid obstacles —
/// axis-aligned rectangles and discs, 0.5–4 m across, placed uniformly (they may overlap and
/// merge) — drawn from `seed`. Issue 14's large-map query measurements use it.
///
/// # Panics
/// As [`OccupancyMap::from_fn`].
pub fn blobs(
    width: usize,
    height: usize,
    resolution: f64,
    count: usize,
    seed: u64,
) -> OccupancyMap {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut occupied = vec![false; width * height];
    let px = |m: f64| (m / resolution).round() as i64;
    for _ in 0..count {
        let (cx, cy) = (
            rng.random_range(0..width) as i64,
            rng.random_range(0..height) as i64,
        );
        let disc = rng.random_bool(0.5);
        let (hw, hh) = (
            px(rng.random_range(0.25..2.0)).max(1),
            px(rng.random_range(0.25..2.0)).max(1),
        );
        for r in (cy - hh).max(0)..(cy + hh).min(height as i64) {
            for c in (cx - hw).max(0)..(cx + hw).min(width as i64) {
                let (dx, dy) = ((c - cx) as f64 / hw as f64, (r - cy) as f64 / hh as f64);
                if !disc || dx * dx + dy * dy <= 1.0 {
                    occupied[r as usize * width + c as usize] = true;
                }
            }
        }
    }
    OccupancyMap::from_fn(width, height, resolution, |c, r| occupied[r * width + c])
}
