//! The particle sphere renderer.

use super::scene_extent;
use super::{bounds_of, Ports};
use crate::calls::ParticleCall;
use ferromol_compute::repr;
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType, Param,
    Versioned,
};
use ferromol_data::scene::RenderObject;

/// Particle spheres: every MMPLD-style list as spheres with its radii and colours.
pub struct ParticleSphereRenderer {
    ports: Ports<ParticleCall>,
    scale: Param<f64>,
}

impl Module for ParticleSphereRenderer {}

impl ModuleType for ParticleSphereRenderer {
    const NAME: &'static str = "ParticleSphereRenderer";
    const DESCRIPTION: &'static str =
        "particle lists as spheres with their stored radii and colours";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the particles to draw",
            "spheres",
            Self::extent,
            Self::data,
        );
        ParticleSphereRenderer {
            ports,
            scale: b.float(
                "radius_scale",
                "multiplier on the particles' radii",
                1.0,
                0.01,
                100.0,
            ),
        }
    }
}

impl ParticleSphereRenderer {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let p = self.ports.input(ctx, r.frame)?;
        let scale = ctx.param(&self.scale) as f32;
        let key = key_of((p.version, ctx.params_generation()));
        self.ports.output(ctx, key, p.version.frame, || {
            Ok(repr::particle_spheres(&p.data, scale))
        })
    }
}
