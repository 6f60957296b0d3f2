//! The physically based material model of the raster engine's `lighting.wgsl` (Mol*'s
//! metalness/roughness): GGX specular with Smith height-correlated visibility and Schlick
//! Fresnel, Lambert diffuse scaled by `1 - F`, and a split-sum ambient term. Light colours
//! carry Mol*'s factor pi, so a white light at normal incidence on a matte surface gives
//! the base colour.

use crate::vec3::{v3, V3};
use ferromol_data::scene::Material;
use std::f32::consts::PI;

/// Mol*'s floor on roughness: keeps highlights of perfect sphere normals finite.
pub const MIN_ROUGHNESS: f32 = 0.0525;

/// A material resolved for one base colour: what every light evaluation needs.
#[derive(Clone, Copy, Debug)]
pub struct Brdf {
    /// Diffuse albedo, `base × (1 − metalness)`.
    pub diffuse_color: V3,
    /// Reflectance at normal incidence: 4 % for dielectrics, the base colour for metals.
    pub f0: V3,
    /// Clamped perceptual roughness.
    pub roughness: f32,
    /// GGX alpha (roughness squared).
    pub alpha: f32,
    /// Multipliers on ambient, diffuse and specular light.
    pub ambient_k: f32,
    /// Multiplier on diffuse light.
    pub diffuse_k: f32,
    /// Multiplier on the specular lobe.
    pub specular_k: f32,
}

impl Brdf {
    /// The model for `base` (linear RGB) under `m`.
    pub fn new(base: V3, m: &Material) -> Brdf {
        let metal = m.metalness.clamp(0.0, 1.0);
        let rough = m.roughness.clamp(MIN_ROUGHNESS, 1.0);
        Brdf {
            diffuse_color: base * (1.0 - metal),
            f0: v3(0.04, 0.04, 0.04).lerp(base, metal),
            roughness: rough,
            alpha: rough * rough,
            ambient_k: m.ambient,
            diffuse_k: m.diffuse,
            specular_k: m.specular,
        }
    }

    /// Light reflected towards `v` from a unit light of direction `l` (towards the light),
    /// `n · l` included; zero below the horizon. `n` and `v` are unit, on the same side.
    #[inline(always)]
    pub fn direct(&self, n: V3, v: V3, l: V3) -> V3 {
        let ndl = n.dot(l);
        if ndl <= 0.0 {
            return V3::default();
        }
        let ndv = n.dot(v).clamp(1e-4, 1.0);
        let h = (l + v).normalize();
        let f = fresnel_schlick(self.f0, v.dot(h));
        let spec = f
            * (PI
                * ggx_distribution(self.alpha, n.dot(h).max(0.0))
                * smith_visibility(self.alpha, ndl, ndv));
        let diffuse = self.diffuse_color.hadamard(v3(1.0, 1.0, 1.0) - f);
        (diffuse * self.diffuse_k + spec * self.specular_k) * ndl
    }

    /// Light reflected towards `v` from uniform ambient light of unit intensity.
    #[inline(always)]
    pub fn ambient(&self, n: V3, v: V3) -> V3 {
        self.ambient_from(self.env(n, v))
    }

    /// The ambient term given the environment BRDF `env`.
    #[inline(always)]
    fn ambient_from(&self, env: V3) -> V3 {
        (self.diffuse_color.hadamard(v3(1.0, 1.0, 1.0) - env) + env * self.specular_k)
            * self.ambient_k
    }

    /// Directional albedo of the specular lobe seen from `v` (the split-sum environment BRDF).
    pub fn env(&self, n: V3, v: V3) -> V3 {
        env_brdf(self.f0, self.roughness, n.dot(v).clamp(1e-4, 1.0))
    }

    /// Exponent of the power-cosine lobe around the mirror direction that approximates the
    /// GGX lobe (the usual Blinn-Phong equivalence `2 / alpha² − 2`), for sampling bounces.
    pub fn lobe_exponent(&self) -> f32 {
        (2.0 / (self.alpha * self.alpha) - 2.0).clamp(1.0, 1.0e4)
    }
}

/// Schlick's Fresnel at cosine `c` between the half vector and the view.
#[inline(always)]
pub fn fresnel_schlick(f0: V3, c: f32) -> V3 {
    // Spelled out rather than `powi(5)`, whose expansion is LLVM's choice: the eight-lane
    // shading (`shade::batch::lanes`) repeats exactly these products.
    let x = 1.0 - c.clamp(0.0, 1.0);
    let x2 = x * x;
    let k = x * (x2 * x2);
    f0 + (v3(1.0, 1.0, 1.0) - f0) * k
}

/// GGX (Trowbridge–Reitz) normal distribution for `a` = roughness squared.
#[inline(always)]
pub fn ggx_distribution(a: f32, ndh: f32) -> f32 {
    let a2 = a * a;
    let d = ndh * ndh * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d)
}

/// Smith height-correlated visibility, `G / (4 n·l n·v)`.
#[inline(always)]
pub fn smith_visibility(a: f32, ndl: f32, ndv: f32) -> f32 {
    let a2 = a * a;
    let gv = ndl * (ndv * ndv * (1.0 - a2) + a2).sqrt();
    let gl = ndv * (ndl * ndl * (1.0 - a2) + a2).sqrt();
    0.5 / (gv + gl).max(1e-6)
}

/// Karis' analytic fit of the split-sum environment BRDF.
pub fn env_brdf(f0: V3, roughness: f32, ndv: f32) -> V3 {
    let r = env_rows(roughness);
    // At roughness 1 (Mol*'s default) `r[0]²` is 0 and the minimum with the positive
    // `exp2` is that 0: the libm call (and the spills around it) only when it can matter.
    let r2 = r[0] * r[0];
    let m = if r2 == 0.0 {
        r2
    } else {
        r2.min((-9.28 * ndv).exp2())
    };
    env_from(f0, r, m)
}

