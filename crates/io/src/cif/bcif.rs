//! BinaryCIF: MessagePack-encoded categories with typed, encoded columns, decoded into the same
//! [`Document`] model as text CIF so the mmCIF conversion is shared.

use std::cell::Cell;
use std::path::Path;

use ferromol_data::Structure;

use super::assembly::missing;
use super::doc::{Block, Category, Column, ColumnData, Document};
use super::msgpack::{self, Value};
use crate::{IoError, Result};

/// Most values one column may decode to; more is treated as a hostile file.
const MAX_VALUES: usize = 1 << 26;

/// RunLength values a file may expand to, per byte of input (plus [`MIN_RUN_BUDGET`]). Real files
/// need a few per byte (a RunLength column per property over coordinates of at least a byte each);
/// without a bound a 2 KB file could claim 64 M rows in every column.
const RUNS_PER_BYTE: usize = 32;

/// RunLength values any file may expand to, however small.
const MIN_RUN_BUDGET: usize = 1 << 20;

/// Reads a BinaryCIF file (its first block with atoms) into a [`Structure`].
pub fn read_bcif(bytes: &[u8], path: &Path) -> Result<Structure> {
    let doc = parse_bcif(bytes, path)?;
    let block = doc
        .blocks
        .iter()
        .find(|b| b.category("atom_site").is_some())
        .ok_or_else(|| missing(path, "atom_site"))?;
    super::mmcif::block_to_structure(block, path)
}

/// Decodes a BinaryCIF file into blocks, categories and columns.
pub fn parse_bcif(bytes: &[u8], path: &Path) -> Result<Document<'static>> {
    let root = msgpack::decode(bytes, path)?;
    let bad = |msg: &str| IoError::whole(path, format!("not BinaryCIF: {msg}"));
    let blocks = root
        .get("dataBlocks")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("no dataBlocks"))?;
    let mut doc = Document::default();
    let budget = Cell::new(
        bytes
            .len()
            .saturating_mul(RUNS_PER_BYTE)
            .max(MIN_RUN_BUDGET),
    );
    for b in blocks {
        let mut block = Block {
            name: b
                .get("header")
                .and_then(Value::as_str)
                .unwrap_or("")
                .to_string(),
            categories: Vec::new(),
        };
        let cats = b
            .get("categories")
            .and_then(Value::as_array)
            .ok_or_else(|| bad("block without categories"))?;
        for c in cats {
            let name = c
                .get("name")
                .and_then(Value::as_str)
                .ok_or_else(|| bad("category without name"))?;
            let mut cat = Category {
                name: name.trim_start_matches('_').to_ascii_lowercase(),
                ..Default::default()
            };
            let rows = c.get("rowCount").and_then(Value::as_i64);
            let cols = c
                .get("columns")
                .and_then(Value::as_array)
                .ok_or_else(|| bad("category without columns"))?;
            for col in cols {
                let fname = col
                    .get("name")
                    .and_then(Value::as_str)
                    .ok_or_else(|| bad("column without name"))?;
                let data = col.get("data").ok_or_else(|| bad("column without data"))?;
                let (values, offset) = decode_encoded(data, path, &budget)?;
                let data = match values {
                    Arr::I(v) => ColumnData::Int(v),
                    Arr::F(v) => ColumnData::Float(v),
                    Arr::S {
                        data,
                        offsets,
                        index,
                    } => ColumnData::Str {
                        data,
                        offsets,
                        index,
                    },
                    Arr::Bytes(..) => {
                        return Err(IoError::at_byte(
                            path,
                            offset,
                            format!("column {name}.{fname} has no type"),
                        ))
                    }
                };
                let mask = match col.get("mask") {
                    None | Some(Value::Nil) => None,
                    Some(m) => match decode_encoded(m, path, &budget)? {
                        (Arr::I(v), _) => Some(
                            v.into_iter()
                                .map(|k| k.clamp(0, 2) as u8)
                                .collect::<Vec<u8>>(),
                        ),
                        (_, at) => return Err(IoError::at_byte(path, at, "mask is not integers")),
                    },
                };
                let column = Column {
                    data,
                    mask,
                    byte_offset: Some(offset),
                };
                if let Some(m) = &column.mask {
                    if m.len() != column.len() {
                        return Err(IoError::at_byte(
                            path,
                            offset,
                            format!("mask of {name}.{fname} has the wrong length"),
                        ));
                    }
                }
                if rows.is_some_and(|r| r as usize != column.len()) {
                    return Err(IoError::at_byte(
                        path,
                        offset,
                        format!(
                            "column {name}.{fname} has {} values, the category {} rows",
                            column.len(),
                            rows.unwrap_or(0)
                        ),
                    ));
                }
                cat.fields.push(fname.to_ascii_lowercase());
                cat.columns.push(column);
            }
            if let Some(first) = cat.columns.first() {
                let n = first.len();
                if cat.columns.iter().any(|c| c.len() != n) {
                    return Err(bad(&format!("columns of {name} differ in length")));
                }
            }
            block.categories.push(cat);
        }
        doc.blocks.push(block);
    }
    Ok(doc)
}

