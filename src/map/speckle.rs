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
