//! GROMACS TRR trajectories: full-precision positions, velocities and forces (any of them per
//! frame), box, step, time and λ, in single or double precision (XDR, big-endian).

use crate::xtc::xdr::{read_exact_at, Xdr};
use crate::{IoError, Result};
use ferromol_data::{Frame, SimBox, TrajectorySource};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// The magic number at the start of every TRR frame.
pub const TRR_MAGIC: i32 = 1993;
/// Enough bytes to hold any frame header (magic, version string, sizes, t and λ in double).
const MAX_HEADER: usize = 4 + 8 + 16 + 13 * 4 + 16;

/// The header of one TRR frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrrHeader {
    /// Bytes of box, virial, pressure, positions, velocities and forces blocks.
    pub sizes: TrrSizes,
    /// Atom count.
    pub natoms: usize,
    /// Step number.
    pub step: i64,
    /// Time in ps.
    pub time: f64,
    /// Free-energy coupling parameter λ.
    pub lambda: f64,
    /// Whether reals are 8 bytes.
    pub double: bool,
    /// Length of this header in bytes.
    pub header_len: usize,
}

/// Byte sizes of a frame's data blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TrrSizes {
    /// Box (9 reals).
    pub box_size: u32,
    /// Virial (9 reals).
    pub vir: u32,
    /// Pressure (9 reals).
    pub pres: u32,
    /// Positions.
    pub x: u32,
    /// Velocities.
    pub v: u32,
    /// Forces.
    pub f: u32,
}

impl TrrHeader {
    /// Total frame length (header plus data).
    pub fn frame_len(&self) -> u64 {
        let s = &self.sizes;
        self.header_len as u64
            + [s.box_size, s.vir, s.pres, s.x, s.v, s.f]
                .iter()
                .map(|&v| u64::from(v))
                .sum::<u64>()
    }
}

/// Parses a frame header at the start of `data` (file offset `base`).
pub fn parse_header(data: &[u8], base: u64, path: &Path) -> Result<TrrHeader> {
    let mut x = Xdr::new(data, base, path);
    let magic = x.i32("frame magic")?;
    if magic != TRR_MAGIC {
        return Err(IoError::at_byte(
            path,
            base,
            format!("not a TRR frame (magic {magic}, expected 1993)"),
        ));
    }
    let _slen = x.i32("version string length")?;
    let len = x.i32("version string")?;
    if !(0..=64).contains(&len) {
        return Err(x.err(format!("bad version string length {len}")));
    }
    let s = x.take((len as usize + 3) & !3, "version string")?;
    if &s[..len as usize] != b"GMX_trn_file" {
        return Err(x.err("version string is not GMX_trn_file"));
    }
    let mut sz = [0i32; 10];
    for (k, v) in sz.iter_mut().enumerate() {
        *v = x.i32("block sizes")?;
        if *v < 0 {
            return Err(IoError::at_byte(
                path,
                base + x.pos as u64 - 4,
                format!("negative block size {v} (field {k})"),
            ));
        }
    }
    let [ir, e, bx, vir, pres, top, sym, xs, vs, fs] = sz;
    if ir != 0 || e != 0 || top != 0 || sym != 0 {
        return Err(x.err(
            "TRR frames with input-record, energy, topology or symmetry blocks are not supported",
        ));
    }
    let natoms = x.i32("atom count")?;
    let step = x.i32("step")?;
    let _nre = x.i32("energy count")?;
    if natoms < 0 {
        return Err(x.err(format!("negative atom count {natoms}")));
    }
    let n3 = 3 * natoms as u64;
    let real = if bx != 0 {
        bx as u64 / 9
    } else if n3 > 0 && xs != 0 {
        xs as u64 / n3
    } else if n3 > 0 && vs != 0 {
        vs as u64 / n3
    } else if n3 > 0 && fs != 0 {
        fs as u64 / n3
    } else {
        4
    };
    if real != 4 && real != 8 {
        return Err(x.err("cannot tell single from double precision (block sizes inconsistent)"));
    }
    for (name, v, want) in [
        ("box", bx, 9 * real),
        ("virial", vir, 9 * real),
        ("pressure", pres, 9 * real),
        ("position", xs, n3 * real),
        ("velocity", vs, n3 * real),
        ("force", fs, n3 * real),
    ] {
        if v != 0 && v as u64 != want {
            return Err(x.err(format!("{name} block has {v} bytes, expected {want}")));
        }
    }
    let double = real == 8;
    let (time, lambda) = if double {
        (x.f64("time")?, x.f64("lambda")?)
    } else {
        (f64::from(x.f32("time")?), f64::from(x.f32("lambda")?))
    };
    Ok(TrrHeader {
        sizes: TrrSizes {
            box_size: bx as u32,
            vir: vir as u32,
            pres: pres as u32,
            x: xs as u32,
            v: vs as u32,
            f: fs as u32,
        },
        natoms: natoms as usize,
        step: i64::from(step),
        time,
        lambda,
        double,
        header_len: x.pos,
    })
}

