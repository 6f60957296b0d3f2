//! CHARMM / NAMD / LAMMPS DCD trajectories: Fortran unformatted records in either byte order,
//! with 32- or 64-bit record markers, optional unit cell, 4th dimension and fixed atoms.

use crate::xtc::xdr::read_exact_at;
use crate::{IoError, Result};
use ferromol_data::{Frame, SimBox, TrajectorySource};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// One AKMA time unit in ps (CHARMM stores the time step in AKMA units).
pub const AKMA_PS: f64 = 4.888821e-2;

/// What the DCD header says about the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct DcdHeader {
    /// Atoms per frame.
    pub natoms: usize,
    /// Frame count claimed in the header (files being written may claim fewer or zero).
    pub nset: i32,
    /// Step of the first frame.
    pub istart: i32,
    /// Steps between frames.
    pub nsavc: i32,
    /// Integration time step in AKMA units (or the writer's own unit for LAMMPS).
    pub delta: f64,
    /// Whether the CHARMM extensions are on (nonzero version field).
    pub charmm: bool,
    /// CHARMM version number field.
    pub charmm_version: i32,
    /// Whether every frame carries a unit-cell record.
    pub has_unit_cell: bool,
    /// Whether frames carry a fourth coordinate record (skipped).
    pub has_4d: bool,
    /// Fixed-atom count (those atoms appear only in the first frame).
    pub fixed_atoms: usize,
    /// Title lines.
    pub title: Vec<String>,
    /// Whether the file is big-endian.
    pub big_endian: bool,
    /// Whether record markers are 64-bit.
    pub marker64: bool,
}

#[derive(Debug, Clone, Copy)]
struct Layout {
    big: bool,
    m: usize,
}

impl Layout {
    fn i32(&self, b: &[u8]) -> i32 {
        let a = [b[0], b[1], b[2], b[3]];
        if self.big {
            i32::from_be_bytes(a)
        } else {
            i32::from_le_bytes(a)
        }
    }
    fn f32(&self, b: &[u8]) -> f32 {
        f32::from_bits(self.i32(b) as u32)
    }
    fn f64(&self, b: &[u8]) -> f64 {
        let a: [u8; 8] = b[..8].try_into().expect("8 bytes");
        if self.big {
            f64::from_be_bytes(a)
        } else {
            f64::from_le_bytes(a)
        }
    }
    fn marker(&self, b: &[u8]) -> i64 {
        if self.m == 4 {
            i64::from(self.i32(b))
        } else {
            let a: [u8; 8] = b[..8].try_into().expect("8 bytes");
            if self.big {
                i64::from_be_bytes(a)
            } else {
                i64::from_le_bytes(a)
            }
        }
    }
}

/// Cursor over Fortran records of the header part.
struct Records<'a> {
    data: &'a [u8],
    pos: usize,
    lay: Layout,
    path: &'a Path,
}

impl<'a> Records<'a> {
    /// The payload of the next record, checking both markers.
    fn next(&mut self, what: &str) -> Result<&'a [u8]> {
        let m = self.lay.m;
        let start = self.pos;
        if self.data.len() - self.pos < m {
            return Err(IoError::at_byte(
                self.path,
                start as u64,
                format!("file ends before the {what} record"),
            ));
        }
        let len = self.lay.marker(&self.data[self.pos..]);
        if len < 0 || len as u64 > (self.data.len() - self.pos - m) as u64 {
            return Err(IoError::at_byte(
                self.path,
                start as u64,
                format!("bad {what} record length {len}"),
            ));
        }
        let len = len as usize;
        let body = self.pos + m;
        if self.data.len() - body - len < m
            || self.lay.marker(&self.data[body + len..]) != len as i64
        {
            return Err(IoError::at_byte(
                self.path,
                (body + len) as u64,
                format!("{what} record's end marker does not match its length {len}"),
            ));
        }
        self.pos = body + len + m;
        Ok(&self.data[body..body + len])
    }
}

