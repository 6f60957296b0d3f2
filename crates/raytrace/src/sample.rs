//! Deterministic random numbers (a hash of pixel, sample and seed) and the direction
//! samplers the shading needs.

use crate::vec3::{basis, V3};
use std::f32::consts::PI;

/// SplitMix64 finaliser: a strong 64-bit mix.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A small per-sample generator (SplitMix64 stream), knowing which of its pixel's samples
/// it serves (for lattices shared by all samples of a pixel, [`Rng::lattice_set`]).
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    /// Sample `index` of `count` in its pixel, and the pixel's lattice shift (`count` 0:
    /// unknown, each lattice gets its own shift).
    stratum: (u32, u32, (f32, f32)),
}

/// `n` points of a rotated lattice: point `k` is [`lattice`]`(first + k · stride, total, rot)`.
#[derive(Clone, Copy, Debug)]
pub struct LatticeSet {
    first: u32,
    stride: u32,
    total: u32,
    rot: (f32, f32),
}

impl LatticeSet {
    /// Point `k` of the set.
    #[inline]
    pub fn point(&self, k: u32) -> (f32, f32) {
        lattice(self.first + k * self.stride, self.total, self.rot)
    }
}

impl Rng {
    /// A placeholder for unused slots of fixed-size arrays (never drawn from in practice).
    pub(crate) const IDLE: Rng = Rng {
        state: 0,
        stratum: (0, 0, (0.0, 0.0)),
    };

    /// The generator of pixel `(x, y)`, sample `sample`, for `seed`: the same inputs give
    /// the same numbers on any thread and tiling.
    #[inline]
    pub fn new(seed: u64, x: u32, y: u32, sample: u32) -> Rng {
        let p = ((y as u64) << 32) | x as u64;
        Rng {
            state: mix64(
                mix64(seed ^ 0x9e37_79b9_7f4a_7c15)
                    ^ mix64(p)
                    ^ mix64(sample as u64 ^ 0xd1b5_4a32_d192_ed03),
            ),
            stratum: (0, 0, (0.0, 0.0)),
        }
    }

    /// [`Rng::new`] for sample `s` of the `n` samples of pass `pass` (sample number
    /// `pass · n + s`), sharing one lattice shift with the pixel's other samples of that pass.
    #[inline]
    pub fn in_pixel(seed: u64, x: u32, y: u32, pass: u32, s: u32, n: u32) -> Rng {
        Rng::in_pixel_with(seed, x, y, pass, s, n, Rng::pixel_shift(seed, x, y, pass))
    }

    /// The lattice shift the samples of pixel `(x, y)` share in pass `pass`.
    #[inline]
    pub fn pixel_shift(seed: u64, x: u32, y: u32, pass: u32) -> (f32, f32) {
        let mut shared = Rng::new(seed ^ 0x5851_f42d_4c95_7f2d, x, y, pass);
        (shared.uniform(), shared.uniform())
    }

    /// [`Rng::in_pixel`] with the pixel's [`Rng::pixel_shift`] already drawn (the same
    /// generator; the shift is computed once for all samples of a pixel).
    #[inline]
    pub fn in_pixel_with(
        seed: u64,
        x: u32,
        y: u32,
        pass: u32,
        s: u32,
        n: u32,
        shift: (f32, f32),
    ) -> Rng {
        let mut rng = Rng::new(seed, x, y, pass.wrapping_mul(n).wrapping_add(s));
        rng.stratum = (s, n, shift);
        rng
    }

    /// The `n` lattice points this sample uses for one estimate (e.g. the AO directions of
    /// a hit). Known pixel samples share one `count · n`-point lattice, each taking every
    /// `count`-th point, so the pixel's samples together stratify the whole square;
    /// otherwise an `n`-point lattice with its own random shift.
    #[inline]
    pub fn lattice_set(&mut self, n: u32) -> LatticeSet {
        match self.stratum {
            (s, count, rot) if count > 1 => LatticeSet {
                first: s,
                stride: count,
                total: count.saturating_mul(n),
                rot,
            },
            _ => LatticeSet {
                first: 0,
                stride: 1,
                total: n,
                rot: (self.uniform(), self.uniform()),
            },
        }
    }

