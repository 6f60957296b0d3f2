//! XTC frames: header parsing, the frame index (byte offsets found by reading each header and
//! skipping its payload), single-frame and parallel decoding.

use super::codec::{self, BlockHeader};
use super::xdr::{read_exact_at, Xdr};
use crate::{IoError, Result};
use ferromol_data::{Frame, SimBox, TrajectorySource};
use rayon::prelude::*;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// The magic number of classic XTC frames.
pub const XTC_MAGIC: i32 = 1995;
/// The magic number GROMACS 2023+ writes for huge systems (64-bit compressed byte count).
pub const XTC_MAGIC_2023: i32 = 2023;
/// nm → Å.
const NM: f32 = 10.0;
/// Bytes before the compressed payload's size field is known: header (56) + precision,
/// minint, maxint, smallidx (32).
const HEAD_BYTES: usize = 56 + 32;

/// Where one frame lies in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameSpan {
    /// Absolute byte offset of the frame's magic number.
    pub offset: u64,
    /// Length of the frame in bytes.
    pub len: u64,
}

/// Parses the fixed header in `head` (from the frame start) and returns (natoms, frame length).
fn frame_extent(head: &[u8], offset: u64, path: &Path) -> Result<(usize, u64)> {
    let mut x = Xdr::new(head, offset, path);
    let magic = x.i32("frame magic")?;
    if magic != XTC_MAGIC && magic != XTC_MAGIC_2023 {
        return Err(IoError::at_byte(
            path,
            offset,
            format!("not an XTC frame (magic {magic}, expected 1995)"),
        ));
    }
    let natoms = x.i32("atom count")?;
    if natoms < 0 {
        return Err(IoError::at_byte(
            path,
            offset + 4,
            format!("negative atom count {natoms}"),
        ));
    }
    x.take(4 + 4 + 36, "frame header")?;
    let natoms2 = x.i32("coordinate count")?;
    if natoms2 != natoms {
        return Err(x.err(format!(
            "coordinate count {natoms2} differs from atom count {natoms}"
        )));
    }
    let natoms = natoms as usize;
    if natoms <= 9 {
        return Ok((natoms, 56 + 12 * natoms as u64));
    }
    x.take(32, "compression header")?;
    let (nbytes, size_field) = if magic == XTC_MAGIC_2023 {
        (x.i64("compressed size")?, 8)
    } else {
        (i64::from(x.i32("compressed size")?), 4)
    };
    if nbytes < 0 {
        return Err(x.err(format!("negative compressed size {nbytes}")));
    }
    let padded = (nbytes as u64 + 3) & !3;
    Ok((natoms, HEAD_BYTES as u64 + size_field + padded))
}

/// Builds the frame index of XTC bytes by walking headers.
pub fn index(bytes: &[u8], path: &Path) -> Result<(usize, Vec<FrameSpan>)> {
    let mut spans = Vec::new();
    let mut natoms = None;
    let mut off = 0usize;
    while off < bytes.len() {
        let head = &bytes[off..bytes.len().min(off + HEAD_BYTES + 8)];
        let (n, len) = frame_extent(head, off as u64, path)?;
        check_natoms(&mut natoms, n, off as u64, path)?;
        if len > (bytes.len() - off) as u64 {
            return Err(IoError::at_byte(
                path,
                off as u64,
                format!(
                    "frame {} truncated: needs {len} bytes, {} left",
                    spans.len(),
                    bytes.len() - off
                ),
            ));
        }
        spans.push(FrameSpan {
            offset: off as u64,
            len,
        });
        off += len as usize;
    }
    Ok((natoms.unwrap_or(0), spans))
}

fn check_natoms(seen: &mut Option<usize>, n: usize, off: u64, path: &Path) -> Result<()> {
    match *seen {
        Some(m) if m != n => Err(IoError::at_byte(
            path,
            off + 4,
            format!("atom count {n} differs from first frame's {m}"),
        )),
        _ => {
            *seen = Some(n);
            Ok(())
        }
    }
}

/// Decodes one XTC frame from `data`, which starts at file offset `base`.
pub fn decode_frame(data: &[u8], base: u64, path: &Path) -> Result<Frame> {
    let mut positions = Vec::new();
    let mut frame = decode_frame_into(data, base, path, &mut positions)?;
    frame.positions = positions;
    Ok(frame)
}

fn decode_frame_into(
    data: &[u8],
    base: u64,
    path: &Path,
    positions: &mut Vec<[f32; 3]>,
) -> Result<Frame> {
    let mut x = Xdr::new(data, base, path);
    let magic = x.i32("frame magic")?;
    if magic != XTC_MAGIC && magic != XTC_MAGIC_2023 {
        return Err(IoError::at_byte(
            path,
            base,
            format!("not an XTC frame (magic {magic})"),
        ));
    }
    let natoms = x.i32("atom count")?;
    if natoms < 0 {
        return Err(x.err("negative atom count"));
    }
    let natoms = natoms as usize;
    let step = x.i32("step")?;
    let time = x.f32("time")?;
    let mut b = [[0f32; 3]; 3];
    for row in &mut b {
        for v in row.iter_mut() {
            *v = x.f32("box")? * NM;
        }
    }
    let n2 = x.i32("coordinate count")?;
    if n2 as i64 != natoms as i64 {
        return Err(x.err(format!(
            "coordinate count {n2} differs from atom count {natoms}"
        )));
    }
    if natoms <= 9 {
        *positions = x.vec3_f32(natoms, NM, "coordinates")?;
    } else {
        let precision = x.f32("precision")?;
        let mut minint = [0; 3];
        let mut maxint = [0; 3];
        for v in &mut minint {
            *v = x.i32("minimum integer")?;
        }
        for v in &mut maxint {
            *v = x.i32("maximum integer")?;
        }
        let smallidx = x.i32("small index")?;
        let nbytes = if magic == XTC_MAGIC_2023 {
            x.i64("compressed size")?
        } else {
            i64::from(x.i32("compressed size")?)
        };
        if nbytes < 0 {
            return Err(x.err("negative compressed size"));
        }
        let payload_at = x.pos;
        let payload = x.take(nbytes as usize, "compressed coordinates")?;
        // Each atom costs at least one bit, so the payload bounds what may be allocated.
        if natoms as u64 > payload.len() as u64 * 8 + 8 {
            return Err(IoError::at_byte(
                path,
                base + 4,
                format!(
                    "{natoms} atoms cannot fit in {} compressed bytes",
                    payload.len()
                ),
            ));
        }
        let h = BlockHeader {
            precision,
            minint,
            maxint,
            smallidx,
        };
        codec::decode(&h, payload, natoms, NM, positions)
            .map_err(|e| IoError::at_byte(path, base + payload_at as u64, e.to_string()))?;
    }
    let sim_box = if b.iter().flatten().all(|&v| v == 0.0) {
        None
    } else {
        Some(SimBox::from_vectors(b))
    };
    Ok(Frame {
        positions: Vec::new(),
        sim_box,
        time: Some(time),
        step: Some(i64::from(step)),
        velocities: None,
        forces: None,
    })
}

