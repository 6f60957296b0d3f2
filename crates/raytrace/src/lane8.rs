//! Eight `f32` lanes in one AVX register, for shading code that must give the scalar
//! code's bits: every operation is one IEEE instruction per lane (no fused multiply-add),
//! and the minimum, maximum and compare helpers spell out which operand wins on ties and
//! NaN so callers can match `f32::clamp`, `f32::max` and `if` tests exactly.
//!
//! Soundness: an [`F8`] can only be made with an [`Avx2`] token, and a token only exists
//! where the CPU has AVX2 and FMA, so the safe methods below never run an instruction the
//! CPU lacks.

use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};

/// Proof that this CPU runs AVX2 and FMA (see [`crate::simd::has_avx2`]).
#[derive(Clone, Copy, Debug)]
pub struct Avx2(());

impl Avx2 {
    /// The token, where the CPU has AVX2 + FMA and `FERROMOL_RT_NO_SIMD` is not set.
    #[inline]
    pub fn get() -> Option<Avx2> {
        crate::simd::has_avx2().then_some(Avx2(()))
    }
}

/// Eight `f32` lanes (or, from the compares, eight all-ones / all-zeros masks).
#[derive(Clone, Copy, Debug)]
pub struct F8(__m256);

impl F8 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(_: Avx2, x: f32) -> F8 {
        // SAFETY: the token proves AVX (module notes).
        F8(unsafe { _mm256_set1_ps(x) })
    }

    /// The lanes of `a`.
    #[inline(always)]
    pub fn load(_: Avx2, a: &[f32; 8]) -> F8 {
        // SAFETY: AVX (token); an unaligned load of exactly the eight floats of `a`.
        F8(unsafe { _mm256_loadu_ps(a.as_ptr()) })
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn arr(self) -> [f32; 8] {
        let mut a = [0.0f32; 8];
        // SAFETY: AVX (this value exists); an unaligned store of exactly eight floats.
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }

    /// `self` where `self > o`, else `o` (`maxps`): `o` on ties and when either is NaN.
    #[inline(always)]
    pub fn max_ps(self, o: F8) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_max_ps(self.0, o.0) })
    }

    /// `self` where `self < o`, else `o` (`minps`): `o` on ties and when either is NaN.
    #[inline(always)]
    pub fn min_ps(self, o: F8) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_min_ps(self.0, o.0) })
    }

    /// `f32::clamp(self, lo, hi)` lane by lane (`if x < lo { lo }`, then `if x > hi { hi }`;
    /// NaN stays NaN).
    #[inline(always)]
    pub fn clamp(self, lo: F8, hi: F8) -> F8 {
        hi.min_ps(lo.max_ps(self))
    }

    /// `f32::max(self, floor)` for a non-NaN `floor`, up to the sign of a zero result
    /// (which IEEE `maxNum` leaves open): NaN lanes give `floor`, as `maxNum` does.
    #[inline(always)]
    pub fn max_num(self, floor: F8) -> F8 {
        self.max_ps(floor)
    }

    /// Square root (correctly rounded, as `f32::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_sqrt_ps(self.0) })
    }

    /// Mask of the lanes where `self > o` (false for NaN).
    #[inline(always)]
    pub fn gt(self, o: F8) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0) })
    }

    /// Mask of the lanes where `self < o` (false for NaN).
    #[inline(always)]
    pub fn lt(self, o: F8) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0) })
    }

    /// Mask of the lanes where `!(self <= o)` (true for NaN).
    #[inline(always)]
    pub fn not_le(self, o: F8) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_cmp_ps::<_CMP_NLE_UQ>(self.0, o.0) })
    }

    /// `a` in the lanes where the mask `self` is set, else `b`.
    #[inline(always)]
    pub fn select(self, a: F8, b: F8) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_blendv_ps(b.0, a.0, self.0) })
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for F8 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: F8) -> F8 {
                // SAFETY: AVX (these values exist).
                F8(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}

binop!(Add, add, _mm256_add_ps);
binop!(Sub, sub, _mm256_sub_ps);
binop!(Mul, mul, _mm256_mul_ps);
binop!(Div, div, _mm256_div_ps);
binop!(BitAnd, bitand, _mm256_and_ps);
binop!(BitOr, bitor, _mm256_or_ps);

impl Neg for F8 {
    type Output = F8;
    /// The sign bit flipped, as scalar `-x`.
    #[inline(always)]
    fn neg(self) -> F8 {
        // SAFETY: AVX (this value exists).
        F8(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
    }
}

/// Eight 3-vectors, one register per component, with [`crate::vec3::V3`]'s arithmetic in
/// the same operation order.
#[derive(Clone, Copy, Debug)]
pub struct V8 {
    /// x lanes.
    pub x: F8,
    /// y lanes.
    pub y: F8,
    /// z lanes.
    pub z: F8,
}

impl V8 {
    /// All lanes `v`.
    #[inline(always)]
    pub fn splat(t: Avx2, v: crate::vec3::V3) -> V8 {
        V8 {
            x: F8::splat(t, v.x),
            y: F8::splat(t, v.y),
            z: F8::splat(t, v.z),
        }
    }

    /// As `V3::dot`: `(x·x' + y·y') + z·z'`.
    #[inline(always)]
    pub fn dot(self, o: V8) -> F8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// As `V3::normalize`: times `1 / length` where the length exceeds `1e-30`.
    #[inline(always)]
    pub fn normalize(self, t: Avx2) -> V8 {
        let l = self.dot(self).sqrt();
        let inv = F8::splat(t, 1.0) / l;
        let big = l.gt(F8::splat(t, 1e-30));
        let s = self * inv;
        V8 {
            x: big.select(s.x, self.x),
            y: big.select(s.y, self.y),
            z: big.select(s.z, self.z),
        }
    }

    /// Component-wise product.
    #[inline(always)]
    pub fn hadamard(self, o: V8) -> V8 {
        V8 {
            x: self.x * o.x,
            y: self.y * o.y,
            z: self.z * o.z,
        }
    }

    /// As `V3::lerp`: `a + (b − a) · t`.
    #[inline(always)]
    pub fn lerp(self, b: V8, t: F8) -> V8 {
        self + (b - self) * t
    }

    /// `a` in the lanes where `mask` is set, else `b`.
    #[inline(always)]
    pub fn select(mask: F8, a: V8, b: V8) -> V8 {
        V8 {
            x: mask.select(a.x, b.x),
            y: mask.select(a.y, b.y),
            z: mask.select(a.z, b.z),
        }
    }
}

impl Add for V8 {
    type Output = V8;
    #[inline(always)]
    fn add(self, o: V8) -> V8 {
        V8 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl Sub for V8 {
    type Output = V8;
    #[inline(always)]
    fn sub(self, o: V8) -> V8 {
        V8 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

impl Mul<F8> for V8 {
    type Output = V8;
    #[inline(always)]
    fn mul(self, s: F8) -> V8 {
        V8 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

impl Neg for V8 {
    type Output = V8;
    #[inline(always)]
    fn neg(self) -> V8 {
        V8 {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}
