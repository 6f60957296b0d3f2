//! Thin representations: lines (bonds), points (atoms) and the backbone trace.

use super::repr::{repr_extent, StructureRepr};
use ferromol_compute::repr;
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType, Param,
    Versioned,
};
use ferromol_data::scene::RenderObject;

/// Lines: bonds as unlit lines of a pixel width, each half in its atom's colour.
pub struct LinesRenderer {
    repr: StructureRepr,
    width: Param<f64>,
}

impl Module for LinesRenderer {}

impl ModuleType for LinesRenderer {
    const NAME: &'static str = "LinesRenderer";
    const DESCRIPTION: &'static str = "lines: bonds as pixel-wide lines, lone atoms as points";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(b, "lines", "element", "all", Self::extent, Self::data);
        LinesRenderer {
            repr,
            width: b.float("width_px", "line width in pixels", 2.0, 0.5, 20.0),
        }
    }
}

impl LinesRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let width = ctx.param(&self.width) as f32;
        let key = key_of(ctx.changed_at(&self.width));
        self.repr
            .data(ctx, r.frame, key, |s| repr::lines_geometry(s, width))
    }
}

/// Points: one unlit square point per atom.
pub struct PointsRenderer {
    repr: StructureRepr,
    size: Param<f64>,
}

impl Module for PointsRenderer {}

impl ModuleType for PointsRenderer {
    const NAME: &'static str = "PointsRenderer";
    const DESCRIPTION: &'static str = "points: one pixel-sized point per atom";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(b, "points", "element", "all", Self::extent, Self::data);
        PointsRenderer {
            repr,
            size: b.float("size_px", "point size in pixels", 4.0, 0.5, 50.0),
        }
    }
}

impl PointsRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let size = ctx.param(&self.size) as f32;
        let key = key_of(ctx.changed_at(&self.size));
        self.repr
            .data(ctx, r.frame, key, |s| repr::points_geometry(s, size))
    }
}

/// Backbone: sticks between consecutive CA (amino acids) and P (nucleotides) atoms.
pub struct BackboneRenderer {
    repr: StructureRepr,
    radius: Param<f64>,
}

impl Module for BackboneRenderer {}

impl ModuleType for BackboneRenderer {
    const NAME: &'static str = "BackboneRenderer";
    const DESCRIPTION: &'static str =
        "backbone trace: sticks through CA of amino acids and P (or C4') of nucleotides";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(
            b,
            "spheres and cylinders (first model)",
            "auto",
            "all",
            Self::extent,
            Self::data,
        );
        BackboneRenderer {
            repr,
            radius: b.float("radius", "trace radius in Å", 0.35, 0.05, 3.0),
        }
    }
}

impl BackboneRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let radius = ctx.param(&self.radius) as f32;
        let key = key_of(ctx.changed_at(&self.radius));
        self.repr
            .data(ctx, r.frame, key, |s| repr::backbone_geometry(s, radius))
    }
}
