//! Tiled, parallel image generation: whole images, depth buffers, picking, and the
//! progressive accumulator.

use crate::options::RenderOptions;
use crate::shade::Frame;
use crate::tracer::Tracer;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// An RGBA8 image, rows top to bottom (the raster engine's `RgbaImage` layout).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub pixels: Vec<u8>,
}

impl Image {
    /// The RGBA value at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

/// Progress reports: `(tiles done, tiles in all)`, called from worker threads.
pub type Progress<'a> = Option<&'a (dyn Fn(usize, usize) + Sync)>;

/// What picking reports for a pixel (the raster engine's `PickHit` fields).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickHit {
    /// Object index.
    pub object: u32,
    /// Instance index.
    pub instance: u32,
    /// Group id.
    pub group: u32,
    /// Window depth in `[0, 1]`.
    pub depth: f32,
}

/// A rectangle of pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    /// Left.
    pub x: u32,
    /// Top.
    pub y: u32,
    /// Width.
    pub w: u32,
    /// Height.
    pub h: u32,
}

/// The tiles of one band of rows `[y, y + h)` across a `width`-wide image.
pub fn band_tiles(width: u32, y: u32, h: u32, tile: u32) -> Vec<Tile> {
    let t = tile.max(1);
    (0..width.div_ceil(t))
        .map(|i| Tile {
            x: i * t,
            y,
            w: t.min(width - i * t),
            h,
        })
        .collect()
}

/// Converts linear `[0, 1]` to a byte like a unorm8 render target.
#[inline]
pub fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// [`to_u8`] of every channel, in order.
fn tile_bytes(px: &[[f32; 4]]) -> Vec<u8> {
    fn bytes(px: &[[f32; 4]]) -> Vec<u8> {
        let mut out = vec![0u8; px.len() * 4];
        for (o, p) in out.chunks_exact_mut(4).zip(px) {
            for k in 0..4 {
                o[k] = to_u8(p[k]);
            }
        }
        out
    }
    /// [`to_u8`] of one pixel at a time in SSE: `maxps(v, 0)` then `minps(·, 1)` is `clamp`
    /// (a NaN becomes 0 where `clamp` keeps it, and both give byte 0), then the same
    /// multiply and add (not fused), truncation and saturating packs.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn bytes_avx2(px: &[[f32; 4]]) -> Vec<u8> {
        use std::arch::x86_64::*;
        let mut out = vec![0u8; px.len() * 4];
        let (zero, one) = (_mm_setzero_ps(), _mm_set1_ps(1.0));
        let (k255, half) = (_mm_set1_ps(255.0), _mm_set1_ps(0.5));
        for (o, p) in out.chunks_exact_mut(4).zip(px) {
            // SAFETY: a four-float load from one pixel, a four-byte store into its bytes.
            unsafe {
                let v = _mm_min_ps(_mm_max_ps(_mm_loadu_ps(p.as_ptr()), zero), one);
                let i = _mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(v, k255), half));
                let b = _mm_packus_epi16(_mm_packus_epi32(i, i), _mm_setzero_si128());
                (o.as_mut_ptr() as *mut i32).write_unaligned(_mm_cvtsi128_si32(b));
            }
        }
        out
    }
    #[cfg(target_arch = "x86_64")]
    if crate::simd::has_avx2() {
        // SAFETY: the CPU has AVX2.
        return unsafe { bytes_avx2(px) };
    }
    bytes(px)
}

impl Frame<'_> {
    /// Linear RGBA of every pixel of `t` for pass `pass`, row-major.
    pub fn tile(&self, t: Tile, pass: u32) -> Vec<[f32; 4]> {
        if let Some(s) = self.batch_spheres() {
            return self.tile_batched(s, t, pass);
        }
        let mut out = Vec::with_capacity((t.w * t.h) as usize);
        for y in t.y..t.y + t.h {
            for x in t.x..t.x + t.w {
                out.push(self.pixel(x, y, pass));
            }
        }
        out
    }
}

/// Pixels a band holds at most (16 MiB as RGBA8) unless one row of tiles is larger: a
/// 1920 × 1080 image is one band, so no thread waits at a band's end for the others, while
/// a 16k image still streams.
const BAND_PIXELS: u64 = 4 << 20;

