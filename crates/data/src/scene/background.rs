//! What fills the pixels no object covers, beyond a flat colour: gradients, an image or a
//! skybox. Both engines evaluate it with the same formulas ([`Background::color_at`]).

use std::sync::Arc;

/// An RGBA8 image (rows top to bottom, tightly packed) used as a background or skybox face.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BackgroundImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes, straight (not premultiplied) alpha.
    pub pixels: Vec<u8>,
}

impl BackgroundImage {
    /// Bilinear lookup at `(u, v)` in `[0, 1]` (v down), clamped to the edge, as linear floats.
    pub fn sample(&self, u: f32, v: f32) -> [f32; 4] {
        let (w, h) = (self.width.max(1) as f32, self.height.max(1) as f32);
        let x = (u * w - 0.5).clamp(0.0, w - 1.0);
        let y = (v * h - 0.5).clamp(0.0, h - 1.0);
        let (x0, y0) = (x.floor() as u32, y.floor() as u32);
        let (x1, y1) = (
            (x0 + 1).min(self.width.saturating_sub(1)),
            (y0 + 1).min(self.height.saturating_sub(1)),
        );
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let px = |x: u32, y: u32| -> [f32; 4] {
            let i = (y as usize * self.width as usize + x as usize) * 4;
            std::array::from_fn(|k| self.pixels.get(i + k).copied().unwrap_or(0) as f32 / 255.0)
        };
        let (a, b, c, d) = (px(x0, y0), px(x1, y0), px(x0, y1), px(x1, y1));
        std::array::from_fn(|k| {
            let top = a[k] + (b[k] - a[k]) * fx;
            let bot = c[k] + (d[k] - c[k]) * fx;
            top + (bot - top) * fy
        })
    }
}

/// Orientation of a linear gradient.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientDirection {
    /// From the top edge (first colour) to the bottom edge (second).
    Vertical,
    /// From the left edge (first colour) to the right edge (second).
    Horizontal,
}

/// A skybox: a colour for every view direction, fixed to the world (it turns with the camera).
#[derive(Clone, Debug, PartialEq)]
pub enum Skybox {
    /// Six square faces in the order +x, −x, +y, −y, +z, −z (OpenGL cube-map orientation).
    Cube(Arc<[BackgroundImage; 6]>),
    /// One equirectangular (longitude × latitude) image.
    Equirect(Arc<BackgroundImage>),
}

/// A background other than a flat colour.
#[derive(Clone, Debug, PartialEq)]
pub enum Background {
    /// A linear blend between two colours across the image.
    Gradient {
        /// Colour at the top (vertical) or left (horizontal) edge.
        from: [f32; 4],
        /// Colour at the bottom or right edge.
        to: [f32; 4],
        /// Which way the colours change.
        direction: GradientDirection,
    },
    /// A blend from the image centre outwards (1 at the corners).
    Radial {
        /// Colour at the centre.
        center: [f32; 4],
        /// Colour at the corners.
        edge: [f32; 4],
    },
    /// An image scaled to cover the whole frame (aspect kept, overflow cropped).
    Image(Arc<BackgroundImage>),
    /// A skybox seen along each pixel's view ray.
    Skybox(Skybox),
}

fn lerp4(a: [f32; 4], b: [f32; 4], t: f32) -> [f32; 4] {
    let t = t.clamp(0.0, 1.0);
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t)
}

/// Cube face and `(u, v)` (v down) of direction `d`, OpenGL cube-map convention.
pub fn cube_face_uv(d: [f32; 3]) -> (usize, f32, f32) {
    let [x, y, z] = d;
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if x > 0.0 {
            (0, -z, -y, ax)
        } else {
            (1, z, -y, ax)
        }
    } else if ay >= az {
        if y > 0.0 {
            (2, x, z, ay)
        } else {
            (3, x, -z, ay)
        }
    } else if z > 0.0 {
        (4, x, -y, az)
    } else {
        (5, -x, -y, az)
    };
    let ma = ma.max(1e-20);
    (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
}

