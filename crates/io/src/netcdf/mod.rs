//! AMBER NetCDF trajectories (and restarts) on a NetCDF-3 reader of our own.
//!
//! No pure-Rust NetCDF crate is both well kept and complete for this (the `netcdf` crate binds
//! the C library; `netcdf3` is a one-person project without CDF-5), and the part AMBER needs —
//! the NetCDF-3 header and fixed-layout record variables — is small, so ferromol reads it itself.

pub mod header;

use crate::{IoError, Result};
use ferromol_data::{Frame, SimBox, TrajectorySource};
use header::{number, Header, NcType, NeedMore, Var};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// kcal → kJ, for forces (ferromol's frames hold kJ/(mol·Å)).
const KCAL_TO_KJ: f64 = 4.184;

/// Streaming reader of an AMBER NetCDF trajectory with random access to frames.
pub struct AmberNetcdfReader<R> {
    src: R,
    path: PathBuf,
    header: Header,
    atoms: usize,
    frames: usize,
    record_size: u64,
    file_len: u64,
}

fn read_header<R: Read + Seek>(src: &mut R, path: &Path, file_len: u64) -> Result<Header> {
    let mut want = 64 * 1024u64;
    loop {
        let n = want.min(file_len) as usize;
        let mut buf = vec![0u8; n];
        src.seek(SeekFrom::Start(0))
            .map_err(|e| IoError::os(path, e))?;
        src.read_exact(&mut buf).map_err(|e| IoError::os(path, e))?;
        match header::parse(&buf, path, file_len) {
            Ok(h) => return Ok(h),
            Err(Ok(e)) => return Err(e),
            Err(Err(NeedMore)) if (n as u64) < file_len => want *= 4,
            Err(Err(NeedMore)) => {
                return Err(IoError::at_byte(
                    path,
                    file_len,
                    "the NetCDF header is truncated",
                ))
            }
        }
    }
}

impl<R: Read + Seek> AmberNetcdfReader<R> {
    /// Opens an AMBER NetCDF stream: parses the header and checks the AMBER layout.
    pub fn new(mut src: R, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let file_len = src
            .seek(SeekFrom::End(0))
            .map_err(|e| IoError::os(&path, e))?;
        let header = read_header(&mut src, &path, file_len)?;
        let coords = header.var("coordinates").ok_or_else(|| {
            IoError::whole(
                &path,
                "no `coordinates` variable: not an AMBER NetCDF trajectory",
            )
        })?;
        let is_record = header.is_record(coords);
        let shape: Vec<u64> = coords.dims.iter().map(|&d| header.dims[d].len).collect();
        let (atoms, spatial) = match (is_record, shape.as_slice()) {
            (true, [_, a, s]) | (false, [a, s]) => (*a, *s),
            _ => {
                return Err(IoError::whole(
                    &path,
                    format!("`coordinates` has shape {shape:?}, not (frame,) atom, spatial"),
                ))
            }
        };
        if spatial != 3 {
            return Err(IoError::whole(
                &path,
                format!("the spatial dimension is {spatial}, not 3"),
            ));
        }
        if !matches!(coords.ty, NcType::Float | NcType::Double) {
            return Err(IoError::whole(&path, "`coordinates` is not floating point"));
        }
        let record_size = header.record_size();
        let frames = if !is_record {
            1
        } else {
            // Streaming writers leave the record count at -1; trust the file length then, and
            // in any case serve only records that lie wholly inside the file.
            let fit = file_len
                .saturating_sub(coords.begin)
                .saturating_add(record_size.saturating_sub(coords.vsize))
                .checked_div(record_size)
                .unwrap_or(0);
            if header.records == u64::from(u32::MAX) {
                fit
            } else {
                header.records.min(fit)
            }
        };
        if header
            .text_attr("Conventions")
            .is_some_and(|c| !c.contains("AMBER"))
        {
            tracing::warn!(file = %path.display(), "NetCDF file without AMBER conventions; reading `coordinates` anyway");
        }
        Ok(Self {
            src,
            path,
            atoms: atoms as usize,
            frames: frames as usize,
            record_size,
            file_len,
            header,
        })
    }

