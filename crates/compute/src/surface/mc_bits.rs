//! Inside bits of a volume for marching cubes: for every grid row, bit `i` says whether sample
//! `i` lies above the iso level, 64 samples to a word. Crossing edges and non-trivial cells
//! of a row then come from a few word operations on neighbouring rows instead of one
//! compare and branch per sample.

use ferromol_data::Volume;
use rayon::prelude::*;

/// Samples per chunk of a row scan: a 64-bit window also holds the next sample, which the
/// x edges and cells of the chunk's last position need.
pub(super) const CHUNK: usize = 32;

/// Inside bits of every row of a volume, with the number of crossing edges per plane and
/// layer (so that each slab knows where its vertices go before making them).
pub(super) struct RowBits {
    /// Words per row, one more than the samples need (so 64-bit windows never run out).
    words: usize,
    /// Rows in memory order (y within z).
    bits: Vec<u64>,
    ny: usize,
    /// Crossing x and y edges of each plane.
    pub xy: Vec<usize>,
    /// Crossing z edges between each plane and the next.
    pub z: Vec<usize>,
}

impl RowBits {
    /// The bits of `v` (dims ≥ 2 on each axis) at `iso`: `value > iso` (false for NaN).
    pub fn new(v: &Volume, iso: f32) -> RowBits {
        let [nx, ny, nz] = v.dims;
        let words = words_per_row(nx);
        let mut bits = vec![0u64; words * ny * nz];
        let xy: Vec<usize> = bits
            .par_chunks_mut(words * ny)
            .zip(v.data.par_chunks(nx * ny))
            .map(|(out, plane)| {
                crate::simd::dispatch(|| {
                    for (w, row) in out.chunks_mut(words).zip(plane.chunks(nx)) {
                        fill_row(w, row, iso);
                    }
                    let rows: Vec<&[u64]> = out.chunks(words).collect();
                    let mut n = 0;
                    for (j, w) in rows.iter().enumerate() {
                        for q in (0..nx - 1).step_by(CHUNK) {
                            let a = window(w, q);
                            let e = (a ^ (a >> 1)) & low_bits((nx - 1 - q).min(CHUNK));
                            n += e.count_ones() as usize;
                        }
                        if let Some(up) = rows.get(j + 1) {
                            n += crossings(w, up);
                        }
                    }
                    n
                })
            })
            .collect();
        let plane = words * ny;
        let z = (0..nz - 1)
            .into_par_iter()
            .map(|k| {
                crossings(
                    &bits[k * plane..][..plane],
                    &bits[(k + 1) * plane..][..plane],
                )
            })
            .collect();
        RowBits {
            words,
            bits,
            ny,
            xy,
            z,
        }
    }

    /// The bits as marching cubes reads them.
    pub fn view(&self) -> Bits<'_> {
        Bits {
            words: self.words,
            ny: self.ny,
            mask: usize::MAX,
            bits: &self.bits,
        }
    }
}

/// Words per row of bits for rows of `nx` samples: one more than the samples need, so
/// 64-bit windows never run out.
pub(super) fn words_per_row(nx: usize) -> usize {
    nx.div_ceil(64) + 1
}

/// Rows of inside bits, plane `k` at slot `k & mask` (all of a volume's planes, or a ring of
/// the last few).
#[derive(Clone, Copy)]
pub(super) struct Bits<'a> {
    words: usize,
    ny: usize,
    mask: usize,
    bits: &'a [u64],
}

impl<'a> Bits<'a> {
    /// `bits` holding planes of `ny` rows of [`words_per_row`] words each.
    pub fn new(bits: &'a [u64], nx: usize, ny: usize, mask: usize) -> Bits<'a> {
        Bits {
            words: words_per_row(nx),
            ny,
            mask,
            bits,
        }
    }

    /// Bits of row `j` of plane `k`.
    #[inline(always)]
    pub fn row(&self, j: usize, k: usize) -> &'a [u64] {
        &self.bits[((k & self.mask) * self.ny + j) * self.words..][..self.words]
    }
}

/// Samples that differ between two rows (or planes) of bits.
fn crossings(a: &[u64], b: &[u64]) -> usize {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x ^ y).count_ones() as usize)
        .sum()
}

/// The `n` (≤ 64) lowest bits set.
#[inline(always)]
pub(super) fn low_bits(n: usize) -> u64 {
    if n >= 64 {
        u64::MAX
    } else {
        (1u64 << n) - 1
    }
}

/// 64 bits of `row` starting at bit `i` (`i` below the samples of the row).
#[inline(always)]
pub(super) fn window(row: &[u64], i: usize) -> u64 {
    let (q, s) = (i / 64, i % 64);
    // Shifting by 1 then by 63 - s gives 0 for s = 0 without a 64-bit shift.
    (row[q] >> s) | ((row[q + 1] << 1) << (63 - s))
}

/// Sets the inside bits of one row of samples.
#[inline(always)]
pub(super) fn fill_row(w: &mut [u64], row: &[f32], iso: f32) {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::wide_vectors() {
        // SAFETY: AVX2 was detected.
        return unsafe { fill_row_avx2(w, row, iso) };
    }
    for (w, chunk) in w.iter_mut().zip(row.chunks(64)) {
        *w = chunk
            .iter()
            .enumerate()
            .fold(0, |m, (t, &v)| m | ((v > iso) as u64) << t);
    }
}

/// [`fill_row`] with AVX2: one compare and mask per eight samples.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn fill_row_avx2(w: &mut [u64], row: &[f32], iso: f32) {
    use std::arch::x86_64::*;
    let vi = _mm256_set1_ps(iso);
    for (w, chunk) in w.iter_mut().zip(row.chunks(64)) {
        let mut m = 0u64;
        let whole = chunk.len() / 8 * 8;
        for b in (0..whole).step_by(8) {
            // SAFETY: b + 8 ≤ chunk.len().
            let v = unsafe { _mm256_loadu_ps(chunk.as_ptr().add(b)) };
            let gt = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(v, vi)) as u32 as u64;
            m |= gt << b;
        }
        for (t, &v) in chunk.iter().enumerate().skip(whole) {
            m |= ((v > iso) as u64) << t;
        }
        *w = m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_read_across_words() {
        let row = [0xF0F0_0000_0000_0001u64, 0x3, 0];
        assert_eq!(window(&row, 0), row[0]);
        assert_eq!(window(&row, 60) & 0xff, 0x3F);
        assert_eq!(window(&row, 64), 3);
        assert_eq!(low_bits(0), 0);
        assert_eq!(low_bits(64), u64::MAX);
    }
}
