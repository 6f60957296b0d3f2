//! MegaMol particle list data (MMPLD) files, versions 1.0–1.3: a header, a seek table of frame
//! offsets, and per frame a set of particle lists with their own vertex and colour layouts.

mod reader;
mod writer;

pub use reader::{decode_frame, parse_header, read, MmpldFile, MmpldReader};
pub use writer::{natural_layout, write};

/// An axis-aligned box as (min, max).
pub type Aabb = ([f32; 3], [f32; 3]);

/// Vertex layout of a list (MMPLD file numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VertexType {
    /// No positions: the list holds no particles.
    None = 0,
    /// f32 x, y, z with a global radius.
    FloatXyz = 1,
    /// f32 x, y, z, radius.
    FloatXyzr = 2,
    /// u16 x, y, z with a global radius.
    ShortXyz = 3,
    /// f64 x, y, z with a global radius.
    DoubleXyz = 4,
}

impl VertexType {
    pub(crate) fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            0 => Self::None,
            1 => Self::FloatXyz,
            2 => Self::FloatXyzr,
            3 => Self::ShortXyz,
            4 => Self::DoubleXyz,
            _ => return None,
        })
    }

    /// Bytes per particle.
    pub fn size(self) -> usize {
        [0, 12, 16, 6, 24][self as usize]
    }

    pub(crate) fn has_global_radius(self) -> bool {
        matches!(self, Self::FloatXyz | Self::ShortXyz | Self::DoubleXyz)
    }
}

/// Colour layout of a list (MMPLD file numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColourType {
    /// One global RGBA colour.
    None = 0,
    /// u8 r, g, b.
    Rgb8 = 1,
    /// u8 r, g, b, a.
    Rgba8 = 2,
    /// f32 intensity with a (min, max) range.
    Intensity = 3,
    /// f32 r, g, b.
    RgbF32 = 4,
    /// f32 r, g, b, a.
    RgbaF32 = 5,
    /// u16 r, g, b, a.
    Rgba16 = 6,
    /// f64 intensity with a (min, max) range.
    IntensityF64 = 7,
}

impl ColourType {
    pub(crate) fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            0 => Self::None,
            1 => Self::Rgb8,
            2 => Self::Rgba8,
            3 => Self::Intensity,
            4 => Self::RgbF32,
            5 => Self::RgbaF32,
            6 => Self::Rgba16,
            7 => Self::IntensityF64,
            _ => return None,
        })
    }

    /// Bytes per particle.
    pub fn size(self) -> usize {
        [0, 3, 4, 4, 12, 16, 8, 8][self as usize]
    }
}

/// The file header.
#[derive(Debug, Clone, PartialEq)]
pub struct MmpldHeader {
    /// Version as major·100 + minor (100–103).
    pub version: u16,
    /// Number of frames.
    pub frame_count: usize,
    /// Data bounding box (min, max).
    pub bbox: Aabb,
    /// Clip box (min, max).
    pub clip_box: Aabb,
}

/// How one list was stored, as the reader found it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ListLayout {
    /// Vertex layout.
    pub vertex: VertexType,
    /// Colour layout (after undoing the colour-type-6 quirk).
    pub colour: ColourType,
}

/// What the reader learned about one frame besides its data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameInfo {
    /// Layout of each list.
    pub layouts: Vec<ListLayout>,
    /// Whether the frame carried a timestamp (files marked 1.3 often do not).
    pub has_timestamp: bool,
    /// Whether double-xyz lists used the "colour type 6 + global colour" quirk.
    pub colour6_quirk: bool,
    /// Cluster count of each list (version 1.1 only; the cluster bytes are skipped).
    pub clusters: Vec<u32>,
}
