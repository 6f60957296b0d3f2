//! Structure renderers: spacefill, ball-and-stick, cartoon.

use super::scene_extent;
use super::{bounds_of, Ports, ThemeParams};
use crate::calls::StructureCall;
use ferromol_compute::cartoon::CartoonParams;
use ferromol_compute::repr::{self, BallAndStickParams, SpacefillParams};
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType, Param,
    Versioned,
};
use ferromol_data::scene::RenderObject;

/// Spacefill: van der Waals spheres for every atom.
pub struct SpacefillRenderer {
    ports: Ports<StructureCall>,
    size: Param<f64>,
    theme: ThemeParams,
}

impl Module for SpacefillRenderer {}

impl ModuleType for SpacefillRenderer {
    const NAME: &'static str = "SpacefillRenderer";
    const DESCRIPTION: &'static str = "spacefill: one van der Waals sphere per atom";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the structure to draw",
            "spheres",
            Self::extent,
            Self::data,
        );
        SpacefillRenderer {
            ports,
            size: b.float(
                "size_factor",
                "multiplier on van der Waals radii",
                1.0,
                0.01,
                10.0,
            ),
            theme: ThemeParams::declare(b, "auto"),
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
        let s = self.ports.input(ctx, r.frame)?;
        let p = SpacefillParams {
            size_factor: ctx.param(&self.size) as f32,
            theme: self.theme.get(ctx),
        };
        let key = key_of((s.version, ctx.params_generation()));
        self.ports.output(ctx, key, s.version.frame, || {
            Ok(vec![repr::spacefill(&s.data, &p)])
        })
    }
}

/// Ball-and-stick: atom spheres and bond cylinders.
pub struct BallAndStickRenderer {
    ports: Ports<StructureCall>,
    atom_scale: Param<f64>,
    bond_radius: Param<f64>,
    theme: ThemeParams,
}

impl Module for BallAndStickRenderer {}

impl ModuleType for BallAndStickRenderer {
    const NAME: &'static str = "BallAndStickRenderer";
    const DESCRIPTION: &'static str = "ball-and-stick: atom spheres joined by bond cylinders";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the structure to draw",
            "spheres and cylinders",
            Self::extent,
            Self::data,
        );
        BallAndStickRenderer {
            ports,
            atom_scale: b.float(
                "atom_scale",
                "atom radius as a fraction of the van der Waals radius",
                0.25,
                0.01,
                2.0,
            ),
            bond_radius: b.float("bond_radius", "bond radius in Å", 0.15, 0.01, 2.0),
            theme: ThemeParams::declare(b, "element"),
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
        let s = self.ports.input(ctx, r.frame)?;
        let p = BallAndStickParams {
            atom_scale: ctx.param(&self.atom_scale) as f32,
            bond_radius: ctx.param(&self.bond_radius) as f32,
            theme: self.theme.get(ctx),
        };
        let key = key_of((s.version, ctx.params_generation()));
        self.ports.output(ctx, key, s.version.frame, || {
            Ok(repr::ball_and_stick(&s.data, &p))
        })
    }
}

/// Cartoon: ribbons for helices, arrows for strands, tubes for coil, nucleic-acid backbone
/// tubes with base blocks (Mol*'s default polymer representation).
pub struct CartoonRenderer {
    ports: Ports<StructureCall>,
    segments: Param<i64>,
    tube_radius: Param<f64>,
    helix_width: Param<f64>,
    sheet_width: Param<f64>,
    bases: Param<bool>,
    theme: ThemeParams,
}

impl Module for CartoonRenderer {}

impl ModuleType for CartoonRenderer {
    const NAME: &'static str = "CartoonRenderer";
    const DESCRIPTION: &'static str =
        "cartoon: helix ribbons, strand arrows, coil tubes, nucleic backbone and bases";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the structure to draw (first model)",
            "the cartoon mesh",
            Self::extent,
            Self::data,
        );
        CartoonRenderer {
            ports,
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
            theme: ThemeParams::declare(b, "auto"),
        }
    }
}

impl CartoonRenderer {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = self.ports.input(ctx, r.frame)?;
        let p = CartoonParams {
            segments_per_residue: ctx.param(&self.segments) as usize,
            tube_radius: ctx.param(&self.tube_radius) as f32,
            helix_width: ctx.param(&self.helix_width) as f32,
            sheet_width: ctx.param(&self.sheet_width) as f32,
            nucleic_bases: ctx.param(&self.bases),
            ..CartoonParams::default()
        };
        let theme = self.theme.get(ctx);
        let key = key_of((s.version, ctx.params_generation()));
        self.ports.output(ctx, key, s.version.frame, || {
            Ok(vec![repr::cartoon_object(&s.data, &p, theme)])
        })
    }
}
