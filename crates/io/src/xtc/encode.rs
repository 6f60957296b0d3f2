//! The xdr3dfcoord encoder, mirroring GROMACS's choices (small-integer index from the smallest
//! neighbour difference, adaptive run sizes, the water swap) so its output matches `gmx` bit
//! for bit, and an XTC frame writer on top.

use super::codec::{FIRST_IDX, MAGIC};
use super::reader::XTC_MAGIC;
use crate::{IoError, Result};
use ferromol_data::Frame;

/// MSB-first bit writer.
struct BitOut {
    bytes: Vec<u8>,
    acc: u64,
    n: u32,
}

impl BitOut {
    fn put(&mut self, nbits: u32, v: u32) {
        if nbits == 0 {
            return;
        }
        self.acc = (self.acc << nbits) | (u64::from(v) & ((1u64 << nbits) - 1));
        self.n += nbits;
        while self.n >= 8 {
            self.n -= 8;
            self.bytes.push((self.acc >> self.n) as u8);
        }
    }

    /// Sends three integers as one mixed-radix number of `nbits` bits, low bytes first.
    fn put_ints(&mut self, nbits: u32, sizes: [u32; 3], v: [u32; 3]) {
        let mut x = (u128::from(v[0]) * u128::from(sizes[1]) + u128::from(v[1]))
            * u128::from(sizes[2])
            + u128::from(v[2]);
        let mut left = nbits;
        while left > 8 {
            self.put(8, (x & 0xff) as u32);
            x >>= 8;
            left -= 8;
        }
        self.put(left, x as u32);
    }

    fn finish(mut self) -> Vec<u8> {
        if self.n > 0 {
            self.bytes.push((self.acc << (8 - self.n)) as u8);
        }
        self.bytes
    }
}

fn size_of_int(size: u32) -> u32 {
    32 - size.leading_zeros().min(32)
}

fn size_of_ints(sizes: [u32; 3]) -> u32 {
    let p = u128::from(sizes[0]) * u128::from(sizes[1]) * u128::from(sizes[2]);
    128 - p.leading_zeros()
}

/// A compressed block: integer ranges, starting small index and the bit stream.
pub(crate) struct Encoded {
    minint: [i32; 3],
    maxint: [i32; 3],
    smallidx: i32,
    bytes: Vec<u8>,
}