/// Decodes one whole frame (header and data) from `data` at file offset `base`.
pub fn decode_frame(data: &[u8], base: u64, path: &Path) -> Result<Frame> {
    let h = parse_header(data, base, path)?;
    let n = h.natoms;
    let vecs = |x: &mut Xdr, size: u32, scale: f64, what: &str| -> Result<Option<Vec<[f32; 3]>>> {
        if size == 0 {
            return Ok(None);
        }
        Ok(Some(if h.double {
            x.vec3_f64(n, scale, what)?
        } else {
            x.vec3_f32(n, scale as f32, what)?
        }))
    };
    let mut x = Xdr::new(data, base, path);
    x.pos = h.header_len;
    let mut sim_box = None;
    if h.sizes.box_size != 0 {
        let v = if h.double {
            x.vec3_f64(3, 10.0, "box")?
        } else {
            x.vec3_f32(3, 10.0, "box")?
        };
        if !v.iter().flatten().all(|&c| c == 0.0) {
            sim_box = Some(SimBox::from_vectors([v[0], v[1], v[2]]));
        }
    }
    x.take((h.sizes.vir + h.sizes.pres) as usize, "virial and pressure")?;
    let positions = vecs(&mut x, h.sizes.x, 10.0, "positions")?;
    let velocities = vecs(&mut x, h.sizes.v, 10.0, "velocities")?;
    let forces = vecs(&mut x, h.sizes.f, 0.1, "forces")?;
    Ok(Frame {
        positions: positions.unwrap_or_default(),
        sim_box,
        time: Some(h.time as f32),
        step: Some(h.step),
        velocities,
        forces,
    })
}

/// Streaming TRR reader with a frame index built from headers at open.
pub struct TrrReader<R> {
    src: R,
    path: PathBuf,
    natoms: usize,
    spans: Vec<(u64, u64)>,
    headers: Vec<TrrHeader>,
    buf: Vec<u8>,
}

impl TrrReader<std::fs::File> {
    /// Opens a file by path (frames are read on demand).
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        Self::new(crate::error::open_file(path.as_ref())?, path)
    }
}

impl<R: Read + Seek> TrrReader<R> {
    /// Opens a TRR stream, indexing frames by reading only their headers.
    pub fn new(mut src: R, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let end = crate::error::stream_len(&mut src, &path)?;
        let mut off = 0u64;
        let mut spans = Vec::new();
        let mut headers = Vec::new();
        let mut head = [0u8; MAX_HEADER];
        let mut natoms = None;
        while off < end {
            src.seek(SeekFrom::Start(off))
                .map_err(|e| IoError::os(&path, e))?;
            let got = read_exact_at(&mut src, &mut head).map_err(|e| IoError::os(&path, e))?;
            let h = parse_header(&head[..got], off, &path)?;
            match natoms {
                Some(n) if n != h.natoms => {
                    return Err(IoError::at_byte(
                        &path,
                        off,
                        format!("atom count {} differs from first frame's {n}", h.natoms),
                    ))
                }
                _ => natoms = Some(h.natoms),
            }
            let len = h.frame_len();
            if len > end - off {
                return Err(IoError::at_byte(
                    &path,
                    off,
                    format!(
                        "frame {} truncated: needs {len} bytes, {} left",
                        spans.len(),
                        end - off
                    ),
                ));
            }
            spans.push((off, len));
            headers.push(h);
            off += len;
        }
        Ok(Self {
            src,
            path,
            natoms: natoms.unwrap_or(0),
            spans,
            headers,
            buf: Vec::new(),
        })
    }