/// Data in the middle of decoding.
enum Arr<'a> {
    Bytes(&'a [u8]),
    I(Vec<i64>),
    F(Vec<f64>),
    S {
        data: String,
        offsets: Vec<usize>,
        index: Vec<i64>,
    },
}

/// Decodes an `EncodedData` map (`data` + `encoding` list); returns the values and data offset.
/// `budget` is the RunLength output still allowed for the whole document.
fn decode_encoded<'a>(v: &Value<'a>, path: &Path, budget: &Cell<usize>) -> Result<(Arr<'a>, u64)> {
    let Some(Value::Bin(bytes, at)) = v.get("data") else {
        return Err(IoError::whole(
            path,
            "BinaryCIF encoded data without binary data",
        ));
    };
    let encodings = v
        .get("encoding")
        .and_then(Value::as_array)
        .ok_or_else(|| IoError::at_byte(path, *at, "BinaryCIF data without encoding list"))?;
    let mut cur = Arr::Bytes(bytes);
    for enc in encodings.iter().rev() {
        cur = apply(cur, enc, path, *at, budget)?;
    }
    Ok((cur, *at))
}

fn ints(a: Arr, path: &Path, at: u64, what: &str) -> Result<Vec<i64>> {
    match a {
        Arr::I(v) => Ok(v),
        _ => Err(IoError::at_byte(
            path,
            at,
            format!("{what} needs integer input"),
        )),
    }
}

