//! The particle sphere renderer.

use super::scene_extent;
use super::{bounds_of, with_chain};
use crate::calls::{ParticleCall, SceneCall};
use ferromol_compute::repr;
use ferromol_core::{
    key_of, CallerSlot, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError,
    ModuleType, Param, Versioned,
};
use ferromol_data::scene::RenderObject;

/// Particle spheres: every MMPLD-style list as spheres with its radii and colours.
pub struct ParticleSphereRenderer {
    input: CallerSlot<ParticleCall>,
    chain: CallerSlot<SceneCall>,
    scale: Param<f64>,
    frames: u32,
    memo: Memo<Vec<RenderObject>>,
}

impl Module for ParticleSphereRenderer {}

impl ModuleType for ParticleSphereRenderer {
    const NAME: &'static str = "ParticleSphereRenderer";
    const DESCRIPTION: &'static str =
        "particle lists as spheres with their stored radii and colours";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<ParticleCall>("input", "the particles to draw");
        let chain =
            b.optional_caller::<SceneCall>("chain", "objects of another renderer, drawn too");
        b.data_callee::<SceneCall>("objects", "spheres", Self::extent, Self::data);
        ParticleSphereRenderer {
            input,
            chain,
            scale: b.float(
                "radius_scale",
                "multiplier on the particles' radii",
                1.0,
                0.01,
                100.0,
            ),
            frames: 1,
            memo: Memo::default(),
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
        let p = ctx.data(&self.input, r.frame)?;
        self.frames = ctx.extent(&self.input, r.frame)?.frame_count;
        let scale = ctx.param(&self.scale) as f32;
        let key = key_of((p.version, ctx.params_generation()));
        with_chain(
            ctx,
            &self.chain,
            &mut self.memo,
            key,
            p.version.frame,
            || Ok(repr::particle_spheres(&p.data, scale)),
        )
    }
}