/// Parses the header from the start of the file; returns it with the free-atom indices and the
/// byte offset where the first frame starts.
fn parse_header(data: &[u8], path: &Path) -> Result<(DcdHeader, Vec<u32>, usize)> {
    if data.len() < 8 {
        return Err(IoError::at_byte(path, 0, "too short for a DCD file"));
    }
    let w32 = |b: &[u8]| [b[0], b[1], b[2], b[3]];
    let lay = if u32::from_le_bytes(w32(data)) == 84 && &data[4..8] == b"CORD" {
        Layout { big: false, m: 4 }
    } else if u32::from_be_bytes(w32(data)) == 84 && &data[4..8] == b"CORD" {
        Layout { big: true, m: 4 }
    } else if data.len() >= 12
        && &data[8..12] == b"CORD"
        && u64::from_le_bytes(data[..8].try_into().expect("8")) == 84
    {
        Layout { big: false, m: 8 }
    } else if data.len() >= 12
        && &data[8..12] == b"CORD"
        && u64::from_be_bytes(data[..8].try_into().expect("8")) == 84
    {
        Layout { big: true, m: 8 }
    } else {
        return Err(IoError::at_byte(
            path,
            0,
            "not a DCD file (no 84-byte CORD header record)",
        ));
    };
    let mut r = Records {
        data,
        pos: 0,
        lay,
        path,
    };
    let h = r.next("header")?;
    let ic: Vec<i32> = (0..20).map(|k| lay.i32(&h[4 + 4 * k..])).collect();
    let charmm_version = ic[19];
    let charmm = charmm_version != 0;
    let delta = if charmm {
        f64::from(lay.f32(&h[4 + 36..]))
    } else {
        lay.f64(&h[4 + 36..])
    };
    let fixed = ic[8];
    let title_rec = r.next("title")?;
    let mut title = Vec::new();
    if title_rec.len() >= 4 {
        let nt = lay.i32(title_rec).max(0) as usize;
        for line in title_rec[4..].chunks(80).take(nt) {
            title.push(
                String::from_utf8_lossy(line)
                    .trim_end_matches(['\0', ' '])
                    .to_string(),
            );
        }
    }
    let na = r.next("atom count")?;
    if na.len() != 4 {
        return Err(IoError::at_byte(
            path,
            r.pos as u64,
            format!("atom count record has {} bytes, expected 4", na.len()),
        ));
    }
    let natoms = lay.i32(na);
    if natoms < 0 {
        return Err(IoError::at_byte(
            path,
            r.pos as u64,
            format!("negative atom count {natoms}"),
        ));
    }
    if fixed < 0 || fixed > natoms {
        return Err(IoError::at_byte(
            path,
            4 + 32,
            format!("fixed-atom count {fixed} outside 0..={natoms}"),
        ));
    }
    let mut free = Vec::new();
    if fixed > 0 {
        let at = r.pos;
        let rec = r.next("free-atom list")?;
        let nfree = (natoms - fixed) as usize;
        if rec.len() != 4 * nfree {
            return Err(IoError::at_byte(
                path,
                at as u64,
                format!(
                    "free-atom list has {} bytes, expected {}",
                    rec.len(),
                    4 * nfree
                ),
            ));
        }
        for c in rec.chunks_exact(4) {
            let idx = lay.i32(c);
            if idx < 1 || idx > natoms {
                return Err(IoError::at_byte(
                    path,
                    at as u64,
                    format!("free-atom index {idx} outside 1..={natoms}"),
                ));
            }
            free.push((idx - 1) as u32);
        }
    }
    let header = DcdHeader {
        natoms: natoms as usize,
        nset: ic[0],
        istart: ic[1],
        nsavc: ic[2],
        delta,
        charmm,
        charmm_version,
        has_unit_cell: charmm && ic[10] != 0,
        has_4d: charmm && ic[11] != 0,
        fixed_atoms: fixed as usize,
        title,
        big_endian: lay.big,
        marker64: lay.m == 8,
    };
    Ok((header, free, r.pos))
}

