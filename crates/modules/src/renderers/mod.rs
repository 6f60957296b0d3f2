//! Renderer modules: structures and particles turned into render objects, chainable like
//! MegaMol's renderers (each may append the objects of the renderer behind it).

mod particles;
mod structure;
mod surface;

pub use particles::ParticleSphereRenderer;
pub use structure::{BallAndStickRenderer, CartoonRenderer, SpacefillRenderer};
pub use surface::GaussianSurfaceRenderer;

use crate::calls::SceneCall;
use ferromol_compute::repr::ColorTheme;
use ferromol_core::{key_of, Aabb, CallerSlot, Color, Context, Memo, ModuleError, Versioned};
use ferromol_data::scene::RenderObject;

/// The colour-theme parameter every structure renderer has.
pub(crate) const THEMES: &[&str] = &["auto", "element", "chain", "secondary-structure", "uniform"];

/// The theme a parameter value names.
pub(crate) fn theme(name: &str, uniform: Color) -> ColorTheme {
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

/// Appends the chained renderer's objects (if connected) to this renderer's own, versioned by both.
pub(crate) fn with_chain(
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
        // An empty selection gives empty objects; engines need not see them.
        objects.retain(|o| o.primitive.element_count() > 0);
        if let Some(c) = chained {
            objects.extend(c.data.iter().cloned());
        }
        Ok(objects)
    })
}

/// The `extent` handler every renderer shares: its frame count and its objects' bounds.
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

pub(crate) use scene_extent;
