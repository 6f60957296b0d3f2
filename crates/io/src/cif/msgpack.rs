//! A small MessagePack decoder for BinaryCIF: values borrow strings and binaries from the input.

use std::path::Path;

use crate::{IoError, Result};

/// Deepest nesting accepted; BinaryCIF needs about six levels.
const MAX_DEPTH: usize = 64;

/// A decoded MessagePack value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value<'a> {
    /// nil.
    Nil,
    /// Boolean.
    Bool(bool),
    /// Any integer.
    Int(i128),
    /// Any float.
    Float(f64),
    /// UTF-8 string (invalid UTF-8 is an error).
    Str(&'a str),
    /// Binary data and its byte offset in the input.
    Bin(&'a [u8], u64),
    /// Array.
    Array(Vec<Value<'a>>),
    /// Map, in file order.
    Map(Vec<(Value<'a>, Value<'a>)>),
    /// Extension types (ignored by BinaryCIF).
    Ext,
}

impl<'a> Value<'a> {
    /// The value under string key `key` of a map.
    pub fn get(&self, key: &str) -> Option<&Value<'a>> {
        match self {
            Value::Map(m) => m
                .iter()
                .find(|(k, _)| matches!(k, Value::Str(s) if *s == key))
                .map(|(_, v)| v),
            _ => None,
        }
    }

    /// The string, if this is one.
    pub fn as_str(&self) -> Option<&'a str> {
        match self {
            Value::Str(s) => Some(s),
            _ => None,
        }
    }

    /// The integer, if this is one (integral floats too).
    pub fn as_i64(&self) -> Option<i64> {
        match *self {
            Value::Int(v) => i64::try_from(v).ok(),
            Value::Float(f) if f.fract() == 0.0 && f.abs() < 9e18 => Some(f as i64),
            _ => None,
        }
    }

    /// The number as a float.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Int(v) => Some(v as f64),
            Value::Float(f) => Some(f),
            _ => None,
        }
    }

    /// The array items, if this is an array.
    pub fn as_array(&self) -> Option<&[Value<'a>]> {
        match self {
            Value::Array(a) => Some(a),
            _ => None,
        }
    }
}

/// Decodes one MessagePack value from the start of `b`.
pub fn decode<'a>(b: &'a [u8], path: &Path) -> Result<Value<'a>> {
    let mut d = Decoder { b, i: 0, path };
    d.value(0)
}

struct Decoder<'a, 'p> {
    b: &'a [u8],
    i: usize,
    path: &'p Path,
}

