//! MegaMol particle list data (MMPLD) files, versions 1.0–1.3: a header, a seek table of frame
//! offsets, and per frame a set of particle lists with their own vertex and colour layouts.

use crate::xtc::xdr::read_exact_at;
use crate::{IoError, Result};
use ferromol_data::{Colours, ParticleFrame, ParticleList, Radii};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// Vertex layout of a list (MMPLD file numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VertexType {
    /// No positions: the list holds no particles.
    None = 0,
    /// f32 x, y, z with a global radius.
    FloatXyz = 1,
    /// f32 x, y, z, radius.
    FloatXyzr = 2,
    /// u16 x, y, z with a global radius.
    ShortXyz = 3,
    /// f64 x, y, z with a global radius.
    DoubleXyz = 4,
}

impl VertexType {
    fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            0 => Self::None,
            1 => Self::FloatXyz,
            2 => Self::FloatXyzr,
            3 => Self::ShortXyz,
            4 => Self::DoubleXyz,
            _ => return None,
        })
    }

    /// Bytes per particle.
    pub fn size(self) -> usize {
        [0, 12, 16, 6, 24][self as usize]
    }

    fn has_global_radius(self) -> bool {
        matches!(self, Self::FloatXyz | Self::ShortXyz | Self::DoubleXyz)
    }
}

/// Colour layout of a list (MMPLD file numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColourType {
    /// One global RGBA colour.
    None = 0,
    /// u8 r, g, b.
    Rgb8 = 1,
    /// u8 r, g, b, a.
    Rgba8 = 2,
    /// f32 intensity with a (min, max) range.
    Intensity = 3,
    /// f32 r, g, b.
    RgbF32 = 4,
    /// f32 r, g, b, a.
    RgbaF32 = 5,
    /// u16 r, g, b, a.
    Rgba16 = 6,
    /// f64 intensity with a (min, max) range.
    IntensityF64 = 7,
}

impl ColourType {
    fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            0 => Self::None,
            1 => Self::Rgb8,
            2 => Self::Rgba8,
            3 => Self::Intensity,
            4 => Self::RgbF32,
            5 => Self::RgbaF32,
            6 => Self::Rgba16,
            7 => Self::IntensityF64,
            _ => return None,
        })
    }

    /// Bytes per particle.
    pub fn size(self) -> usize {
        [0, 3, 4, 4, 12, 16, 8, 8][self as usize]
    }
}

/// The file header.
#[derive(Debug, Clone, PartialEq)]
pub struct MmpldHeader {
    /// Version as major·100 + minor (100–103).
    pub version: u16,
    /// Number of frames.
    pub frame_count: usize,
    /// Data bounding box (min, max).
    pub bbox: ([f32; 3], [f32; 3]),
    /// Clip box (min, max).
    pub clip_box: ([f32; 3], [f32; 3]),
}

/// How one list was stored, as the reader found it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ListLayout {
    /// Vertex layout.
    pub vertex: VertexType,
    /// Colour layout (after undoing the colour-type-6 quirk).
    pub colour: ColourType,
}

/// What the reader learned about one frame besides its data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameInfo {
    /// Layout of each list.
    pub layouts: Vec<ListLayout>,
    /// Whether the frame carried a timestamp (files marked 1.3 often do not).
    pub has_timestamp: bool,
    /// Whether double-xyz lists used the "colour type 6 + global colour" quirk.
    pub colour6_quirk: bool,
    /// Cluster count of each list (version 1.1 only; the cluster bytes are skipped).
    pub clusters: Vec<u32>,
}

struct Cur<'a> {
    d: &'a [u8],
    p: usize,
    base: u64,
    path: &'a Path,
}

impl<'a> Cur<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8]> {
        if self.d.len() - self.p < n {
            return Err(IoError::at_byte(
                self.path,
                self.base + self.p as u64,
                format!("frame ends inside {what}"),
            ));
        }
        let s = &self.d[self.p..self.p + n];
        self.p += n;
        Ok(s)
    }
    fn u8(&mut self, what: &str) -> Result<u8> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4"),
        ))
    }
    fn u64(&mut self, what: &str) -> Result<u64> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8"),
        ))
    }
    fn f32(&mut self, what: &str) -> Result<f32> {
        Ok(f32::from_bits(self.u32(what)?))
    }
    fn box6(&mut self, what: &str) -> Result<([f32; 3], [f32; 3])> {
        let mut v = [0f32; 6];
        for x in &mut v {
            *x = self.f32(what)?;
        }
        Ok(([v[0], v[1], v[2]], [v[3], v[4], v[5]]))
    }
}

