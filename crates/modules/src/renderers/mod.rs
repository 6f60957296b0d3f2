//! Renderer modules: structures and particles turned into render objects, chainable like
//! MegaMol's renderers (each may append the objects of the renderer behind it).

mod particles;
mod structure;
mod surface;

pub use particles::ParticleSphereRenderer;
pub use structure::{BallAndStickRenderer, CartoonRenderer, SpacefillRenderer};
pub use surface::{GaussianSurfaceRenderer, MolecularSurfaceRenderer};

use crate::calls::SceneCall;
use ferromol_compute::repr::ColorTheme;
use ferromol_core::module::HandlerFn;
use ferromol_core::{
    key_of, Aabb, CallerSlot, Color, Context, DataCall, GetData, GetExtent, Memo, ModuleBuilder,
    ModuleError, ModuleType, Param, Versioned,
};
use ferromol_data::scene::RenderObject;

/// The colour-theme parameter every structure renderer has.
const THEMES: &[&str] = &["auto", "element", "chain", "secondary-structure", "uniform"];

/// The theme a parameter value names.
fn theme(name: &str, uniform: Color) -> ColorTheme {
    match name {
        "element" => ColorTheme::Element,
        "chain" => ColorTheme::Chain,
        "secondary-structure" => ColorTheme::SecondaryStructure,
        "uniform" => ColorTheme::Uniform(uniform.0),
        _ => ColorTheme::Auto,
    }
}

/// The bounds of render objects, if any has extent.
pub(crate) fn bounds_of(objects: &[RenderObject]) -> Option<Aabb> {
    let mut b = ferromol_data::scene::Aabb::empty();
    for o in objects {
        b.union(&o.bounds());
    }
    (!b.is_empty()).then_some(Aabb {
        min: b.min,
        max: b.max,
    })
}

/// The slots every renderer has — its input, the optional renderer chained behind it, its
/// objects — and the cache of what it produced.
pub(crate) struct Ports<C> {
    input: CallerSlot<C>,
    chain: CallerSlot<SceneCall>,
    /// Frame count of the input, for `extent`.
    pub(crate) frames: u32,
    memo: Memo<Vec<RenderObject>>,
}

impl<C: DataCall> Ports<C> {
    /// Declares `input` (call type `C`), `chain` and the `objects` output with its handlers.
    pub(crate) fn declare<M: ModuleType>(
        b: &mut ModuleBuilder<M>,
        input: &'static str,
        output: &'static str,
        extent: HandlerFn<M, GetExtent<SceneCall>>,
        data: HandlerFn<M, GetData<SceneCall>>,
    ) -> Self {
        let input = b.caller::<C>("input", input);
        let chain =
            b.optional_caller::<SceneCall>("chain", "objects of another renderer, drawn too");
        b.data_callee::<SceneCall>("objects", output, extent, data);
        Ports {
            input,
            chain,
            frames: 1,
            memo: Memo::default(),
        }
    }

    /// The input's payload for a frame (its frame count is remembered for `extent`).
    pub(crate) fn input(
        &mut self,
        ctx: &Context,
        frame: u32,
    ) -> Result<Versioned<C::Data>, ModuleError> {
        let v = ctx.data(&self.input, frame)?;
        self.frames = ctx.extent(&self.input, frame)?.frame_count;
        Ok(v)
    }

    /// This renderer's objects (made by `own` when `own_key` changed) followed by the chained
    /// renderer's, versioned by both.
    pub(crate) fn output(
        &mut self,
        ctx: &Context,
        own_key: u64,
        frame: u32,
        own: impl FnOnce() -> Result<Vec<RenderObject>, ModuleError>,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let chained = if ctx.is_connected(&self.chain) {
            Some(ctx.data(&self.chain, frame)?)
        } else {
            None
        };
        let key = key_of((own_key, chained.as_ref().map(|c| c.version)));
        self.memo.get_or_try(key, frame, || {
            let mut objects = own()?;
            // An empty selection gives empty objects; engines need not see them.
            objects.retain(|o| o.primitive.element_count() > 0);
            if let Some(c) = chained {
                objects.extend(c.data.iter().cloned());
            }
            Ok(objects)
        })
    }
}

/// The colour-theme parameters every structure renderer has.
pub(crate) struct ThemeParams {
    theme: Param<String>,
    color: Param<Color>,
}

impl ThemeParams {
    /// Declares `color::theme` (defaulting to `default`) and `color::uniform`.
    pub(crate) fn declare<M: ModuleType>(b: &mut ModuleBuilder<M>, default: &str) -> Self {
        ThemeParams {
            theme: b.enumeration("color::theme", "colour theme", THEMES, default),
            color: b.color(
                "color::uniform",
                "the colour of the uniform theme",
                Color([0.7, 0.7, 0.7, 1.0]),
            ),
        }
    }

    /// The chosen theme.
    pub(crate) fn get(&self, ctx: &Context) -> ColorTheme {
        theme(&ctx.param(&self.theme), ctx.param(&self.color))
    }
}

/// The `extent` handler every renderer shares: its frame count and its objects' bounds.
macro_rules! scene_extent {
    () => {
        fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
            let v = self.data(ctx, r)?;
            Ok(Extent {
                frame_count: self.ports.frames.max(1),
                bounds: bounds_of(&v.data),
            })
        }
    };
}

pub(crate) use scene_extent;
