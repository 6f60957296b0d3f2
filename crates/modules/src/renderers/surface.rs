//! The surface renderers: Gaussian surface, and molecular surface (SES or SAS).

use super::scene_extent;
use super::{bounds_of, Ports, ThemeParams};
use crate::calls::StructureCall;
use ferromol_compute::repr::{self, MolecularSurfaceRepr, SurfaceParams};
use ferromol_compute::surface::{GaussianParams, MolecularSurfaceKind, MolecularSurfaceParams};
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError, ModuleType,
    Param, Versioned,
};
use ferromol_data::scene::RenderObject;

/// Gaussian surface: Mol*'s smooth molecular surface, coloured by the atom under each vertex.
pub struct GaussianSurfaceRenderer {
    ports: Ports<StructureCall>,
    resolution: Param<f64>,
    smoothness: Param<f64>,
    radius_offset: Param<f64>,
    alpha: Param<f64>,
    theme: ThemeParams,
    /// The mesh, rebuilt only when geometry parameters or the structure change.
    mesh: Memo<ferromol_data::Mesh>,
}

impl Module for GaussianSurfaceRenderer {}

impl ModuleType for GaussianSurfaceRenderer {
    const NAME: &'static str = "GaussianSurfaceRenderer";
    const DESCRIPTION: &'static str =
        "Gaussian molecular surface (Mol*'s parameters), marching cubes";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the structure to surface (first model)",
            "the surface mesh",
            Self::extent,
            Self::data,
        );
        GaussianSurfaceRenderer {
            ports,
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
            theme: ThemeParams::declare(b, "chain"),
            mesh: Memo::default(),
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
        let s = self.ports.input(ctx, r.frame)?;
        let gaussian = GaussianParams {
            resolution: ctx.param(&self.resolution) as f32,
            smoothness: ctx.param(&self.smoothness) as f32,
            radius_offset: ctx.param(&self.radius_offset) as f32,
        };
        let theme = self.theme.get(ctx);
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
        self.ports.output(ctx, key, s.version.frame, || {
            let mut o = repr::mesh_object(&s.data, (*mesh.data).clone(), theme);
            o.style.alpha = alpha;
            Ok(vec![o])
        })
    }
}

/// Molecular surface: Mol*'s solvent-excluded surface (`kind = ses`) or the solvent-accessible
/// surface (`kind = sas`) for a probe radius, coloured by the atom under each vertex.
pub struct MolecularSurfaceRenderer {
    ports: Ports<StructureCall>,
    kind: Param<String>,
    probe: Param<f64>,
    resolution: Param<f64>,
    probe_positions: Param<i64>,
    alpha: Param<f64>,
    theme: ThemeParams,
    /// The mesh, rebuilt only when geometry parameters or the structure change.
    mesh: Memo<ferromol_data::Mesh>,
}

impl Module for MolecularSurfaceRenderer {}

impl ModuleType for MolecularSurfaceRenderer {
    const NAME: &'static str = "MolecularSurface";
    const DESCRIPTION: &'static str =
        "solvent-excluded (Mol*'s molecular surface) or solvent-accessible surface, marching cubes";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the structure to surface (first model)",
            "the surface mesh",
            Self::extent,
            Self::data,
        );
        let d = MolecularSurfaceParams::default();
        MolecularSurfaceRenderer {
            ports,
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
            probe_positions: b.int(
                "probe_positions",
                "probe positions tested per circle where two enlarged atoms meet (SES)",
                d.probe_positions as i64,
                12,
                90,
            ),
            alpha: b.float("alpha", "opacity", 1.0, 0.0, 1.0),
            theme: ThemeParams::declare(b, "chain"),
            mesh: Memo::default(),
        }
    }
}

impl MolecularSurfaceRenderer {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = self.ports.input(ctx, r.frame)?;
        let kind = match ctx.param(&self.kind).as_str() {
            "sas" => MolecularSurfaceKind::Sas,
            _ => MolecularSurfaceKind::Ses,
        };
        let theme = self.theme.get(ctx);
        let p = MolecularSurfaceRepr {
            kind,
            params: MolecularSurfaceParams {
                resolution: ctx.param(&self.resolution) as f32,
                probe_radius: ctx.param(&self.probe) as f32,
                probe_positions: ctx.param(&self.probe_positions).clamp(1, 1000) as usize,
            },
            theme,
        };
        let geometry_key = key_of((
            s.version,
            ctx.changed_at(&self.kind),
            ctx.changed_at(&self.probe),
            ctx.changed_at(&self.resolution),
            ctx.changed_at(&self.probe_positions),
        ));
        let mesh = self
            .mesh
            .get_or_try::<ModuleError>(geometry_key, s.version.frame, || {
                Ok(repr::molecular_surface_mesh(&s.data, &p))
            })?;
        let alpha = ctx.param(&self.alpha) as f32;
        let key = key_of((mesh.version, ctx.params_generation()));
        self.ports.output(ctx, key, s.version.frame, || {
            let mut o = repr::mesh_object(&s.data, (*mesh.data).clone(), theme);
            o.style.alpha = alpha;
            Ok(vec![o])
        })
    }
}