fn apply<'a>(
    cur: Arr<'a>,
    enc: &Value<'a>,
    path: &Path,
    at: u64,
    budget: &Cell<usize>,
) -> Result<Arr<'a>> {
    let err = |m: String| IoError::at_byte(path, at, m);
    let kind = enc
        .get("kind")
        .and_then(Value::as_str)
        .ok_or_else(|| err("encoding without kind".into()))?;
    let num = |k: &str| {
        enc.get(k)
            .and_then(Value::as_f64)
            .ok_or_else(|| err(format!("{kind} without {k}")))
    };
    let int = |k: &str| {
        enc.get(k)
            .and_then(Value::as_i64)
            .ok_or_else(|| err(format!("{kind} without {k}")))
    };
    Ok(match kind {
        "ByteArray" => {
            let Arr::Bytes(b) = cur else {
                return Err(err("ByteArray needs bytes".into()));
            };
            byte_array(b, int("type")?)
                .ok_or_else(|| err("ByteArray of unknown type or ragged length".into()))?
        }
        "FixedPoint" => {
            let f = num("factor")?;
            if f == 0.0 {
                return Err(err("FixedPoint factor 0".into()));
            }
            Arr::F(
                ints(cur, path, at, kind)?
                    .into_iter()
                    .map(|v| v as f64 / f)
                    .collect(),
            )
        }
        "IntervalQuantization" => {
            let (lo, hi, steps) = (num("min")?, num("max")?, int("numSteps")?);
            let delta = if steps > 1 {
                (hi - lo) / (steps - 1) as f64
            } else {
                0.0
            };
            Arr::F(
                ints(cur, path, at, kind)?
                    .into_iter()
                    .map(|v| lo + delta * v as f64)
                    .collect(),
            )
        }
        "RunLength" => {
            let v = ints(cur, path, at, kind)?;
            let size = int("srcSize")?;
            if v.len() % 2 != 0 || !(0..=MAX_VALUES as i64).contains(&size) {
                return Err(err("RunLength data malformed".into()));
            }
            let left = budget.get().checked_sub(size as usize).ok_or_else(|| {
                err(format!(
                    "RunLength expands to {size} values, more than a file of this size can hold"
                ))
            })?;
            budget.set(left);
            let mut out = Vec::with_capacity((size as usize).min(1 << 20));
            for pair in v.chunks_exact(2) {
                let n = pair[1];
                if n < 0 || n > size - out.len() as i64 {
                    return Err(err("RunLength expands past its srcSize".into()));
                }
                out.extend(std::iter::repeat_n(pair[0], n as usize));
            }
            if out.len() as i64 != size {
                return Err(err("RunLength expands short of its srcSize".into()));
            }
            Arr::I(out)
        }
        "Delta" => {
            let origin = int("origin")?;
            let mut v = ints(cur, path, at, kind)?;
            let mut acc = origin;
            for x in &mut v {
                acc = acc.wrapping_add(*x);
                *x = acc;
            }
            Arr::I(v)
        }
        "IntegerPacking" => {
            let bytes = int("byteCount")?;
            let unsigned = matches!(enc.get("isUnsigned"), Some(Value::Bool(true)));
            let size = int("srcSize")?;
            let (upper, lower) = match (bytes, unsigned) {
                (1, true) => (0xff, i64::MIN),
                (2, true) => (0xffff, i64::MIN),
                (1, false) => (0x7f, -0x80),
                (2, false) => (0x7fff, -0x8000),
                _ => return Err(err(format!("IntegerPacking with byteCount {bytes}"))),
            };
            let v = ints(cur, path, at, kind)?;
            let mut out =
                Vec::with_capacity(v.len().min(size.clamp(0, MAX_VALUES as i64) as usize));
            let mut i = 0;
            while i < v.len() {
                let mut acc: i64 = 0;
                while i < v.len() && (v[i] == upper || v[i] == lower) {
                    acc = acc.wrapping_add(v[i]);
                    i += 1;
                }
                if i < v.len() {
                    acc = acc.wrapping_add(v[i]);
                    i += 1;
                }
                out.push(acc);
            }
            if out.len() as i64 != size {
                return Err(err(
                    "IntegerPacking unpacks to a length other than srcSize".into()
                ));
            }
            Arr::I(out)
        }
        "StringArray" => {
            let Arr::Bytes(b) = cur else {
                return Err(err("StringArray needs bytes".into()));
            };
            let data = enc
                .get("stringData")
                .and_then(Value::as_str)
                .ok_or_else(|| err("StringArray without stringData".into()))?;
            let offs_enc = enc
                .get("offsetEncoding")
                .ok_or_else(|| err("StringArray without offsetEncoding".into()))?;
            let data_enc = enc
                .get("dataEncoding")
                .ok_or_else(|| err("StringArray without dataEncoding".into()))?;
            let Some(Value::Bin(ob, oat)) = enc.get("offsets") else {
                return Err(err("StringArray without offsets".into()));
            };
            let wrap = |bin: &'a [u8], at: u64, e: &Value<'a>| -> Result<Arr<'a>> {
                let mut a = Arr::Bytes(bin);
                for x in e.as_array().unwrap_or(&[]).iter().rev() {
                    a = apply(a, x, path, at, budget)?;
                }
                Ok(a)
            };
            let offsets = ints(wrap(ob, *oat, offs_enc)?, path, *oat, "StringArray offsets")?;
            let index = ints(wrap(b, at, data_enc)?, path, at, "StringArray indices")?;
            let mut offs = Vec::with_capacity(offsets.len());
            for &o in &offsets {
                if o < 0
                    || o as usize > data.len()
                    || offs.last().is_some_and(|&p| (o as usize) < p)
                    || !data.is_char_boundary(o as usize)
                {
                    return Err(err("StringArray offsets out of range".into()));
                }
                offs.push(o as usize);
            }
            if index
                .iter()
                .any(|&k| k >= 0 && (k as usize) + 1 >= offs.len().max(1))
            {
                return Err(err("StringArray index out of range".into()));
            }
            Arr::S {
                data: data.to_string(),
                offsets: offs,
                index,
            }
        }
        other => return Err(err(format!("unknown BinaryCIF encoding {other}"))),
    })
}

