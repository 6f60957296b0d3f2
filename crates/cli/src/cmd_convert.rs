//! `ferromol convert IN OUT`: between structure, trajectory and particle formats, optionally
//! keeping a selection and a range of frames.

use crate::failure::{CmdResult, Failure};
use anyhow::{anyhow, bail, Context as _};
use ferromol_data::merge::concat_models;
use ferromol_data::select::Selection;
use ferromol_data::{Colours, Element, Frame, ParticleFrame, ParticleList, Radii, Structure};
use ferromol_io::detect::format_from_name;
use ferromol_io::open::open_trajectory;
use ferromol_io::Format;
use ferromol_modules::{load_structure, BondMode};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `ferromol convert`.
#[derive(clap::Args)]
pub struct ConvertArgs {
    /// Input: a structure file, or a trajectory with `--topology`.
    input: PathBuf,
    /// Output; the format follows the extension: pdb, cif, xyz, gro, xtc, trr, dcd, mmpld.
    output: PathBuf,
    /// Keep only the atoms of this selection (e.g. `protein and not hydrogen`).
    #[arg(long, value_name = "SEL")]
    select: Option<String>,
    /// Frames to keep, Python-style START:STOP:STEP (e.g. `0:10`, `::5`, `-1:`).
    #[arg(long, value_name = "START:STOP:STEP")]
    frames: Option<String>,
    /// Topology for a trajectory input (PDB, GRO, PSF, prmtop, …).
    #[arg(long, value_name = "FILE")]
    topology: Option<PathBuf>,
}

/// Frame indices `START:STOP:STEP` selects out of `count`, with Python's slice rules.
pub fn frame_range(spec: &str, count: usize) -> anyhow::Result<Vec<usize>> {
    let parts: Vec<&str> = spec.split(':').collect();
    if parts.is_empty() || parts.len() > 3 {
        bail!("--frames `{spec}`: expected START:STOP:STEP");
    }
    let num = |s: &str, what: &str| -> anyhow::Result<Option<i64>> {
        let s = s.trim();
        if s.is_empty() {
            return Ok(None);
        }
        s.parse::<i64>()
            .map(Some)
            .map_err(|_| anyhow!("--frames `{spec}`: {what} `{s}` is not an integer"))
    };
    let n = count as i64;
    let step = num(parts.get(2).copied().unwrap_or(""), "step")?.unwrap_or(1);
    if step <= 0 {
        bail!("--frames `{spec}`: the step must be positive");
    }
    let clamp = |v: i64| if v < 0 { (v + n).max(0) } else { v.min(n) };
    let start = num(parts[0], "start")?.map(clamp).unwrap_or(0);
    // A lone index (`5`) means just that frame.
    let stop = if parts.len() == 1 {
        start + 1
    } else {
        num(parts[1], "stop")?.map(clamp).unwrap_or(n)
    };
    Ok((start..stop.min(n))
        .step_by(step as usize)
        .map(|i| i as usize)
        .collect())
}

/// The topology and the frames to convert.
fn gather(args: &ConvertArgs) -> anyhow::Result<(Structure, Vec<Frame>)> {
    let (structure, mut traj) = match &args.topology {
        Some(top) => {
            let (s, _) = load_structure(top, BondMode::File)?;
            let (_, t) = open_trajectory(&args.input)?;
            (s, t)
        }
        None => {
            let (s, _) = load_structure(&args.input, BondMode::File)
                .map_err(|e| anyhow!("{e} (for a trajectory give its topology with --topology)"))?;
            let (_, t) = open_trajectory(&args.input)?;
            let frames = t.frame_count();
            // Equal-sized models are frames: keep one model as the topology.
            let s = if frames > 1 && s.model_count() == frames {
                let keep: Vec<bool> = (0..s.atom_count())
                    .map(|i| s.model_atoms(0).contains(&(i as u32)))
                    .collect();
                s.subset(&keep)
            } else {
                s
            };
            (s, t)
        }
    };
    if traj.atom_count() != structure.atom_count() {
        bail!(
            "the topology has {} atoms but the frames {}",
            structure.atom_count(),
            traj.atom_count()
        );
    }
    let indices = match &args.frames {
        Some(spec) => frame_range(spec, traj.frame_count())?,
        None => (0..traj.frame_count()).collect(),
    };
    let mut frames = Vec::with_capacity(indices.len());
    for i in indices {
        frames.push(traj.read_frame(i)?);
    }
    Ok((structure, frames))
}

fn with_positions(s: &Structure, f: &Frame) -> Structure {
    let mut out = s.clone();
    out.atoms.position = f.positions.clone();
    out
}

