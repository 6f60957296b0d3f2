//! The envelope around every message: magic, version, kind, codec and lengths.

use crate::error::{ProtocolError, Result};
use crate::message::Message;
use crate::quant::Quantization;
use crate::wire::{Reader, Writer};
use crate::VERSION;

/// The first four bytes of every message.
pub const MAGIC: [u8; 4] = *b"FMWP";

/// Bytes in the envelope header.
pub const HEADER_LEN: usize = 16;

/// lz4 never expands less than 1 byte per 255 output bytes; a larger claim is a bomb.
const LZ4_MAX_RATIO: usize = 255;

/// How a payload is compressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Compression {
    /// Sent as is (small messages, loopback).
    None,
    /// lz4 block compression.
    #[default]
    Lz4,
}

/// Choices the sender makes per message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct EncodeOptions {
    /// Position quantization.
    pub quantization: Quantization,
    /// Payload compression.
    pub compression: Compression,
}

/// Encodes `msg` into one binary WebSocket frame.
pub fn encode(msg: &Message, opts: EncodeOptions) -> Vec<u8> {
    let mut payload = Writer::default();
    msg.write_payload(&mut payload, opts.quantization);
    let raw_len = payload.buf.len();
    // Tiny payloads do not pay for compression.
    let (codec, body) = match opts.compression {
        Compression::Lz4 if raw_len > 64 => (1u8, lz4_flex::block::compress(&payload.buf)),
        _ => (0u8, payload.buf),
    };
    let mut w = Writer::with_capacity(HEADER_LEN + body.len());
    w.bytes(&MAGIC);
    w.u16(VERSION);
    w.u8(msg.kind());
    w.u8(codec);
    w.len(raw_len);
    w.len(body.len());
    w.bytes(&body);
    w.buf
}

/// Decodes one frame, refusing anything whose decompressed size would exceed `max_len`.
pub fn decode(frame: &[u8], max_len: usize) -> Result<Message> {
    if frame.len() > max_len.saturating_add(HEADER_LEN) {
        return Err(ProtocolError::TooLarge {
            size: frame.len() as u64,
            limit: max_len as u64,
        });
    }
    let mut r = Reader::new(frame);
    if r.take(4, "magic")? != MAGIC {
        return Err(ProtocolError::invalid(
            0,
            "not a ferromol protocol message (bad magic)",
        ));
    }
    let version = r.u16("version")?;
    if version != VERSION {
        return Err(ProtocolError::Version {
            got: version,
            supported: VERSION,
        });
    }
    let kind = r.u8("kind")?;
    let codec_at = r.pos();
    let codec = r.u8("codec")?;
    let raw_len = r.u32("raw length")? as usize;
    let body_len = r.u32("body length")? as usize;
    if raw_len > max_len {
        return Err(ProtocolError::TooLarge {
            size: raw_len as u64,
            limit: max_len as u64,
        });
    }
    if body_len != r.remaining() {
        return Err(ProtocolError::invalid(
            12,
            format!("body length {body_len} but {} bytes follow", r.remaining()),
        ));
    }
    let body = r.take(body_len, "body")?;
    match codec {
        0 => {
            if raw_len != body_len {
                return Err(ProtocolError::invalid(8, "raw and body lengths differ"));
            }
            Message::read_payload(kind, body)
        }
        1 => {
            if raw_len > body_len.saturating_mul(LZ4_MAX_RATIO) + 16 {
                return Err(ProtocolError::invalid(
                    8,
                    format!("lz4 body of {body_len} bytes cannot expand to {raw_len}"),
                ));
            }
            let raw = lz4_flex::block::decompress(body, raw_len).map_err(|e| {
                ProtocolError::invalid(HEADER_LEN, format!("lz4 payload is corrupt: {e}"))
            })?;
            if raw.len() != raw_len {
                return Err(ProtocolError::invalid(8, "decompressed length differs"));
            }
            Message::read_payload(kind, &raw)
        }
        c => Err(ProtocolError::invalid(
            codec_at,
            format!("unknown codec {c}"),
        )),
    }
}
