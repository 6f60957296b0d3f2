//! The xdr3dfcoord compressed-coordinate codec of GROMACS XTC files (Frans van Hoesel's scheme):
//! coordinates are scaled to integers, packed into mixed-radix numbers, and runs of atoms close to
//! their predecessor are sent as small differences whose size adapts as the run goes on.

/// The radix table: each entry is about 2^(1/3) times the previous, so three small integers of
/// size `MAGIC[i]` pack into roughly `i` bits.
pub(crate) const MAGIC: [u32; 73] = [
    0, 0, 0, 0, 0, 0, 0, 0, 0, 8, 10, 12, 16, 20, 25, 32, 40, 50, 64, 80, 101, 128, 161, 203, 256,
    322, 406, 512, 645, 812, 1024, 1290, 1625, 2048, 2580, 3250, 4096, 5060, 6501, 8192, 10321,
    13003, 16384, 20642, 26007, 32768, 41285, 52015, 65536, 82570, 104031, 131072, 165140, 208063,
    262144, 330280, 416127, 524287, 660561, 832255, 1048576, 1321122, 1664510, 2097152, 2642245,
    3329021, 4194304, 5284491, 6658042, 8388607, 10568983, 13316085, 16777216,
];

/// First usable index of [`MAGIC`] (earlier entries are zero).
pub(crate) const FIRST_IDX: usize = 9;

/// Why a compressed block could not be decoded; the caller adds file and offset.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum CodecError {
    /// The bit stream ended before all atoms were decoded.
    Truncated,
    /// A header value is outside what the codec allows.
    BadHeader(&'static str),
    /// A run of small differences goes past the atom count or the radix table.
    BadRun,
}

impl std::fmt::Display for CodecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CodecError::Truncated => write!(f, "compressed coordinates end early"),
            CodecError::BadHeader(m) => write!(f, "bad compressed-coordinate header: {m}"),
            CodecError::BadRun => write!(f, "corrupt compressed coordinates (bad run)"),
        }
    }
}

/// MSB-first bit reader over the compressed bytes, refilled eight bytes at a time.
struct Bits<'a> {
    data: &'a [u8],
    pos: usize,
    acc: u64,
    avail: u32,
    /// Set when a read needed bytes past the end (zeros were supplied instead).
    overrun: bool,
}

impl<'a> Bits<'a> {
    fn new(data: &'a [u8]) -> Self {
        Self {
            data,
            pos: 0,
            acc: 0,
            avail: 0,
            overrun: false,
        }
    }

    /// Makes at least `n` ≤ 56 bits available.
    #[inline(always)]
    fn ensure(&mut self, n: u32) {
        if self.avail >= n {
            return;
        }
        if let Some(w) = self.data.get(self.pos..self.pos + 8) {
            let w = u64::from_be_bytes(w.try_into().expect("8 bytes"));
            // Whole bytes that fit beside the live bits (at least one, as avail < 56).
            let take = (63 - self.avail) >> 3;
            self.acc = (self.acc << (take * 8)) | (w >> (64 - take * 8));
            self.pos += take as usize;
            self.avail += take * 8;
        } else {
            self.ensure_slow(n);
        }
    }

    #[cold]
    fn ensure_slow(&mut self, n: u32) {
        // Near the end one byte at a time, so that running out is noticed only when a bit past
        // the end is actually needed.
        while self.avail < n {
            let b = match self.data.get(self.pos) {
                Some(&b) => b,
                None => {
                    self.overrun = true;
                    0
                }
            };
            self.pos += 1;
            self.acc = (self.acc << 8) | u64::from(b);
            self.avail += 8;
        }
    }

    /// Reads `n` ≤ 56 bits.
    #[inline(always)]
    fn read(&mut self, n: u32) -> u64 {
        if n == 0 {
            return 0;
        }
        self.ensure(n);
        self.avail -= n;
        (self.acc >> self.avail) & ((1u64 << n) - 1)
    }

