//! FXAA constants shared with `post_fxaa.wgsl`.

/// Pixels around a tile FXAA reads: its edge search walks up to this far.
pub const GUARD_PX: u32 = 20;
