//! The map's pixels as bits: one bit a pixel, each row starting on a 64-bit word. An
//! 8000 × 8000 px map is 8 MB this way, not the 64 MB of a `Vec<bool>`, and a row's occupied
//! pixels are found a word at a time (the exact clearance scans ask for little else).

/// Row-major occupancy bits (row 0 at the top of the image).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Occupancy {
    width: usize,
    height: usize,
    /// Words a row: the width rounded up to 64 bits.
    stride: usize,
    /// Bit `col % 64` of word `row * stride + col / 64`; the bits past the width are 0.
    words: Vec<u64>,
}

/// The occupied columns of a row range, in increasing order ([`Occupancy::ones_in_row`]):
/// word by word, the current word's bits lowest first.
#[derive(Debug, Clone)]
pub struct OnesInRow<'a> {
    line: &'a [u64],
    /// The current word and what is left of its bits.
    k: usize,
    word: u64,
    /// The last word and the mask of its columns in the range.
    w1: usize,
    last_mask: u64,
}

impl Iterator for OnesInRow<'_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        while self.word == 0 {
            if self.k >= self.w1 {
                return None;
            }
            self.k += 1;
            self.word = self.line[self.k];
            if self.k == self.w1 {
                self.word &= self.last_mask;
            }
        }
        let bit = self.word.trailing_zeros() as usize;
        self.word &= self.word - 1;
        Some(self.k * 64 + bit)
    }
}

impl Occupancy {
    /// `width × height` pixels read row-major from `occupied` (which must hold that many).
    pub fn from_bools(width: usize, height: usize, occupied: &[bool]) -> Self {
        assert_eq!(occupied.len(), width * height, "occupancy size mismatch");
        let stride = width.div_ceil(64);
        let mut words = vec![0u64; stride * height];
        if width > 0 {
            for (row, pixels) in occupied.chunks_exact(width).enumerate() {
                let line = &mut words[row * stride..(row + 1) * stride];
                for (word, bits) in line.iter_mut().zip(pixels.chunks(64)) {
                    *word = bits
                        .iter()
                        .enumerate()
                        .fold(0, |w, (k, &o)| w | (u64::from(o) << k));
                }
            }
        }
        Self {
            width,
            height,
            stride,
            words,
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }
    pub fn height(&self) -> usize {
        self.height
    }

    /// Whether pixel (row, col) is occupied; both must be inside the map.
    #[inline]
    pub fn get(&self, row: usize, col: usize) -> bool {
        debug_assert!(row < self.height && col < self.width);
        self.words[row * self.stride + col / 64] >> (col % 64) & 1 == 1
    }

    /// Marks pixel (row, col) occupied.
    pub fn set(&mut self, row: usize, col: usize) {
        assert!(
            row < self.height && col < self.width,
            "pixel outside the map"
        );
        self.words[row * self.stride + col / 64] |= 1 << (col % 64);
    }

    /// Words a row takes (the width rounded up to 64 bits).
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Row `row`'s words, for scans that work on 64 pixels at once (the tracer, the exact
    /// model's crack edges and corners): bit `c % 64` of word `c / 64` is column `c`; the
    /// bits past the width are 0.
    #[inline]
    pub fn row_words(&self, row: usize) -> &[u64] {
        &self.words[row * self.stride..(row + 1) * self.stride]
    }

    /// Marks occupied the pixels of row `row` whose bits are set in `bits`, word `k` of the row
    /// ([`Occupancy::row_words`]); `bits` must have none past the width.
    #[inline]
    pub fn or_word(&mut self, row: usize, k: usize, bits: u64) {
        debug_assert!(
            k * 64 + (64 - bits.leading_zeros() as usize) <= self.width,
            "bits past the width"
        );
        self.words[row * self.stride + k] |= bits;
    }

    /// The occupied pixels of the map.
    pub fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The columns in `first..=last` of row `row` whose pixel is occupied, in increasing order
    /// (none when `first > last`; `last` is capped at the width).
    pub fn ones_in_row(&self, row: usize, first: usize, last: usize) -> OnesInRow<'_> {
        let last = last.min(self.width.saturating_sub(1));
        let line = self.row_words(row);
        if first > last || self.width == 0 {
            return OnesInRow {
                line,
                k: 0,
                w1: 0,
                last_mask: 0,
                word: 0,
            };
        }
        let (w0, w1) = (first / 64, last / 64);
        let last_mask = u64::MAX >> (63 - last % 64);
        let mut word = line[w0] & (u64::MAX << (first % 64));
        if w0 == w1 {
            word &= last_mask;
        }
        OnesInRow {
            line,
            k: w0,
            w1,
            last_mask,
            word,
        }
    }

