//! `ferromol surface IN -o OUT.{ply,obj,stl,glb}`: a molecular surface as a mesh file.

use crate::failure::{CmdResult, Failure};
use anyhow::{anyhow, Context as _};
use ferromol_compute::repr::{
    color::atom_colors, molecular_surface_mesh, surface_mesh, ColorTheme, MolecularSurfaceRepr,
    SurfaceParams,
};
use ferromol_compute::surface::{GaussianParams, MolecularSurfaceKind, MolecularSurfaceParams};
use ferromol_data::select::Selection;
use ferromol_modules::{load_structure, BondMode};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `ferromol surface`.
#[derive(clap::Args)]
pub struct SurfaceArgs {
    /// A structure file.
    input: PathBuf,
    /// The mesh to write: .ply, .obj, .stl or .glb.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Surface kind: Mol*'s Gaussian surface, the solvent-excluded or the solvent-accessible.
    #[arg(long, value_parser = ["gaussian", "ses", "sas"], default_value = "gaussian")]
    kind: String,
    /// Grid spacing in Å (default: Mol*'s automatic quality by atom count).
    #[arg(long)]
    resolution: Option<f32>,
    /// Probe radius in Å (SES/SAS).
    #[arg(long, default_value_t = 1.4)]
    probe: f32,
    /// Atoms to surface (default: the polymer, `protein or nucleic`).
    #[arg(long, value_name = "SEL", default_value = "protein or nucleic")]
    select: String,
}

/// Computes the surface, writes the mesh and prints its figures.
pub fn run(args: SurfaceArgs) -> CmdResult {
    if !(args.probe.is_finite() && (0.0..=10.0).contains(&args.probe)) {
        return Err(Failure::User(anyhow!(
            "--probe {}: give a radius between 0 and 10 Å",
            args.probe
        )));
    }
    if let Some(r) = args.resolution {
        if !(r.is_finite() && r > 0.0) {
            return Err(Failure::User(anyhow!(
                "--resolution {r}: give a positive spacing in Å"
            )));
        }
    }
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !["ply", "obj", "stl", "glb"].contains(&ext.as_str()) {
        return Err(Failure::User(anyhow!(
            "{}: write .ply, .obj, .stl or .glb",
            args.output.display()
        )));
    }
    let (s, _) = load_structure(&args.input, BondMode::None)?;
    let sel =
        Selection::parse(&args.select).map_err(|e| anyhow!("--select `{}`: {e}", args.select))?;
    let s = s.subset(&sel.evaluate(&s));
    if s.atom_count() == 0 {
        return Err(Failure::User(anyhow!(
            "--select `{}` picks no atoms",
            args.select
        )));
    }
    let started = Instant::now();
    let resolution = args.resolution.unwrap_or(0.0);
    let mut mesh = match args.kind.as_str() {
        "gaussian" => surface_mesh(
            &s,
            &SurfaceParams {
                gaussian: GaussianParams {
                    resolution,
                    ..GaussianParams::default()
                },
                theme: ColorTheme::Chain,
            },
        ),
        kind => molecular_surface_mesh(
            &s,
            &MolecularSurfaceRepr {
                kind: if kind == "sas" {
                    MolecularSurfaceKind::Sas
                } else {
                    MolecularSurfaceKind::Ses
                },
                params: MolecularSurfaceParams {
                    resolution,
                    probe_radius: args.probe,
                },
                theme: ColorTheme::Chain,
            },
        ),
    };
    let elapsed = started.elapsed();
    // Vertex colours from the atom under each vertex, for viewers that show them.
    if let Some(groups) = &mesh.groups {
        let colors = atom_colors(&s, ColorTheme::Chain);
        mesh.colors = Some(
            groups
                .iter()
                .map(|g| {
                    colors.get(*g as usize).map_or([200, 200, 200, 255], |c| {
                        c.map(|v| (v * 255.0).round() as u8)
                    })
                })
                .collect(),
        );
    }
    let bytes = match ext.as_str() {
        "ply" => ferromol_io::mesh_out::write_ply(&mesh),
        "obj" => ferromol_io::mesh_out::write_obj(&mesh).into_bytes(),
        "stl" => ferromol_io::mesh_out::write_stl(&mesh),
        _ => ferromol_io::mesh_out::write_glb(&mesh),
    };
    std::fs::write(&args.output, bytes)
        .with_context(|| format!("writing {}", args.output.display()))?;
    println!("atoms          {}", s.atom_count());
    println!("triangles      {}", mesh.triangle_count());
    println!("area           {:.1} Å²", mesh.area());
    println!("volume         {:.1} Å³", mesh.enclosed_volume());
    println!("time           {:.1} ms", elapsed.as_secs_f64() * 1e3);
    Ok(())
}
