//! Array codecs: positions quantized within their bounds, octahedral normals, varint ids.

use crate::error::{ProtocolError, Result};
use crate::wire::{Reader, Writer};

/// How finely positions (and other per-element reals) are sent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Quantization {
    /// Full `f32` values, no error.
    Float32,
    /// 16 bits per axis within the array's bounds (error ≤ extent / 131 070).
    #[default]
    Bits16,
    /// 8 bits per axis within the array's bounds (error ≤ extent / 510); for previews.
    Bits8,
}

impl Quantization {
    /// The tag written on the wire.
    pub fn code(self) -> u8 {
        match self {
            Quantization::Float32 => 32,
            Quantization::Bits16 => 16,
            Quantization::Bits8 => 8,
        }
    }

    /// The quantization a wire tag stands for.
    pub fn from_code(code: u8, at: usize) -> Result<Quantization> {
        match code {
            32 => Ok(Quantization::Float32),
            16 => Ok(Quantization::Bits16),
            8 => Ok(Quantization::Bits8),
            c => Err(ProtocolError::invalid(
                at,
                format!("unknown quantization {c}"),
            )),
        }
    }

    /// The largest integer code, 0 for floats.
    fn levels(self) -> u32 {
        match self {
            Quantization::Float32 => 0,
            Quantization::Bits16 => u16::MAX as u32,
            Quantization::Bits8 => u8::MAX as u32,
        }
    }

    /// Bytes per value.
    fn width(self) -> usize {
        match self {
            Quantization::Float32 => 4,
            Quantization::Bits16 => 2,
            Quantization::Bits8 => 1,
        }
    }

    /// The largest per-axis error for values spanning `extent`.
    pub fn max_error(self, extent: f32) -> f32 {
        match self.levels() {
            0 => 0.0,
            l => 0.5 * extent / l as f32,
        }
    }
}

fn put_code(w: &mut Writer, q: Quantization, code: u32) {
    match q {
        Quantization::Bits16 => w.u16(code as u16),
        Quantization::Bits8 => w.u8(code as u8),
        Quantization::Float32 => unreachable!("floats are written raw"),
    }
}

fn get_code(bytes: &[u8], q: Quantization, i: usize) -> u32 {
    match q {
        Quantization::Bits16 => u16::from_le_bytes([bytes[2 * i], bytes[2 * i + 1]]) as u32,
        Quantization::Bits8 => bytes[i] as u32,
        Quantization::Float32 => unreachable!("floats are read raw"),
    }
}

fn quantize(v: f32, lo: f32, extent: f32, levels: u32) -> u32 {
    if extent <= 0.0 {
        return 0;
    }
    (((v - lo) / extent) * levels as f32)
        .round()
        .clamp(0.0, levels as f32) as u32
}