    /// Reads an `nbits`-bit mixed-radix number: GROMACS sends it as whole bytes, least
    /// significant first, then the remaining high bits.
    #[inline(always)]
    fn read_packed_u64(&mut self, nbits: u32) -> u64 {
        if nbits <= 56 {
            if nbits <= 8 {
                return self.read(nbits);
            }
            let x = self.read(nbits);
            let full = (nbits - 1) / 8;
            let rest = nbits - 8 * full;
            let bytes = x >> rest;
            let last = x & ((1u64 << rest) - 1);
            // The full bytes arrived low byte first: reverse them into place.
            (bytes.swap_bytes() >> (64 - 8 * full)) | (last << (8 * full))
        } else {
            let mut v = 0u64;
            let mut shift = 0;
            let mut left = nbits;
            while left > 8 {
                v |= self.read(8) << shift;
                shift += 8;
                left -= 8;
            }
            v | (self.read(left) << shift)
        }
    }

    fn read_packed_u128(&mut self, nbits: u32) -> u128 {
        let mut v = 0u128;
        let mut shift = 0;
        let mut left = nbits;
        while left > 8 {
            v |= u128::from(self.read(8)) << shift;
            shift += 8;
            left -= 8;
        }
        v | (u128::from(self.read(left)) << shift)
    }

    /// Reads three integers packed with radices `sizes` into `nbits` bits.
    #[inline(always)]
    fn read_ints(&mut self, nbits: u32, sizes: [u32; 3]) -> [i32; 3] {
        if nbits <= 64 {
            let v = self.read_packed_u64(nbits);
            if v <= u64::from(u32::MAX) {
                // 32-bit division is much cheaper, and small packed numbers are the common case.
                let v = v as u32;
                let z = v % sizes[2];
                let v = v / sizes[2];
                let y = v % sizes[1];
                return [(v / sizes[1]) as i32, y as i32, z as i32];
            }
            let (s1, s2) = (u64::from(sizes[1]), u64::from(sizes[2]));
            let z = v % s2;
            let v = v / s2;
            let y = v % s1;
            [(v / s1) as u32 as i32, y as i32, z as i32]
        } else {
            let v = self.read_packed_u128(nbits);
            let (s1, s2) = (u128::from(sizes[1]), u128::from(sizes[2]));
            let z = v % s2;
            let v = v / s2;
            let y = v % s1;
            [(v / s1) as u32 as i32, y as i32, z as i32]
        }
    }
}

/// Bits needed for an integer in `0..size` as GROMACS computes it.
fn size_of_int(size: u32) -> u32 {
    let mut num: u64 = 1;
    let mut bits = 0;
    while u64::from(size) >= num && bits < 32 {
        bits += 1;
        num <<= 1;
    }
    bits
}

/// Bits needed for the product of three radices (the bit length of the product).
fn size_of_ints(sizes: [u32; 3]) -> u32 {
    let p = u128::from(sizes[0]) * u128::from(sizes[1]) * u128::from(sizes[2]);
    if p == 0 {
        0
    } else {
        128 - p.leading_zeros()
    }
}

/// The fixed part of a compressed block, read before the bytes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockHeader {
    /// Coordinates are integers divided by this.
    pub precision: f32,
    /// Smallest integer coordinate per axis.
    pub minint: [i32; 3],
    /// Largest integer coordinate per axis.
    pub maxint: [i32; 3],
    /// Initial index into [`MAGIC`] for small differences.
    pub smallidx: i32,
}

