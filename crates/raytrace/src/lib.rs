//! ferromol's CPU ray tracer (the OSPRay role): the same [`Scene`] as the raster engine,
//! traced through a two-level BVH (binned SAH per object, instances above) with exact
//! sphere, capped-cylinder and triangle intersections; Blinn-Phong shading matching the
//! raster engine, ambient occlusion, hard and soft shadows and a progressive path tracer;
//! tiled, parallel (rayon), deterministic for a seed, and streaming to PNG at any size.
//!
//! [`Scene`]: ferromol_data::scene::Scene

pub mod bvh;
pub mod geom;
pub mod tracer;
pub mod vec3;

pub use tracer::{Hit, Tracer};
pub mod options;
pub mod pixel;
pub mod png_out;
pub mod render;
pub mod sample;
pub mod shade;

pub use options::{Mode, RenderOptions, Shadows};
pub use png_out::{render_to_png, PROJECT_KEYWORD};
pub use render::{Accumulator, Image, PickHit, Progress};
#[cfg(feature = "progress")]
pub mod progress;
