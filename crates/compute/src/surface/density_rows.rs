//! The density's inner kernels: one atom's contribution added to a row of voxels (baseline and
//! AVX2), and a plane's statistics.

/// Vector width the density rows are padded to (eight f32 lanes of AVX2).
pub(super) const LANES: usize = 8;

/// Adds one atom's contribution to a row of voxels: `eyz · ex[i]` where `dyz2 + dx2[i]` is
/// within the cutoff `cut`, keeping per voxel the largest contribution and its atom.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn add_row<const WIDE: bool>(
    d: &mut [f32],
    best: &mut [f32],
    ids: &mut [u32],
    ex: &[f32],
    dx2: &[f32],
    dyz2: f32,
    cut: f32,
    eyz: f32,
    atom: u32,
) {
    // Branch-free and in fixed-width chunks so the row vectorises; overlapping atoms make
    // the comparisons unpredictable for a branch.
    #[inline(always)]
    fn lane(d: &mut f32, b: &mut f32, id: &mut u32, e: f32, q: f32, k: (f32, f32, f32, u32)) {
        let (dyz2, cut, eyz, atom) = k;
        // Mol*'s spherical cutoff d ≤ 2r, as a mask.
        let v = if dyz2 + q <= cut { eyz * e } else { 0.0 };
        *d += v;
        let take = v > *b;
        *b = if take { v } else { *b };
        *id = if take { atom } else { *id };
    }
    #[cfg(target_arch = "x86_64")]
    if WIDE {
        // SAFETY: `WIDE` only from code run after AVX2 was detected; all slices are checked
        // to hold `d.len()` values.
        unsafe { add_row_avx2(d, best, ids, ex, dx2, dyz2, cut, eyz, atom) };
        return;
    }
    let k = (dyz2, cut, eyz, atom);
    let n = d.len();
    let (best, ids, ex, dx2) = (&mut best[..n], &mut ids[..n], &ex[..n], &dx2[..n]);
    let mut dc = d.chunks_exact_mut(LANES);
    let mut bc = best.chunks_exact_mut(LANES);
    let mut ic = ids.chunks_exact_mut(LANES);
    let mut ec = ex.chunks_exact(LANES);
    let mut qc = dx2.chunks_exact(LANES);
    for ((((d, b), id), e), q) in (&mut dc)
        .zip(&mut bc)
        .zip(&mut ic)
        .zip(&mut ec)
        .zip(&mut qc)
    {
        for t in 0..LANES {
            lane(&mut d[t], &mut b[t], &mut id[t], e[t], q[t], k);
        }
    }
    let rest = dc
        .into_remainder()
        .iter_mut()
        .zip(bc.into_remainder())
        .zip(ic.into_remainder());
    for (((d, b), id), (&e, &q)) in rest.zip(ec.remainder().iter().zip(qc.remainder())) {
        lane(d, b, id, e, q, k);
    }
}

/// [`add_row`] with AVX2 intrinsics, eight voxels at a time (the same operations and
/// comparisons, so bit-identical results); the tail of a row shorter than eight goes scalar.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx2")]
unsafe fn add_row_avx2(
    d: &mut [f32],
    best: &mut [f32],
    ids: &mut [u32],
    ex: &[f32],
    dx2: &[f32],
    dyz2: f32,
    cut: f32,
    eyz: f32,
    atom: u32,
) {
    use std::arch::x86_64::*;
    let n = d.len();
    assert!(best.len() >= n && ids.len() >= n && ex.len() >= n && dx2.len() >= n);
    let (vdyz2, vcut, veyz) = (
        _mm256_set1_ps(dyz2),
        _mm256_set1_ps(cut),
        _mm256_set1_ps(eyz),
    );
    let vatom = _mm256_set1_epi32(atom as i32);
    let mut i = 0;
    while i + LANES <= n {
        // SAFETY: i + 8 ≤ n ≤ every slice's length (asserted above).
        unsafe {
            let q = _mm256_loadu_ps(dx2.as_ptr().add(i));
            let e = _mm256_loadu_ps(ex.as_ptr().add(i));
            let inside = _mm256_cmp_ps::<_CMP_LE_OQ>(_mm256_add_ps(vdyz2, q), vcut);
            let v = _mm256_and_ps(inside, _mm256_mul_ps(veyz, e));
            let pd = d.as_mut_ptr().add(i);
            _mm256_storeu_ps(pd, _mm256_add_ps(_mm256_loadu_ps(pd), v));
            let pb = best.as_mut_ptr().add(i);
            let b = _mm256_loadu_ps(pb);
            let take = _mm256_cmp_ps::<_CMP_GT_OQ>(v, b);
            // Written without a blend of the loaded value: LLVM turns "store(blend(load p))"
            // into a masked store, which is microcoded and slow on AMD cores. `max` is the
            // same choice (`v > b ? v : b`, neither is NaN), and the id moves by
            // `(atom - id) & take`.
            _mm256_storeu_ps(pb, _mm256_max_ps(v, b));
            let pi = ids.as_mut_ptr().add(i) as *mut __m256i;
            let id = _mm256_loadu_si256(pi);
            let step = _mm256_and_si256(_mm256_sub_epi32(vatom, id), _mm256_castps_si256(take));
            _mm256_storeu_si256(pi, _mm256_add_epi32(id, step));
        }
        i += LANES;
    }
    for t in i..n {
        let v = if dyz2 + dx2[t] <= cut {
            eyz * ex[t]
        } else {
            0.0
        };
        d[t] += v;
        if v > best[t] {
            best[t] = v;
            ids[t] = atom;
        }
    }
}

/// (min, max, sum, sum of squares) of a slab, in eight lanes so it vectorises; partial sums
/// are flushed to f64 every few thousand values to keep f32 rounding small.
#[inline(always)]
pub(super) fn slab_stats(v: &[f32]) -> (f32, f32, f64, f64) {
    let (mut lo, mut hi, mut sum, mut sq) = (f32::INFINITY, f32::NEG_INFINITY, 0.0f64, 0.0f64);
    for block in v.chunks(4096) {
        let (mut l, mut h, mut s, mut q) = (
            [f32::INFINITY; 8],
            [f32::NEG_INFINITY; 8],
            [0.0f32; 8],
            [0.0f32; 8],
        );
        let mut it = block.chunks_exact(8);
        for c in &mut it {
            for k in 0..8 {
                // Comparisons rather than `f32::min`, whose NaN rule keeps it scalar.
                l[k] = if c[k] < l[k] { c[k] } else { l[k] };
                h[k] = if c[k] > h[k] { c[k] } else { h[k] };
                s[k] += c[k];
                q[k] += c[k] * c[k];
            }
        }
        for &x in it.remainder() {
            l[0] = l[0].min(x);
            h[0] = h[0].max(x);
            s[0] += x;
            q[0] += x * x;
        }
        for k in 0..8 {
            lo = lo.min(l[k]);
            hi = hi.max(h[k]);
            sum += s[k] as f64;
            sq += q[k] as f64;
        }
    }
    (lo, hi, sum, sq)
}