    /// Frame headers, in file order (which blocks each frame has, precision, time).
    pub fn headers(&self) -> &[TrrHeader] {
        &self.headers
    }

    /// Reads frame `i`.
    pub fn read_frame(&mut self, i: usize) -> Result<Frame> {
        let &(off, len) = self.spans.get(i).ok_or_else(|| {
            IoError::whole(
                &self.path,
                format!("frame {i} out of range ({} frames)", self.spans.len()),
            )
        })?;
        self.buf.resize(len as usize, 0);
        self.src
            .seek(SeekFrom::Start(off))
            .map_err(|e| IoError::os(&self.path, e))?;
        let got =
            read_exact_at(&mut self.src, &mut self.buf).map_err(|e| IoError::os(&self.path, e))?;
        if got < self.buf.len() {
            return Err(IoError::at_byte(
                &self.path,
                off + got as u64,
                "file ends inside a frame",
            ));
        }
        decode_frame(&self.buf, off, &self.path)
    }
}

impl<R: Read + Seek + Send> TrajectorySource for TrrReader<R> {
    type Error = IoError;

    fn atom_count(&self) -> usize {
        self.natoms
    }

    fn frame_count(&self) -> usize {
        self.spans.len()
    }

    fn read_frame(&mut self, i: usize) -> Result<Frame> {
        TrrReader::read_frame(self, i)
    }
}

/// Reads every frame of TRR bytes.
pub fn read(bytes: &[u8], path: &Path) -> Result<Vec<Frame>> {
    let mut r = TrrReader::new(std::io::Cursor::new(bytes), path)?;
    (0..r.spans.len()).map(|i| r.read_frame(i)).collect()
}

/// Appends one TRR frame (Å, Å/ps, kJ/(mol·Å) converted to GROMACS units) in single or
/// double precision; absent velocities or forces are left out of the frame.
pub fn write_frame(frame: &Frame, double: bool, out: &mut Vec<u8>) {
    let n = frame.positions.len();
    let real = if double { 8 } else { 4 };
    let int = |out: &mut Vec<u8>, v: i32| out.extend_from_slice(&v.to_be_bytes());
    let r = |out: &mut Vec<u8>, v: f64| {
        if double {
            out.extend_from_slice(&v.to_be_bytes());
        } else {
            out.extend_from_slice(&(v as f32).to_be_bytes());
        }
    };
    let block = |present: bool, count: usize| {
        if present {
            (count * 3 * real) as i32
        } else {
            0
        }
    };
    let vel = frame.velocities.as_ref().filter(|v| v.len() == n);
    let frc = frame.forces.as_ref().filter(|f| f.len() == n);
    int(out, TRR_MAGIC);
    int(out, 13);
    int(out, 12);
    out.extend_from_slice(b"GMX_trn_file");
    let sizes = [
        0,
        0,
        block(frame.sim_box.is_some(), 3),
        0,
        0,
        0,
        0,
        block(n > 0, n),
        block(vel.is_some(), n),
        block(frc.is_some(), n),
    ];
    for v in sizes {
        int(out, v);
    }
    int(out, n as i32);
    int(out, frame.step.unwrap_or(0) as i32);
    int(out, 0);
    r(out, f64::from(frame.time.unwrap_or(0.0)));
    r(out, 0.0);
    let vecs = |out: &mut Vec<u8>, v: &[[f32; 3]], scale: f64| {
        for x in v.iter().flatten() {
            r(out, f64::from(*x) * scale);
        }
    };
    if let Some(b) = frame.sim_box {
        vecs(out, &b.vectors, 0.1);
    }
    vecs(out, &frame.positions, 0.1);
    if let Some(v) = vel {
        vecs(out, v, 0.1);
    }
    if let Some(f) = frc {
        vecs(out, f, 10.0);
    }
}

/// Writes frames as a TRR file.
pub fn write(frames: &[Frame], double: bool) -> Vec<u8> {
    let mut out = Vec::new();
    for f in frames {
        write_frame(f, double, &mut out);
    }
    out
}