/// Writes `N`-component vectors, quantized within their per-component bounds.
pub fn write_vecs<const N: usize>(w: &mut Writer, v: &[[f32; N]], q: Quantization) {
    w.u8(q.code());
    w.len(v.len());
    if q == Quantization::Float32 {
        v.iter().flatten().for_each(|&x| w.f32(x));
        return;
    }
    let mut lo = [f32::INFINITY; N];
    let mut hi = [f32::NEG_INFINITY; N];
    for p in v {
        for k in 0..N {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if v.is_empty() {
        (lo, hi) = ([0.0; N], [0.0; N]);
    }
    lo.iter().chain(&hi).for_each(|&x| w.f32(x));
    let levels = q.levels();
    // Byte planes (all low bytes of x, then all high bytes of x, then y…): neighbouring
    // atoms share high bytes, which gives lz4 long runs to find.
    let width = q.width();
    let base = w.buf.len();
    w.buf.resize(base + v.len() * N * width, 0);
    let n = v.len();
    for (i, p) in v.iter().enumerate() {
        for k in 0..N {
            let c = quantize(p[k], lo[k], hi[k] - lo[k], levels);
            for b in 0..width {
                w.buf[base + (k * width + b) * n + i] = (c >> (8 * b)) as u8;
            }
        }
    }
}

/// Reads vectors written by [`write_vecs`].
pub fn read_vecs<const N: usize>(r: &mut Reader, what: &'static str) -> Result<Vec<[f32; N]>> {
    let at = r.pos();
    let q = Quantization::from_code(r.u8(what)?, at)?;
    if q == Quantization::Float32 {
        let n = r.count(4 * N, what)?;
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let mut p = [0.0; N];
            for x in &mut p {
                *x = r.f32(what)?;
            }
            out.push(p);
        }
        return Ok(out);
    }
    let n = r.count(q.width() * N, what)?;
    let mut lo = [0.0; N];
    let mut hi = [0.0; N];
    for x in lo.iter_mut().chain(hi.iter_mut()) {
        *x = r.f32(what)?;
    }
    if (0..N).any(|k| hi[k] < lo[k]) {
        return Err(ProtocolError::invalid(
            at,
            format!("{what} bounds are inverted"),
        ));
    }
    let width = q.width();
    let bytes = r.take(n * N * width, what)?;
    let scale: [f32; N] = std::array::from_fn(|k| (hi[k] - lo[k]) / q.levels() as f32);
    let code = |i: usize, k: usize| {
        (0..width).fold(0u32, |c, b| {
            c | (bytes[(k * width + b) * n + i] as u32) << (8 * b)
        })
    };
    Ok((0..n)
        .map(|i| std::array::from_fn(|k| lo[k] + code(i, k) as f32 * scale[k]))
        .collect())
}

/// Tag of a palette-coded real array (radii usually take a handful of values per element).
const PALETTE: u8 = 0xff;

/// Writes reals (radii, sizes): as a palette of at most 256 exact values with one byte per
/// element when that fits, else with the same scheme as one-component vectors.
pub fn write_reals(w: &mut Writer, v: &[f32], q: Quantization) {
    let mut palette: Vec<u32> = Vec::new();
    for x in v {
        if !palette.contains(&x.to_bits()) {
            palette.push(x.to_bits());
            if palette.len() > 256 {
                break;
            }
        }
    }
    if v.len() > 1 && palette.len() <= 256 {
        w.u8(PALETTE);
        w.len(palette.len());
        palette.iter().for_each(|&b| w.f32(f32::from_bits(b)));
        w.len(v.len());
        for x in v {
            let i = palette.iter().position(|&b| b == x.to_bits()).unwrap_or(0);
            w.u8(i as u8);
        }
        return;
    }
    let as_vecs: Vec<[f32; 1]> = v.iter().map(|&x| [x]).collect();
    write_vecs(w, &as_vecs, q);
}

/// Reads reals written by [`write_reals`].
pub fn read_reals(r: &mut Reader, what: &'static str) -> Result<Vec<f32>> {
    let at = r.pos();
    if r.peek_u8() == Some(PALETTE) {
        r.u8(what)?;
        let m = r.count(4, what)?;
        let palette = (0..m).map(|_| r.f32(what)).collect::<Result<Vec<_>>>()?;
        let n = r.count(1, what)?;
        let idx = r.take(n, what)?;
        return idx
            .iter()
            .map(|&i| {
                palette.get(i as usize).copied().ok_or_else(|| {
                    ProtocolError::invalid(at, format!("{what} palette index {i} out of range"))
                })
            })
            .collect();
    }
    Ok(read_vecs::<1>(r, what)?.into_iter().map(|[x]| x).collect())
}

fn oct_wrap(v: f32, other: f32) -> f32 {
    (1.0 - other.abs()) * if v >= 0.0 { 1.0 } else { -1.0 }
}

/// Unit normal → octahedral coordinates in `[-1, 1]²` (uniform error over the sphere).
pub fn oct_encode(n: [f32; 3]) -> [f32; 2] {
    let l1 = n[0].abs() + n[1].abs() + n[2].abs();
    if l1 <= 0.0 {
        return [0.0, 0.0];
    }
    let (x, y) = (n[0] / l1, n[1] / l1);
    if n[2] >= 0.0 {
        [x, y]
    } else {
        [oct_wrap(x, y), oct_wrap(y, x)]
    }
}

/// Octahedral coordinates → unit normal.
pub fn oct_decode(e: [f32; 2]) -> [f32; 3] {
    let z = 1.0 - e[0].abs() - e[1].abs();
    let (x, y) = if z >= 0.0 {
        (e[0], e[1])
    } else {
        (oct_wrap(e[0], e[1]), oct_wrap(e[1], e[0]))
    };
    let l = (x * x + y * y + z * z).sqrt().max(1e-20);
    [x / l, y / l, z / l]
}

/// Writes unit normals: raw for `Float32`, else octahedral with fixed `[-1, 1]` bounds.
pub fn write_normals(w: &mut Writer, v: &[[f32; 3]], q: Quantization) {
    w.u8(q.code());
    w.len(v.len());
    if q == Quantization::Float32 {
        v.iter().flatten().for_each(|&x| w.f32(x));
        return;
    }
    let levels = q.levels();
    for n in v {
        for c in oct_encode(*n) {
            put_code(w, q, quantize(c, -1.0, 2.0, levels));
        }
    }
}

/// Reads normals written by [`write_normals`].
pub fn read_normals(r: &mut Reader, what: &'static str) -> Result<Vec<[f32; 3]>> {
    let at = r.pos();
    let q = Quantization::from_code(r.u8(what)?, at)?;
    if q == Quantization::Float32 {
        let n = r.count(12, what)?;
        return (0..n).map(|_| r.vec3(what)).collect();
    }
    let n = r.count(2 * q.width(), what)?;
    let bytes = r.take(n * 2 * q.width(), what)?;
    let s = 2.0 / q.levels() as f32;
    Ok((0..n)
        .map(|i| {
            let e = [
                -1.0 + get_code(bytes, q, 2 * i) as f32 * s,
                -1.0 + get_code(bytes, q, 2 * i + 1) as f32 * s,
            ];
            oct_decode(e)
        })
        .collect())
}

/// Writes ids as zig-zag varint deltas: runs of consecutive atoms cost one byte each.
pub fn write_ids(w: &mut Writer, ids: &[u32]) {
    w.len(ids.len());
    let mut prev = 0i64;
    for &id in ids {
        let d = id as i64 - prev;
        prev = id as i64;
        w.varint(((d << 1) ^ (d >> 63)) as u64);
    }
}

/// Reads ids written by [`write_ids`].
pub fn read_ids(r: &mut Reader, what: &'static str) -> Result<Vec<u32>> {
    let n = r.count(1, what)?;
    let mut out = Vec::with_capacity(n);
    let mut prev = 0i64;
    for _ in 0..n {
        let at = r.pos();
        let zz = r.varint(what)?;
        let d = (zz >> 1) as i64 ^ -((zz & 1) as i64);
        let v = prev + d;
        let v = u32::try_from(v)
            .map_err(|_| ProtocolError::invalid(at, format!("{what} id {v} out of range")))?;
        out.push(v);
        prev = v as i64;
    }
    Ok(out)
}
