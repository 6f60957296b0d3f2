//! Text labels for one image: the raster engine draws them as camera-facing quads cut from
//! the SDF font atlas, so here each label becomes one world-space quad (its box) at its own
//! depth, and a hit is kept only where the atlas says the raster engine draws: the box
//! where there is a background, else where glyph coverage reaches one half.

use crate::tracer::{CameraRays, Hit, Tracer};
use crate::vec3::V3;
use ferromol_data::scene::text::{self, GlyphQuad, EM_PX};
use ferromol_data::scene::{math, Label, Mat4, Primitive, RenderObject, Scene, TextSize};
use std::collections::HashMap;

/// A text object kept for per-resolution conversion.
#[derive(Clone, Debug)]
pub struct TextPrimitive {
    /// Object index in the scene.
    pub object: u32,
    /// Labels.
    pub labels: Vec<Label>,
    /// Em size.
    pub size: TextSize,
    /// Style size factor.
    pub size_factor: f32,
    /// Screen offset (em) and shift towards the camera (world units).
    pub offset: [f32; 3],
    /// Background box colour.
    pub background: Option<[f32; 4]>,
    /// Box padding in em.
    pub padding: f32,
    /// Group per label.
    pub groups: Option<Vec<u32>>,
    /// Instance transforms.
    pub transforms: Vec<Mat4>,
    /// Reported by picking.
    pub pickable: bool,
    /// Style opacity below one: edges blend instead of being cut.
    pub blended: bool,
}

/// The text objects of `scene`.
pub fn collect(scene: &Scene) -> Vec<TextPrimitive> {
    let mut out = Vec::new();
    for (i, o) in scene.objects.iter().enumerate() {
        if let Primitive::Text {
            labels,
            size,
            offset,
            background,
            padding,
            groups,
        } = &o.primitive
        {
            if o.flags.visible && o.primitive.validate().is_ok() && !labels.is_empty() {
                out.push(TextPrimitive {
                    object: i as u32,
                    labels: labels.clone(),
                    size: *size,
                    size_factor: o.style.size_factor,
                    offset: *offset,
                    background: background.filter(|c| c[3] > 0.0),
                    padding: *padding,
                    groups: groups.clone(),
                    transforms: o.instance_transforms(),
                    pickable: o.flags.pickable,
                    blended: o.style.alpha < 1.0,
                });
            }
        }
    }
    out
}

/// Whether `o` is a text object (drawn unlit by both engines).
pub fn is_text(o: &RenderObject) -> bool {
    matches!(o.primitive, Primitive::Text { .. })
}

/// One placed label.
struct Placed {
    object: u32,
    instance: u32,
    group: u32,
    origin: V3,
    /// World length of one em.
    em: f32,
    /// Atlas pixels per screen pixel.
    scale: f32,
    glyphs: Vec<GlyphQuad>,
    background: Option<[f32; 4]>,
    blended: bool,
    pickable: bool,
}

/// What a label shows at a point: glyph coverage and the background it sits on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextSample {
    /// Ink coverage in `[0, 1]` of the topmost glyph drawn there.
    pub coverage: f32,
    /// The background colour, if the label has a box.
    pub background: Option<[f32; 4]>,
    /// Whether edges blend (translucent object) rather than being cut at one half.
    pub blended: bool,
}

impl TextSample {
    /// The colour shown for the text colour `text` (RGBA).
    pub fn color(&self, text: [f32; 4]) -> [f32; 4] {
        match self.background {
            Some(bg) => std::array::from_fn(|k| bg[k] + (text[k] - bg[k]) * self.coverage),
            None if self.blended => [text[0], text[1], text[2], text[3] * self.coverage],
            None => text,
        }
    }
}

/// Label quads for one image size, with the map back to labels.
pub struct TextOverlay {
    tracer: Tracer,
    placed: Vec<Placed>,
    right: V3,
    up: V3,
    /// Labels by (object, instance, group), for colour look-ups at hits.
    by_group: HashMap<(u32, u32, u32), Vec<u32>>,
}

impl Placed {
    /// The sample at em position `(x, y)`, or `None` where the raster engine draws nothing.
    fn sample(&self, x: f32, y: f32) -> Option<TextSample> {
        let atlas = text::atlas();
        // Where glyph quads overlap, the raster engine keeps the last one that draws:
        // on a box any positive coverage draws, without one half coverage does.
        let (mut last, mut max) = (None, 0.0f32);
        for g in &self.glyphs {
            let [x0, y0, x1, y1] = g.rect;
            if x < x0 || x > x1 || y < y0 || y > y1 {
                continue;
            }
            let (u, v) = g.atlas_point(x, y);
            let c = text::coverage(atlas.sample(u, v), self.scale);
            if c > 0.0 {
                last = Some(c);
            }
            max = max.max(c);
        }
        match self.background {
            Some(_) => Some(last.unwrap_or(0.0)),
            None if self.blended && max > 0.0 => Some(max),
            None if !self.blended && max >= 0.5 => Some(max),
            None => None,
        }
        .map(|coverage| TextSample {
            coverage,
            background: self.background,
            blended: self.blended,
        })
    }
}

