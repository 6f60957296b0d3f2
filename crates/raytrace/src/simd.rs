//! The two hot kernels, eight lanes at a time: a ray against the eight child boxes of a
//! wide node, and a ray against up to eight spheres stored lane-wise. Each comes as AVX2
//! (`std::arch`, for callers compiled with AVX2 + FMA after a runtime check) and as a
//! portable scalar loop with the same results.

use crate::vec3::V3;
use crate::wide::{RayBox, WideNode, WIDTH};

/// Whether this CPU runs the AVX2 + FMA kernels (checked once, then a relaxed load).
#[inline]
pub fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::sync::atomic::{AtomicU8, Ordering};
        static STATE: AtomicU8 = AtomicU8::new(0);
        match STATE.load(Ordering::Relaxed) {
            1 => true,
            2 => false,
            _ => {
                let yes = std::env::var_os("FERROMOL_RT_NO_SIMD").is_none()
                    && is_x86_feature_detected!("avx2")
                    && is_x86_feature_detected!("fma");
                STATE.store(if yes { 1 } else { 2 }, Ordering::Relaxed);
                yes
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Spheres stored lane-wise (centre x, y, z, radius), each array padded with [`WIDTH`]
/// zero-radius entries so an eight-lane load from any sphere stays in bounds.
#[derive(Clone, Debug, Default)]
pub struct SphereLanes {
    /// Centre x.
    pub x: Vec<f32>,
    /// Centre y.
    pub y: Vec<f32>,
    /// Centre z.
    pub z: Vec<f32>,
    /// Radius.
    pub r: Vec<f32>,
}

impl SphereLanes {
    /// Lane-wise copy of packed centre + radius data.
    pub fn new(data: &[[f32; 4]]) -> SphereLanes {
        let col = |k: usize| {
            let mut v: Vec<f32> = Vec::with_capacity(data.len() + WIDTH);
            v.extend(data.iter().map(|s| s[k]));
            v.resize(data.len() + WIDTH, 0.0);
            v
        };
        SphereLanes {
            x: col(0),
            y: col(1),
            z: col(2),
            r: col(3),
        }
    }

    /// Number of spheres (padding excluded).
    pub fn len(&self) -> usize {
        self.x.len().saturating_sub(WIDTH)
    }

    /// Whether there are no spheres.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Centre and radius of sphere `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> (V3, f32) {
        (crate::vec3::v3(self.x[i], self.y[i], self.z[i]), self.r[i])
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.x.len() * 16
    }
}

/// Bit mask of the child boxes hit within `[tmin, tmax]`, with entry distances in `dist`.
#[inline(always)]
pub fn node_hits_scalar(
    n: &WideNode,
    r: &RayBox,
    tmin: f32,
    tmax: f32,
    dist: &mut [f32; WIDTH],
) -> u32 {
    let [nx, ny, nz] = r.near;
    let mut mask = 0;
    for (i, di) in dist.iter_mut().enumerate() {
        let slab =
            |near: usize, inv: f32, oi: f32| (n.b[near][i] * inv - oi, n.b[near ^ 1][i] * inv - oi);
        let (x0, x1) = slab(nx, r.inv.x, r.oi.x);
        let (y0, y1) = slab(ny, r.inv.y, r.oi.y);
        let (z0, z1) = slab(nz, r.inv.z, r.oi.z);
        let t0 = x0.max(y0).max(z0.max(tmin));
        let t1 = x1.min(y1).min(z1.min(tmax));
        *di = t0;
        mask |= u32::from(t0 <= t1) << i;
    }
    mask
}

/// [`node_hits_scalar`] with AVX2; only for code compiled with AVX2 and FMA enabled.
#[inline(always)]
pub fn node_hits_avx2(
    n: &WideNode,
    r: &RayBox,
    tmin: f32,
    tmax: f32,
    dist: &mut [f32; WIDTH],
) -> u32 {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the caller runs with AVX2 + FMA (checked by `has_avx2`); the node is 64-byte
    // aligned and each row holds eight floats.
    unsafe {
        use std::arch::x86_64::*;
        let [nx, ny, nz] = r.near;
        let b = n.b.as_ptr() as *const f32;
        // A plain function, not a closure: closures do not inherit AVX2, and the intrinsics
        // in them would become calls.
        #[inline(always)]
        unsafe fn slab(b: *const f32, near: usize, inv: f32, oi: f32) -> (__m256, __m256) {
            let (i, o) = (_mm256_set1_ps(inv), _mm256_set1_ps(oi));
            (
                _mm256_fmsub_ps(_mm256_load_ps(b.add(near * WIDTH)), i, o),
                _mm256_fmsub_ps(_mm256_load_ps(b.add((near ^ 1) * WIDTH)), i, o),
            )
        }
        let (x0, x1) = slab(b, nx, r.inv.x, r.oi.x);
        let (y0, y1) = slab(b, ny, r.inv.y, r.oi.y);
        let (z0, z1) = slab(b, nz, r.inv.z, r.oi.z);
        let t0 = _mm256_max_ps(
            _mm256_max_ps(x0, y0),
            _mm256_max_ps(z0, _mm256_set1_ps(tmin)),
        );
        let t1 = _mm256_min_ps(
            _mm256_min_ps(x1, y1),
            _mm256_min_ps(z1, _mm256_set1_ps(tmax)),
        );
        _mm256_storeu_ps(dist.as_mut_ptr(), t0);
        _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(t0, t1)) as u32
    }
    #[cfg(not(target_arch = "x86_64"))]
    node_hits_scalar(n, r, tmin, tmax, dist)
}

