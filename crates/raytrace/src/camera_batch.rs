//! Primary rays of a packet, eight at a time: the per-ray set-up ([`CameraRays::ray`] and
//! [`crate::wide::RayBox::new`], a square root and four divisions each) was a latency chain that cost as
//! much as tracing the ray through the BVH. The AVX2 path runs the scalar formulas' exact
//! operations in their order on eight lanes (IEEE division and square root round the same
//! in both), so every ray is bit for bit the one [`CameraRays::ray`] makes.

use crate::packet_hit::Rays;
use crate::tracer::CameraRays;
use crate::vec3::V3;

/// Lanes of one AVX2 batch.
const LANES: usize = 8;

impl CameraRays {
    /// Pushes the rays through window positions `(fx[j], fy[j])` onto `rays`, each with
    /// interval `(0, far)`: the same slots as `rays.push(o, d, 0.0, far)` for
    /// `(o, d, far) = self.ray(fx[j], fy[j])`.
    pub fn push_rays(&self, fx: &[f32], fy: &[f32], rays: &mut Rays) {
        assert_eq!(fx.len(), fy.len(), "one y per x");
        #[cfg(target_arch = "x86_64")]
        if crate::simd::has_avx2() {
            for (cx, cy) in fx.chunks(LANES).zip(fy.chunks(LANES)) {
                // SAFETY: the CPU has AVX2 (`has_avx2`).
                unsafe { self.push_avx2(cx, cy, rays) };
            }
            return;
        }
        for (&x, &y) in fx.iter().zip(fy) {
            let (o, d, far) = self.ray(x, y);
            rays.push(o, d, 0.0, far);
        }
    }

    /// [`CameraRays::push_rays`] for at most [`LANES`] positions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn push_avx2(&self, fx: &[f32], fy: &[f32], rays: &mut Rays) {
        use std::arch::x86_64::*;
        let m = fx.len().min(LANES);
        let (mut xs, mut ys) = ([0.5f32; LANES], [0.5f32; LANES]);
        xs[..m].copy_from_slice(&fx[..m]);
        ys[..m].copy_from_slice(&fy[..m]);
        let set = _mm256_set1_ps;
        // SAFETY (all loads and stores): fixed-size local arrays of eight lanes.
        let (fxv, fyv) = unsafe { (_mm256_loadu_ps(xs.as_ptr()), _mm256_loadu_ps(ys.as_ptr())) };
        let (one, two) = (set(1.0), set(2.0));
        // `fx / w * 2 - 1` and `1 - fy / h * 2`.
        let nx = _mm256_sub_ps(
            _mm256_mul_ps(_mm256_div_ps(fxv, set(self.size.0 as f32)), two),
            one,
        );
        let ny = _mm256_sub_ps(
            one,
            _mm256_mul_ps(_mm256_div_ps(fyv, set(self.size.1 as f32)), two),
        );
        let comp = |v: V3, c: usize| [v.x, v.y, v.z][c];
        // `o + dx · nx + dy · ny` on the near (0) and far (1) plane, per component.
        let at = |k: usize, c: usize| {
            let [o, dx, dy] = self.planes[k];
            _mm256_add_ps(
                _mm256_add_ps(set(comp(o, c)), _mm256_mul_ps(set(comp(dx, c)), nx)),
                _mm256_mul_ps(set(comp(dy, c)), ny),
            )
        };
        let a = [at(0, 0), at(0, 1), at(0, 2)];
        let d = [
            _mm256_sub_ps(at(1, 0), a[0]),
            _mm256_sub_ps(at(1, 1), a[1]),
            _mm256_sub_ps(at(1, 2), a[2]),
        ];
        let dot = _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(d[0], d[0]), _mm256_mul_ps(d[1], d[1])),
            _mm256_mul_ps(d[2], d[2]),
        );
        let far = _mm256_sqrt_ps(dot);
        let inv_far = _mm256_div_ps(one, far);
        let sign = set(-0.0);
        let (mut inv, mut oi, mut dir) = ([one; 3], [one; 3], [one; 3]);
        for c in 0..3 {
            dir[c] = _mm256_mul_ps(d[c], inv_far);
            // `RayBox::new`: `1 / d`, or ±1e30 (the sign of `d`) for |d| < 1e-30.
            let tiny = _mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_andnot_ps(sign, dir[c]), set(1e-30));
            let big = _mm256_or_ps(set(1e30), _mm256_and_ps(sign, dir[c]));
            inv[c] = _mm256_blendv_ps(_mm256_div_ps(one, dir[c]), big, tiny);
            oi[c] = _mm256_mul_ps(a[c], inv[c]);
        }
        // Each ray's first eight box floats (`o`, `inv`, `oi.x`, `oi.y`) as one row: an 8 × 8
        // transposition in registers instead of 64 single-float moves through memory.
        let head = transpose8([a[0], a[1], a[2], inv[0], inv[1], inv[2], oi[0], oi[1]]);
        let mut rows = [[0.0f32; LANES]; LANES];
        let mut tail = [[0.0f32; LANES]; 5];
        unsafe {
            for (row, v) in rows.iter_mut().zip(head) {
                _mm256_storeu_ps(row.as_mut_ptr(), v);
            }
            for (row, v) in tail.iter_mut().zip([oi[2], dir[0], dir[1], dir[2], far]) {
                _mm256_storeu_ps(row.as_mut_ptr(), v);
            }
        }
        rays.push_lanes(&rows[..m], &tail, 0.0);
    }
}