fn le_f32(b: &[u8]) -> f32 {
    f32::from_le_bytes([b[0], b[1], b[2], b[3]])
}
fn le_f64(b: &[u8]) -> f64 {
    f64::from_le_bytes(b[..8].try_into().expect("8"))
}
fn le_u16(b: &[u8]) -> u16 {
    u16::from_le_bytes([b[0], b[1]])
}

/// Parses the 60-byte header and the seek table at the start of `data`.
pub fn parse_header(data: &[u8], path: &Path) -> Result<(MmpldHeader, Vec<u64>)> {
    if data.len() < 60 || &data[..6] != b"MMPLD\0" {
        return Err(IoError::at_byte(
            path,
            0,
            "not an MMPLD file (no MMPLD magic)",
        ));
    }
    let mut c = Cur {
        d: data,
        p: 6,
        base: 0,
        path,
    };
    let version = u16::from_le_bytes(c.take(2, "version")?.try_into().expect("2"));
    if version == 0 {
        return Err(IoError::at_byte(
            path,
            6,
            "MMPLD version 0: the writer never finished this file",
        ));
    }
    if !(100..=103).contains(&version) {
        return Err(IoError::at_byte(
            path,
            6,
            format!("unsupported MMPLD version {version} (100–103 supported)"),
        ));
    }
    let n = c.u32("frame count")? as usize;
    let bbox = c.box6("bounding box")?;
    let clip_box = c.box6("clip box")?;
    if (n as u64 + 1) * 8 > (data.len() - 60) as u64 {
        return Err(IoError::at_byte(
            path,
            8,
            format!("frame count {n} needs a seek table larger than the file"),
        ));
    }
    let mut offsets = Vec::with_capacity(n + 1);
    for _ in 0..=n {
        offsets.push(c.u64("seek table")?);
    }
    let table_end = 60 + 8 * (n as u64 + 1);
    for (i, w) in offsets.windows(2).enumerate() {
        if w[0] < table_end || w[1] < w[0] {
            return Err(IoError::at_byte(
                path,
                60 + 8 * i as u64,
                format!("seek table entry {i} ({}) out of order", w[0]),
            ));
        }
    }
    Ok((
        MmpldHeader {
            version,
            frame_count: n,
            bbox,
            clip_box,
        },
        offsets,
    ))
}

