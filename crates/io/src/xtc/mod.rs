//! GROMACS XTC trajectories: compressed coordinates, box, step and time per frame.

mod codec;
mod encode;
mod reader;
pub(crate) mod xdr;

pub use encode::{write, write_frame};
pub use reader::{
    decode_frame, decode_spans_parallel, index, read, FrameSpan, XtcReader, XTC_MAGIC,
    XTC_MAGIC_2023,
};