/// Compresses coordinates (in the file's unit, nm) at `precision`.
pub(crate) fn encode(coords: &[[f32; 3]], precision: f32) -> std::result::Result<Encoded, String> {
    let max_abs = f32::from_bits((i32::MAX as f32).to_bits() - 1);
    let mut ints = Vec::with_capacity(coords.len());
    let mut minint = [i32::MAX; 3];
    let mut maxint = [i32::MIN; 3];
    let mut mindiff = i64::from(i32::MAX);
    let mut old = [0i32; 3];
    for (i, c) in coords.iter().enumerate() {
        let mut l = [0i32; 3];
        for k in 0..3 {
            let s = c[k] * precision;
            let lf = if c[k] >= 0.0 {
                (f64::from(s) + 0.5) as f32
            } else {
                (f64::from(s) - 0.5) as f32
            };
            if lf.is_nan() || lf.abs() > max_abs {
                return Err(format!(
                    "coordinate {} of atom {i} too large for precision {precision}",
                    c[k]
                ));
            }
            l[k] = lf as i32;
            minint[k] = minint[k].min(l[k]);
            maxint[k] = maxint[k].max(l[k]);
        }
        let diff: i64 = (0..3)
            .map(|k| (i64::from(old[k]) - i64::from(l[k])).abs())
            .sum();
        if diff < mindiff && i > 0 {
            mindiff = diff;
        }
        old = l;
        ints.push(l);
    }
    let mut sizeint = [0u32; 3];
    for k in 0..3 {
        let s = i64::from(maxint[k]) - i64::from(minint[k]) + 1;
        if s > i64::from(u32::MAX) {
            return Err("coordinate range too large for XTC".into());
        }
        sizeint[k] = s as u32;
    }
    let large = (sizeint[0] | sizeint[1] | sizeint[2]) > 0xff_ffff;
    let bitsizeint = sizeint.map(size_of_int);
    let bitsize = if large { 0 } else { size_of_ints(sizeint) };
    let last = MAGIC.len() - 1;
    let mut smallidx = FIRST_IDX;
    while smallidx < last && i64::from(MAGIC[smallidx]) < mindiff {
        smallidx += 1;
    }
    let start_idx = smallidx as i32;
    let maxidx = (smallidx + 8).min(MAGIC.len());
    let minidx = maxidx - 8;
    let mut smaller = (MAGIC[(smallidx - 1).max(FIRST_IDX)] / 2) as i32;
    let mut smallnum = (MAGIC[smallidx] / 2) as i32;
    let mut sizesmall = [MAGIC[smallidx]; 3];
    let larger = (MAGIC[maxidx.min(last)] / 2) as i32;

    let mut out = BitOut {
        bytes: Vec::with_capacity(coords.len() * 4),
        acc: 0,
        n: 0,
    };
    let n = ints.len();
    let mut prev = [0i32; 3];
    let mut prevrun: i32 = -1;
    let mut i = 0;
    let close = |a: [i32; 3], b: [i32; 3], lim: i32| {
        (0..3).all(|k| (i64::from(a[k]) - i64::from(b[k])).abs() < i64::from(lim))
    };
    while i < n {
        let mut is_small = false;
        let mut is_smaller: i32 = if smallidx < maxidx && i >= 1 && close(ints[i], prev, larger) {
            1
        } else if smallidx > minidx {
            -1
        } else {
            0
        };
        if i + 1 < n && close(ints[i], ints[i + 1], smallnum) {
            // Water trick: send the second atom first so that both O–H differences are small.
            ints.swap(i, i + 1);
            is_small = true;
        }
        let t = ints[i];
        let rel = [0, 1, 2].map(|k| t[k].wrapping_sub(minint[k]) as u32);
        if large {
            for k in 0..3 {
                out.put(bitsizeint[k], rel[k]);
            }
        } else {
            out.put_ints(bitsize, sizeint, rel);
        }
        prev = t;
        i += 1;
        let mut run = Vec::with_capacity(8);
        if !is_small && is_smaller == -1 {
            is_smaller = 0;
        }
        while is_small && run.len() < 8 {
            let t = ints[i];
            let d2: i64 = (0..3)
                .map(|k| (i64::from(t[k]) - i64::from(prev[k])).pow(2))
                .sum();
            if is_smaller == -1 && d2 >= i64::from(smaller) * i64::from(smaller) {
                is_smaller = 0;
            }
            run.push([0, 1, 2].map(|k| (t[k] - prev[k] + smallnum) as u32));
            prev = t;
            i += 1;
            is_small = i < n && close(ints[i], prev, smallnum);
        }
        let run3 = 3 * run.len() as i32;
        if run3 != prevrun || is_smaller != 0 {
            prevrun = run3;
            out.put(1, 1);
            out.put(5, (run3 + is_smaller + 1) as u32);
        } else {
            out.put(1, 0);
        }
        for d in &run {
            out.put_ints(smallidx as u32, sizesmall, *d);
        }
        if is_smaller != 0 {
            smallidx = (smallidx as i32 + is_smaller) as usize;
            if is_smaller < 0 {
                smallnum = smaller;
                smaller = (MAGIC[smallidx - 1] / 2) as i32;
            } else {
                smaller = smallnum;
                smallnum = (MAGIC[smallidx] / 2) as i32;
            }
            sizesmall = [MAGIC[smallidx]; 3];
        }
    }
    Ok(Encoded {
        minint,
        maxint,
        smallidx: start_idx,
        bytes: out.finish(),
    })
}

/// Appends one XTC frame (positions in Å, box in Å) at `precision` (GROMACS default 1000).
pub fn write_frame(frame: &Frame, precision: f32, out: &mut Vec<u8>) -> Result<()> {
    let werr = |m: String| IoError::whole("<xtc writer>", m);
    if !(precision.is_finite() && precision > 0.0) {
        return Err(werr(format!("precision {precision} must be positive")));
    }
    let n = frame.positions.len();
    let int = |out: &mut Vec<u8>, v: i32| out.extend_from_slice(&v.to_be_bytes());
    let float = |out: &mut Vec<u8>, v: f32| out.extend_from_slice(&v.to_be_bytes());
    int(out, XTC_MAGIC);
    int(out, n as i32);
    int(out, frame.step.unwrap_or(0) as i32);
    float(out, frame.time.unwrap_or(0.0));
    let b = frame.sim_box.map_or([[0.0; 3]; 3], |b| b.vectors);
    for v in b.iter().flatten() {
        float(out, v / 10.0);
    }
    int(out, n as i32);
    let nm: Vec<[f32; 3]> = frame
        .positions
        .iter()
        .map(|p| p.map(|x| x / 10.0))
        .collect();
    if n <= 9 {
        for v in nm.iter().flatten() {
            float(out, *v);
        }
        return Ok(());
    }
    let Encoded {
        minint,
        maxint,
        smallidx,
        bytes,
    } = encode(&nm, precision).map_err(werr)?;
    float(out, precision);
    for v in minint.iter().chain(&maxint) {
        int(out, *v);
    }
    int(out, smallidx);
    int(out, bytes.len() as i32);
    out.extend_from_slice(&bytes);
    out.resize((out.len() + 3) & !3, 0);
    Ok(())
}

/// Writes frames as an XTC file at `precision` (1000 = 0.001 nm, the GROMACS default).
pub fn write(frames: &[Frame], precision: f32) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    for f in frames {
        write_frame(f, precision, &mut out)?;
    }
    Ok(out)
}