/// Reads every frame of XTC bytes, decoding frames in parallel.
pub fn read(bytes: &[u8], path: &Path) -> Result<Vec<Frame>> {
    let (_, spans) = index(bytes, path)?;
    decode_spans_parallel(bytes, &spans, path)
}

/// Decodes the given frames of in-memory XTC bytes in parallel (spans from [`index`]).
pub fn decode_spans_parallel(bytes: &[u8], spans: &[FrameSpan], path: &Path) -> Result<Vec<Frame>> {
    spans
        .par_iter()
        .map(|s| {
            let end = s
                .offset
                .checked_add(s.len)
                .filter(|&e| e <= bytes.len() as u64)
                .ok_or_else(|| IoError::at_byte(path, s.offset, "frame span past end of file"))?;
            decode_frame(&bytes[s.offset as usize..end as usize], s.offset, path)
        })
        .collect()
}

/// Streaming XTC reader with random access through a frame index built at open.
pub struct XtcReader<R> {
    src: R,
    path: PathBuf,
    natoms: usize,
    spans: Vec<FrameSpan>,
    buf: Vec<u8>,
}

impl XtcReader<std::fs::File> {
    /// Opens a file by path (frames are read on demand).
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        Self::new(crate::error::open_file(path.as_ref())?, path)
    }
}

impl<R: Read + Seek> XtcReader<R> {
    /// Opens an XTC stream and indexes its frames by reading only their headers.
    pub fn new(mut src: R, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let end = crate::error::stream_len(&mut src, &path)?;
        let mut off = 0u64;
        let mut spans = Vec::new();
        let mut natoms = None;
        let mut head = [0u8; HEAD_BYTES + 8];
        while off < end {
            src.seek(SeekFrom::Start(off))
                .map_err(|e| IoError::os(&path, e))?;
            let got = read_exact_at(&mut src, &mut head).map_err(|e| IoError::os(&path, e))?;
            let (n, len) = frame_extent(&head[..got], off, &path)?;
            check_natoms(&mut natoms, n, off, &path)?;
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
            spans.push(FrameSpan { offset: off, len });
            off += len;
        }
        Ok(Self {
            src,
            path,
            natoms: natoms.unwrap_or(0),
            spans,
            buf: Vec::new(),
        })
    }

    /// Byte offsets and lengths of all frames.
    pub fn spans(&self) -> &[FrameSpan] {
        &self.spans
    }

    fn load(&mut self, i: usize, buf: &mut Vec<u8>) -> Result<FrameSpan> {
        let s = *self.spans.get(i).ok_or_else(|| {
            IoError::whole(
                &self.path,
                format!("frame {i} out of range ({} frames)", self.spans.len()),
            )
        })?;
        buf.resize(s.len as usize, 0);
        self.src
            .seek(SeekFrom::Start(s.offset))
            .map_err(|e| IoError::os(&self.path, e))?;
        let got = read_exact_at(&mut self.src, buf).map_err(|e| IoError::os(&self.path, e))?;
        if got < buf.len() {
            return Err(IoError::at_byte(
                &self.path,
                s.offset + got as u64,
                "file shrank while reading",
            ));
        }
        Ok(s)
    }

    /// Reads frame `i`.
    pub fn read_frame(&mut self, i: usize) -> Result<Frame> {
        let mut buf = std::mem::take(&mut self.buf);
        let r = self
            .load(i, &mut buf)
            .and_then(|s| decode_frame(&buf, s.offset, &self.path));
        self.buf = buf;
        r
    }

    /// Reads the frames at `indices` (in that order), decoding them in parallel.
    pub fn read_frames_parallel(&mut self, indices: &[usize]) -> Result<Vec<Frame>> {
        let mut raw = Vec::with_capacity(indices.len().min(self.spans.len()));
        for &i in indices {
            let mut b = Vec::new();
            let s = self.load(i, &mut b)?;
            raw.push((s.offset, b));
        }
        let path = &self.path;
        raw.par_iter()
            .map(|(off, b)| decode_frame(b, *off, path))
            .collect()
    }
}

impl<R: Read + Seek + Send> TrajectorySource for XtcReader<R> {
    type Error = IoError;

    fn atom_count(&self) -> usize {
        self.natoms
    }

    fn frame_count(&self) -> usize {
        self.spans.len()
    }

    fn read_frame(&mut self, i: usize) -> Result<Frame> {
        XtcReader::read_frame(self, i)
    }
}
