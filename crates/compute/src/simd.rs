//! Runtime selection of wider vector code for the hot geometry loops.
//!
//! The workspace builds for the baseline x86-64 target (SSE2). The kernels are written as plain,
//! auto-vectorisable loops; [`dispatch`] runs such a loop body compiled a second time for
//! AVX2 + FMA when the CPU has them. Rust never contracts `a * b + c` into an FMA by itself and
//! the loops hold no floating-point reductions that the compiler could reorder, so both builds
//! give bit-identical results (tested in `tests/simd.rs`).

use std::sync::atomic::{AtomicU8, Ordering};

/// 0: not yet probed, 1: scalar (baseline) code, 2: AVX2 code.
static LEVEL: AtomicU8 = AtomicU8::new(0);

/// Forces the baseline code path (`false`) or restores runtime detection (`true`); for tests
/// and benchmarks comparing the two.
#[doc(hidden)]
pub fn set_wide_vectors(enabled: bool) {
    LEVEL.store(if enabled { 0 } else { 1 }, Ordering::Relaxed);
}

/// Whether [`dispatch`] currently runs the AVX2 build.
#[doc(hidden)]
pub fn wide_vectors() -> bool {
    level() == 2
}

#[inline]
fn level() -> u8 {
    match LEVEL.load(Ordering::Relaxed) {
        0 => {
            let l = detect();
            LEVEL.store(l, Ordering::Relaxed);
            l
        }
        l => l,
    }
}

fn detect() -> u8 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return 2;
        }
    }
    1
}

/// Runs `f`, compiled for AVX2 + FMA when the CPU supports them (the closure and what it
/// inlines are code-generated inside the wider function).
#[inline(always)]
pub(crate) fn dispatch<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if level() == 2 {
            // SAFETY: `level() == 2` only after AVX2 and FMA were detected on this CPU.
            return unsafe { avx2(f) };
        }
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// Spheres tested at once by [`Balls::find`] (eight f32 lanes of AVX2).
pub(crate) const BLOCK: usize = 8;

/// The bit of sphere `skip` in the hit mask of the block starting at `b` (0 when outside it).
#[inline(always)]
fn skip_bit(skip: usize, b: usize) -> u32 {
    match skip.wrapping_sub(b) {
        d if d < BLOCK => 1 << d,
        _ => 0,
    }
}

/// Sphere centres and squared radii in columns, to test one point against many at once.
#[derive(Debug, Default, Clone)]
pub(crate) struct Balls {
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    pub z: Vec<f32>,
    pub r2: Vec<f32>,
}

impl Balls {
    /// Number of spheres, padding included.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Adds the sphere of centre `c` and squared radius `r2`.
    #[inline]
    pub fn push(&mut self, c: [f32; 3], r2: f32) {
        self.x.push(c[0]);
        self.y.push(c[1]);
        self.z.push(c[2]);
        self.r2.push(r2);
    }

    /// Pads with spheres that contain no point (at infinity, radius 0) to a multiple of
    /// [`BLOCK`].
    pub fn pad(&mut self) {
        while !self.x.len().is_multiple_of(BLOCK) {
            self.push([f32::INFINITY; 3], 0.0);
        }
    }

    /// Whether sphere `o` contains `p` strictly (squared distance below its squared radius).
    #[inline(always)]
    pub fn inside(&self, o: usize, p: [f32; 3]) -> bool {
        let (dx, dy, dz) = (p[0] - self.x[o], p[1] - self.y[o], p[2] - self.z[o]);
        dx * dx + dy * dy + dz * dz < self.r2[o]
    }

    /// The first sphere of `range` (in order), other than sphere `skip`, that contains `p`;
    /// `range.start` must be a multiple of [`BLOCK`].
    #[inline(always)]
    pub fn find(&self, range: std::ops::Range<usize>, p: [f32; 3], skip: usize) -> Option<usize> {
        #[cfg(target_arch = "x86_64")]
        if wide_vectors() {
            // SAFETY: AVX2 was detected on this CPU.
            return unsafe { self.find_avx2(range, p, skip) };
        }
        let mut b = range.start;
        while b < range.end {
            let e = (b + BLOCK).min(range.end);
            // Whole blocks without an early exit, so the compiler may vectorise them.
            let mut hit = 0u32;
            for o in b..e {
                hit |= (self.inside(o, p) as u32) << (o - b);
            }
            hit &= !skip_bit(skip, b);
            if hit != 0 {
                return Some(b + hit.trailing_zeros() as usize);
            }
            b = e;
        }
        None
    }

    /// [`Balls::find`] with AVX2: the same arithmetic in the same order, eight spheres at a
    /// time; a tail shorter than eight goes scalar.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn find_avx2(
        &self,
        range: std::ops::Range<usize>,
        p: [f32; 3],
        skip: usize,
    ) -> Option<usize> {
        use std::arch::x86_64::*;
        let n = self.x.len();
        assert!(range.end <= n && self.y.len() == n && self.z.len() == n && self.r2.len() == n);
        let (px, py, pz) = (
            _mm256_set1_ps(p[0]),
            _mm256_set1_ps(p[1]),
            _mm256_set1_ps(p[2]),
        );
        let mut b = range.start;
        while b < range.end {
            let mut hit = if b + BLOCK <= range.end {
                // SAFETY: b + 8 ≤ range.end ≤ every column's length (asserted above).
                unsafe {
                    let dx = _mm256_sub_ps(px, _mm256_loadu_ps(self.x.as_ptr().add(b)));
                    let dy = _mm256_sub_ps(py, _mm256_loadu_ps(self.y.as_ptr().add(b)));
                    let dz = _mm256_sub_ps(pz, _mm256_loadu_ps(self.z.as_ptr().add(b)));
                    let d2 = _mm256_add_ps(
                        _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)),
                        _mm256_mul_ps(dz, dz),
                    );
                    let r2 = _mm256_loadu_ps(self.r2.as_ptr().add(b));
                    _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(d2, r2)) as u32
                }
            } else {
                (b..range.end).fold(0u32, |h, o| h | ((self.inside(o, p) as u32) << (o - b)))
            };
            hit &= !skip_bit(skip, b);
            if hit != 0 {
                return Some(b + hit.trailing_zeros() as usize);
            }
            b += BLOCK;
        }
        None
    }
}
