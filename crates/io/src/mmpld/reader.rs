//! MMPLD reading: header, seek table, and frames with the known writer quirks undone.

use super::{ColourType, FrameInfo, ListLayout, MmpldHeader, VertexType};
use crate::xtc::xdr::read_exact_at;
use crate::{IoError, Result};
use ferromol_data::{Colours, ParticleFrame, ParticleList, Radii};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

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

impl MmpldReader<std::fs::File> {
    /// Opens a file by path (frames are read on demand).
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        Self::new(crate::error::open_file(path.as_ref())?, path)
    }
}

impl<R: Read + Seek> MmpldReader<R> {
    /// Opens an MMPLD stream, reading its header and seek table.
    pub fn new(mut src: R, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let len = crate::error::stream_len(&mut src, &path)?;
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