/// Decodes `natoms` compressed coordinates into `out` (in the file's length unit times `scale`).
pub(crate) fn decode(
    h: &BlockHeader,
    data: &[u8],
    natoms: usize,
    scale: f32,
    out: &mut Vec<[f32; 3]>,
) -> Result<(), CodecError> {
    if !(h.precision.is_finite() && h.precision > 0.0) {
        return Err(CodecError::BadHeader("precision not positive"));
    }
    let mut sizeint = [0u32; 3];
    for ((size, lo), hi) in sizeint.iter_mut().zip(h.minint).zip(h.maxint) {
        let s = i64::from(hi) - i64::from(lo) + 1;
        if s <= 0 || s > i64::from(u32::MAX) {
            return Err(CodecError::BadHeader("coordinate range"));
        }
        *size = s as u32;
    }
    let large = (sizeint[0] | sizeint[1] | sizeint[2]) > 0xff_ffff;
    let bitsizeint = sizeint.map(size_of_int);
    let bitsize = if large { 0 } else { size_of_ints(sizeint) };
    if h.smallidx < FIRST_IDX as i32 || h.smallidx >= MAGIC.len() as i32 {
        return Err(CodecError::BadHeader("small-integer index"));
    }
    let mut smallidx = h.smallidx as usize;
    let mut smaller = (MAGIC[(smallidx - 1).max(FIRST_IDX)] / 2) as i32;
    let mut smallnum = (MAGIC[smallidx] / 2) as i32;
    let mut sizesmall = [MAGIC[smallidx]; 3];

    let inv = 1.0f32 / h.precision;
    let emit = |out: &mut Vec<[f32; 3]>, c: [i32; 3]| {
        out.push([
            (c[0] as f32 * inv) * scale,
            (c[1] as f32 * inv) * scale,
            (c[2] as f32 * inv) * scale,
        ]);
    };
    out.clear();
    out.reserve(natoms);
    let mut bits = Bits::new(data);
    let mut i = 0usize;
    let mut run: u32 = 0;
    while i < natoms {
        let mut this = if large {
            [
                bits.read(bitsizeint[0]) as i32,
                bits.read(bitsizeint[1]) as i32,
                bits.read(bitsizeint[2]) as i32,
            ]
        } else {
            bits.read_ints(bitsize, sizeint)
        };
        i += 1;
        for (c, lo) in this.iter_mut().zip(h.minint) {
            *c = c.wrapping_add(lo);
        }
        let mut prev = this;
        let flag = bits.read(1);
        let mut is_smaller: i32 = 0;
        if flag == 1 {
            run = bits.read(5) as u32;
            is_smaller = (run % 3) as i32;
            run -= is_smaller as u32;
            is_smaller -= 1;
        }
        if run > 0 {
            if i + (run / 3) as usize > natoms {
                return Err(CodecError::BadRun);
            }
            let mut k = 0;
            while k < run {
                let d = bits.read_ints(smallidx as u32, sizesmall);
                i += 1;
                let mut c = [
                    d[0].wrapping_add(prev[0]).wrapping_sub(smallnum),
                    d[1].wrapping_add(prev[1]).wrapping_sub(smallnum),
                    d[2].wrapping_add(prev[2]).wrapping_sub(smallnum),
                ];
                if k == 0 {
                    // Water trick: the encoder swapped the first two atoms so that O–H
                    // differences stay small; swap them back.
                    std::mem::swap(&mut c, &mut prev);
                    emit(out, prev);
                } else {
                    prev = c;
                }
                emit(out, c);
                k += 3;
            }
        } else {
            emit(out, this);
        }
        let next = smallidx as i32 + is_smaller;
        if next < FIRST_IDX as i32 || next >= MAGIC.len() as i32 {
            return Err(CodecError::BadRun);
        }
        smallidx = next as usize;
        if is_smaller < 0 {
            smallnum = smaller;
            smaller = if smallidx > FIRST_IDX {
                (MAGIC[smallidx - 1] / 2) as i32
            } else {
                0
            };
        } else if is_smaller > 0 {
            smaller = smallnum;
            smallnum = (MAGIC[smallidx] / 2) as i32;
        }
        sizesmall = [MAGIC[smallidx]; 3];
        if bits.overrun {
            return Err(CodecError::Truncated);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_match_gromacs_definitions() {
        assert_eq!(size_of_int(0), 0);
        assert_eq!(size_of_int(1), 1);
        assert_eq!(size_of_int(255), 8);
        assert_eq!(size_of_int(256), 9);
        assert_eq!(size_of_ints([8, 8, 8]), 10);
        assert_eq!(size_of_ints([1, 1, 1]), 1);
    }

    #[test]
    fn packed_ints_round_trip() {
        // 5*10*12 radices, value (3, 7, 11) packs as ((3*10)+7)*12+11 = 455 into 10 bits.
        let v: u32 = 455;
        let bytes = [(v & 0xff) as u8, ((v >> 8) as u8) << 6];
        let mut b = Bits::new(&bytes);
        assert_eq!(b.read_ints(10, [5, 10, 12]), [3, 7, 11]);
    }
}
