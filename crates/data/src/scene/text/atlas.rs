//! The glyph atlas: one signed-distance-field cell per character of the embedded font,
//! packed in rows into a single-channel texture. Both engines sample it with the same
//! bilinear filter ([`GlyphAtlas::sample`]) so raster and ray-traced text agree.

use super::outline;
use super::sdf::signed_distance;
use ttf_parser::Face;

/// The embedded font: DejaVu Sans, subset to ASCII, `°`, `±`, `Å` and Greek lower case.
pub const FONT: &[u8] = include_bytes!("DejaVuSans-subset.ttf");
/// Atlas pixels per em.
pub const EM_PX: f32 = 40.0;
/// Distance range in atlas pixels on each side of an edge that the field resolves.
pub const SPREAD: f32 = 5.0;
/// Atlas width in pixels.
const WIDTH: u32 = 512;

/// Where one glyph lives in the atlas and how it sits on the baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Glyph {
    /// The character.
    pub ch: char,
    /// Horizontal advance in em.
    pub advance: f32,
    /// Cell rectangle in em relative to the pen position: `[x0, y0, x1, y1]` (y up).
    pub plane: [f32; 4],
    /// Cell rectangle in atlas pixels: `[u0, v0, u1, v1]` (v down; `v0` is the top edge).
    pub uv: [f32; 4],
}

/// The SDF atlas of the embedded font.
#[derive(Clone, Debug, PartialEq)]
pub struct GlyphAtlas {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Distance values, row-major: 0.5 on the outline, 1 at `SPREAD` px inside, 0 outside.
    pub pixels: Vec<u8>,
    /// Glyphs sorted by character.
    pub glyphs: Vec<Glyph>,
    /// Font ascender in em (above the baseline).
    pub ascender: f32,
    /// Font descender in em (negative, below the baseline).
    pub descender: f32,
}

struct Cell {
    glyph: Glyph,
    w: u32,
    h: u32,
    values: Vec<u8>,
}

fn encode(d_px: f32) -> u8 {
    ((0.5 + 0.5 * d_px / SPREAD).clamp(0.0, 1.0) * 255.0).round() as u8
}

