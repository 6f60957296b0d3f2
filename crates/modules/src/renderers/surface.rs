//! The surface renderers: Gaussian surface, and molecular surface (SES or SAS). Both are
//! [`StructureRepr`]s: their own `selection` (the atoms surfaced), `color::*`,
//! `overpaint::*` and `style::*` parameters, the mesh cached apart from its colours.

use super::repr::{repr_extent, StructureRepr};
use ferromol_compute::repr::{self, ColorTheme, MolecularSurfaceRepr, SurfaceParams};
use ferromol_compute::surface::{GaussianParams, MolecularSurfaceKind, MolecularSurfaceParams};
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType, Param,
    Versioned,
};
use ferromol_data::scene::{Primitive, RenderObject};

/// Gaussian surface: Mol*'s smooth molecular surface, coloured by the atom under each vertex.
pub struct GaussianSurfaceRenderer {
    repr: StructureRepr,
    resolution: Param<f64>,
    smoothness: Param<f64>,
    radius_offset: Param<f64>,
}

impl Module for GaussianSurfaceRenderer {}

impl ModuleType for GaussianSurfaceRenderer {
    const NAME: &'static str = "GaussianSurfaceRenderer";
    const DESCRIPTION: &'static str =
        "Gaussian molecular surface (Mol*'s parameters), marching cubes";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(
            b,
            "the surface mesh of the selected atoms (first model)",
            "chain",
            "all",
            Self::extent,
            Self::data,
        );
        GaussianSurfaceRenderer {
            repr,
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
        }
    }
}

impl GaussianSurfaceRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let gaussian = GaussianParams {
            resolution: ctx.param(&self.resolution) as f32,
            smoothness: ctx.param(&self.smoothness) as f32,
            radius_offset: ctx.param(&self.radius_offset) as f32,
        };
        let key = key_of((
            ctx.changed_at(&self.resolution),
            ctx.changed_at(&self.smoothness),
            ctx.changed_at(&self.radius_offset),
        ));
        self.repr.data(ctx, r.frame, key, |s| {
            // The theme here is a placeholder: `StructureRepr` paints the colours.
            let params = SurfaceParams {
                gaussian,
                theme: ColorTheme::Auto,
            };
            surface_object(repr::surface_mesh(s, &params))
        })
    }
}

/// The mesh as an object with atom-index groups; an empty selection gives no object.
fn surface_object(mesh: ferromol_data::Mesh) -> Vec<RenderObject> {
    if mesh.triangles.is_empty() {
        return Vec::new();
    }
    // Colours are painted per atom by `StructureRepr`; the object only carries the groups.
    vec![RenderObject::new(Primitive::Mesh {
        positions: mesh.positions,
        normals: mesh.normals,
        indices: mesh.triangles.iter().flatten().copied().collect(),
        groups: mesh.groups,
    })]
}

/// Molecular surface: Mol*'s solvent-excluded surface (`kind = ses`) or the solvent-accessible
/// surface (`kind = sas`) for a probe radius, coloured by the atom under each vertex.
pub struct MolecularSurfaceRenderer {
    repr: StructureRepr,
    kind: Param<String>,
    probe: Param<f64>,
    resolution: Param<f64>,
}

impl Module for MolecularSurfaceRenderer {}

impl ModuleType for MolecularSurfaceRenderer {
    const NAME: &'static str = "MolecularSurface";
    const DESCRIPTION: &'static str =
        "solvent-excluded (Mol*'s molecular surface) or solvent-accessible surface, marching cubes";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let repr = StructureRepr::declare(
            b,
            "the surface mesh of the selected atoms (first model)",
            "chain",
            "all",
            Self::extent,
            Self::data,
        );
        let d = MolecularSurfaceParams::default();
        MolecularSurfaceRenderer {
            repr,
            kind: b.enumeration(
                "kind",
                "ses: where the probe's surface reaches; sas: where its centre reaches",
                &["ses", "sas"],
                "ses",
            ),
            probe: b.float(
                "probe",
                "probe (solvent) radius in Å",
                d.probe_radius as f64,
                0.0,
                10.0,
            ),
            resolution: b.float(
                "resolution",
                "grid spacing in Å; 0 picks the automatic quality by atom count",
                0.0,
                0.0,
                20.0,
            ),
        }
    }
}

impl MolecularSurfaceRenderer {
    repr_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let kind = match ctx.param(&self.kind).as_str() {
            "sas" => MolecularSurfaceKind::Sas,
            _ => MolecularSurfaceKind::Ses,
        };
        let p = MolecularSurfaceRepr {
            kind,
            params: MolecularSurfaceParams {
                resolution: ctx.param(&self.resolution) as f32,
                probe_radius: ctx.param(&self.probe) as f32,
            },
            theme: ColorTheme::Auto,
        };
        let key = key_of((
            ctx.changed_at(&self.kind),
            ctx.changed_at(&self.probe),
            ctx.changed_at(&self.resolution),
        ));
        self.repr.data(ctx, r.frame, key, |s| {
            surface_object(repr::molecular_surface_mesh(s, &p))
        })
    }
}
