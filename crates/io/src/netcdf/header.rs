//! The NetCDF-3 header (classic `CDF\x01`, 64-bit offset `CDF\x02`, 64-bit data `CDF\x05`).

use crate::IoError;
use std::path::Path;

/// Element types of NetCDF-3 (CDF-5 adds the unsigned and 64-bit ones).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NcType {
    /// 8-bit signed.
    Byte,
    /// 8-bit character.
    Char,
    /// 16-bit signed.
    Short,
    /// 32-bit signed.
    Int,
    /// 32-bit IEEE float.
    Float,
    /// 64-bit IEEE float.
    Double,
    /// 8-bit unsigned (CDF-5).
    UByte,
    /// 16-bit unsigned (CDF-5).
    UShort,
    /// 32-bit unsigned (CDF-5).
    UInt,
    /// 64-bit signed (CDF-5).
    Int64,
    /// 64-bit unsigned (CDF-5).
    UInt64,
}

impl NcType {
    fn from_code(c: u32) -> Option<NcType> {
        Some(match c {
            1 => NcType::Byte,
            2 => NcType::Char,
            3 => NcType::Short,
            4 => NcType::Int,
            5 => NcType::Float,
            6 => NcType::Double,
            7 => NcType::UByte,
            8 => NcType::UShort,
            9 => NcType::UInt,
            10 => NcType::Int64,
            11 => NcType::UInt64,
            _ => return None,
        })
    }

    /// Bytes per element.
    pub fn size(self) -> u64 {
        match self {
            NcType::Byte | NcType::Char | NcType::UByte => 1,
            NcType::Short | NcType::UShort => 2,
            NcType::Int | NcType::Float | NcType::UInt => 4,
            NcType::Double | NcType::Int64 | NcType::UInt64 => 8,
        }
    }
}

/// A dimension; length 0 marks the record (unlimited) dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct Dim {
    /// Name.
    pub name: String,
    /// Length (0 for the record dimension).
    pub len: u64,
}

/// An attribute value.
#[derive(Debug, Clone, PartialEq)]
pub enum AttrValue {
    /// Character data.
    Text(String),
    /// Numbers of any type, as f64.
    Numbers(Vec<f64>),
}

/// A variable: its dimensions, attributes, type and where its data starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Var {
    /// Name.
    pub name: String,
    /// Dimension indices.
    pub dims: Vec<usize>,
    /// Attributes.
    pub attrs: Vec<(String, AttrValue)>,
    /// Element type.
    pub ty: NcType,
    /// Bytes per record (record variables) or in total.
    pub vsize: u64,
    /// File offset of the data (of record 0 for record variables).
    pub begin: u64,
}

impl Var {
    /// A numeric attribute's first value.
    pub fn number_attr(&self, name: &str) -> Option<f64> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| match v {
                AttrValue::Numbers(n) => n.first().copied(),
                AttrValue::Text(_) => None,
            })
    }
}

/// A parsed header.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// 1, 2 or 5.
    pub version: u8,
    /// Number of records (frames).
    pub records: u64,
    /// Dimensions.
    pub dims: Vec<Dim>,
    /// Global attributes.
    pub attrs: Vec<(String, AttrValue)>,
    /// Variables.
    pub vars: Vec<Var>,
    /// Bytes in the header.
    pub len: u64,
}

impl Header {
    /// A variable by name.
    pub fn var(&self, name: &str) -> Option<&Var> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// A global text attribute.
    pub fn text_attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| match v {
                AttrValue::Text(t) => Some(t.as_str()),
                AttrValue::Numbers(_) => None,
            })
    }

    /// Whether a variable's first dimension is the record dimension.
    pub fn is_record(&self, v: &Var) -> bool {
        v.dims.first().is_some_and(|&d| self.dims[d].len == 0)
    }

    /// Bytes between consecutive records (all record variables, one record each).
    pub fn record_size(&self) -> u64 {
        let rec: Vec<&Var> = self.vars.iter().filter(|v| self.is_record(v)).collect();
        // With a single record variable the records are packed without padding (spec).
        if rec.len() == 1 {
            let v = rec[0];
            return v.dims[1..]
                .iter()
                .map(|&d| self.dims[d].len)
                .product::<u64>()
                * v.ty.size();
        }
        rec.iter().map(|v| v.vsize).sum()
    }
}

/// Signals that more bytes are needed to finish the header.
pub(crate) struct NeedMore;

struct Cursor<'a> {
    b: &'a [u8],
    at: usize,
    path: &'a Path,
    wide: bool,
}

type Step<T> = std::result::Result<T, std::result::Result<IoError, NeedMore>>;

