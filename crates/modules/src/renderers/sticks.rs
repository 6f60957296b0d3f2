//! The licorice renderer: equal-radius sticks and atom spheres.

use super::repr::{repr_extent, StructureRepr};
use ferromol_compute::repr;
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType, Param,
    Versioned,
};
use ferromol_data::scene::RenderObject;

/// Licorice: bonds as sticks, atoms as spheres of the same radius.
pub struct LicoriceRenderer {
    repr: StructureRepr,
    radius: Param<f64>,
}

impl Module for LicoriceRenderer {}

impl ModuleType for LicoriceRenderer {
    const NAME: &'static str = "LicoriceRenderer";
    const DESCRIPTION: &'static str = "licorice: equal-radius bond sticks and atom spheres";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(
            b,
            "spheres and cylinders",
            "element",
            "all",
            Self::extent,
            Self::data,
        );
        LicoriceRenderer {
            repr,
            radius: b.float("radius", "stick and atom radius in Å", 0.25, 0.01, 2.0),
        }
    }
}

impl LicoriceRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let radius = ctx.param(&self.radius) as f32;
        let key = key_of(ctx.changed_at(&self.radius));
        self.repr
            .data(ctx, r.frame, key, |s| repr::licorice_geometry(s, radius))
    }
}
