//! Decoding errors: every one names the byte offset in the (decompressed) payload.

/// Why a message could not be decoded or encoded.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ProtocolError {
    /// The bytes end before the field that starts at `offset`.
    #[error("message truncated at byte {offset}: {what} needs {need} more bytes, {have} left")]
    Truncated {
        /// Offset of the field.
        offset: usize,
        /// The field.
        what: &'static str,
        /// Bytes the field needs.
        need: usize,
        /// Bytes left.
        have: usize,
    },
    /// A field holds a value the protocol does not allow.
    #[error("invalid message at byte {offset}: {msg}")]
    Invalid {
        /// Offset of the field.
        offset: usize,
        /// What is wrong.
        msg: String,
    },
    /// The peer speaks another protocol version.
    #[error("protocol version {got} is not supported (this build speaks {supported})")]
    Version {
        /// Version in the message.
        got: u16,
        /// Version of this build.
        supported: u16,
    },
    /// A message is larger than the receiver accepts.
    #[error("message of {size} bytes exceeds the limit of {limit} bytes")]
    TooLarge {
        /// Claimed or actual size.
        size: u64,
        /// The limit.
        limit: u64,
    },
}

impl ProtocolError {
    /// An `Invalid` error at `offset`.
    pub fn invalid(offset: usize, msg: impl Into<String>) -> ProtocolError {
        ProtocolError::Invalid {
            offset,
            msg: msg.into(),
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, ProtocolError>;