/// Converts the six stored cell numbers `[A, γ, B, β, α, C]` to a box, as MDAnalysis does:
/// angle cosines (CHARMM, NAMD > 2.5), plain angles (older NAMD, LAMMPS), or the symmetric
/// shape matrix of CHARMM ≥ c36 when the numbers cannot be a cell.
pub fn unit_cell_to_box(c: [f64; 6]) -> Option<SimBox> {
    if c.iter().all(|&v| v == 0.0) {
        return None;
    }
    let (a, b, cc) = (c[0], c[2], c[5]);
    let (mut al, mut be, mut ga) = (c[4], c[3], c[1]);
    let unit = |x: f64| (-1.0..=1.0).contains(&x);
    if unit(al) && unit(be) && unit(ga) {
        // 90 − asin keeps right angles exact where acos would round.
        al = 90.0 - al.asin().to_degrees();
        be = 90.0 - be.asin().to_degrees();
        ga = 90.0 - ga.asin().to_degrees();
    }
    let valid = a > 0.0
        && b > 0.0
        && cc > 0.0
        && [al, be, ga].iter().all(|&x| x > 0.0 && x < 180.0)
        && al + be + ga < 360.0
        && al < be + ga
        && be < al + ga
        && ga < al + be;
    if valid {
        return Some(SimBox::from_lengths_angles(
            [a as f32, b as f32, cc as f32],
            [al as f32, be as f32, ga as f32],
        ));
    }
    let h = c.map(|x| x as f32);
    Some(SimBox::from_vectors([
        [h[0], h[1], h[3]],
        [h[1], h[2], h[4]],
        [h[3], h[4], h[5]],
    ]))
}

/// Byte geometry of frames.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    lay: Layout,
    first_offset: u64,
    first_len: u64,
    len: u64,
    count: usize,
}

impl Geometry {
    fn frame_len(h: &DcdHeader, lay: Layout, n: usize) -> u64 {
        let rec = |payload: u64| payload + 2 * lay.m as u64;
        let mut l = 3 * rec(4 * n as u64);
        if h.has_unit_cell {
            l += rec(48);
        }
        if h.has_4d {
            l += rec(4 * n as u64);
        }
        l
    }

    fn new(h: &DcdHeader, lay: Layout, start: usize, file_len: u64) -> Self {
        let first_len = Self::frame_len(h, lay, h.natoms);
        let len = Self::frame_len(h, lay, h.natoms - h.fixed_atoms);
        let avail = file_len.saturating_sub(start as u64);
        // Count frames from the file size, not NSET, which writers update only at the end.
        let count = if avail < first_len {
            0
        } else {
            1 + ((avail - first_len) / len) as usize
        };
        Self {
            lay,
            first_offset: start as u64,
            first_len,
            len,
            count,
        }
    }

    fn span(&self, i: usize) -> (u64, u64) {
        if i == 0 {
            (self.first_offset, self.first_len)
        } else {
            (
                self.first_offset + self.first_len + (i as u64 - 1) * self.len,
                self.len,
            )
        }
    }
}

/// Decodes one frame's bytes (`n` atoms in each coordinate record).
fn decode(
    h: &DcdHeader,
    g: &Geometry,
    data: &[u8],
    base: u64,
    n: usize,
    path: &Path,
) -> Result<(Vec<[f32; 3]>, Option<SimBox>)> {
    let lay = g.lay;
    let mut r = Records {
        data,
        pos: 0,
        lay,
        path,
    };
    let err_at = |e: IoError| IoError {
        location: crate::Location::Byte(
            base + if let crate::Location::Byte(b) = e.location {
                b
            } else {
                0
            },
        ),
        ..e
    };
    let mut sim_box = None;
    if h.has_unit_cell {
        let c = r.next("unit cell").map_err(err_at)?;
        if c.len() != 48 {
            return Err(IoError::at_byte(
                path,
                base,
                format!("unit cell record has {} bytes, expected 48", c.len()),
            ));
        }
        let mut v = [0f64; 6];
        for (k, x) in v.iter_mut().enumerate() {
            *x = lay.f64(&c[8 * k..]);
        }
        sim_box = unit_cell_to_box(v);
    }
    let mut pos = vec![[0f32; 3]; n];
    for axis in 0..3 {
        let at = r.pos;
        let rec = r.next(["x", "y", "z"][axis]).map_err(err_at)?;
        if rec.len() != 4 * n {
            return Err(IoError::at_byte(
                path,
                base + at as u64,
                format!(
                    "coordinate record has {} bytes, expected {}",
                    rec.len(),
                    4 * n
                ),
            ));
        }
        for (p, c) in pos.iter_mut().zip(rec.chunks_exact(4)) {
            p[axis] = lay.f32(c);
        }
    }
    Ok((pos, sim_box))
}