/// Equirectangular `(u, v)` (v down) of unit direction `d`: longitude 0 looks along −z.
pub fn equirect_uv(d: [f32; 3]) -> (f32, f32) {
    let lon = d[0].atan2(-d[2]);
    let lat = d[1].clamp(-1.0, 1.0).asin();
    (
        0.5 + lon / (2.0 * std::f32::consts::PI),
        0.5 - lat / std::f32::consts::PI,
    )
}

/// `(u, v)` of full-image pixel `(x, y)` for an image of aspect `img_aspect` covering a
/// `width × height` frame.
pub fn cover_uv(x: f32, y: f32, width: f32, height: f32, img_aspect: f32) -> (f32, f32) {
    let (mut u, mut v) = (x / width, y / height);
    let frame_aspect = width / height;
    if frame_aspect > img_aspect {
        // Frame wider than the image: crop the image's top and bottom.
        v = 0.5 + (v - 0.5) * img_aspect / frame_aspect;
    } else {
        u = 0.5 + (u - 0.5) * frame_aspect / img_aspect;
    }
    (u, v)
}

impl Background {
    /// The colour at full-image pixel position `(x, y)` (pixel centres at +0.5) of a
    /// `width × height` image whose view ray there has world direction `dir` (unit).
    pub fn color_at(&self, x: f32, y: f32, width: f32, height: f32, dir: [f32; 3]) -> [f32; 4] {
        match self {
            Background::Gradient {
                from,
                to,
                direction,
            } => {
                let t = match direction {
                    GradientDirection::Vertical => y / height,
                    GradientDirection::Horizontal => x / width,
                };
                lerp4(*from, *to, t)
            }
            Background::Radial { center, edge } => {
                let (dx, dy) = (x - 0.5 * width, y - 0.5 * height);
                let r =
                    (dx * dx + dy * dy).sqrt() / (0.5 * (width * width + height * height).sqrt());
                lerp4(*center, *edge, r)
            }
            Background::Image(img) => {
                let aspect = img.width.max(1) as f32 / img.height.max(1) as f32;
                let (u, v) = cover_uv(x, y, width, height, aspect);
                img.sample(u, v)
            }
            Background::Skybox(Skybox::Cube(faces)) => {
                let (f, u, v) = cube_face_uv(dir);
                faces[f].sample(u, v)
            }
            Background::Skybox(Skybox::Equirect(img)) => {
                let (u, v) = equirect_uv(dir);
                img.sample(u, v)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradients_run_between_their_colours() {
        let g = Background::Gradient {
            from: [1.0, 0.0, 0.0, 1.0],
            to: [0.0, 0.0, 1.0, 1.0],
            direction: GradientDirection::Vertical,
        };
        assert_eq!(
            g.color_at(5.0, 0.0, 10.0, 10.0, [0.0; 3]),
            [1.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            g.color_at(5.0, 5.0, 10.0, 10.0, [0.0; 3]),
            [0.5, 0.0, 0.5, 1.0]
        );
        let r = Background::Radial {
            center: [1.0; 4],
            edge: [0.0, 0.0, 0.0, 1.0],
        };
        assert_eq!(r.color_at(5.0, 5.0, 10.0, 10.0, [0.0; 3]), [1.0; 4]);
        assert_eq!(r.color_at(0.0, 0.0, 10.0, 10.0, [0.0; 3])[0], 0.0);
    }

    #[test]
    fn cube_faces_follow_the_major_axis() {
        assert_eq!(cube_face_uv([1.0, 0.0, 0.0]), (0, 0.5, 0.5));
        assert_eq!(cube_face_uv([0.0, -1.0, 0.0]).0, 3);
        assert_eq!(cube_face_uv([0.0, 0.0, -1.0]).0, 5);
        // Up on the +z face is the top row (v = 0).
        let (_, _, v) = cube_face_uv([0.0, 0.7, 1.0]);
        assert!(v < 0.5);
        let (u, v) = equirect_uv([0.0, 0.0, -1.0]);
        assert!((u - 0.5).abs() < 1e-6 && (v - 0.5).abs() < 1e-6);
    }

    #[test]
    fn cover_keeps_the_image_aspect() {
        // A square image on a 2:1 frame: full width, the middle half of the rows.
        let (u, v) = cover_uv(0.0, 0.0, 200.0, 100.0, 1.0);
        assert_eq!((u, v), (0.0, 0.25));
    }
}
