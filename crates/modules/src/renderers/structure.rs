//! Structure renderers: spacefill, ball-and-stick, cartoon.

use super::repr::{repr_extent, StructureRepr};
use super::style::SizeParams;
use ferromol_compute::cartoon::CartoonParams;
use ferromol_compute::repr;
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType, Param,
    Versioned,
};
use ferromol_data::scene::RenderObject;

/// Spacefill: one sphere per atom, sized by the size theme (van der Waals by default).
pub struct SpacefillRenderer {
    repr: StructureRepr,
    size: Param<f64>,
    size_theme: SizeParams,
}

impl Module for SpacefillRenderer {}

impl ModuleType for SpacefillRenderer {
    const NAME: &'static str = "SpacefillRenderer";
    const DESCRIPTION: &'static str = "spacefill: one van der Waals sphere per atom";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(b, "spheres", "auto", "all", Self::extent, Self::data);
        SpacefillRenderer {
            repr,
            size: b.float(
                "size_factor",
                "multiplier on the atom sizes",
                1.0,
                0.01,
                10.0,
            ),
            size_theme: SizeParams::declare(b),
        }
    }
}

impl SpacefillRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let factor = ctx.param(&self.size) as f32;
        let sizes = self.size_theme.get(ctx);
        let key = key_of((ctx.changed_at(&self.size), self.size_theme.key(ctx)));
        self.repr.data(ctx, r.frame, key, |s| {
            let radii = repr::atom_sizes(s, sizes)
                .into_iter()
                .map(|r| r * factor)
                .collect();
            repr::spacefill_geometry(s, radii)
        })
    }
}

/// Ball-and-stick: atom spheres and bond cylinders.
pub struct BallAndStickRenderer {
    repr: StructureRepr,
    atom_scale: Param<f64>,
    bond_radius: Param<f64>,
    size_theme: SizeParams,
}

impl Module for BallAndStickRenderer {}

impl ModuleType for BallAndStickRenderer {
    const NAME: &'static str = "BallAndStickRenderer";
    const DESCRIPTION: &'static str = "ball-and-stick: atom spheres joined by bond cylinders";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(
            b,
            "spheres and cylinders",
            "element",
            "all",
            Self::extent,
            Self::data,
        );
        BallAndStickRenderer {
            repr,
            atom_scale: b.float(
                "atom_scale",
                "atom radius as a fraction of the atom size (van der Waals radius)",
                0.25,
                0.01,
                2.0,
            ),
            bond_radius: b.float("bond_radius", "bond radius in Å", 0.15, 0.01, 2.0),
            size_theme: SizeParams::declare(b),
        }
    }
}

impl BallAndStickRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let scale = ctx.param(&self.atom_scale) as f32;
        let bond = ctx.param(&self.bond_radius) as f32;
        let sizes = self.size_theme.get(ctx);
        let key = key_of((
            ctx.changed_at(&self.atom_scale),
            ctx.changed_at(&self.bond_radius),
            self.size_theme.key(ctx),
        ));
        self.repr.data(ctx, r.frame, key, |s| {
            let radii = repr::atom_sizes(s, sizes)
                .into_iter()
                .map(|r| r * scale)
                .collect();
            repr::ball_and_stick_geometry(s, radii, bond)
        })
    }
}

/// Cartoon: ribbons for helices, arrows for strands, tubes for coil, nucleic-acid backbone
/// tubes with base blocks (Mol*'s default polymer representation).
pub struct CartoonRenderer {
    repr: StructureRepr,
    segments: Param<i64>,
    tube_radius: Param<f64>,
    helix_width: Param<f64>,
    sheet_width: Param<f64>,
    bases: Param<bool>,
}

impl Module for CartoonRenderer {}

impl ModuleType for CartoonRenderer {
    const NAME: &'static str = "CartoonRenderer";
    const DESCRIPTION: &'static str =
        "cartoon: helix ribbons, strand arrows, coil tubes, nucleic backbone and bases";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(
            b,
            "the cartoon mesh (first model)",
            "auto",
            "all",
            Self::extent,
            Self::data,
        );
        CartoonRenderer {
            repr,
            segments: b.int(
                "segments_per_residue",
                "spline samples per residue",
                8,
                1,
                32,
            ),
            tube_radius: b.float("tube_radius", "coil tube radius in Å", 0.25, 0.05, 2.0),
            helix_width: b.float("helix_width", "helix ribbon width in Å", 2.0, 0.2, 6.0),
            sheet_width: b.float("sheet_width", "strand ribbon width in Å", 2.0, 0.2, 6.0),
            bases: b.bool("nucleic_bases", "draw base blocks for nucleotides", true),
        }
    }
}

impl CartoonRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let p = CartoonParams {
            segments_per_residue: ctx.param(&self.segments) as usize,
            tube_radius: ctx.param(&self.tube_radius) as f32,
            helix_width: ctx.param(&self.helix_width) as f32,
            sheet_width: ctx.param(&self.sheet_width) as f32,
            nucleic_bases: ctx.param(&self.bases),
            ..CartoonParams::default()
        };
        let key = key_of((
            ctx.changed_at(&self.segments),
            ctx.changed_at(&self.tube_radius),
            ctx.changed_at(&self.helix_width),
            ctx.changed_at(&self.sheet_width),
            ctx.changed_at(&self.bases),
        ));
        self.repr
            .data(ctx, r.frame, key, |s| repr::cartoon_geometry_objects(s, &p))
    }
}
