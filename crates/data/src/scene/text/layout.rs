//! Placing a label's glyphs: one line, advance widths only, centred on the anchor.

use super::atlas::GlyphAtlas;

/// One glyph quad of a laid-out label.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlyphQuad {
    /// Rectangle in em relative to the anchor: `[x0, y0, x1, y1]` (x right, y up on screen).
    pub rect: [f32; 4],
    /// The same rectangle in atlas pixels: `[u0, v0, u1, v1]` (`v0` at `y1`).
    pub uv: [f32; 4],
}

/// A laid-out label.
#[derive(Clone, Debug, PartialEq)]
pub struct LabelLayout {
    /// Glyph quads (blank characters have none).
    pub glyphs: Vec<GlyphQuad>,
    /// The background box in em relative to the anchor (text extents plus padding).
    pub background: [f32; 4],
}

/// Lays out `text` centred on the anchor, moved by `offset` (em), with `padding` (em) around
/// the text for the background box.
pub fn layout(atlas: &GlyphAtlas, text: &str, offset: [f32; 2], padding: f32) -> LabelLayout {
    let mut pen = 0.0f32;
    let mut glyphs = Vec::with_capacity(text.len());
    for ch in text.chars() {
        let g = atlas.glyph(ch);
        if g.uv[2] > g.uv[0] {
            let p = g.plane;
            glyphs.push(GlyphQuad {
                rect: [pen + p[0], p[1], pen + p[2], p[3]],
                uv: g.uv,
            });
        }
        pen += g.advance;
    }
    let dx = offset[0] - 0.5 * pen;
    let dy = offset[1] - 0.5 * (atlas.ascender + atlas.descender);
    for q in &mut glyphs {
        q.rect = [
            q.rect[0] + dx,
            q.rect[1] + dy,
            q.rect[2] + dx,
            q.rect[3] + dy,
        ];
    }
    LabelLayout {
        glyphs,
        background: [
            dx - padding,
            atlas.descender + dy - padding,
            pen + dx + padding,
            atlas.ascender + dy + padding,
        ],
    }
}

impl GlyphQuad {
    /// Atlas pixel coordinates of the em point `(x, y)` inside this quad.
    #[inline]
    pub fn atlas_point(&self, x: f32, y: f32) -> (f32, f32) {
        let [x0, y0, x1, y1] = self.rect;
        let [u0, v0, u1, v1] = self.uv;
        (
            u0 + (x - x0) / (x1 - x0) * (u1 - u0),
            v0 + (y1 - y) / (y1 - y0) * (v1 - v0),
        )
    }
}