fn rasterize(face: &Face, ch: char) -> Option<Cell> {
    let id = face.glyph_index(ch)?;
    let upem = face.units_per_em() as f32;
    let advance = face.glyph_hor_advance(id).unwrap_or(0) as f32 / upem;
    let contours = outline::contours(face, id);
    let mut lo = [f32::INFINITY; 2];
    let mut hi = [f32::NEG_INFINITY; 2];
    for p in contours.iter().flatten() {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if contours.is_empty() {
        return Some(Cell {
            glyph: Glyph {
                ch,
                advance,
                plane: [0.0; 4],
                uv: [0.0; 4],
            },
            w: 0,
            h: 0,
            values: Vec::new(),
        });
    }
    let x0 = (lo[0] * EM_PX - SPREAD).floor();
    let y0 = (lo[1] * EM_PX - SPREAD).floor();
    let x1 = (hi[0] * EM_PX + SPREAD).ceil();
    let y1 = (hi[1] * EM_PX + SPREAD).ceil();
    let (w, h) = ((x1 - x0) as u32, (y1 - y0) as u32);
    let mut values = Vec::with_capacity((w * h) as usize);
    for row in 0..h {
        // Row 0 is the top of the cell.
        let y = (y1 - row as f32 - 0.5) / EM_PX;
        for col in 0..w {
            let x = (x0 + col as f32 + 0.5) / EM_PX;
            values.push(encode(signed_distance(&contours, [x, y]) * EM_PX));
        }
    }
    Some(Cell {
        glyph: Glyph {
            ch,
            advance,
            plane: [x0 / EM_PX, y0 / EM_PX, x1 / EM_PX, y1 / EM_PX],
            uv: [0.0; 4],
        },
        w,
        h,
        values,
    })
}

/// The characters the atlas holds (the embedded font's subset).
fn charset() -> impl Iterator<Item = char> {
    (' '..='~').chain(['°', '±', 'Å']).chain('α'..='ω')
}

impl GlyphAtlas {
    /// Builds the atlas from the embedded font (a few tens of milliseconds; use [`atlas`]).
    ///
    /// [`atlas`]: super::atlas
    pub fn build() -> GlyphAtlas {
        let face = Face::parse(FONT, 0).expect("the embedded font parses");
        let upem = face.units_per_em() as f32;
        let mut cells: Vec<Cell> = charset().filter_map(|c| rasterize(&face, c)).collect();
        cells.sort_by_key(|c| c.glyph.ch);
        // Shelf packing with a one-pixel empty gutter, so bilinear taps never reach a neighbour.
        let (mut x, mut y, mut shelf) = (1u32, 1u32, 0u32);
        let mut places = Vec::with_capacity(cells.len());
        for c in &cells {
            if x + c.w + 1 > WIDTH {
                x = 1;
                y += shelf + 1;
                shelf = 0;
            }
            places.push((x, y));
            x += c.w + 1;
            shelf = shelf.max(c.h);
        }
        let height = (y + shelf + 1).next_power_of_two();
        let mut pixels = vec![0u8; (WIDTH * height) as usize];
        let mut glyphs = Vec::with_capacity(cells.len());
        for (c, &(px, py)) in cells.iter().zip(&places) {
            for row in 0..c.h {
                let dst = ((py + row) * WIDTH + px) as usize;
                let src = (row * c.w) as usize;
                pixels[dst..dst + c.w as usize].copy_from_slice(&c.values[src..src + c.w as usize]);
            }
            let mut g = c.glyph;
            if c.w > 0 {
                g.uv = [px as f32, py as f32, (px + c.w) as f32, (py + c.h) as f32];
            }
            glyphs.push(g);
        }
        GlyphAtlas {
            width: WIDTH,
            height,
            pixels,
            glyphs,
            ascender: face.ascender() as f32 / upem,
            descender: face.descender() as f32 / upem,
        }
    }

    /// The glyph of `ch`, falling back to `?` for characters the font subset lacks.
    pub fn glyph(&self, ch: char) -> &Glyph {
        let find = |c: char| self.glyphs.binary_search_by_key(&c, |g| g.ch).ok();
        let i = find(ch).or_else(|| find('?')).unwrap_or(0);
        &self.glyphs[i]
    }

    /// The texel at `(x, y)`, zero outside the atlas, as the GPU's `textureLoad` of an
    /// R8Unorm texture returns it.
    #[inline]
    fn texel(&self, x: i32, y: i32) -> f32 {
        if x < 0 || y < 0 || x >= self.width as i32 || y >= self.height as i32 {
            return 0.0;
        }
        self.pixels[(y as u32 * self.width + x as u32) as usize] as f32 / 255.0
    }

    /// The bilinearly filtered field at atlas pixel coordinates `(u, v)` (texel centres at
    /// half-integers), the same filter `text.wgsl` applies.
    pub fn sample(&self, u: f32, v: f32) -> f32 {
        let (x, y) = (u - 0.5, v - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (i, j) = (x0 as i32, y0 as i32);
        let top = self.texel(i, j) * (1.0 - fx) + self.texel(i + 1, j) * fx;
        let bottom = self.texel(i, j + 1) * (1.0 - fx) + self.texel(i + 1, j + 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// Ink coverage in `[0, 1]` of a filtered field value, with a one-screen-pixel edge ramp;
/// `atlas_px_per_screen_px` is how many atlas pixels one screen pixel spans.
pub fn coverage(value: f32, atlas_px_per_screen_px: f32) -> f32 {
    let d_atlas = (value - 0.5) * 2.0 * SPREAD;
    (d_atlas / atlas_px_per_screen_px.max(1e-6) + 0.5).clamp(0.0, 1.0)
}