impl<'a> Decoder<'a, '_> {
    fn err(&self, msg: &str) -> IoError {
        IoError::at_byte(self.path, self.i as u64, msg)
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        if self.b.len() - self.i < n {
            return Err(self.err("MessagePack data ends early"));
        }
        let s = &self.b[self.i..self.i + n];
        self.i += n;
        Ok(s)
    }

    fn uint(&mut self, n: usize) -> Result<u64> {
        Ok(self.take(n)?.iter().fold(0u64, |a, &c| (a << 8) | c as u64))
    }

    /// A collection length, which the remaining bytes must be able to back.
    fn len(&mut self, n: usize, per_item: usize) -> Result<usize> {
        let at = self.i;
        let len = self.uint(n)? as usize;
        if len.saturating_mul(per_item) > self.b.len() - self.i {
            return Err(IoError::at_byte(
                self.path,
                at as u64,
                "MessagePack length exceeds the data",
            ));
        }
        Ok(len)
    }

    fn value(&mut self, depth: usize) -> Result<Value<'a>> {
        if depth > MAX_DEPTH {
            return Err(self.err("MessagePack nesting too deep"));
        }
        let c = self.take(1)?[0];
        Ok(match c {
            0x00..=0x7f => Value::Int(c as i128),
            0x80..=0x8f => self.map((c & 0x0f) as usize, depth)?,
            0x90..=0x9f => self.array((c & 0x0f) as usize, depth)?,
            0xa0..=0xbf => self.str((c & 0x1f) as usize)?,
            0xc0 => Value::Nil,
            0xc2 => Value::Bool(false),
            0xc3 => Value::Bool(true),
            0xc4..=0xc6 => {
                let n = self.len(1 << (c - 0xc4), 1)?;
                let at = self.i as u64;
                Value::Bin(self.take(n)?, at)
            }
            0xc7..=0xc9 => {
                let n = self.len(1 << (c - 0xc7), 1)?;
                self.take(n + 1)?;
                Value::Ext
            }
            0xca => Value::Float(f32::from_bits(self.uint(4)? as u32) as f64),
            0xcb => Value::Float(f64::from_bits(self.uint(8)?)),
            0xcc..=0xcf => Value::Int(self.uint(1 << (c - 0xcc))? as i128),
            0xd0 => Value::Int(self.uint(1)? as u8 as i8 as i128),
            0xd1 => Value::Int(self.uint(2)? as u16 as i16 as i128),
            0xd2 => Value::Int(self.uint(4)? as u32 as i32 as i128),
            0xd3 => Value::Int(self.uint(8)? as i64 as i128),
            0xd4..=0xd8 => {
                self.take(1 + (1 << (c - 0xd4)))?;
                Value::Ext
            }
            0xd9..=0xdb => {
                let n = self.len(1 << (c - 0xd9), 1)?;
                self.str(n)?
            }
            0xdc | 0xdd => {
                let n = self.len(if c == 0xdc { 2 } else { 4 }, 1)?;
                self.array(n, depth)?
            }
            0xde | 0xdf => {
                let n = self.len(if c == 0xde { 2 } else { 4 }, 2)?;
                self.map(n, depth)?
            }
            0xe0..=0xff => Value::Int(c as i8 as i128),
            0xc1 => {
                return Err(IoError::at_byte(
                    self.path,
                    self.i as u64 - 1,
                    "invalid MessagePack byte 0xc1",
                ))
            }
        })
    }

    fn str(&mut self, n: usize) -> Result<Value<'a>> {
        let at = self.i;
        let s = self.take(n)?;
        std::str::from_utf8(s)
            .map(Value::Str)
            .map_err(|_| IoError::at_byte(self.path, at as u64, "MessagePack string is not UTF-8"))
    }

    fn array(&mut self, n: usize, depth: usize) -> Result<Value<'a>> {
        let mut v = Vec::with_capacity(n.min(self.b.len() - self.i));
        for _ in 0..n {
            v.push(self.value(depth + 1)?);
        }
        Ok(Value::Array(v))
    }

    fn map(&mut self, n: usize, depth: usize) -> Result<Value<'a>> {
        let mut v = Vec::with_capacity(n.min((self.b.len() - self.i) / 2));
        for _ in 0..n {
            let k = self.value(depth + 1)?;
            let val = self.value(depth + 1)?;
            v.push((k, val));
        }
        Ok(Value::Map(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basics() {
        let p = Path::new("m");
        // {"a": [1, -1, 300, "xy", nil, true, 1.5]}
        let b = [
            0x81, 0xa1, b'a', 0x97, 0x01, 0xff, 0xcd, 0x01, 0x2c, 0xa2, b'x', b'y', 0xc0, 0xc3,
            0xcb, 0x3f, 0xf8, 0, 0, 0, 0, 0, 0,
        ];
        let v = decode(&b, p).unwrap();
        let a = v.get("a").unwrap().as_array().unwrap();
        assert_eq!(a[0], Value::Int(1));
        assert_eq!(a[1], Value::Int(-1));
        assert_eq!(a[2], Value::Int(300));
        assert_eq!(a[3], Value::Str("xy"));
        assert_eq!(a[6], Value::Float(1.5));
        assert!(decode(&b[..10], p).is_err());
        assert!(decode(&[0xdd, 0xff, 0xff, 0xff, 0xff], p).is_err());
        assert!(decode(&[0x91; 200], p).is_err());
    }
}