/// Renders bands of rows in parallel tiles and hands each finished band (RGBA8 rows) to
/// `sink` in order; only one band is held at a time, so any image size fits in memory. The
/// band is handed over, so an in-memory sink keeps a one-band image without a copy.
pub fn render_bands(
    tracer: &Tracer,
    width: u32,
    height: u32,
    opts: &RenderOptions,
    progress: Progress,
    mut sink: impl FnMut(u32, Vec<u8>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let frame = Frame::new(tracer, width, height, opts);
    let ts = opts.tile_size.max(1);
    let total = (width.div_ceil(ts) * height.div_ceil(ts)) as usize;
    let done = AtomicUsize::new(0);
    let tile_rows = (BAND_PIXELS / (width as u64 * ts as u64).max(1)).max(1) as u32;
    let mut y = 0;
    while y < height {
        let bh = (ts * tile_rows).min(height - y);
        let tiles: Vec<Tile> = (y..y + bh)
            .step_by(ts as usize)
            .flat_map(|ty| band_tiles(width, ty, ts.min(y + bh - ty), ts))
            .collect();
        // Each worker turns its tile into bytes, so the band is only copied together.
        let rendered: Vec<Vec<u8>> = tiles
            .par_iter()
            .map(|&t| {
                let px = tile_bytes(&frame.tile(t, 0));
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(p) = progress {
                    p(d, total);
                }
                px
            })
            .collect();
        let mut band = vec![0u8; width as usize * bh as usize * 4];
        let row_bytes = width as usize * 4;
        for (t, px) in tiles.iter().zip(&rendered) {
            let w = t.w as usize * 4;
            for (row, src) in px.chunks_exact(w).enumerate() {
                let o = (t.y - y) as usize * row_bytes + row * row_bytes + t.x as usize * 4;
                band[o..o + w].copy_from_slice(src);
            }
        }
        sink(y, band)?;
        y += bh;
    }
    Ok(())
}

impl Tracer {
    /// Renders a `width × height` image in parallel tiles; `progress` hears about each tile.
    pub fn render(
        &self,
        width: u32,
        height: u32,
        opts: &RenderOptions,
        progress: Progress,
    ) -> Image {
        let mut pixels = Vec::new();
        render_bands(self, width, height, opts, progress, |_, band| {
            if pixels.is_empty() {
                // The first (at 1920 × 1080 the only) band becomes the image: no 8 MiB copy.
                pixels = band;
                pixels.reserve_exact(width as usize * height as usize * 4 - pixels.len());
            } else {
                pixels.extend_from_slice(&band);
            }
            Ok(())
        })
        .expect("an in-memory sink cannot fail");
        Image {
            width,
            height,
            pixels,
        }
    }

    /// The window depth (wgpu's `[0, 1]`, 1 = background) of the nearest opaque surface at
    /// every pixel centre, row-major.
    pub fn render_depth(&self, width: u32, height: u32) -> Vec<f32> {
        let frame = Frame::new(self, width, height, &RenderOptions::default());
        (0..height)
            .into_par_iter()
            .flat_map_iter(|y| {
                let frame = &frame;
                (0..width).map(move |x| frame.depth(x, y))
            })
            .collect()
    }

    /// What is visible at pixel `(x, y)` of a `width × height` image (pickable objects only,
    /// transparent ones included, like the raster engine's id pass).
    pub fn pick(&self, x: u32, y: u32, width: u32, height: u32) -> Option<PickHit> {
        if x >= width || y >= height {
            return None;
        }
        let frame = Frame::new(self, width, height, &RenderOptions::default());
        let cam = &frame.cam;
        let (o, d, far) = cam.ray(x as f32 + 0.5, y as f32 + 0.5);
        frame.nearest(o, d, 0.0, far, true).map(|h| PickHit {
            object: h.object,
            instance: h.instance,
            group: h.group,
            depth: cam.depth(h.position),
        })
    }
}

/// Progressive accumulation: add passes (each with fresh samples) and read the running
/// mean as an image at any time.
pub struct Accumulator {
    width: u32,
    height: u32,
    sum: Vec<[f32; 4]>,
    passes: u32,
}

impl Accumulator {
    /// An empty accumulator for `width × height`.
    pub fn new(width: u32, height: u32) -> Accumulator {
        Accumulator {
            width,
            height,
            sum: vec![[0.0; 4]; width as usize * height as usize],
            passes: 0,
        }
    }

    /// Passes added so far.
    pub fn passes(&self) -> u32 {
        self.passes
    }

    /// Renders one more pass of `tracer` with `opts` and adds it.
    pub fn add_pass(&mut self, tracer: &Tracer, opts: &RenderOptions) {
        let frame = Frame::new(tracer, self.width, self.height, opts);
        let pass = self.passes;
        let w = self.width as usize;
        self.sum
            .par_chunks_mut(w.max(1))
            .enumerate()
            .for_each(|(y, row)| {
                for (x, s) in row.iter_mut().enumerate() {
                    let c = frame.pixel(x as u32, y as u32, pass);
                    for k in 0..4 {
                        s[k] += c[k];
                    }
                }
            });
        self.passes += 1;
    }

    /// The mean of the passes so far as RGBA8 (transparent black before any pass).
    pub fn image(&self) -> Image {
        let inv = if self.passes > 0 {
            1.0 / self.passes as f32
        } else {
            0.0
        };
        Image {
            width: self.width,
            height: self.height,
            pixels: self
                .sum
                .iter()
                .flat_map(|s| s.map(|v| to_u8(v * inv)))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dispatched tile conversion equals [`to_u8`] channel by channel, out-of-range
    /// values, signed zeros, infinities and NaN included.
    #[test]
    fn tile_bytes_equal_to_u8() {
        let mut vals = vec![
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            1.0,
            -1e-9,
            1.0 + 1e-7,
        ];
        vals.extend((0..=4000).map(|i| i as f32 / 3000.0 - 0.1));
        vals.extend((0..=255).map(|i| (i as f32 + 0.5) / 255.0));
        while vals.len() % 4 != 0 {
            vals.push(0.5);
        }
        let px: Vec<[f32; 4]> = vals
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect();
        let want: Vec<u8> = vals.iter().map(|&v| to_u8(v)).collect();
        assert_eq!(tile_bytes(&px), want);
    }
}
