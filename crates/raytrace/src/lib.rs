//! ferromol's CPU ray tracer (the OSPRay role): the same [`Scene`] as the raster engine,
//! traced through a two-level BVH (per object: Morton-code splits for ranges above 256
//! primitives, binned SAH below, collapsed into 8-wide nodes tested with AVX2 where the CPU
//! has it; instances above) with exact
//! sphere, capped-cylinder and triangle intersections; physically based shading matching the
//! raster engine, ambient occlusion, hard and soft shadows and a progressive path tracer;
//! tiled, parallel (rayon), deterministic for a seed, and streaming to PNG at any size.
//!
//! ```
//! use ferromol_data::scene::{Primitive, RenderObject, Scene};
//! use ferromol_raytrace::{Mode, RenderOptions, Shadows, Tracer};
//!
//! let sphere = Primitive::Spheres { centers: vec![[0.0; 3]], radii: vec![1.0], groups: None };
//! let mut scene = Scene { objects: vec![RenderObject::new(sphere)], ..Scene::default() };
//! scene.fit_camera(4.0 / 3.0);
//! let tracer = Tracer::new(&scene); // builds the BVHs
//! let opts = RenderOptions {
//!     mode: Mode::AmbientOcclusion { samples: 8, distance: 0.0 },
//!     shadows: Shadows::Hard,
//!     ..RenderOptions::default()
//! };
//! let image = tracer.render(64, 48, &opts, None);
//! assert_eq!(image.pixels.len(), 64 * 48 * 4);
//! let depth = tracer.render_depth(64, 48); // wgpu window depth, 1 = background
//! assert!(depth[24 * 64 + 32] < 1.0);
//! ```
//!
//! [`Scene`]: ferromol_data::scene::Scene

pub mod background;
pub mod brdf;
pub mod bvh;
mod camera_batch;
pub mod geom;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lane8;
pub mod simd;
pub mod tracer;
pub mod vec3;
pub mod wide;

pub use tracer::{Hit, Tracer};
pub mod options;
pub mod packet;
mod packet_fat;
pub mod packet_hit;
pub mod pixel;
pub mod png_out;
pub mod render;
pub mod sample;
pub mod shade;
pub mod text;

pub use options::{Mode, RenderOptions, Shadows};
pub use png_out::{render_scene_to_png, render_to_png, PROJECT_KEYWORD};
pub use render::{Accumulator, Image, PickHit, Progress};
#[cfg(feature = "progress")]
pub mod progress;