impl Cursor<'_> {
    fn err(&self, msg: impl Into<String>) -> std::result::Result<IoError, NeedMore> {
        Ok(IoError::at_byte(self.path, self.at as u64, msg))
    }

    fn take(&mut self, n: usize) -> Step<&[u8]> {
        let end = self.at.checked_add(n).ok_or(Err(NeedMore))?;
        if end > self.b.len() {
            return Err(Err(NeedMore));
        }
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn u32(&mut self) -> Step<u32> {
        let s = self.take(4)?;
        Ok(u32::from_be_bytes([s[0], s[1], s[2], s[3]]))
    }

    fn u64(&mut self) -> Step<u64> {
        let s = self.take(8)?;
        Ok(u64::from_be_bytes([
            s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7],
        ]))
    }

    /// A count: 32-bit, or 64-bit in CDF-5.
    fn count(&mut self, what: &str, max: u64) -> Step<u64> {
        let n = if self.wide {
            self.u64()?
        } else {
            u64::from(self.u32()?)
        };
        if n > max {
            return Err(self.err(format!("{what} count {n} is absurd")));
        }
        Ok(n)
    }

    fn padded(&mut self, n: usize) -> Step<&[u8]> {
        let start = self.at;
        self.take(n.div_ceil(4) * 4)?;
        Ok(&self.b[start..start + n])
    }

    fn name(&mut self) -> Step<String> {
        let n = self.count("name length", 1 << 16)? as usize;
        let s = self.padded(n)?;
        String::from_utf8(s.to_vec()).map_err(|_| self.err("a name is not UTF-8"))
    }

    fn list_tag(&mut self, tag: u32, what: &str) -> Step<u64> {
        let t = self.u32()?;
        let n = self.count(what, 1 << 20)?;
        if t == 0 && n == 0 {
            return Ok(0);
        }
        if t != tag {
            return Err(self.err(format!(
                "expected the {what} list tag {tag:#x}, found {t:#x}"
            )));
        }
        Ok(n)
    }

    fn attrs(&mut self) -> Step<Vec<(String, AttrValue)>> {
        let n = self.list_tag(0x0C, "attribute")?;
        let mut out = Vec::new();
        for _ in 0..n {
            let name = self.name()?;
            let code = self.u32()?;
            let ty = NcType::from_code(code)
                .ok_or_else(|| self.err(format!("unknown attribute type {code}")))?;
            let count = self.count("attribute value", self.b.len() as u64)? as usize;
            let bytes = self.padded(count * ty.size() as usize)?;
            let value = if ty == NcType::Char {
                AttrValue::Text(
                    String::from_utf8_lossy(bytes)
                        .trim_end_matches('\0')
                        .to_string(),
                )
            } else {
                AttrValue::Numbers((0..count).map(|i| number(bytes, i, ty)).collect())
            };
            out.push((name, value));
        }
        Ok(out)
    }
}

/// Element `i` of big-endian data of type `ty`, as f64.
pub fn number(b: &[u8], i: usize, ty: NcType) -> f64 {
    let s = ty.size() as usize;
    let c = &b[i * s..i * s + s];
    match ty {
        NcType::Byte => c[0] as i8 as f64,
        NcType::Char | NcType::UByte => c[0] as f64,
        NcType::Short => i16::from_be_bytes([c[0], c[1]]) as f64,
        NcType::UShort => u16::from_be_bytes([c[0], c[1]]) as f64,
        NcType::Int => i32::from_be_bytes([c[0], c[1], c[2], c[3]]) as f64,
        NcType::UInt => u32::from_be_bytes([c[0], c[1], c[2], c[3]]) as f64,
        NcType::Float => f32::from_be_bytes([c[0], c[1], c[2], c[3]]) as f64,
        NcType::Double => f64::from_be_bytes(c.try_into().expect("8 bytes")),
        NcType::Int64 => i64::from_be_bytes(c.try_into().expect("8 bytes")) as f64,
        NcType::UInt64 => u64::from_be_bytes(c.try_into().expect("8 bytes")) as f64,
    }
}

/// Parses a header from the start of a file; `Err(Err(NeedMore))` asks for a longer prefix.
pub(crate) fn parse(
    b: &[u8],
    path: &Path,
    file_len: u64,
) -> std::result::Result<Header, std::result::Result<IoError, NeedMore>> {
    let mut c = Cursor {
        b,
        at: 0,
        path,
        wide: false,
    };
    let magic = c.take(4)?;
    if &magic[..3] != b"CDF" || !matches!(magic[3], 1 | 2 | 5) {
        return Err(Ok(IoError::at_byte(
            path,
            0,
            "not a NetCDF-3 file (magic CDF\\x01, \\x02 or \\x05)",
        )));
    }
    let version = magic[3];
    c.wide = version == 5;
    let records = if c.wide {
        c.u64()?
    } else {
        u64::from(c.u32()?)
    };
    let ndims = c.list_tag(0x0A, "dimension")?;
    let mut dims = Vec::new();
    for _ in 0..ndims {
        let name = c.name()?;
        let len = if c.wide {
            c.u64()?
        } else {
            u64::from(c.u32()?)
        };
        dims.push(Dim { name, len });
    }
    let attrs = c.attrs()?;
    let nvars = c.list_tag(0x0B, "variable")?;
    let mut vars = Vec::new();
    for _ in 0..nvars {
        let name = c.name()?;
        let nd = c.count("variable dimension", 1024)?;
        let mut vdims = Vec::new();
        for _ in 0..nd {
            let d = c.count("dimension id", u64::from(u32::MAX))? as usize;
            if d >= dims.len() {
                return Err(c.err(format!(
                    "variable `{name}` names dimension {d} of {}",
                    dims.len()
                )));
            }
            vdims.push(d);
        }
        let vattrs = c.attrs()?;
        let code = c.u32()?;
        let ty = NcType::from_code(code)
            .ok_or_else(|| c.err(format!("variable `{name}` has unknown type {code}")))?;
        let vsize = if c.wide {
            c.u64()?
        } else {
            u64::from(c.u32()?)
        };
        let begin = if version == 1 {
            u64::from(c.u32()?)
        } else {
            c.u64()?
        };
        if begin > file_len {
            return Err(c.err(format!(
                "variable `{name}` starts at byte {begin}, past the end ({file_len})"
            )));
        }
        vars.push(Var {
            name,
            dims: vdims,
            attrs: vattrs,
            ty,
            vsize,
            begin,
        });
    }
    Ok(Header {
        version,
        records,
        dims,
        attrs,
        vars,
        len: c.at as u64,
    })
}