/// Parses the lists of one frame; `ts` and `quirk6` pick the variant to try.
fn parse_lists(
    c: &mut Cur,
    version: u16,
    ts: bool,
    quirk6: bool,
) -> Result<(Option<f32>, Vec<ParticleList>, FrameInfo)> {
    let time = if ts { Some(c.f32("timestamp")?) } else { None };
    let nlists = c.u32("list count")? as usize;
    // Each list header is at least 10 bytes, which bounds the count.
    if nlists > (c.d.len() - c.p) / 10 + 1 {
        return Err(IoError::at_byte(
            c.path,
            c.base + c.p as u64 - 4,
            format!("list count {nlists} cannot fit in the frame"),
        ));
    }
    let mut lists = Vec::with_capacity(nlists);
    let mut info = FrameInfo {
        has_timestamp: ts,
        colour6_quirk: quirk6,
        ..FrameInfo::default()
    };
    for _ in 0..nlists {
        let at = c.base + c.p as u64;
        let vt = c.u8("vertex type")?;
        let vertex = VertexType::from_u8(vt)
            .ok_or_else(|| IoError::at_byte(c.path, at, format!("unknown vertex type {vt}")))?;
        let ct = c.u8("colour type")?;
        let mut colour = ColourType::from_u8(ct)
            .ok_or_else(|| IoError::at_byte(c.path, at + 1, format!("unknown colour type {ct}")))?;
        let quirk = quirk6 && vertex == VertexType::DoubleXyz && colour == ColourType::Rgba16;
        if quirk {
            colour = ColourType::None;
        }
        let radius = if vertex.has_global_radius() {
            c.f32("global radius")?
        } else {
            0.5
        };
        let global = if colour == ColourType::None {
            c.take(4, "global colour")?.try_into().expect("4")
        } else {
            [255u8; 4]
        };
        let range = if matches!(colour, ColourType::Intensity | ColourType::IntensityF64) {
            (c.f32("intensity min")?, c.f32("intensity max")?)
        } else {
            (0.0, 1.0)
        };
        let count = c.u64("particle count")?;
        let bbox = if version >= 103 {
            Some(c.box6("list bounding box")?)
        } else {
            None
        };
        let rec = vertex.size() + colour.size();
        let left = (c.d.len() - c.p) as u64;
        if rec == 0 && count > 0 && vertex == VertexType::None {
            // Vertex type 0 means no particles whatever the count says.
        } else if count.checked_mul(rec as u64).is_none_or(|b| b > left) {
            return Err(IoError::at_byte(
                c.path,
                c.base + c.p as u64,
                format!("{count} particles of {rec} bytes do not fit in the frame"),
            ));
        }
        let n = if vertex == VertexType::None {
            0
        } else {
            count as usize
        };
        let data = c.take(n * rec, "particles")?;
        let mut positions = Vec::with_capacity(n);
        let mut radii = Vec::new();
        for r in data.chunks_exact(rec.max(1)).take(n) {
            positions.push(match vertex {
                VertexType::FloatXyz | VertexType::FloatXyzr => {
                    [le_f32(r), le_f32(&r[4..]), le_f32(&r[8..])]
                }
                VertexType::ShortXyz => [
                    le_u16(r) as f32,
                    le_u16(&r[2..]) as f32,
                    le_u16(&r[4..]) as f32,
                ],
                VertexType::DoubleXyz => [
                    le_f64(r) as f32,
                    le_f64(&r[8..]) as f32,
                    le_f64(&r[16..]) as f32,
                ],
                VertexType::None => [0.0; 3],
            });
            if vertex == VertexType::FloatXyzr {
                radii.push(le_f32(&r[12..]));
            }
        }
        let cols = data
            .chunks_exact(rec.max(1))
            .take(n)
            .map(|r| &r[vertex.size()..]);
        let colours = match colour {
            ColourType::None => Colours::Global(global),
            ColourType::Rgb8 => Colours::Rgba8(cols.map(|c| [c[0], c[1], c[2], 255]).collect()),
            ColourType::Rgba8 => Colours::Rgba8(cols.map(|c| [c[0], c[1], c[2], c[3]]).collect()),
            ColourType::Intensity => Colours::Intensity {
                values: cols.map(le_f32).collect(),
                range,
            },
            ColourType::IntensityF64 => Colours::Intensity {
                values: cols.map(|c| le_f64(c) as f32).collect(),
                range,
            },
            ColourType::RgbF32 => Colours::RgbaF32(
                cols.map(|c| [le_f32(c), le_f32(&c[4..]), le_f32(&c[8..]), 1.0])
                    .collect(),
            ),
            ColourType::RgbaF32 => Colours::RgbaF32(
                cols.map(|c| {
                    [
                        le_f32(c),
                        le_f32(&c[4..]),
                        le_f32(&c[8..]),
                        le_f32(&c[12..]),
                    ]
                })
                .collect(),
            ),
            ColourType::Rgba16 => Colours::Rgba16(
                cols.map(|c| [le_u16(c), le_u16(&c[2..]), le_u16(&c[4..]), le_u16(&c[6..])])
                    .collect(),
            ),
        };
        if version == 101 {
            let nclusters = c.u32("cluster count")?;
            let size = c.u64("cluster data size")?;
            if size > (c.d.len() - c.p) as u64 {
                return Err(IoError::at_byte(
                    c.path,
                    c.base + c.p as u64,
                    format!("cluster data of {size} bytes does not fit in the frame"),
                ));
            }
            c.take(size as usize, "cluster data")?;
            info.clusters.push(nclusters);
        }
        info.layouts.push(ListLayout { vertex, colour });
        let radii = if vertex == VertexType::FloatXyzr {
            Radii::PerParticle(radii)
        } else {
            Radii::Global(radius)
        };
        lists.push(ParticleList {
            positions,
            radii,
            colours,
            ids: None,
            bbox,
        });
    }
    Ok((time, lists, info))
}

