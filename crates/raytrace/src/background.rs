//! The scene's backdrop (gradient, image, skybox) where a primary ray escapes: the same
//! formulas as the raster engine's background pass ([`Background::color_at`]).

use crate::vec3::V3;
use ferromol_data::scene::{Background, Scene};

/// What a primary ray that hits nothing shows, for one image.
pub struct Backdrop {
    flat: [f32; 4],
    fill: Option<Background>,
    width: f32,
    height: f32,
}

impl Backdrop {
    /// The backdrop of `scene` in a `width × height` image.
    pub fn new(scene: &Scene, width: u32, height: u32) -> Backdrop {
        Backdrop {
            flat: scene.background,
            fill: scene.backdrop.clone(),
            width: width.max(1) as f32,
            height: height.max(1) as f32,
        }
    }

    /// Linear RGBA at image position `(x, y)` (pixel centres at +0.5) along world ray `dir`.
    pub fn at(&self, x: f32, y: f32, dir: V3) -> [f32; 4] {
        match &self.fill {
            None => self.flat,
            Some(b) => {
                let d = dir.normalize();
                b.color_at(x, y, self.width, self.height, [d.x, d.y, d.z])
            }
        }
    }
}