    /// The next uniform number in `[0, 1)`.
    #[inline]
    pub fn uniform(&mut self) -> f32 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        (mix64(self.state) >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
}

/// A cosine-weighted direction about the unit normal `n`.
#[inline]
pub fn cosine_hemisphere(n: V3, u1: f32, u2: f32) -> V3 {
    let r = u1.sqrt();
    let phi = 2.0 * PI * u2;
    let (t, b) = basis(n);
    let z = (1.0 - u1).max(0.0).sqrt();
    t * (r * phi.cos()) + b * (r * phi.sin()) + n * z
}

/// A direction uniformly inside the cone of half-angle with cosine `cos_max` about `axis`.
#[inline]
pub fn cone(axis: V3, cos_max: f32, u1: f32, u2: f32) -> V3 {
    let c = 1.0 - u1 * (1.0 - cos_max);
    let s = (1.0 - c * c).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    let (t, b) = basis(axis);
    t * (s * phi.cos()) + b * (s * phi.sin()) + axis * c
}

/// A direction about `axis` with density ∝ cos^`power` (a Phong lobe).
#[inline]
pub fn power_cosine(axis: V3, power: f32, u1: f32, u2: f32) -> V3 {
    let c = u1.powf(1.0 / (power + 1.0));
    let s = (1.0 - c * c).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    let (t, b) = basis(axis);
    t * (s * phi.cos()) + b * (s * phi.sin()) + axis * c
}

/// `v` mirrored about the unit normal `n`.
#[inline]
pub fn reflect(v: V3, n: V3) -> V3 {
    v - n * (2.0 * v.dot(n))
}

/// Point `k` of an `n`-point Fibonacci lattice in the unit square, shifted by `rot`
/// (Cranley–Patterson rotation, one random shift per set): the `n` points of one set
/// stratify both axes, so `n` hemisphere samples built from them are much less noisy than
/// `n` independent ones, while the random shift keeps the estimate unbiased.
#[inline]
pub fn lattice(k: u32, n: u32, rot: (f32, f32)) -> (f32, f32) {
    // 1/φ: the golden-ratio step spreads the second axis evenly for any n.
    const INV_PHI: f32 = 0.618_034;
    let u1 = (k as f32 + 0.5) / n.max(1) as f32 + rot.0;
    let u2 = (k as f32 * INV_PHI).fract() + rot.1;
    (u1.fract(), u2.fract())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The samples of a pixel share one shifted lattice and together take each of its
    /// points once; the points stratify the first axis (one per 1/total strip).
    #[test]
    fn pixel_samples_split_one_lattice() {
        let (n, ns) = (13u32, 3u32);
        let mut strips = vec![0u32; (n * ns) as usize];
        let mut rot = None;
        for s in 0..n {
            let mut rng = Rng::in_pixel(7, 3, 5, 0, s, n);
            let set = rng.lattice_set(ns);
            assert_eq!(*rot.get_or_insert(set.rot), set.rot);
            for k in 0..ns {
                let (u1, u2) = set.point(k);
                assert!((0.0..1.0).contains(&u1) && (0.0..1.0).contains(&u2));
                strips[(u1 * (n * ns) as f32) as usize] += 1;
            }
        }
        assert!(strips.iter().all(|&c| c == 1), "{strips:?}");
        // Without pixel samples, each set draws its own shift.
        let mut rng = Rng::new(7, 3, 5, 0);
        let (a, b) = (rng.lattice_set(4), rng.lattice_set(4));
        assert_ne!(a.rot, b.rot);
        assert_eq!((a.total, a.stride), (4, 1));
    }
}