/// Decodes one frame from its bytes (exactly the span the seek table gives).
pub fn decode_frame(
    data: &[u8],
    base: u64,
    header: &MmpldHeader,
    path: &Path,
) -> Result<(ParticleFrame, FrameInfo)> {
    let ts_first = header.version >= 102;
    // Writers got the timestamp and the double-xyz colour wrong in the wild: try the variants
    // and keep the one whose lists end exactly where the seek table says the frame ends.
    let variants: &[(bool, bool)] = if ts_first {
        &[(true, false), (false, false), (true, true), (false, true)]
    } else {
        &[(false, false), (false, true)]
    };
    let mut first_err = None;
    let mut fallback = None;
    for &(ts, q6) in variants {
        let mut c = Cur {
            d: data,
            p: 0,
            base,
            path,
        };
        match parse_lists(&mut c, header.version, ts, q6) {
            Ok(r) if c.p == data.len() => return Ok(finish(r, header)),
            Ok(r) => {
                fallback.get_or_insert(r);
            }
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    match (fallback, first_err) {
        (Some(r), _) => Ok(finish(r, header)),
        (None, Some(e)) => Err(e),
        (None, None) => Err(IoError::at_byte(path, base, "frame could not be parsed")),
    }
}

fn finish(
    (time, lists, info): (Option<f32>, Vec<ParticleList>, FrameInfo),
    h: &MmpldHeader,
) -> (ParticleFrame, FrameInfo) {
    (
        ParticleFrame {
            lists,
            bbox: h.bbox,
            clip_box: h.clip_box,
            time,
        },
        info,
    )
}

/// Random-access MMPLD reader over a seekable stream.
pub struct MmpldReader<R> {
    src: R,
    path: PathBuf,
    header: MmpldHeader,
    offsets: Vec<u64>,
    buf: Vec<u8>,
}

impl<R: Read + Seek> MmpldReader<R> {
    /// Opens an MMPLD stream, reading its header and seek table.
    pub fn new(mut src: R, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let len = src
            .seek(SeekFrom::End(0))
            .map_err(|e| IoError::os(&path, e))?;
        src.seek(SeekFrom::Start(0))
            .map_err(|e| IoError::os(&path, e))?;
        let mut head = [0u8; 60];
        let got = read_exact_at(&mut src, &mut head).map_err(|e| IoError::os(&path, e))?;
        if got < 60 {
            return Err(IoError::at_byte(
                &path,
                got as u64,
                "file too short for an MMPLD header",
            ));
        }
        let n = u32::from_le_bytes(head[8..12].try_into().expect("4")) as u64;
        let table = (n + 1) * 8;
        if 60 + table > len {
            return Err(IoError::at_byte(
                &path,
                8,
                format!("frame count {n} needs a seek table larger than the file"),
            ));
        }
        let mut all = head.to_vec();
        all.resize(60 + table as usize, 0);
        let got = read_exact_at(&mut src, &mut all[60..]).map_err(|e| IoError::os(&path, e))?;
        all.truncate(60 + got);
        let (header, offsets) = parse_header(&all, &path)?;
        if let Some(&end) = offsets.last() {
            if end > len {
                return Err(IoError::at_byte(
                    &path,
                    60 + 8 * n,
                    format!("seek table ends at {end}, past the file's {len} bytes"),
                ));
            }
        }
        Ok(Self {
            src,
            path,
            header,
            offsets,
            buf: Vec::new(),
        })
    }

    /// The header.
    pub fn header(&self) -> &MmpldHeader {
        &self.header
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.header.frame_count
    }

    /// Reads frame `i` with what was learned about its layout.
    pub fn read_frame_info(&mut self, i: usize) -> Result<(ParticleFrame, FrameInfo)> {
        if i >= self.header.frame_count {
            return Err(IoError::whole(
                &self.path,
                format!(
                    "frame {i} out of range ({} frames)",
                    self.header.frame_count
                ),
            ));
        }
        let (a, b) = (self.offsets[i], self.offsets[i + 1]);
        self.buf.resize((b - a) as usize, 0);
        self.src
            .seek(SeekFrom::Start(a))
            .map_err(|e| IoError::os(&self.path, e))?;
        let got =
            read_exact_at(&mut self.src, &mut self.buf).map_err(|e| IoError::os(&self.path, e))?;
        if got < self.buf.len() {
            return Err(IoError::at_byte(
                &self.path,
                a + got as u64,
                "file ends inside a frame",
            ));
        }
        decode_frame(&self.buf, a, &self.header, &self.path)
    }

    /// Reads frame `i`.
    pub fn read_frame(&mut self, i: usize) -> Result<ParticleFrame> {
        Ok(self.read_frame_info(i)?.0)
    }
}

/// A whole MMPLD file in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct MmpldFile {
    /// Header.
    pub header: MmpldHeader,
    /// Frames.
    pub frames: Vec<ParticleFrame>,
    /// Layout details per frame.
    pub info: Vec<FrameInfo>,
}

/// Reads all frames of MMPLD bytes.
pub fn read(bytes: &[u8], path: &Path) -> Result<MmpldFile> {
    let mut r = MmpldReader::new(std::io::Cursor::new(bytes), path)?;
    let mut frames = Vec::with_capacity(r.frame_count());
    let mut info = Vec::with_capacity(r.frame_count());
    for i in 0..r.frame_count() {
        let (f, inf) = r.read_frame_info(i)?;
        frames.push(f);
        info.push(inf);
    }
    Ok(MmpldFile {
        header: r.header,
        frames,
        info,
    })
}

/// Picks a natural file layout for a list: f32 positions (with radius when per-particle) and
/// the colour storage the list already has.
pub fn natural_layout(list: &ParticleList) -> ListLayout {
    let vertex = match list.radii {
        Radii::PerParticle(_) => VertexType::FloatXyzr,
        Radii::Global(_) => VertexType::FloatXyz,
    };
    let colour = match list.colours {
        Colours::Global(_) => ColourType::None,
        Colours::Rgba8(_) => ColourType::Rgba8,
        Colours::Rgba16(_) => ColourType::Rgba16,
        Colours::RgbaF32(_) => ColourType::RgbaF32,
        Colours::Intensity { .. } => ColourType::Intensity,
    };
    ListLayout { vertex, colour }
}

fn colour_f32(c: &Colours, i: usize) -> [f32; 4] {
    let white = [1.0; 4];
    match c {
        Colours::Global(g) => g.map(|x| f32::from(x) / 255.0),
        Colours::Rgba8(v) => v.get(i).map_or(white, |c| c.map(|x| f32::from(x) / 255.0)),
        Colours::Rgba16(v) => v
            .get(i)
            .map_or(white, |c| c.map(|x| f32::from(x) / 65535.0)),
        Colours::RgbaF32(v) => v.get(i).copied().unwrap_or(white),
        Colours::Intensity { values, .. } => [values.get(i).copied().unwrap_or(0.0); 4],
    }
}

/// Number of per-particle entries a list's radii and colours carry (None when global).
fn per_particle_lengths(l: &ParticleList) -> [Option<usize>; 2] {
    let r = match &l.radii {
        Radii::PerParticle(v) => Some(v.len()),
        Radii::Global(_) => None,
    };
    let c = match &l.colours {
        Colours::Global(_) => None,
        Colours::Rgba8(v) => Some(v.len()),
        Colours::Rgba16(v) => Some(v.len()),
        Colours::RgbaF32(v) => Some(v.len()),
        Colours::Intensity { values, .. } => Some(values.len()),
    };
    [r, c]
}

fn global_radius(r: &Radii) -> f32 {
    match r {
        Radii::Global(r) => *r,
        Radii::PerParticle(v) => v.first().copied().unwrap_or(0.5),
    }
}

fn bounds(lists: &[ParticleList]) -> (([f32; 3], [f32; 3]), ([f32; 3], [f32; 3])) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    let mut rmax = 0f32;
    for l in lists {
        for (i, p) in l.positions.iter().enumerate() {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            let r = match &l.radii {
                Radii::Global(r) => *r,
                Radii::PerParticle(v) => v.get(i).copied().unwrap_or(0.0),
            };
            rmax = rmax.max(r);
        }
    }
    if lo[0] > hi[0] {
        return (([0.0; 3], [0.0; 3]), ([0.0; 3], [0.0; 3]));
    }
    ((lo, hi), (lo.map(|x| x - rmax), hi.map(|x| x + rmax)))
}

