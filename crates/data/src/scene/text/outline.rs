//! Glyph outlines from the embedded font, flattened to closed polygons in em units.

use ttf_parser::{Face, GlyphId, OutlineBuilder};

/// Straight pieces per quadratic or cubic curve; the SDF is sampled coarser than that.
const CURVE_STEPS: usize = 8;

/// Closed contours of one glyph: each a list of points in em units (y up, baseline 0).
pub type Contours = Vec<Vec<[f32; 2]>>;

struct Flattener {
    scale: f32,
    contours: Contours,
    current: Vec<[f32; 2]>,
    last: [f32; 2],
}

impl Flattener {
    fn point(&mut self, x: f32, y: f32) {
        let p = [x * self.scale, y * self.scale];
        self.current.push(p);
        self.last = p;
    }

    fn finish(&mut self) {
        if self.current.len() > 2 {
            self.contours.push(std::mem::take(&mut self.current));
        } else {
            self.current.clear();
        }
    }
}

impl OutlineBuilder for Flattener {
    fn move_to(&mut self, x: f32, y: f32) {
        self.finish();
        self.point(x, y);
    }

    fn line_to(&mut self, x: f32, y: f32) {
        self.point(x, y);
    }

    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let p0 = self.last;
        let (c, e) = (
            [x1 * self.scale, y1 * self.scale],
            [x * self.scale, y * self.scale],
        );
        for k in 1..=CURVE_STEPS {
            let t = k as f32 / CURVE_STEPS as f32;
            let u = 1.0 - t;
            let q = [
                u * u * p0[0] + 2.0 * u * t * c[0] + t * t * e[0],
                u * u * p0[1] + 2.0 * u * t * c[1] + t * t * e[1],
            ];
            self.current.push(q);
        }
        self.last = e;
    }

    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let p0 = self.last;
        let s = self.scale;
        let (c1, c2, e) = ([x1 * s, y1 * s], [x2 * s, y2 * s], [x * s, y * s]);
        for k in 1..=CURVE_STEPS {
            let t = k as f32 / CURVE_STEPS as f32;
            let u = 1.0 - t;
            let (a, b, c, d) = (u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t);
            self.current.push([
                a * p0[0] + b * c1[0] + c * c2[0] + d * e[0],
                a * p0[1] + b * c1[1] + c * c2[1] + d * e[1],
            ]);
        }
        self.last = e;
    }

    fn close(&mut self) {
        self.finish();
    }
}

/// The flattened contours of glyph `id` (empty for blank glyphs such as the space).
pub fn contours(face: &Face, id: GlyphId) -> Contours {
    let mut f = Flattener {
        scale: 1.0 / face.units_per_em() as f32,
        contours: Vec::new(),
        current: Vec::new(),
        last: [0.0; 2],
    };
    face.outline_glyph(id, &mut f);
    f.finish();
    f.contours
}
