//! `ferromol info FILE`: what a file holds, as text or one JSON object.

use crate::failure::CmdResult;
use ferromol_data::Structure;
use ferromol_io::open::{open_particles, open_trajectory, read_volume};
use ferromol_io::Format;
use ferromol_modules::{load_structure, BondMode};
use serde::Serialize;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Arguments of `ferromol info`.
#[derive(clap::Args)]
pub struct InfoArgs {
    /// The file to describe (any supported format, gzip/bzip2 too).
    file: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// The facts `info` reports; counts a format cannot know are `null`.
#[derive(Serialize, Default)]
struct Info {
    file: String,
    format: &'static str,
    atoms: Option<usize>,
    residues: Option<usize>,
    chains: Option<usize>,
    models: Option<usize>,
    frames: Option<usize>,
    bonds: Option<usize>,
    #[serde(rename = "box")]
    sim_box: Option<Value>,
    bounds: Option<Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    volume: Option<Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    particle_lists: Option<usize>,
}

fn bounds_json(b: Option<([f32; 3], [f32; 3])>) -> Option<Value> {
    b.map(|(min, max)| json!({ "min": min, "max": max }))
}

fn box_json(lengths: [f32; 3], angles: [f32; 3]) -> Value {
    json!({ "lengths": lengths, "angles": angles })
}

/// Per-model figures, as structural biologists count them: atoms, residues and distinct author
/// chains of the first model (the others are usually copies: NMR ensembles, frames).
fn structure_info(info: &mut Info, s: &Structure) {
    let first_atoms = if s.model_count() > 0 {
        s.model_atoms(0).len()
    } else {
        0
    };
    let first_residues = if s.model_count() > 0 {
        s.model_residues(0).len()
    } else {
        0
    };
    info.atoms = Some(first_atoms);
    info.residues = Some(first_residues);
    info.chains = Some(if s.model_count() > 0 {
        s.author_chain_names(0).len()
    } else {
        0
    });
    info.models = Some(s.model_count());
    let first = if s.model_count() > 0 {
        s.model_atoms(0)
    } else {
        0..0
    };
    info.bonds = Some(
        s.bonds
            .iter()
            .filter(|b| first.contains(&b.a) && first.contains(&b.b))
            .count(),
    );
    info.bounds = bounds_json(s.bounds());
    info.sim_box = s.cell.as_ref().map(|c| box_json(c.lengths, c.angles));
}

fn trajectory_info(info: &mut Info, path: &Path) -> anyhow::Result<()> {
    let (_, mut t) = open_trajectory(path)?;
    info.frames = Some(t.frame_count());
    info.atoms.get_or_insert(t.atom_count());
    if t.frame_count() > 0 {
        let f = t.read_frame(0)?;
        if let Some(b) = f.sim_box {
            let (l, a) = b.lengths_angles();
            info.sim_box = Some(box_json(l, a));
        }
        if info.bounds.is_none() {
            info.bounds = bounds_json(ferromol_data::bounds_of(&f.positions));
        }
    }
    Ok(())
}

fn gather(path: &Path) -> anyhow::Result<Info> {
    let bytes = ferromol_io::read_bytes(path)?;
    let format = ferromol_io::detect(&bytes, path)?;
    drop(bytes);
    let mut info = Info {
        file: path.display().to_string(),
        format: format.name(),
        ..Info::default()
    };
    match format {
        Format::Xtc | Format::Trr | Format::Dcd | Format::AmberNetcdf => {
            trajectory_info(&mut info, path)?
        }
        Format::Mmpld => {
            let mut r = open_particles(path)?;
            info.frames = Some(r.frame_count());
            let h = r.header().clone();
            info.bounds = bounds_json(Some(h.bbox));
            if r.frame_count() > 0 {
                let f = r.read_frame(0)?;
                info.atoms = Some(f.particle_count());
                info.particle_lists = Some(f.lists.len());
            }
        }
        Format::Ccp4 | Format::Dx => info.volume = Some(volume_json(path)?),
        _ => {
            let (s, _) = load_structure(path, BondMode::Auto)?;
            structure_info(&mut info, &s);
            if matches!(format, Format::Psf | Format::Prmtop) {
                // Topology files carry no coordinates.
                info.bounds = None;
                info.frames = Some(0);
            } else {
                trajectory_info(&mut info, path)?;
            }
            if format == Format::Cube {
                info.volume = Some(volume_json(path)?);
            }
        }
    }
    Ok(info)
}

fn volume_json(path: &Path) -> anyhow::Result<Value> {
    let v = read_volume(path)?;
    Ok(json!({
        "dims": v.dims,
        "origin": v.origin,
        "voxel_axes": v.axes,
        "min": v.stats.min,
        "max": v.stats.max,
        "mean": v.stats.mean,
        "rms": v.stats.rms,
    }))
}

/// Prints what the file holds.
pub fn run(args: InfoArgs) -> CmdResult {
    let info = gather(&args.file)?;
    if args.json {
        println!("{}", serde_json::to_string(&info)?);
        return Ok(());
    }
    let value = serde_json::to_value(&info)?;
    for (k, v) in value.as_object().expect("Info serialises to an object") {
        let shown = match v {
            Value::Null => "-".to_string(),
            Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        println!("{k:<15}{shown}");
    }
    Ok(())
}
