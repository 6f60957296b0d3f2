//! Text labels: the embedded font's signed-distance-field atlas, label layout and the
//! coverage rule both engines share.

mod atlas;
mod layout;
mod outline;
mod sdf;

pub use atlas::{coverage, Glyph, GlyphAtlas, EM_PX, FONT, SPREAD};
pub use layout::{layout, GlyphQuad, LabelLayout};

use std::sync::OnceLock;

/// The font's atlas, built on first use and shared afterwards.
pub fn atlas() -> &'static GlyphAtlas {
    static ATLAS: OnceLock<GlyphAtlas> = OnceLock::new();
    ATLAS.get_or_init(GlyphAtlas::build)
}

/// How tall a label's em is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TextSize {
    /// World units (Å), scaled by instance transforms like any geometry.
    World(f32),
    /// Screen pixels, whatever the distance.
    Pixels(f32),
}

/// One label: an anchor and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// Anchor position (object space).
    pub position: [f32; 3],
    /// The text (one line).
    pub text: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atlas_holds_the_charset_with_inside_positive() {
        let a = atlas();
        assert!(a.glyphs.len() >= 95 + 3 + 25, "{} glyphs", a.glyphs.len());
        assert!(a.ascender > 0.7 && a.ascender < 1.0, "{}", a.ascender);
        assert!(a.descender < -0.1 && a.descender > -0.4, "{}", a.descender);
        // The middle of the bar of an `I` is ink; the corner of its cell is not.
        let g = *a.glyph('I');
        let (cu, cv) = (0.5 * (g.uv[0] + g.uv[2]), 0.5 * (g.uv[1] + g.uv[3]));
        assert!(a.sample(cu, cv) > 0.6, "{}", a.sample(cu, cv));
        assert!(a.sample(g.uv[0] + 0.5, g.uv[1] + 0.5) < 0.1);
        // Missing characters fall back to `?`.
        assert_eq!(a.glyph('€').ch, '?');
    }

    #[test]
    fn layout_centres_text() {
        let a = atlas();
        let l = layout(a, "ALA 12", [0.0, 0.0], 0.2);
        assert_eq!(l.glyphs.len(), 5);
        let [x0, y0, x1, y1] = l.background;
        assert!((x0 + x1).abs() < 1e-5 && (y0 + y1).abs() < 1e-5);
        assert!(x1 - x0 > 3.0 && x1 - x0 < 5.0, "{x0} {x1}");
        let q = l.glyphs[0];
        let (u, v) = q.atlas_point(q.rect[0], q.rect[3]);
        assert!((u - q.uv[0]).abs() < 1e-4 && (v - q.uv[1]).abs() < 1e-4);
        assert!(coverage(0.5, 1.0) == 0.5 && coverage(1.0, 1.0) == 1.0);
    }
}