/// Nearest sphere among `first..first + count` (at most eight) hit in `(tmin, tmax)` by the
/// unit ray `o + t d`: `(t, index)`. Nearest root only, like [`crate::geom::sphere_t`].
#[inline(always)]
pub fn spheres_nearest_scalar(
    s: &SphereLanes,
    o: V3,
    d: V3,
    first: usize,
    count: usize,
    tmin: f32,
    tmax: f32,
) -> Option<(f32, usize)> {
    let mut best = None;
    let mut tmax = tmax;
    for i in first..first + count {
        let (c, rad) = s.get(i);
        let ray = crate::geom::LocalRay { o, d };
        if let Some(t) = crate::geom::sphere_t(&ray, c, rad, tmin, tmax) {
            tmax = t;
            best = Some((t, i));
        }
    }
    best
}

/// Lanes (bit `i` for sphere `first + i`) of the spheres hit in `(tmin, tmax)`, and their
/// distances, with AVX2; only for code compiled with AVX2 and FMA enabled.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn sphere_lanes_avx2(
    s: &SphereLanes,
    o: V3,
    d: V3,
    first: usize,
    count: usize,
    tmin: f32,
    tmax: f32,
) -> (u32, std::arch::x86_64::__m256) {
    // SAFETY: the caller runs with AVX2 + FMA; the arrays are padded by eight entries past
    // the last sphere, so the unaligned loads stay in bounds for any `first < len`.
    unsafe {
        use std::arch::x86_64::*;
        debug_assert!(first + WIDTH <= s.x.len());
        // A plain function, not a closure: closures do not inherit AVX2, and the intrinsics
        // in them would become calls.
        #[inline(always)]
        unsafe fn ld(v: &[f32], first: usize) -> __m256 {
            _mm256_loadu_ps(v.as_ptr().add(first))
        }
        let sph = [
            ld(&s.x, first),
            ld(&s.y, first),
            ld(&s.z, first),
            ld(&s.r, first),
        ];
        let (b, h) = sphere_b_h(sph, o, d);
        let t = _mm256_sub_ps(
            _mm256_sub_ps(_mm256_setzero_ps(), b),
            _mm256_sqrt_ps(_mm256_max_ps(h, _mm256_setzero_ps())),
        );
        let ok = _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GE_OQ>(h, _mm256_setzero_ps()),
            _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_GT_OQ>(t, _mm256_set1_ps(tmin)),
                _mm256_cmp_ps::<_CMP_LT_OQ>(t, _mm256_set1_ps(tmax)),
            ),
        );
        let lanes = (1u32 << count) - 1;
        (_mm256_movemask_ps(ok) as u32 & lanes, t)
    }
}

/// [`spheres_nearest_scalar`] with AVX2; only for code compiled with AVX2 and FMA enabled.
#[inline(always)]
pub fn spheres_nearest_avx2(
    s: &SphereLanes,
    o: V3,
    d: V3,
    first: usize,
    count: usize,
    tmin: f32,
    tmax: f32,
) -> Option<(f32, usize)> {
    #[cfg(target_arch = "x86_64")]
    {
        let (mut m, t) = sphere_lanes_avx2(s, o, d, first, count, tmin, tmax);
        if m == 0 {
            return None;
        }
        let mut ts = [0.0f32; WIDTH];
        // SAFETY: an eight-float store into an eight-float array.
        unsafe { std::arch::x86_64::_mm256_storeu_ps(ts.as_mut_ptr(), t) };
        let mut best = (f32::INFINITY, 0);
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            if ts[i] < best.0 {
                best = (ts[i], first + i);
            }
        }
        Some(best)
    }
    #[cfg(not(target_arch = "x86_64"))]
    spheres_nearest_scalar(s, o, d, first, count, tmin, tmax)
}