    /// The parsed NetCDF header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    fn read_var(&mut self, v: &Var, frame: usize) -> Result<Vec<f64>> {
        let skip = usize::from(self.header.is_record(v));
        let count = v.dims[skip..]
            .iter()
            .try_fold(1u64, |acc, &d| acc.checked_mul(self.header.dims[d].len));
        let bytes = count.and_then(|c| c.checked_mul(v.ty.size()));
        let offset = (frame as u64)
            .checked_mul(if skip == 1 { self.record_size } else { 0 })
            .and_then(|o| o.checked_add(v.begin));
        // Sizes come from the header: never allocate more than the file can back.
        let (count, bytes, offset) = match (count, bytes, offset) {
            (Some(c), Some(b), Some(o))
                if o.checked_add(b).is_some_and(|end| end <= self.file_len) =>
            {
                (c, b, o)
            }
            _ => {
                return Err(IoError::at_byte(
                    &self.path,
                    v.begin,
                    format!(
                        "variable `{}` of frame {frame} lies beyond the end of the file",
                        v.name
                    ),
                ))
            }
        };
        let mut buf = vec![0u8; bytes as usize];
        self.src
            .seek(SeekFrom::Start(offset))
            .map_err(|e| IoError::os(&self.path, e))?;
        self.src.read_exact(&mut buf).map_err(|_| {
            IoError::at_byte(
                &self.path,
                offset,
                format!("variable `{}` of frame {frame} is truncated", v.name),
            )
        })?;
        let scale = v.number_attr("scale_factor").unwrap_or(1.0);
        Ok((0..count as usize)
            .map(|i| number(&buf, i, v.ty) * scale)
            .collect())
    }

    fn triples(&mut self, name: &str, frame: usize, unit: f64) -> Result<Option<Vec<[f32; 3]>>> {
        let Some(v) = self.header.var(name).cloned() else {
            return Ok(None);
        };
        let vals = self.read_var(&v, frame)?;
        Ok(Some(
            vals.chunks_exact(3)
                .map(|c| {
                    [
                        (c[0] * unit) as f32,
                        (c[1] * unit) as f32,
                        (c[2] * unit) as f32,
                    ]
                })
                .collect(),
        ))
    }

    /// Reads frame `i`.
    pub fn read_frame(&mut self, i: usize) -> Result<Frame> {
        if i >= self.frames {
            return Err(IoError::whole(
                &self.path,
                format!("frame {i} out of range ({} frames)", self.frames),
            ));
        }
        let positions = self
            .triples("coordinates", i, 1.0)?
            .expect("checked at open");
        let velocities = self.triples("velocities", i, 1.0)?;
        let forces = self.triples("forces", i, KCAL_TO_KJ)?;
        let time = match self.header.var("time").cloned() {
            Some(v) => self.read_var(&v, i)?.first().map(|t| *t as f32),
            None => None,
        };
        let lengths = match self.header.var("cell_lengths").cloned() {
            Some(v) => Some(self.read_var(&v, i)?),
            None => None,
        };
        let angles = match self.header.var("cell_angles").cloned() {
            Some(v) => Some(self.read_var(&v, i)?),
            None => None,
        };
        let sim_box = match (lengths, angles) {
            (Some(l), Some(a)) if l.len() == 3 && a.len() == 3 && l.iter().all(|x| *x > 0.0) => {
                Some(SimBox::from_lengths_angles(
                    [l[0] as f32, l[1] as f32, l[2] as f32],
                    [a[0] as f32, a[1] as f32, a[2] as f32],
                ))
            }
            _ => None,
        };
        Ok(Frame {
            positions,
            sim_box,
            time,
            step: None,
            velocities,
            forces,
        })
    }
}

impl<R: Read + Seek + Send> TrajectorySource for AmberNetcdfReader<R> {
    type Error = IoError;

    fn atom_count(&self) -> usize {
        self.atoms
    }

    fn frame_count(&self) -> usize {
        self.frames
    }

    fn read_frame(&mut self, i: usize) -> Result<Frame> {
        AmberNetcdfReader::read_frame(self, i)
    }
}

/// Reads every frame of an AMBER NetCDF file held in memory.
pub fn read(bytes: &[u8], path: &Path) -> Result<Vec<Frame>> {
    let mut r = AmberNetcdfReader::new(std::io::Cursor::new(bytes), path)?;
    (0..r.frames).map(|i| r.read_frame(i)).collect()
}
