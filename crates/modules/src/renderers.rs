//! Renderer modules: structures and particles turned into render objects, chainable like
//! MegaMol's renderers (each may append the objects of the renderer behind it).

use crate::calls::{ParticleCall, SceneCall, StructureCall};
use ferromol_compute::repr::{self, BallAndStickParams, ColorTheme, SpacefillParams};
use ferromol_core::{
    key_of, Aabb, CallerSlot, Color, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder,
    ModuleError, ModuleType, Param, Versioned,
};
use ferromol_data::scene::RenderObject;

/// The colour-theme parameter every structure renderer has.
const THEMES: &[&str] = &["auto", "element", "chain", "uniform"];

fn theme(name: &str, uniform: Color) -> ColorTheme {
    match name {
        "element" => ColorTheme::Element,
        "chain" => ColorTheme::Chain,
        "uniform" => ColorTheme::Uniform(uniform.0),
        _ => ColorTheme::Auto,
    }
}

fn bounds_of(objects: &[RenderObject]) -> Option<Aabb> {
    let mut b = ferromol_data::scene::Aabb::empty();
    for o in objects {
        b.union(&o.bounds());
    }
    (!b.is_empty()).then_some(Aabb {
        min: b.min,
        max: b.max,
    })
}

/// Appends the chained renderer's objects (if connected) to this renderer's own, versioned by both.
fn with_chain(
    ctx: &Context,
    chain: &CallerSlot<SceneCall>,
    memo: &mut Memo<Vec<RenderObject>>,
    own_key: u64,
    frame: u32,
    own: impl FnOnce() -> Result<Vec<RenderObject>, ModuleError>,
) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
    let chained = if ctx.is_connected(chain) {
        Some(ctx.data(chain, frame)?)
    } else {
        None
    };
    let key = key_of((own_key, chained.as_ref().map(|c| c.version)));
    memo.get_or_try(key, frame, || {
        let mut objects = own()?;
        if let Some(c) = chained {
            objects.extend(c.data.iter().cloned());
        }
        Ok(objects)
    })
}

macro_rules! scene_extent {
    () => {
        fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
            let v = self.data(ctx, r)?;
            Ok(Extent {
                frame_count: self.frames.max(1),
                bounds: bounds_of(&v.data),
            })
        }
    };
}

/// Spacefill: van der Waals spheres for every atom.
pub struct SpacefillRenderer {
    input: CallerSlot<StructureCall>,
    chain: CallerSlot<SceneCall>,
    size: Param<f64>,
    theme: Param<String>,
    color: Param<Color>,
    frames: u32,
    memo: Memo<Vec<RenderObject>>,
}

impl Module for SpacefillRenderer {}

impl ModuleType for SpacefillRenderer {
    const NAME: &'static str = "SpacefillRenderer";
    const DESCRIPTION: &'static str = "spacefill: one van der Waals sphere per atom";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<StructureCall>("input", "the structure to draw");
        let chain =
            b.optional_caller::<SceneCall>("chain", "objects of another renderer, drawn too");
        b.data_callee::<SceneCall>("objects", "spheres", Self::extent, Self::data);
        SpacefillRenderer {
            input,
            chain,
            size: b.float(
                "size_factor",
                "multiplier on van der Waals radii",
                1.0,
                0.01,
                10.0,
            ),
            theme: b.enumeration("color::theme", "colour theme", THEMES, "auto"),
            color: b.color(
                "color::uniform",
                "the colour of the uniform theme",
                Color([0.7, 0.7, 0.7, 1.0]),
            ),
            frames: 1,
            memo: Memo::default(),
        }
    }
}

impl SpacefillRenderer {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = ctx.data(&self.input, r.frame)?;
        self.frames = ctx.extent(&self.input, r.frame)?.frame_count;
        let p = SpacefillParams {
            size_factor: ctx.param(&self.size) as f32,
            theme: theme(&ctx.param(&self.theme), ctx.param(&self.color)),
        };
        let key = key_of((s.version, ctx.params_generation()));
        with_chain(
            ctx,
            &self.chain,
            &mut self.memo,
            key,
            s.version.frame,
            || Ok(vec![repr::spacefill(&s.data, &p)]),
        )
    }
}

/// Ball-and-stick: atom spheres and bond cylinders.
pub struct BallAndStickRenderer {
    input: CallerSlot<StructureCall>,
    chain: CallerSlot<SceneCall>,
    atom_scale: Param<f64>,
    bond_radius: Param<f64>,
    theme: Param<String>,
    color: Param<Color>,
    frames: u32,
    memo: Memo<Vec<RenderObject>>,
}

impl Module for BallAndStickRenderer {}

impl ModuleType for BallAndStickRenderer {
    const NAME: &'static str = "BallAndStickRenderer";
    const DESCRIPTION: &'static str = "ball-and-stick: atom spheres joined by bond cylinders";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<StructureCall>("input", "the structure to draw");
        let chain =
            b.optional_caller::<SceneCall>("chain", "objects of another renderer, drawn too");
        b.data_callee::<SceneCall>("objects", "spheres and cylinders", Self::extent, Self::data);
        BallAndStickRenderer {
            input,
            chain,
            atom_scale: b.float(
                "atom_scale",
                "atom radius as a fraction of the van der Waals radius",
                0.25,
                0.01,
                2.0,
            ),
            bond_radius: b.float("bond_radius", "bond radius in Å", 0.15, 0.01, 2.0),
            theme: b.enumeration("color::theme", "colour theme", THEMES, "element"),
            color: b.color(
                "color::uniform",
                "the colour of the uniform theme",
                Color([0.7, 0.7, 0.7, 1.0]),
            ),
            frames: 1,
            memo: Memo::default(),
        }
    }
}

impl BallAndStickRenderer {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = ctx.data(&self.input, r.frame)?;
        self.frames = ctx.extent(&self.input, r.frame)?.frame_count;
        let p = BallAndStickParams {
            atom_scale: ctx.param(&self.atom_scale) as f32,
            bond_radius: ctx.param(&self.bond_radius) as f32,
            theme: theme(&ctx.param(&self.theme), ctx.param(&self.color)),
        };
        let key = key_of((s.version, ctx.params_generation()));
        with_chain(
            ctx,
            &self.chain,
            &mut self.memo,
            key,
            s.version.frame,
            || Ok(repr::ball_and_stick(&s.data, &p)),
        )
    }
}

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
