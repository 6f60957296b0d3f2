//! Big-endian XDR reading over byte slices, shared by the XTC and TRR readers.

use crate::{IoError, Result};
use std::path::Path;

/// A cursor over a big-endian byte slice whose errors name the file and absolute byte offset.
pub(crate) struct Xdr<'a> {
    /// The bytes (one frame or the whole file).
    pub data: &'a [u8],
    /// Read position within `data`.
    pub pos: usize,
    /// Absolute file offset of `data[0]`, for messages.
    pub base: u64,
    /// File name, for messages.
    pub path: &'a Path,
}

impl<'a> Xdr<'a> {
    /// A cursor at the start of `data`, which begins at file offset `base`.
    pub fn new(data: &'a [u8], base: u64, path: &'a Path) -> Self {
        Self {
            data,
            pos: 0,
            base,
            path,
        }
    }

    /// An error at the current position.
    pub fn err(&self, msg: impl Into<String>) -> IoError {
        IoError::at_byte(self.path, self.base + self.pos as u64, msg)
    }

    /// The next `n` bytes.
    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8]> {
        if self.data.len() - self.pos < n {
            return Err(self.err(format!(
                "file ends inside {what} ({n} bytes needed, {} left)",
                self.data.len() - self.pos
            )));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    /// A big-endian i32.
    pub fn i32(&mut self, what: &str) -> Result<i32> {
        let b = self.take(4, what)?;
        Ok(i32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A big-endian i64.
    pub fn i64(&mut self, what: &str) -> Result<i64> {
        let b = self.take(8, what)?;
        Ok(i64::from_be_bytes(b.try_into().expect("8 bytes")))
    }

    /// A big-endian f32.
    pub fn f32(&mut self, what: &str) -> Result<f32> {
        Ok(f32::from_bits(self.i32(what)? as u32))
    }

    /// A big-endian f64.
    pub fn f64(&mut self, what: &str) -> Result<f64> {
        Ok(f64::from_bits(self.i64(what)? as u64))
    }

    /// Reads `n` big-endian f32 triples scaled by `scale` into a vector.
    pub fn vec3_f32(&mut self, n: usize, scale: f32, what: &str) -> Result<Vec<[f32; 3]>> {
        let bytes = self.take(
            n.checked_mul(12)
                .ok_or_else(|| self.err("atom count overflows"))?,
            what,
        )?;
        Ok(bytes
            .chunks_exact(12)
            .map(|c| {
                let f = |o: usize| f32::from_be_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]) * scale;
                [f(0), f(4), f(8)]
            })
            .collect())
    }

    /// Reads `n` big-endian f64 triples scaled by `scale`, narrowed to f32.
    pub fn vec3_f64(&mut self, n: usize, scale: f64, what: &str) -> Result<Vec<[f32; 3]>> {
        let bytes = self.take(
            n.checked_mul(24)
                .ok_or_else(|| self.err("atom count overflows"))?,
            what,
        )?;
        Ok(bytes
            .chunks_exact(24)
            .map(|c| {
                let f = |o: usize| {
                    (f64::from_be_bytes(c[o..o + 8].try_into().expect("8 bytes")) * scale) as f32
                };
                [f(0), f(8), f(16)]
            })
            .collect())
    }
}

/// Reads exactly `buf.len()` bytes or reports how the stream ended.
pub(crate) fn read_exact_at<R: std::io::Read>(r: &mut R, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}
