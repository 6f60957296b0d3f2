//! The `Post` uniform block shared by every post pass, filled from the settings and frame.

use super::{BloomSource, FocusShape, FrameInputs, PostSettings, BLOOM_LEVELS};
use ferromol_data::scene::{math, Mat4};

/// The `Post` uniform block of `post_common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PostUniforms {
    pub(crate) proj: Mat4,
    pub(crate) inv_proj: Mat4,
    pub(crate) size: [f32; 4],
    pub(crate) origin: [f32; 4],
    pub(crate) ssao: [f32; 4],
    pub(crate) ssao2: [f32; 4],
    pub(crate) radii: [f32; 4],
    pub(crate) outline: [f32; 4],
    pub(crate) outline_color: [f32; 4],
    pub(crate) fog: [f32; 4],
    pub(crate) light: [f32; 4],
    pub(crate) shadow: [f32; 4],
    pub(crate) dof: [f32; 4],
    pub(crate) dof2: [f32; 4],
    pub(crate) bloom: [f32; 4],
    /// Bloom passes: source drawn size (xy) and output size (zw).
    pub(crate) level: [f32; 4],
    /// Bloom passes: this level's weight, whether a coarser level exists.
    pub(crate) level2: [f32; 4],
}

/// The uniforms of one frame of `s`.
pub(crate) fn uniforms(s: &PostSettings, f: &FrameInputs) -> PostUniforms {
    let inv_proj = math::invert(&f.proj).unwrap_or(math::IDENTITY);
    let (w, h) = (f.width as f32, f.height as f32);
    let mut u = PostUniforms {
        proj: f.proj,
        inv_proj,
        size: [w, h, 1.0 / w, 1.0 / h],
        origin: [
            f.origin[0] as f32,
            f.origin[1] as f32,
            f.sample as f32,
            1.0 / s.samples.max(1) as f32,
        ],
        ssao: [0.0; 4],
        ssao2: [0.0; 4],
        radii: [0.0; 4],
        outline: [0.0; 4],
        outline_color: [0.0; 4],
        fog: f.fog.map_or([0.0; 4], |[a, b]| [a, b, 1.0, 0.0]),
        light: [f.light[0], f.light[1], f.light[2], 0.0],
        shadow: [0.0; 4],
        dof: [0.0; 4],
        dof2: [0.0; 4],
        bloom: [0.0; 4],
        level: [w, h, w, h],
        level2: [0.0; 4],
    };
    if let Some(a) = &s.ssao {
        let (radii, n) = a.radii();
        u.ssao = [a.max_radius(), a.bias, a.intensity, a.samples.max(1) as f32];
        if n == 0.0 {
            u.ssao[0] = a.radius;
        }
        u.ssao2 = [
            a.blur_kernel.max(1) as f32,
            n,
            a.max_radius_px.max(1.0),
            0.0,
        ];
        u.radii = radii;
        u.outline[3] = 1.0;
    }
    if let Some(o) = &s.outline {
        u.outline[0] = o.scale;
        u.outline[1] = o.threshold;
        u.outline[2] = 1.0;
        u.outline_color = o.color;
    }
    if let Some(sh) = &s.shadows {
        u.light[3] = 1.0;
        u.shadow = [
            sh.steps.clamp(1, 256) as f32,
            sh.distance.max(0.0),
            sh.tolerance.max(0.0),
            sh.intensity.clamp(0.0, 1.0),
        ];
        u.ssao2[3] = sh.max_px.max(1.0);
    }
    if let Some(d) = &s.dof {
        u.dof = [
            d.focus.unwrap_or(f.focus_distance),
            0.5 * d.in_focus.max(0.0),
            d.spread.max(1e-3),
            d.blur_px.max(0.0),
        ];
        u.dof2[0] = match d.shape {
            FocusShape::Plane => 0.0,
            FocusShape::Sphere => 1.0,
        };
    }
    if let Some(b) = &s.bloom {
        u.bloom = [
            b.threshold.clamp(0.0, 1.0),
            b.strength.max(0.0),
            match b.source {
                BloomSource::Emissive => 0.0,
                BloomSource::Luminance => 1.0,
            },
            BLOOM_LEVELS as f32,
        ];
    }
    u
}