/// Whether any sphere among `first..first + count` is hit in `(tmin, tmax)`, with AVX2 when
/// `AVX` (only for code compiled with AVX2 and FMA enabled).
#[inline(always)]
pub fn spheres_any<const AVX: bool>(
    s: &SphereLanes,
    o: V3,
    d: V3,
    first: usize,
    count: usize,
    tmin: f32,
    tmax: f32,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: the caller runs with AVX2 + FMA; the arrays are padded by eight entries
        // past the last sphere, so the unaligned loads stay in bounds for any `first < len`.
        unsafe {
            use std::arch::x86_64::*;
            debug_assert!(first + WIDTH <= s.x.len());
            let p = |v: &[f32]| v.as_ptr().add(first);
            let (cx, cy, cz, r) = (
                _mm256_loadu_ps(p(&s.x)),
                _mm256_loadu_ps(p(&s.y)),
                _mm256_loadu_ps(p(&s.z)),
                _mm256_loadu_ps(p(&s.r)),
            );
            let ok = any_lanes_avx2([cx, cy, cz, r], o, d, tmin, tmax);
            return _mm256_movemask_ps(ok) as u32 & ((1u32 << count) - 1) != 0;
        }
    }
    spheres_nearest_scalar(s, o, d, first, count, tmin, tmax).is_some()
}

/// `b = (o − c) · d` and `h = r² − |(o − c) − b d|²` of the unit ray `o + t d` against eight
/// spheres (centre x, y, z and radius rows): a sphere is met where `h ≥ 0`, at `t = −b ± √h`.
/// Only for code compiled with AVX2 + FMA.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn sphere_b_h(
    sph: [std::arch::x86_64::__m256; 4],
    o: V3,
    d: V3,
) -> (std::arch::x86_64::__m256, std::arch::x86_64::__m256) {
    use std::arch::x86_64::*;
    let [cx, cy, cz, rad] = sph;
    let ocx = _mm256_sub_ps(_mm256_set1_ps(o.x), cx);
    let ocy = _mm256_sub_ps(_mm256_set1_ps(o.y), cy);
    let ocz = _mm256_sub_ps(_mm256_set1_ps(o.z), cz);
    let (dx, dy, dz) = (
        _mm256_set1_ps(d.x),
        _mm256_set1_ps(d.y),
        _mm256_set1_ps(d.z),
    );
    let b = _mm256_fmadd_ps(ocz, dz, _mm256_fmadd_ps(ocy, dy, _mm256_mul_ps(ocx, dx)));
    // |oc − b d|²: the centre's squared distance from the line, accurate far away.
    let qx = _mm256_fnmadd_ps(dx, b, ocx);
    let qy = _mm256_fnmadd_ps(dy, b, ocy);
    let qz = _mm256_fnmadd_ps(dz, b, ocz);
    let q2 = _mm256_fmadd_ps(qz, qz, _mm256_fmadd_ps(qy, qy, _mm256_mul_ps(qx, qx)));
    (b, _mm256_fmsub_ps(rad, rad, q2))
}

/// Lanes of the spheres (centre x, y, z and radius rows) whose nearest root along the unit
/// ray `o + t d` lies in `(tmin, tmax)`, without the square root: `−b − √h > tmin` is
/// `u = −b − tmin > 0 ∧ u² > h`, and `−b − √h < tmax` is `w = −b − tmax < 0 ∨ w² < h`
/// (any-hit tests only need the sign, and the square root is the kernel's slowest step).
/// Only for code compiled with AVX2 + FMA.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn any_lanes_avx2(
    sph: [std::arch::x86_64::__m256; 4],
    o: V3,
    d: V3,
    tmin: f32,
    tmax: f32,
) -> std::arch::x86_64::__m256 {
    use std::arch::x86_64::*;
    let (b, h) = sphere_b_h(sph, o, d);
    let zero = _mm256_setzero_ps();
    let nb = _mm256_sub_ps(zero, b);
    let u = _mm256_sub_ps(nb, _mm256_set1_ps(tmin));
    let w = _mm256_sub_ps(nb, _mm256_set1_ps(tmax));
    let above = _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GT_OQ>(u, zero),
        _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_mul_ps(u, u), h),
    );
    let below = _mm256_or_ps(
        _mm256_cmp_ps::<_CMP_LT_OQ>(w, zero),
        _mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_mul_ps(w, w), h),
    );
    _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GE_OQ>(h, zero),
        _mm256_and_ps(above, below),
    )
}

/// Defines `fn $name(&self, args) -> ret` that runs `self.$imp::<true>(args)` compiled with
/// AVX2 + FMA (through the `unsafe fn $avx`) when the CPU has them, else
/// `self.$imp::<false>(args)`; `$imp` must be `#[inline(always)]` so the whole traversal
/// lands in the AVX2 function.
macro_rules! avx2_dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident / $avx:ident / $imp:ident
        (&self $(, $arg:ident : $ty:ty)*) -> $ret:ty) => {
        $(#[$m])*
        #[inline]
        $vis fn $name(&self $(, $arg: $ty)*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if $crate::simd::has_avx2() {
                // SAFETY: the CPU has AVX2 and FMA.
                return unsafe { self.$avx($($arg),*) };
            }
            self.$imp::<false>($($arg),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx(&self $(, $arg: $ty)*) -> $ret {
            self.$imp::<true>($($arg),*)
        }
    };
}
pub(crate) use avx2_dispatch;