    /// Row `row` as booleans into `buf` with one free pixel on each side: pixel (row, c) is
    /// `buf[c + 1]`. Rows outside the map (−1 and `height`) are all free.
    pub fn padded_row(&self, row: isize, buf: &mut Vec<bool>) {
        buf.clear();
        buf.resize(self.width + 2, false);
        if row >= 0 && (row as usize) < self.height {
            for col in self.ones_in_row(row as usize, 0, self.width) {
                buf[col + 1] = true;
            }
        }
    }

    /// Every pixel as a boolean, row-major (a copy: 8 times the memory of the bits).
    pub fn to_vec(&self) -> Vec<bool> {
        let mut out = vec![false; self.width * self.height];
        if self.width == 0 {
            return out;
        }
        for (line, words) in out
            .chunks_exact_mut(self.width)
            .zip(self.words.chunks_exact(self.stride))
        {
            for (pixels, &word) in line.chunks_mut(64).zip(words) {
                for (k, pixel) in pixels.iter_mut().enumerate() {
                    *pixel = word >> k & 1 == 1;
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn random(width: usize, height: usize, seed: u64) -> (Vec<bool>, Occupancy) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let bools: Vec<bool> = (0..width * height).map(|_| rng.random_bool(0.3)).collect();
        let bits = Occupancy::from_bools(width, height, &bools);
        (bools, bits)
    }

    #[test]
    fn the_bits_read_back_as_the_booleans_they_were_built_from() {
        for (w, h) in [(0, 3), (3, 0), (1, 1), (63, 3), (64, 2), (65, 5), (200, 7)] {
            let (bools, bits) = random(w, h, w as u64);
            assert_eq!(bits.to_vec(), bools, "{w} × {h}");
            assert_eq!(bits.count(), bools.iter().filter(|&&o| o).count());
            for r in 0..h {
                for c in 0..w {
                    assert_eq!(bits.get(r, c), bools[r * w + c]);
                }
            }
        }
    }

    #[test]
    fn a_row_scan_finds_exactly_the_occupied_columns_of_the_range() {
        let (w, h) = (200, 4);
        let (bools, bits) = random(w, h, 7);
        for r in 0..h {
            for (first, last) in [(0, 199), (0, 500), (3, 3), (60, 70), (64, 127), (130, 129)] {
                let scan: Vec<usize> = bits.ones_in_row(r, first, last).collect();
                let want: Vec<usize> = (first..=last.min(w - 1))
                    .filter(|&c| bools[r * w + c])
                    .collect();
                assert_eq!(scan, want, "row {r}, {first}..={last}");
            }
        }
    }

    #[test]
    fn a_padded_row_has_a_free_pixel_on_each_side_and_free_rows_outside() {
        let (w, h) = (70, 3);
        let (bools, mut bits) = random(w, h, 3);
        bits.set(1, 69);
        let mut buf = Vec::new();
        bits.padded_row(1, &mut buf);
        assert_eq!(buf.len(), w + 2);
        assert!(!buf[0] && !buf[w + 1] && buf[w]);
        assert_eq!(&buf[1..w], &bools[w..2 * w - 1]);
        for outside in [-1, h as isize] {
            bits.padded_row(outside, &mut buf);
            assert!(buf.iter().all(|&o| !o));
        }
    }

    #[test]
    fn row_words_hold_the_row_and_nothing_past_the_width() {
        let (w, h) = (130, 3);
        let (bools, bits) = random(w, h, 5);
        assert_eq!(bits.stride(), 3);
        for r in 0..h {
            let words = bits.row_words(r);
            assert_eq!(words.len(), 3);
            for c in 0..192 {
                let bit = words[c / 64] >> (c % 64) & 1 == 1;
                assert_eq!(bit, c < w && bools[r * w + c], "row {r} col {c}");
            }
        }
    }
}
