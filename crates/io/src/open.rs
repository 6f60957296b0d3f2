//! Opening any supported file as the data kind it holds: trajectories (streamed where the
//! format allows), volumes and particle frames.

use crate::detect::{detect, format_from_content, format_from_name, read_bytes, Format};
use crate::{compress, IoError, Result};
use ferromol_data::{Frame, ParticleFrame, SimBox, Structure, TrajectorySource, Volume};
use std::fs::File;
use std::io::{BufReader, Cursor, Read, Seek};
use std::path::Path;

/// Anything a streaming reader can read and seek.
pub trait ReadSeek: Read + Seek + Send {}
impl<T: Read + Seek + Send> ReadSeek for T {}

/// A trajectory of any format, read frame by frame.
pub type DynTrajectory = Box<dyn TrajectorySource<Error = IoError>>;

/// Frames held in memory (text formats that list every frame in full).
struct InMemory {
    frames: Vec<Frame>,
    path: std::path::PathBuf,
}

impl TrajectorySource for InMemory {
    type Error = IoError;

    fn atom_count(&self) -> usize {
        self.frames.first().map_or(0, Frame::atom_count)
    }

    fn frame_count(&self) -> usize {
        self.frames.len()
    }

    fn read_frame(&mut self, i: usize) -> Result<Frame> {
        self.frames.get(i).cloned().ok_or_else(|| {
            IoError::whole(
                &self.path,
                format!("frame {i} out of range ({} frames)", self.frames.len()),
            )
        })
    }
}

/// Opens a file for seeking: the file itself when uncompressed, its decompressed bytes otherwise.
fn open_seekable(path: &Path) -> Result<(Box<dyn ReadSeek>, Vec<u8>)> {
    let mut file = File::open(path).map_err(|e| IoError::os(path, e))?;
    let mut head = vec![0u8; 4096];
    let n = read_up_to(&mut file, &mut head).map_err(|e| IoError::os(path, e))?;
    head.truncate(n);
    if compress::detect(&head) == compress::Compression::None {
        file.rewind().map_err(|e| IoError::os(path, e))?;
        Ok((Box::new(BufReader::with_capacity(1 << 20, file)), head))
    } else {
        let bytes = read_bytes(path)?;
        let head = bytes[..bytes.len().min(4096)].to_vec();
        Ok((Box::new(Cursor::new(bytes)), head))
    }
}

fn read_up_to(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..])? {
            0 => break,
            n => got += n,
        }
    }
    Ok(got)
}

fn structure_frames(s: &Structure) -> Vec<Frame> {
    // Models of equal size are frames (NMR ensembles), as MDAnalysis reads them.
    let n = s.model_count().max(1);
    let per = s.atom_count() / n;
    if n == 1 || (0..n).any(|m| s.model_atoms(m).len() != per) {
        return vec![Frame {
            positions: s.atoms.position.clone(),
            ..Frame::default()
        }];
    }
    (0..n)
        .map(|m| {
            let r = s.model_atoms(m);
            Frame {
                positions: s.atoms.position[r.start as usize..r.end as usize].to_vec(),
                ..Frame::default()
            }
        })
        .collect()
}

/// Opens any file with coordinates as a trajectory: XTC, TRR and DCD stream from disk; GRO,
/// XYZ, LAMMPS dumps and multi-model structure files are read whole.
pub fn open_trajectory(path: &Path) -> Result<(Format, DynTrajectory)> {
    let (src, head) = open_seekable(path)?;
    let format = format_from_content(&head)
        .or_else(|| format_from_name(path))
        .ok_or_else(|| IoError::whole(path, "unrecognised trajectory format"))?;
    let traj: DynTrajectory = match format {
        Format::Xtc => Box::new(crate::xtc::XtcReader::new(src, path)?),
        Format::Trr => Box::new(crate::trr::TrrReader::new(src, path)?),
        Format::Dcd => Box::new(crate::dcd::DcdReader::new(src, path)?),
        Format::AmberNetcdf => Box::new(crate::netcdf::AmberNetcdfReader::new(src, path)?),
        _ => {
            drop(src);
            let bytes = read_bytes(path)?;
            let frames = in_memory_frames(&bytes, format, path)?;
            Box::new(InMemory {
                frames,
                path: path.to_path_buf(),
            })
        }
    };
    Ok((format, traj))
}

fn in_memory_frames(bytes: &[u8], format: Format, path: &Path) -> Result<Vec<Frame>> {
    Ok(match format {
        Format::Gro => crate::gro::read(bytes, path)?.trajectory.frames,
        Format::Xyz => crate::xyz::read(bytes, path)?
            .frames
            .into_iter()
            .map(|f| Frame {
                positions: f.positions,
                sim_box: f.lattice.map(SimBox::from_vectors),
                ..Frame::default()
            })
            .collect(),
        Format::LammpsDump => crate::lammps::read_dump(bytes, path)?
            .frames
            .into_iter()
            .map(|f| Frame {
                positions: f.positions,
                sim_box: Some(SimBox::from_vectors(f.simbox.vectors)),
                step: Some(f.timestep),
                ..Frame::default()
            })
            .collect(),
        other => structure_frames(&crate::detect::structure_from_bytes(bytes, other, path)?),
    })
}

/// Reads a density map or grid (CCP4/MRC, OpenDX, Gaussian cube: its first volume).
pub fn read_volume(path: &Path) -> Result<Volume> {
    let bytes = read_bytes(path)?;
    match detect(&bytes, path)? {
        Format::Ccp4 => Ok(crate::ccp4::read(&bytes, path)?.volume),
        Format::Dx => crate::dx::read(&bytes, path),
        Format::Cube => crate::cube::read(&bytes, path)?
            .volumes
            .into_iter()
            .next()
            .ok_or_else(|| IoError::whole(path, "the cube file holds no volume")),
        other => Err(IoError::whole(
            path,
            format!("a {} file holds no volume", other.name()),
        )),
    }
}

/// Particle frames of an MMPLD file, read on demand.
pub fn open_particles(path: &Path) -> Result<crate::mmpld::MmpldReader<Box<dyn ReadSeek>>> {
    let (src, _) = open_seekable(path)?;
    crate::mmpld::MmpldReader::new(src, path)
}

/// Reads one particle frame of an MMPLD file.
pub fn read_particle_frame(path: &Path, frame: usize) -> Result<ParticleFrame> {
    open_particles(path)?.read_frame(frame)
}