impl TextOverlay {
    /// Places the labels of `tracer` for its camera at `width × height`.
    pub fn build(tracer: &Tracer, cam: &CameraRays, _width: u32, height: u32) -> Option<Self> {
        if tracer.text_primitives.is_empty() {
            return None;
        }
        let c = &tracer.settings.camera;
        let right = V3::from(c.right());
        let forward = V3::from(c.forward());
        let up = right.cross(forward);
        let eye = V3::from(c.position);
        let tan_half = (0.5 * c.fov_y_deg.to_radians()).tan();
        let h = height.max(1) as f32;
        let world_per_px = |p: V3| {
            if cam.ortho {
                2.0 * c.half_height_at_target() / h
            } else {
                2.0 * (p - eye).dot(forward).max(0.0) * tan_half / h
            }
        };
        let atlas = text::atlas();
        let mut placed = Vec::new();
        let mut positions = Vec::new();
        for tp in &tracer.text_primitives {
            for (ii, m) in tp.transforms.iter().enumerate() {
                let scale = math::length([m[0][0], m[0][1], m[0][2]]);
                for (li, l) in tp.labels.iter().enumerate() {
                    let a = V3::from(math::transform_point(m, l.position));
                    let origin = if cam.ortho {
                        a - forward * tp.offset[2]
                    } else {
                        a + (eye - a).normalize() * tp.offset[2]
                    };
                    let wpp = world_per_px(origin);
                    let em = match tp.size {
                        TextSize::World(s) => s * tp.size_factor * scale,
                        TextSize::Pixels(px) => px * tp.size_factor * wpp,
                    };
                    if em.is_nan() || em <= 0.0 {
                        continue;
                    }
                    let lay =
                        text::layout(atlas, &l.text, [tp.offset[0], tp.offset[1]], tp.padding);
                    let rect = if tp.background.is_some() {
                        lay.background
                    } else {
                        let mut r = [f32::INFINITY, f32::INFINITY, -f32::INFINITY, -f32::INFINITY];
                        for g in &lay.glyphs {
                            r = [
                                r[0].min(g.rect[0]),
                                r[1].min(g.rect[1]),
                                r[2].max(g.rect[2]),
                                r[3].max(g.rect[3]),
                            ];
                        }
                        r
                    };
                    if rect[2].is_nan() || rect[2] <= rect[0] {
                        continue;
                    }
                    let corner = |x: f32, y: f32| origin + right * (x * em) + up * (y * em);
                    positions.extend([
                        corner(rect[0], rect[1]),
                        corner(rect[2], rect[1]),
                        corner(rect[0], rect[3]),
                        corner(rect[2], rect[3]),
                    ]);
                    placed.push(Placed {
                        object: tp.object,
                        instance: ii as u32,
                        group: tp.groups.as_ref().map_or(li as u32, |g| g[li]),
                        origin,
                        em,
                        scale: EM_PX * wpp / em,
                        glyphs: lay.glyphs,
                        background: tp.background,
                        blended: tp.blended,
                        pickable: tp.pickable,
                    });
                }
            }
        }
        if placed.is_empty() {
            return None;
        }
        let n = placed.len() as u32;
        let indices = (0..n)
            .flat_map(|q| [4 * q, 4 * q + 1, 4 * q + 3, 4 * q, 4 * q + 3, 4 * q + 2])
            .collect();
        let groups = (0..n).flat_map(|q| [q; 4]).collect();
        let scene = Scene {
            objects: vec![RenderObject::new(Primitive::Mesh {
                positions: positions.iter().map(|p| p.arr()).collect(),
                normals: None,
                indices,
                groups: Some(groups),
            })],
            camera: c.clone(),
            ..Scene::default()
        };
        let mut by_group: HashMap<(u32, u32, u32), Vec<u32>> = HashMap::new();
        for (i, p) in placed.iter().enumerate() {
            by_group
                .entry((p.object, p.instance, p.group))
                .or_default()
                .push(i as u32);
        }
        Some(TextOverlay {
            tracer: Tracer::new(&scene),
            placed,
            right,
            up,
            by_group,
        })
    }

    fn sample_at(&self, p: &Placed, at: V3) -> Option<TextSample> {
        let d = at - p.origin;
        p.sample(d.dot(self.right) / p.em, d.dot(self.up) / p.em)
    }

    /// Nearest label hit where the label draws something, reported with the original
    /// object, instance and group.
    pub fn intersect(&self, o: V3, d: V3, tmin: f32, tmax: f32, pick_only: bool) -> Option<Hit> {
        let mut tmin = tmin;
        loop {
            let mut h = self.tracer.intersect(o, d, tmin, tmax, false)?;
            let p = &self.placed[h.group as usize];
            if (pick_only && !p.pickable) || self.sample_at(p, h.position).is_none() {
                tmin = h.t + self.tracer.epsilon.max(1e-6 * h.t);
                continue;
            }
            h.object = p.object;
            h.instance = p.instance;
            h.group = p.group;
            return Some(h);
        }
    }

    /// What the label hit by `h` (a hit [`intersect`](Self::intersect) returned) shows there.
    pub fn sample(&self, h: &Hit) -> Option<TextSample> {
        let ids = self.by_group.get(&(h.object, h.instance, h.group))?;
        let mut best: Option<(f32, TextSample)> = None;
        for &i in ids {
            let p = &self.placed[i as usize];
            // The label whose plane holds the hit (labels of one group may stack).
            let off = (h.position - p.origin).dot(self.right.cross(self.up)).abs();
            if let Some(s) = self.sample_at(p, h.position) {
                if best.is_none_or(|(o, _)| off < o) {
                    best = Some((off, s));
                }
            }
        }
        best.map(|(_, s)| s)
    }
}