/// One particle list per element, with its van der Waals radius and CPK colour.
fn particles(s: &Structure, f: &Frame) -> ParticleFrame {
    let mut by_element: BTreeMap<Element, Vec<[f32; 3]>> = BTreeMap::new();
    for (e, p) in s.atoms.element.iter().zip(&f.positions) {
        by_element.entry(*e).or_default().push(*p);
    }
    let lists: Vec<ParticleList> = by_element
        .into_iter()
        .map(|(e, positions)| {
            let [r, g, b] = e.cpk_rgb();
            ParticleList {
                bbox: ferromol_data::bounds_of(&positions),
                positions,
                radii: Radii::Global(e.vdw_radius()),
                colours: Colours::Global([r, g, b, 255]),
                ids: None,
            }
        })
        .collect();
    let bbox = ferromol_data::bounds_of(&f.positions).unwrap_or(([0.0; 3], [0.0; 3]));
    let pad = 2.0;
    let clip = (bbox.0.map(|v| v - pad), bbox.1.map(|v| v + pad));
    ParticleFrame {
        lists,
        bbox,
        clip_box: clip,
        time: f.time,
    }
}

fn write_output(out: &Path, format: Format, s: &Structure, frames: &[Frame]) -> anyhow::Result<()> {
    let many = || concat_models(frames.iter().map(|f| with_positions(s, f)));
    let bytes: Vec<u8> = match format {
        Format::Pdb => ferromol_io::pdb::write(&many()).into_bytes(),
        Format::MmCif => ferromol_io::cif::write_mmcif(&many()).into_bytes(),
        Format::Xyz => {
            let positions: Vec<Vec<[f32; 3]>> =
                frames.iter().map(|f| f.positions.clone()).collect();
            ferromol_io::xyz::write_frames(s, &positions, &s.title).into_bytes()
        }
        Format::Gro => ferromol_io::gro::write(s, frames, &s.title).into_bytes(),
        Format::Dcd => ferromol_io::dcd::write(
            frames,
            &ferromol_io::dcd::DcdWriteOptions {
                big_endian: false,
                marker64: false,
                istart: 0,
                nsavc: 1,
                delta: 1.0,
                title: vec![format!("written by ferromol {}", env!("CARGO_PKG_VERSION"))],
            },
        ),
        Format::Xtc => ferromol_io::xtc::write(frames, 1000.0)?,
        Format::Trr => ferromol_io::trr::write(frames, false),
        Format::Mmpld => {
            let pf: Vec<ParticleFrame> = frames.iter().map(|f| particles(s, f)).collect();
            ferromol_io::mmpld::write(&pf, 103, &[])?
        }
        other => bail!(
            "cannot write {} files (pdb, cif, xyz, gro, xtc, trr, dcd and mmpld can be written)",
            other.name()
        ),
    };
    std::fs::write(out, bytes).with_context(|| format!("writing {}", out.display()))
}

/// Converts the input to the output's format.
pub fn run(args: ConvertArgs) -> CmdResult {
    let format = format_from_name(&args.output).ok_or_else(|| {
        Failure::User(anyhow!(
            "{}: cannot tell the output format from the name",
            args.output.display()
        ))
    })?;
    let (mut structure, mut frames) = gather(&args)?;
    if let Some(text) = &args.select {
        let sel = Selection::parse(text).map_err(|e| anyhow!("--select `{text}`: {e}"))?;
        let keep = sel.evaluate(&structure);
        structure = structure.subset(&keep);
        for f in &mut frames {
            f.positions = f
                .positions
                .iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(p, _)| *p)
                .collect();
            f.velocities = None;
            f.forces = None;
        }
    }
    if frames.is_empty() {
        return Err(Failure::User(anyhow!("no frames selected")));
    }
    write_output(&args.output, format, &structure, &frames)?;
    eprintln!(
        "wrote {} ({} atoms, {} frame{})",
        args.output.display(),
        structure.atom_count(),
        frames.len(),
        if frames.len() == 1 { "" } else { "s" }
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::frame_range;

    #[test]
    fn python_slices() {
        assert_eq!(frame_range("0:3", 10).unwrap(), vec![0, 1, 2]);
        assert_eq!(frame_range("::4", 10).unwrap(), vec![0, 4, 8]);
        assert_eq!(frame_range("-2:", 10).unwrap(), vec![8, 9]);
        assert_eq!(frame_range("5", 10).unwrap(), vec![5]);
        assert_eq!(frame_range("8:100", 10).unwrap(), vec![8, 9]);
        assert!(frame_range("::0", 10).is_err());
        assert!(frame_range("a:b", 10).is_err());
    }
}