/// Writes frames as MMPLD `version` (100–103) with the given layout per list index (lists
/// beyond `layouts` use [`natural_layout`]); colours are converted between storages, but an
/// intensity layout needs intensity data.
pub fn write(frames: &[ParticleFrame], version: u16, layouts: &[ListLayout]) -> Result<Vec<u8>> {
    let werr = |m: String| IoError::whole("<mmpld writer>", m);
    if !(100..=103).contains(&version) {
        return Err(werr(format!("cannot write MMPLD version {version}")));
    }
    let all: Vec<ParticleList> = frames
        .iter()
        .flat_map(|f| f.lists.iter().cloned())
        .collect();
    let (bbox, clip) = bounds(&all);
    let mut out = b"MMPLD\0".to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(frames.len() as u32).to_le_bytes());
    for v in [bbox.0, bbox.1, clip.0, clip.1].iter().flatten() {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let table_at = out.len();
    out.resize(table_at + 8 * (frames.len() + 1), 0);
    let mut offsets = Vec::with_capacity(frames.len() + 1);
    for (fi, f) in frames.iter().enumerate() {
        offsets.push(out.len() as u64);
        if version >= 102 {
            out.extend_from_slice(&f.time.unwrap_or(fi as f32).to_le_bytes());
        }
        out.extend_from_slice(&(f.lists.len() as u32).to_le_bytes());
        for (li, l) in f.lists.iter().enumerate() {
            let lay = layouts
                .get(li)
                .copied()
                .unwrap_or_else(|| natural_layout(l));
            let (v, c) = (lay.vertex, lay.colour);
            if per_particle_lengths(l)
                .iter()
                .flatten()
                .any(|&k| k != l.positions.len())
            {
                return Err(werr(format!("frame {fi} list {li}: per-particle radii or colours do not match the particle count")));
            }
            let intensity = matches!(c, ColourType::Intensity | ColourType::IntensityF64);
            let (values, range) = match &l.colours {
                Colours::Intensity { values, range } => (Some(values), *range),
                _ if intensity => {
                    return Err(werr(format!(
                        "list {li}: intensity layout needs intensity colours"
                    )))
                }
                _ => (None, (0.0, 1.0)),
            };
            out.push(v as u8);
            out.push(c as u8);
            if v.has_global_radius() {
                out.extend_from_slice(&global_radius(&l.radii).to_le_bytes());
            }
            if c == ColourType::None {
                let g = match l.colours {
                    Colours::Global(g) => g,
                    _ => {
                        colour_f32(&l.colours, 0).map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
                    }
                };
                out.extend_from_slice(&g);
            }
            if intensity {
                out.extend_from_slice(&range.0.to_le_bytes());
                out.extend_from_slice(&range.1.to_le_bytes());
            }
            let n = if v == VertexType::None {
                0
            } else {
                l.positions.len()
            };
            out.extend_from_slice(&(n as u64).to_le_bytes());
            if version >= 103 {
                let (b, _) = l
                    .bbox
                    .map_or_else(|| bounds(std::slice::from_ref(l)), |b| (b, b));
                for x in [b.0, b.1].iter().flatten() {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
            for (i, p) in l.positions.iter().enumerate().take(n) {
                match v {
                    VertexType::FloatXyz | VertexType::FloatXyzr => p
                        .iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
                    VertexType::ShortXyz => p.iter().for_each(|x| {
                        out.extend_from_slice(&(x.clamp(0.0, 65535.0).round() as u16).to_le_bytes())
                    }),
                    VertexType::DoubleXyz => p
                        .iter()
                        .for_each(|x| out.extend_from_slice(&f64::from(*x).to_le_bytes())),
                    VertexType::None => {}
                }
                if v == VertexType::FloatXyzr {
                    out.extend_from_slice(&l.radius(i).to_le_bytes());
                }
                let rgba = colour_f32(&l.colours, i);
                let u8s = || rgba.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
                match c {
                    ColourType::None => {}
                    ColourType::Rgb8 => out.extend_from_slice(&u8s()[..3]),
                    ColourType::Rgba8 => out.extend_from_slice(&match &l.colours {
                        Colours::Rgba8(v) => v[i],
                        _ => u8s(),
                    }),
                    ColourType::Intensity => {
                        out.extend_from_slice(&values.map_or(0.0, |v| v[i]).to_le_bytes())
                    }
                    ColourType::IntensityF64 => out
                        .extend_from_slice(&f64::from(values.map_or(0.0, |v| v[i])).to_le_bytes()),
                    ColourType::RgbF32 => rgba[..3]
                        .iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
                    ColourType::RgbaF32 => rgba
                        .iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
                    ColourType::Rgba16 => {
                        let q = match &l.colours {
                            Colours::Rgba16(v) => v[i],
                            _ => rgba.map(|x| (x.clamp(0.0, 1.0) * 65535.0).round() as u16),
                        };
                        q.iter()
                            .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
                    }
                }
            }
            if version == 101 {
                out.extend_from_slice(&0u32.to_le_bytes());
                out.extend_from_slice(&0u64.to_le_bytes());
            }
        }
    }
    offsets.push(out.len() as u64);
    for (k, o) in offsets.iter().enumerate() {
        out[table_at + 8 * k..table_at + 8 * k + 8].copy_from_slice(&o.to_le_bytes());
    }
    Ok(out)
}