/// Streaming DCD reader with random access (frames have a fixed size after the first).
pub struct DcdReader<R> {
    src: R,
    path: PathBuf,
    header: DcdHeader,
    free: Vec<u32>,
    geom: Geometry,
    /// The full first frame, needed to fill fixed atoms into later frames.
    first: Option<Vec<[f32; 3]>>,
    buf: Vec<u8>,
}

impl DcdReader<std::fs::File> {
    /// Opens a file by path (frames are read on demand).
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        Self::new(crate::error::open_file(path.as_ref())?, path)
    }
}

impl<R: Read + Seek> DcdReader<R> {
    /// Opens a DCD stream, reading its header.
    pub fn new(mut src: R, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let file_len = crate::error::stream_len(&mut src, &path)?;
        src.seek(SeekFrom::Start(0))
            .map_err(|e| IoError::os(&path, e))?;
        // Titles are short, but the free-atom list can be long: read what the header needs.
        let mut head = vec![0u8; file_len.min(1 << 16) as usize];
        let got = read_exact_at(&mut src, &mut head).map_err(|e| IoError::os(&path, e))?;
        head.truncate(got);
        let parsed = match parse_header(&head, &path) {
            Ok(p) => p,
            Err(_) if (got as u64) < file_len => {
                src.seek(SeekFrom::Start(0))
                    .map_err(|e| IoError::os(&path, e))?;
                head.clear();
                src.read_to_end(&mut head)
                    .map_err(|e| IoError::os(&path, e))?;
                parse_header(&head, &path)?
            }
            Err(e) => return Err(e),
        };
        let (header, free, start) = parsed;
        let lay = Layout {
            big: header.big_endian,
            m: if header.marker64 { 8 } else { 4 },
        };
        let geom = Geometry::new(&header, lay, start, file_len);
        if header.nset > 0 && header.nset as usize != geom.count {
            tracing::debug!(
                "{}: header claims {} frames, file holds {}",
                path.display(),
                header.nset,
                geom.count
            );
        }
        let mut r = Self {
            src,
            path,
            header,
            free,
            geom,
            first: None,
            buf: Vec::new(),
        };
        if r.header.fixed_atoms > 0 && r.geom.count > 0 {
            let f = r.read_raw(0)?;
            r.first = Some(f.0);
        }
        Ok(r)
    }

    /// The parsed header.
    pub fn header(&self) -> &DcdHeader {
        &self.header
    }

    fn read_raw(&mut self, i: usize) -> Result<(Vec<[f32; 3]>, Option<SimBox>)> {
        if i >= self.geom.count {
            return Err(IoError::whole(
                &self.path,
                format!("frame {i} out of range ({} frames)", self.geom.count),
            ));
        }
        let (off, len) = self.geom.span(i);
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
        let n = if i == 0 {
            self.header.natoms
        } else {
            self.header.natoms - self.header.fixed_atoms
        };
        decode(&self.header, &self.geom, &self.buf, off, n, &self.path)
    }

    /// Reads frame `i`; positions in Å, time in ps from the AKMA time step.
    pub fn read_frame(&mut self, i: usize) -> Result<Frame> {
        let (raw, sim_box) = self.read_raw(i)?;
        let positions = match (&self.first, i) {
            (Some(first), i) if i > 0 => {
                let mut all = first.clone();
                for (&k, p) in self.free.iter().zip(raw) {
                    all[k as usize] = p;
                }
                all
            }
            _ => raw,
        };
        let step = i64::from(self.header.istart) + i as i64 * i64::from(self.header.nsavc);
        let time = (self.header.delta != 0.0)
            .then_some((step as f64 * self.header.delta * AKMA_PS) as f32);
        Ok(Frame {
            positions,
            sim_box,
            time,
            step: Some(step),
            velocities: None,
            forces: None,
        })
    }
}

impl<R: Read + Seek + Send> TrajectorySource for DcdReader<R> {
    type Error = IoError;

    fn atom_count(&self) -> usize {
        self.header.natoms
    }

    fn frame_count(&self) -> usize {
        self.geom.count
    }

    fn read_frame(&mut self, i: usize) -> Result<Frame> {
        DcdReader::read_frame(self, i)
    }
}

