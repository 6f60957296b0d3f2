//! Renderer modules: structures and particles turned into render objects, chainable like
//! MegaMol's renderers (each may append the objects of the renderer behind it).

use crate::calls::{ParticleCall, SceneCall, StructureCall};
use ferromol_compute::repr::{
    self, BallAndStickParams, ColorTheme, SpacefillParams, SurfaceParams,
};
use ferromol_compute::surface::GaussianParams;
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

/// Gaussian surface: Mol*'s smooth molecular surface, coloured by the atom under each vertex.
pub struct GaussianSurfaceRenderer {
    input: CallerSlot<StructureCall>,
    chain: CallerSlot<SceneCall>,
    resolution: Param<f64>,
    smoothness: Param<f64>,
    radius_offset: Param<f64>,
    alpha: Param<f64>,
    theme: Param<String>,
    color: Param<Color>,
    frames: u32,
    /// The mesh, rebuilt only when geometry parameters or the structure change.
    mesh: Memo<ferromol_data::Mesh>,
    memo: Memo<Vec<RenderObject>>,
}

impl Module for GaussianSurfaceRenderer {}

impl ModuleType for GaussianSurfaceRenderer {
    const NAME: &'static str = "GaussianSurfaceRenderer";
    const DESCRIPTION: &'static str =
        "Gaussian molecular surface (Mol*'s parameters), marching cubes";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<StructureCall>("input", "the structure to surface (first model)");
        let chain =
            b.optional_caller::<SceneCall>("chain", "objects of another renderer, drawn too");
        b.data_callee::<SceneCall>("objects", "the surface mesh", Self::extent, Self::data);
        GaussianSurfaceRenderer {
            input,
            chain,
            resolution: b.float(
                "resolution",
                "grid spacing in Å; 0 picks Mol*'s automatic quality by atom count",
                0.0,
                0.0,
                20.0,
            ),
            smoothness: b.float(
                "smoothness",
                "Gaussian smoothness (Mol*: 1.5)",
                1.5,
                0.1,
                10.0,
            ),
            radius_offset: b.float(
                "radius_offset",
                "added to every van der Waals radius, in Å",
                0.0,
                -1.0,
                10.0,
            ),
            alpha: b.float("alpha", "opacity", 1.0, 0.0, 1.0),
            theme: b.enumeration("color::theme", "colour theme", THEMES, "chain"),
            color: b.color(
                "color::uniform",
                "the colour of the uniform theme",
                Color([0.7, 0.7, 0.7, 1.0]),
            ),
            frames: 1,
            mesh: Memo::default(),
            memo: Memo::default(),
        }
    }
}

impl GaussianSurfaceRenderer {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = ctx.data(&self.input, r.frame)?;
        self.frames = ctx.extent(&self.input, r.frame)?.frame_count;
        let gaussian = GaussianParams {
            resolution: ctx.param(&self.resolution) as f32,
            smoothness: ctx.param(&self.smoothness) as f32,
            radius_offset: ctx.param(&self.radius_offset) as f32,
        };
        let theme = theme(&ctx.param(&self.theme), ctx.param(&self.color));
        // Geometry depends on the structure and the three grid parameters only: recolouring
        // or changing opacity reuses the mesh.
        let geometry_key = key_of((
            s.version,
            ctx.changed_at(&self.resolution),
            ctx.changed_at(&self.smoothness),
            ctx.changed_at(&self.radius_offset),
        ));
        let params = SurfaceParams { gaussian, theme };
        let mesh = self
            .mesh
            .get_or_try::<ModuleError>(geometry_key, s.version.frame, || {
                Ok(repr::surface_mesh(&s.data, &params))
            })?;
        let alpha = ctx.param(&self.alpha) as f32;
        let key = key_of((mesh.version, ctx.params_generation()));
        with_chain(
            ctx,
            &self.chain,
            &mut self.memo,
            key,
            s.version.frame,
            || {
                let mut o = repr::mesh_object(&s.data, (*mesh.data).clone(), theme);
                o.style.alpha = alpha;
                Ok(vec![o])
            },
        )
    }
}
