//! ferromol's wgpu raster engine: a flat [`Scene`](ferromol_data::scene::Scene) of render
//! objects drawn offscreen into RGBA8 images.
//!
//! Spheres and cylinders are ray-cast impostors with exact depth; meshes, pixel-sized points
//! and lines are plain rasterised; every primitive is instanced and carries group ids for
//! picking and per-group colours. Styling lives apart from geometry (a uniform block and a
//! colour data texture), so recolouring never re-uploads geometry. Images larger than the
//! device allows are rendered as off-centre tiles and stitched. A screen-space chain
//! ([`PostSettings`]: ambient occlusion, screen-space shadows, outlines, depth of field, bloom,
//! SMAA or FXAA, jittered temporal samples) runs after
//! the colour pass; tiles carry a guard band so effects match one-shot renders.

pub mod background;
pub mod camera;
pub mod context;
pub mod display;
pub mod error;
pub mod frame_timer;
mod layout;
pub mod marking;
pub mod objects;
pub mod picking;
pub mod png_out;
pub mod post;
pub mod present;
pub mod renderer;
pub mod shader;
pub mod styling;
pub mod target;
pub mod texture;
pub mod tiles;
mod timestamps;
pub mod transparency;
pub mod view_params;

pub use context::{device_descriptor, RenderContext};
pub use display::{display_texture, DISPLAY_FORMAT};
pub use error::{RenderError, Result};
pub use frame_timer::FrameTimer;
pub use marking::{MarkingSettings, MARK_HIGHLIGHT, MARK_SELECT};
pub use picking::PickHit;
pub use png_out::{read_png, read_png_project, write_png, PROJECT_KEYWORD};
pub use post::{
    Antialias, BloomSettings, BloomSource, DofSettings, FocusShape, OutlineSettings, PostSettings,
    ShadowSettings, SsaoSettings,
};
pub use present::Presenter;
pub use renderer::{Renderer, UploadStats, DEFAULT_TILE_SIZE};
pub use target::RgbaImage;
pub use transparency::{TransparencyMode, TransparencySettings};

/// Renders `scene` at `width × height` on a fresh headless context (native only).
#[cfg(not(target_arch = "wasm32"))]
pub fn render_to_image(
    scene: &ferromol_data::scene::Scene,
    width: u32,
    height: u32,
) -> Result<RgbaImage> {
    let ctx = RenderContext::new_headless()?;
    let mut r = Renderer::new(&ctx)?;
    r.render_scene(scene, width, height)
}