/// Reads a whole DCD file from bytes: header and every frame.
/// Unlike [`DcdReader`], which serves the complete frames of a file still being written, this
/// reports a trailing partial frame as an error.
pub fn read(bytes: &[u8], path: &Path) -> Result<(DcdHeader, Vec<Frame>)> {
    let mut r = DcdReader::new(std::io::Cursor::new(bytes), path)?;
    let end = match r.geom.count {
        0 => r.geom.first_offset,
        n => {
            let (off, len) = r.geom.span(n - 1);
            off + len
        }
    };
    if end != bytes.len() as u64 {
        return Err(IoError::at_byte(
            path,
            end,
            format!(
                "{} bytes after the last complete frame (truncated file?)",
                bytes.len() as u64 - end
            ),
        ));
    }
    let frames = (0..r.geom.count)
        .map(|i| r.read_frame(i))
        .collect::<Result<Vec<_>>>()?;
    Ok((r.header.clone(), frames))
}

/// Options of the DCD writer.
#[derive(Debug, Clone, PartialEq)]
pub struct DcdWriteOptions {
    /// Write big-endian.
    pub big_endian: bool,
    /// Write 64-bit record markers.
    pub marker64: bool,
    /// Step of the first frame.
    pub istart: i32,
    /// Steps between frames.
    pub nsavc: i32,
    /// Time step in AKMA units.
    pub delta: f32,
    /// Title lines (each cut to 80 characters).
    pub title: Vec<String>,
}

impl Default for DcdWriteOptions {
    fn default() -> Self {
        Self {
            big_endian: false,
            marker64: false,
            istart: 0,
            nsavc: 1,
            delta: 1.0,
            title: vec!["* written by ferromol".into()],
        }
    }
}

/// Writes frames as a CHARMM-style DCD (unit cell as lengths and angle cosines when frames have boxes).
pub fn write(frames: &[Frame], opts: &DcdWriteOptions) -> Vec<u8> {
    let natoms = frames.first().map_or(0, |f| f.positions.len());
    let has_cell = frames.iter().any(|f| f.sim_box.is_some());
    let mut out = Vec::new();
    let int = |out: &mut Vec<u8>, v: i32| {
        out.extend_from_slice(&if opts.big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        })
    };
    let record = |out: &mut Vec<u8>, body: &[u8]| {
        let m = |out: &mut Vec<u8>| {
            if opts.marker64 {
                let v = body.len() as i64;
                out.extend_from_slice(&if opts.big_endian {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                });
            } else {
                let v = body.len() as i32;
                out.extend_from_slice(&if opts.big_endian {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                });
            }
        };
        m(out);
        out.extend_from_slice(body);
        m(out);
    };
    let mut h = b"CORD".to_vec();
    let mut ic = [0i32; 20];
    ic[0] = frames.len() as i32;
    ic[1] = opts.istart;
    ic[2] = opts.nsavc;
    ic[3] = opts.istart + opts.nsavc * frames.len() as i32;
    ic[9] = opts.delta.to_bits() as i32;
    ic[10] = i32::from(has_cell);
    ic[19] = 24;
    for v in ic {
        int(&mut h, v);
    }
    record(&mut out, &h);
    let mut t = Vec::new();
    int(&mut t, opts.title.len() as i32);
    for line in &opts.title {
        let mut l = line.as_bytes().to_vec();
        l.resize(80, b' ');
        t.extend_from_slice(&l);
    }
    record(&mut out, &t);
    let mut n = Vec::new();
    int(&mut n, natoms as i32);
    record(&mut out, &n);
    for f in frames {
        if has_cell {
            let (l, a) = f
                .sim_box
                .map_or(([0.0; 3], [90.0; 3]), |b| b.lengths_angles());
            let cosd = |deg: f32| {
                if deg == 90.0 {
                    0.0
                } else {
                    f64::from(deg).to_radians().cos()
                }
            };
            let cell = [
                f64::from(l[0]),
                cosd(a[2]),
                f64::from(l[1]),
                cosd(a[1]),
                cosd(a[0]),
                f64::from(l[2]),
            ];
            let mut c = Vec::new();
            for v in cell {
                c.extend_from_slice(&if opts.big_endian {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                });
            }
            record(&mut out, &c);
        }
        for axis in 0..3 {
            let mut r = Vec::with_capacity(4 * natoms);
            for k in 0..natoms {
                let v = f.positions.get(k).map_or(0.0, |p| p[axis]);
                r.extend_from_slice(&if opts.big_endian {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                });
            }
            record(&mut out, &r);
        }
    }
    out
}