/// [`env_brdf`] where [`exp_free`] holds for `roughness`: no libm call; the same bits.
#[inline(always)]
pub fn env_brdf_exp_free(f0: V3, roughness: f32) -> V3 {
    let (a, b) = env_scale_bias_exp_free(roughness);
    f0 * a + v3(b, b, b)
}

/// `(a, b)` with [`env_brdf_exp_free`]`(f0, roughness) = f0 · a + b`: independent of the
/// view where [`exp_free`] holds, so code shading many hits computes them once.
#[inline(always)]
pub fn env_scale_bias_exp_free(roughness: f32) -> (f32, f32) {
    let r = env_rows(roughness);
    env_scale_bias(r, r[0] * r[0])
}

/// Whether [`env_brdf`] at `roughness` never calls `exp2` (its `r[0]²` is 0: roughness 1).
pub fn exp_free(roughness: f32) -> bool {
    let r = env_rows(roughness);
    r[0] * r[0] == 0.0
}

/// The fit's roughness-dependent coefficients.
#[inline(always)]
fn env_rows(roughness: f32) -> [f32; 4] {
    let c0 = [-1.0, -0.0275, -0.572, 0.022];
    let c1 = [1.0, 0.0425, 1.04, -0.04];
    std::array::from_fn(|i| roughness * c0[i] + c1[i])
}

/// The fit from its coefficients `r` and `m = min(r[0]², 2^(−9.28 n·v))`.
#[inline(always)]
fn env_from(f0: V3, r: [f32; 4], m: f32) -> V3 {
    let (a, b) = env_scale_bias(r, m);
    f0 * a + v3(b, b, b)
}

/// The fit's scale on `f0` and its bias, from `r` and `m` as for [`env_from`].
#[inline(always)]
fn env_scale_bias(r: [f32; 4], m: f32) -> (f32, f32) {
    let a004 = m * r[0] + r[1];
    (-1.04 * a004 + r[2], 1.04 * a004 + r[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lum(c: V3) -> f32 {
        (c.x + c.y + c.z) / 3.0
    }

    #[test]
    fn matte_white_at_normal_incidence_is_about_the_base_colour() {
        let b = Brdf::new(v3(0.5, 0.5, 0.5), &Material::default());
        let n = v3(0.0, 0.0, 1.0);
        let c = b.direct(n, n, n);
        assert!((lum(c) - 0.5).abs() < 0.05, "{c:?}");
    }

    /// The skipped `exp2` at roughness 1 changes no bit: the unguarded minimum gives the same.
    #[test]
    fn env_brdf_at_roughness_one_equals_the_full_minimum() {
        let f0 = v3(0.04, 0.3, 0.9);
        for i in 0..=1000 {
            let ndv = (i as f32 / 1000.0).clamp(1e-4, 1.0);
            let r = [0.0f32, -0.0275 + 0.0425, -0.572 + 1.04, 0.022 - 0.04];
            let a004 = (r[0] * r[0]).min((-9.28 * ndv).exp2()) * r[0] + r[1];
            let (a, b) = (-1.04 * a004 + r[2], 1.04 * a004 + r[3]);
            let want = f0 * a + v3(b, b, b);
            let got = env_brdf(f0, 1.0, ndv);
            assert_eq!(got.arr().map(f32::to_bits), want.arr().map(f32::to_bits));
        }
    }

    #[test]
    fn rougher_highlights_are_dimmer_at_the_peak() {
        let n = v3(0.0, 0.0, 1.0);
        let peak = |r: f32| {
            let m = Material {
                roughness: r,
                diffuse: 0.0,
                ..Material::default()
            };
            lum(Brdf::new(v3(0.5, 0.5, 0.5), &m).direct(n, n, n))
        };
        assert!(peak(0.2) > peak(0.5) && peak(0.5) > peak(1.0));
    }

    #[test]
    fn energy_stays_below_the_incoming_light_for_white_surfaces() {
        // Reflected radiance integrated over the hemisphere with a uniform grid.
        for &(metal, rough) in &[(0.0, 0.3), (0.0, 1.0), (1.0, 0.3), (1.0, 1.0)] {
            let m = Material {
                metalness: metal,
                roughness: rough,
                ..Material::default()
            };
            let b = Brdf::new(v3(1.0, 1.0, 1.0), &m);
            let n = v3(0.0, 0.0, 1.0);
            let l = v3(0.3, 0.0, 1.0).normalize();
            let (nt, np) = (256, 128);
            let mut sum = 0.0;
            for i in 0..nt {
                let th = (i as f32 + 0.5) / nt as f32 * 0.5 * PI;
                for j in 0..np {
                    let ph = (j as f32 + 0.5) / np as f32 * 2.0 * PI;
                    let v = v3(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                    // Radiance / pi per unit of pi-scaled irradiance, times cos(view).
                    let r = lum(b.direct(n, v, l)) / PI;
                    sum +=
                        r * th.cos() * th.sin() * (0.5 * PI / nt as f32) * (2.0 * PI / np as f32);
                }
            }
            let irradiance = n.dot(l);
            assert!(
                sum <= irradiance * 1.02,
                "{metal} {rough}: {sum} > {irradiance}"
            );
            // Single-scattering GGX loses up to ~70 % at roughness 1 (no multiple-scattering term).
            assert!(sum > 0.25 * irradiance, "{metal} {rough}: {sum}");
        }
    }
}
