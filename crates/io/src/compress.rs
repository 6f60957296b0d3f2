//! Transparent decompression of gzip (multi-member too) and bzip2 files, recognised by magic bytes.

use std::io::Read;
use std::path::Path;

use crate::{IoError, Result};

/// The most bytes a decompressed file may have; beyond it the file is treated as hostile.
pub const MAX_DECOMPRESSED: u64 = 8 << 30;

/// Compression formats recognised from the first bytes of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    /// Not compressed (or not a format we know).
    None,
    /// gzip (RFC 1952), possibly several members.
    Gzip,
    /// bzip2.
    Bzip2,
}

/// Detects the compression of `bytes` from its magic number.
pub fn detect(bytes: &[u8]) -> Compression {
    if bytes.starts_with(&[0x1f, 0x8b]) {
        Compression::Gzip
    } else if bytes.len() >= 4 && bytes.starts_with(b"BZh") && (b'1'..=b'9').contains(&bytes[3]) {
        Compression::Bzip2
    } else {
        Compression::None
    }
}

/// Returns `bytes` decompressed when they are gzip or bzip2, unchanged otherwise.
pub fn decompress(bytes: Vec<u8>, path: &Path) -> Result<Vec<u8>> {
    decompress_limited(bytes, path, MAX_DECOMPRESSED)
}

/// Like [`decompress`] with a caller-chosen output cap in bytes.
pub fn decompress_limited(bytes: Vec<u8>, path: &Path, limit: u64) -> Result<Vec<u8>> {
    match detect(&bytes) {
        Compression::None => Ok(bytes),
        Compression::Gzip => {
            let reader = flate2::read::MultiGzDecoder::new(&bytes[..]);
            read_capped(reader, path, limit, bytes.len(), "gzip")
        }
        Compression::Bzip2 => {
            let reader = bzip2::read::MultiBzDecoder::new(&bytes[..]);
            read_capped(reader, path, limit, bytes.len(), "bzip2")
        }
    }
}

fn read_capped(
    reader: impl Read,
    path: &Path,
    limit: u64,
    input_len: usize,
    what: &str,
) -> Result<Vec<u8>> {
    // A guess from typical ratios; the vector grows as needed.
    let mut out = Vec::with_capacity(input_len.saturating_mul(4).min(1 << 30));
    let mut limited = reader.take(limit + 1);
    limited
        .read_to_end(&mut out)
        .map_err(|e| IoError::whole(path, format!("corrupt {what} data: {e}")))?;
    if out.len() as u64 > limit {
        return Err(IoError::whole(
            path,
            format!("{what} data decompresses to more than {limit} bytes"),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn gzip_multi_member_and_plain() {
        let mut all = Vec::new();
        for part in [&b"hello "[..], b"world"] {
            let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
            e.write_all(part).unwrap();
            all.extend(e.finish().unwrap());
        }
        let p = Path::new("x.gz");
        assert_eq!(decompress(all, p).unwrap(), b"hello world");
        assert_eq!(decompress(b"plain".to_vec(), p).unwrap(), b"plain");
    }

    #[test]
    fn bzip2_and_cap() {
        let mut e = bzip2::write::BzEncoder::new(Vec::new(), bzip2::Compression::fast());
        e.write_all(&[b'a'; 10000]).unwrap();
        let z = e.finish().unwrap();
        let p = Path::new("x.bz2");
        assert_eq!(decompress(z.clone(), p).unwrap().len(), 10000);
        assert!(decompress_limited(z, p, 100).is_err());
        assert!(decompress(b"BZh9garbage".to_vec(), p).is_err());
        assert!(decompress(vec![0x1f, 0x8b, 8, 0, 1], p).is_err());
    }
}