/// Little-endian typed array: Int8=1, Int16=2, Int32=3, Uint8=4, Uint16=5, Uint32=6,
/// Float32=32, Float64=33.
#[allow(clippy::modulo_one)]
fn byte_array(b: &[u8], ty: i64) -> Option<Arr<'_>> {
    macro_rules! conv {
        ($t:ty, $n:expr, $wrap:ident, $as:ty) => {{
            if b.len() % $n != 0 {
                return None;
            }
            Arr::$wrap(
                b.chunks_exact($n)
                    .map(|c| <$t>::from_le_bytes(c.try_into().expect("chunk size")) as $as)
                    .collect(),
            )
        }};
    }
    Some(match ty {
        1 => conv!(i8, 1, I, i64),
        2 => conv!(i16, 2, I, i64),
        3 => conv!(i32, 4, I, i64),
        4 => conv!(u8, 1, I, i64),
        5 => conv!(u16, 2, I, i64),
        6 => conv!(u32, 4, I, i64),
        32 => conv!(f32, 4, F, f64),
        33 => conv!(f64, 8, F, f64),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enc<'a>(kind: &'a str, extra: Vec<(&'a str, Value<'a>)>) -> Value<'a> {
        let mut m = vec![(Value::Str("kind"), Value::Str(kind))];
        m.extend(extra.into_iter().map(|(k, v)| (Value::Str(k), v)));
        Value::Map(m)
    }

    fn run<'a>(bytes: &'a [u8], encs: Vec<Value<'a>>) -> Result<Arr<'a>> {
        let v = Value::Map(vec![
            (Value::Str("data"), Value::Bin(bytes, 0)),
            (Value::Str("encoding"), Value::Array(encs)),
        ]);
        decode_encoded(&v, Path::new("t.bcif"), &Cell::new(MIN_RUN_BUDGET)).map(|(a, _)| a)
    }

    fn ints_of(a: Arr) -> Vec<i64> {
        match a {
            Arr::I(v) => v,
            _ => panic!("not ints"),
        }
    }

    #[test]
    fn encodings() {
        let ba = |t: i64| enc("ByteArray", vec![("type", Value::Int(t as i128))]);
        // Int16 little endian.
        assert_eq!(
            ints_of(run(&[1, 0, 0xff, 0xff], vec![ba(2)]).unwrap()),
            vec![1, -1]
        );
        assert_eq!(
            ints_of(run(&[0xff, 0xff], vec![ba(5)]).unwrap()),
            vec![65535]
        );
        // Signed 1-byte packing: 127 + 3 = 130, -128 + -2 = -130, 5.
        let pack = enc(
            "IntegerPacking",
            vec![
                ("byteCount", Value::Int(1)),
                ("isUnsigned", Value::Bool(false)),
                ("srcSize", Value::Int(3)),
            ],
        );
        let a = run(&[127, 3, 0x80, 0xfe, 5], vec![pack, ba(1)]).unwrap();
        assert_eq!(ints_of(a), vec![130, -130, 5]);
        // Unsigned 2-byte packing.
        let pack = enc(
            "IntegerPacking",
            vec![
                ("byteCount", Value::Int(2)),
                ("isUnsigned", Value::Bool(true)),
                ("srcSize", Value::Int(1)),
            ],
        );
        assert_eq!(
            ints_of(run(&[0xff, 0xff, 2, 0], vec![pack, ba(5)]).unwrap()),
            vec![65537]
        );
        // Delta over RunLength: runs (1 x3) from origin 10 → 11, 12, 13.
        let rl = enc(
            "RunLength",
            vec![("srcType", Value::Int(3)), ("srcSize", Value::Int(3))],
        );
        let delta = enc(
            "Delta",
            vec![("origin", Value::Int(10)), ("srcType", Value::Int(3))],
        );
        let d = run(&[1, 0, 0, 0, 3, 0, 0, 0], vec![delta, rl.clone(), ba(3)]).unwrap();
        assert_eq!(ints_of(d), vec![11, 12, 13]);
        assert!(run(&[1, 0, 0, 0, 9, 0, 0, 0], vec![rl, ba(3)]).is_err());
        // IntervalQuantization and FixedPoint.
        let iq = enc(
            "IntervalQuantization",
            vec![
                ("min", Value::Float(0.0)),
                ("max", Value::Float(1.0)),
                ("numSteps", Value::Int(3)),
                ("srcType", Value::Int(32)),
            ],
        );
        match run(&[0, 1, 2], vec![iq, ba(4)]).unwrap() {
            Arr::F(v) => assert_eq!(v, vec![0.0, 0.5, 1.0]),
            _ => panic!(),
        }
        let fp = enc(
            "FixedPoint",
            vec![("factor", Value::Int(100)), ("srcType", Value::Int(33))],
        );
        match run(&[0x39, 0x30, 0, 0], vec![fp, ba(3)]).unwrap() {
            Arr::F(v) => assert_eq!(v, vec![123.45]),
            _ => panic!(),
        }
        // Floats straight from bytes.
        match run(&1.5f32.to_le_bytes(), vec![ba(32)]).unwrap() {
            Arr::F(v) => assert_eq!(v, vec![1.5]),
            _ => panic!(),
        }
        // StringArray: "ab" "c", rows 1, 0, 1.
        let offs = [0u8, 2, 3];
        let sa = enc(
            "StringArray",
            vec![
                ("stringData", Value::Str("abc")),
                ("offsets", Value::Bin(&offs, 0)),
                ("offsetEncoding", Value::Array(vec![ba(4)])),
                ("dataEncoding", Value::Array(vec![ba(4)])),
            ],
        );
        match run(&[1, 0, 1], vec![sa.clone()]).unwrap() {
            Arr::S {
                data,
                offsets,
                index,
            } => {
                let col = Column {
                    data: ColumnData::Str {
                        data,
                        offsets,
                        index,
                    },
                    mask: None,
                    byte_offset: None,
                };
                assert_eq!(
                    (col.str(0), col.str(1), col.str(2)),
                    ("c".into(), "ab".into(), "c".into())
                );
            }
            _ => panic!(),
        }
        assert!(run(&[7], vec![sa]).is_err());
        assert!(run(&[1, 2, 3], vec![ba(2)]).is_err());
        assert!(run(&[1], vec![enc("Nope", vec![])]).is_err());
    }
}