/// The 8 × 8 transposition of `r` (row `j` of the result: lane `j` of every input).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn transpose8(r: [std::arch::x86_64::__m256; 8]) -> [std::arch::x86_64::__m256; 8] {
    use std::arch::x86_64::*;
    let lo = |a, b| _mm256_unpacklo_ps(a, b);
    let hi = |a, b| _mm256_unpackhi_ps(a, b);
    let t = [
        lo(r[0], r[1]),
        hi(r[0], r[1]),
        lo(r[2], r[3]),
        hi(r[2], r[3]),
        lo(r[4], r[5]),
        hi(r[4], r[5]),
        lo(r[6], r[7]),
        hi(r[6], r[7]),
    ];
    // Per 128-bit half: columns 0/4, 1/5, 2/6, 3/7 of rows 0–3 (`s[0..4]`) and 4–7.
    let s = [
        _mm256_shuffle_ps::<0x44>(t[0], t[2]),
        _mm256_shuffle_ps::<0xEE>(t[0], t[2]),
        _mm256_shuffle_ps::<0x44>(t[1], t[3]),
        _mm256_shuffle_ps::<0xEE>(t[1], t[3]),
        _mm256_shuffle_ps::<0x44>(t[4], t[6]),
        _mm256_shuffle_ps::<0xEE>(t[4], t[6]),
        _mm256_shuffle_ps::<0x44>(t[5], t[7]),
        _mm256_shuffle_ps::<0xEE>(t[5], t[7]),
    ];
    std::array::from_fn(|j| {
        let (k, upper) = (j % 4, j >= 4);
        if upper {
            _mm256_permute2f128_ps::<0x31>(s[k], s[k + 4])
        } else {
            _mm256_permute2f128_ps::<0x20>(s[k], s[k + 4])
        }
    })
}

#[cfg(test)]
mod tests {
    use crate::packet_hit::Rays;
    use crate::tracer::Tracer;
    use ferromol_data::scene::{Primitive, Projection, RenderObject, Scene};

    /// Batched camera rays equal [`crate::tracer::CameraRays::ray`] + `Rays::push` bit for
    /// bit, for both projections and partial batches.
    #[test]
    fn batched_camera_rays_equal_single_rays() {
        let obj = RenderObject::new(Primitive::Spheres {
            centers: vec![[0.0, 0.0, 0.0], [4.0, 1.0, -2.0]],
            radii: vec![1.0, 1.5],
            groups: None,
        });
        let mut scene = Scene {
            objects: vec![obj],
            ..Scene::default()
        };
        scene.fit_camera(1.7);
        let mut ortho = scene.clone();
        ortho.camera.projection = Projection::Orthographic;
        for sc in [&scene, &ortho] {
            let tracer = Tracer::new(sc);
            let cam = tracer.camera_rays(173, 101);
            for m in [1usize, 5, 8, 13, 16] {
                let fx: Vec<f32> = (0..m).map(|j| 0.5 + 11.3 * j as f32).collect();
                let fy: Vec<f32> = (0..m).map(|j| 100.9 - 7.1 * j as f32).collect();
                let mut got = Rays::default();
                cam.push_rays(&fx, &fy, &mut got);
                let mut want = Rays::default();
                for j in 0..m {
                    let (o, d, far) = cam.ray(fx[j], fy[j]);
                    want.push(o, d, 0.0, far);
                }
                assert_eq!(got.len, m);
                for j in 0..m {
                    assert_eq!(format!("{:?}", got.slot(j)), format!("{:?}", want.slot(j)));
                    assert_eq!(got.tmax[j].to_bits(), want.tmax[j].to_bits());
                }
            }
        }
    }
}
