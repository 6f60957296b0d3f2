//! The renderable scene after Mol*: a flat list of render objects, a camera, lights and fog.
//!
//! Plain data shared by the raster engine (`ferromol-render`) and the CPU ray tracer; no GPU types.
//! Every primitive element carries a group id (atom, residue, chain…; default = element index),
//! which picking reports and per-group colouring indexes.

mod background;
mod camera;
pub mod math;
pub mod text;

pub use background::{
    cover_uv, cube_face_uv, equirect_uv, Background, BackgroundImage, GradientDirection, Skybox,
};
pub use camera::{Camera, Projection};
pub use math::Mat4;
pub use text::{Label, TextSize};

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: [f32; 3],
    /// Largest corner.
    pub max: [f32; 3],
}

impl Aabb {
    /// The empty box (adding any point makes it that point).
    pub fn empty() -> Aabb {
        Aabb {
            min: [f32::INFINITY; 3],
            max: [f32::NEG_INFINITY; 3],
        }
    }

    /// Whether no point was added.
    pub fn is_empty(&self) -> bool {
        (0..3).any(|i| self.min[i] > self.max[i])
    }

    /// Grows the box to hold the sphere at `p` with radius `r`.
    pub fn add_sphere(&mut self, p: [f32; 3], r: f32) {
        for (i, v) in p.iter().enumerate() {
            self.min[i] = self.min[i].min(v - r);
            self.max[i] = self.max[i].max(v + r);
        }
    }

    /// Grows the box to hold `other`.
    pub fn union(&mut self, other: &Aabb) {
        if !other.is_empty() {
            self.add_sphere(other.min, 0.0);
            self.add_sphere(other.max, 0.0);
        }
    }

    /// The box centre.
    pub fn center(&self) -> [f32; 3] {
        math::scale(math::add(self.min, self.max), 0.5)
    }

    /// The radius of the sphere around the centre that holds the box.
    pub fn radius(&self) -> f32 {
        0.5 * math::length(math::sub(self.max, self.min))
    }

    /// The eight corners.
    pub fn corners(&self) -> [[f32; 3]; 8] {
        let (a, b) = (self.min, self.max);
        std::array::from_fn(|i| {
            [
                if i & 1 == 0 { a[0] } else { b[0] },
                if i & 2 == 0 { a[1] } else { b[1] },
                if i & 4 == 0 { a[2] } else { b[2] },
            ]
        })
    }

    /// The box holding this one after the affine transform `m`.
    pub fn transformed(&self, m: &Mat4) -> Aabb {
        let mut out = Aabb::empty();
        if !self.is_empty() {
            for c in self.corners() {
                out.add_sphere(math::transform_point(m, c), 0.0);
            }
        }
        out
    }
}

/// How cylinder ends are closed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CylinderCaps {
    /// Open tubes.
    None,
    /// Flat discs at both ends.
    #[default]
    Flat,
    /// Hemispheres at both ends (capsules), as ball-and-stick bonds look best with.
    Round,
}

/// The geometry of one render object. Per-element arrays have one entry per element; `radii`
/// may instead hold a single value for all. `groups: None` means group = element index
/// (for meshes: vertex index).
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// Spheres (drawn as ray-cast impostors).
    Spheres {
        /// Centres.
        centers: Vec<[f32; 3]>,
        /// Radii (one per sphere, or one for all).
        radii: Vec<f32>,
        /// Group id per sphere.
        groups: Option<Vec<u32>>,
    },
    /// Capped cylinders from `starts[i]` to `ends[i]`, coloured in two halves by the end groups.
    Cylinders {
        /// Start points.
        starts: Vec<[f32; 3]>,
        /// End points.
        ends: Vec<[f32; 3]>,
        /// Radii (one per cylinder, or one for all).
        radii: Vec<f32>,
        /// End closure.
        caps: CylinderCaps,
        /// Group id of the start half and of the end half.
        groups: Option<Vec<[u32; 2]>>,
    },
    /// An indexed triangle mesh.
    Mesh {
        /// Vertex positions.
        positions: Vec<[f32; 3]>,
        /// Vertex normals; `None` shades flat per triangle.
        normals: Option<Vec<[f32; 3]>>,
        /// Triangle list indices.
        indices: Vec<u32>,
        /// Group id per vertex.
        groups: Option<Vec<u32>>,
    },
    /// Unlit square points of a fixed pixel size.
    Points {
        /// Positions.
        positions: Vec<[f32; 3]>,
        /// Edge length in pixels.
        size_px: f32,
        /// Group id per point.
        groups: Option<Vec<u32>>,
    },
    /// Unlit line segments of a fixed pixel width.
    Lines {
        /// Segment starts.
        starts: Vec<[f32; 3]>,
        /// Segment ends.
        ends: Vec<[f32; 3]>,
        /// Width in pixels.
        width_px: f32,
        /// Group id per segment.
        groups: Option<Vec<u32>>,
    },
    /// Camera-facing text labels drawn from the signed-distance-field font atlas
    /// ([`text::atlas`]), unlit, each optionally on a background box.
    Text {
        /// Anchors and strings.
        labels: Vec<Label>,
        /// Em height (times the style's size factor).
        size: TextSize,
        /// Shift of every label: x, y in em on screen, z towards the camera in world units
        /// (keeps labels in front of the atom they name).
        offset: [f32; 3],
        /// Background box colour, if any.
        background: Option<[f32; 4]>,
        /// Space between text and box edge, in em.
        padding: f32,
        /// Group id per label.
        groups: Option<Vec<u32>>,
    },
}

fn check_len(what: &str, got: usize, want: usize) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!("{what} has {got} entries, expected {want}"))
    }
}

fn check_radii(radii: &[f32], n: usize) -> Result<(), String> {
    if radii.len() == 1 || radii.len() == n || (n == 0 && radii.is_empty()) {
        Ok(())
    } else {
        Err(format!(
            "radii has {} entries, expected 1 or {n}",
            radii.len()
        ))
    }
}

/// The radius of element `i` (broadcasting a single radius).
pub fn radius_at(radii: &[f32], i: usize) -> f32 {
    if radii.len() == 1 {
        radii[0]
    } else {
        radii.get(i).copied().unwrap_or(1.0)
    }
}

impl Primitive {
    /// Number of elements (spheres, cylinders, triangles, points, segments).
    pub fn element_count(&self) -> usize {
        match self {
            Primitive::Spheres { centers, .. } => centers.len(),
            Primitive::Cylinders { starts, .. } => starts.len(),
            Primitive::Mesh { indices, .. } => indices.len() / 3,
            Primitive::Points { positions, .. } => positions.len(),
            Primitive::Lines { starts, .. } => starts.len(),
            Primitive::Text { labels, .. } => labels.len(),
        }
    }

    /// Checks that the per-element arrays agree in length and mesh indices are in range.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            Primitive::Spheres {
                centers,
                radii,
                groups,
            } => {
                check_radii(radii, centers.len())?;
                if let Some(g) = groups {
                    check_len("groups", g.len(), centers.len())?;
                }
            }
            Primitive::Cylinders {
                starts,
                ends,
                radii,
                groups,
                ..
            } => {
                check_len("ends", ends.len(), starts.len())?;
                check_radii(radii, starts.len())?;
                if let Some(g) = groups {
                    check_len("groups", g.len(), starts.len())?;
                }
            }
            Primitive::Mesh {
                positions,
                normals,
                indices,
                groups,
            } => {
                if let Some(n) = normals {
                    check_len("normals", n.len(), positions.len())?;
                }
                if let Some(g) = groups {
                    check_len("groups", g.len(), positions.len())?;
                }
                if indices.len() % 3 != 0 {
                    return Err(format!(
                        "{} indices is not a whole number of triangles",
                        indices.len()
                    ));
                }
                if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
                    return Err(format!(
                        "index {bad} out of range for {} vertices",
                        positions.len()
                    ));
                }
            }
            Primitive::Points {
                positions, groups, ..
            } => {
                if let Some(g) = groups {
                    check_len("groups", g.len(), positions.len())?;
                }
            }
            Primitive::Lines {
                starts,
                ends,
                groups,
                ..
            } => {
                check_len("ends", ends.len(), starts.len())?;
                if let Some(g) = groups {
                    check_len("groups", g.len(), starts.len())?;
                }
            }
            Primitive::Text { labels, groups, .. } => {
                if let Some(g) = groups {
                    check_len("groups", g.len(), labels.len())?;
                }
            }
        }
        Ok(())
    }

    /// The bounding box of the untransformed geometry (radii scaled by `size_factor`).
    pub fn bounds(&self, size_factor: f32) -> Aabb {
        let mut b = Aabb::empty();
        match self {
            Primitive::Spheres { centers, radii, .. } => {
                for (i, c) in centers.iter().enumerate() {
                    b.add_sphere(*c, radius_at(radii, i) * size_factor);
                }
            }
            Primitive::Cylinders {
                starts,
                ends,
                radii,
                ..
            } => {
                for (i, (s, e)) in starts.iter().zip(ends).enumerate() {
                    let r = radius_at(radii, i) * size_factor;
                    b.add_sphere(*s, r);
                    b.add_sphere(*e, r);
                }
            }
            Primitive::Mesh { positions, .. } | Primitive::Points { positions, .. } => {
                for p in positions {
                    b.add_sphere(*p, 0.0);
                }
            }
            Primitive::Lines { starts, ends, .. } => {
                for (s, e) in starts.iter().zip(ends) {
                    b.add_sphere(*s, 0.0);
                    b.add_sphere(*e, 0.0);
                }
            }
            // Anchors only: a label's extent depends on the view (and pixel-sized ones on
            // the image), so framing goes by what the labels name.
            Primitive::Text { labels, .. } => {
                for l in labels {
                    b.add_sphere(l.position, 0.0);
                }
            }
        }
        b
    }
}

/// Where an object's colours come from (RGBA, components in `[0, 1]`).
#[derive(Clone, Debug, PartialEq)]
pub enum ColorSource {
    /// One colour for the whole object.
    Uniform([f32; 4]),
    /// One colour per group id (ids past the end take the last colour).
    PerGroup(Vec<[f32; 4]>),
    /// One colour per instance.
    PerInstance(Vec<[f32; 4]>),
    /// One colour per group in each instance (Mol*'s `groupInstance`), instance-major: group
    /// `g` of instance `i` at `i · groups + g`; group ids past `groups` take the instance's
    /// last colour, instances past the end the last instance's. For themes that depend on the
    /// copy, such as the operator theme, combined with per-group overpaint.
    PerInstanceGroup {
        /// Colours per instance (at least 1).
        groups: u32,
        /// `instances · groups` colours.
        colors: Vec<[f32; 4]>,
    },
}

impl ColorSource {
    /// The colour list [`ColorSource::index`] indexes.
    pub fn colors(&self) -> &[[f32; 4]] {
        match self {
            ColorSource::Uniform(c) => std::slice::from_ref(c),
            ColorSource::PerGroup(c) | ColorSource::PerInstance(c) => c,
            ColorSource::PerInstanceGroup { colors, .. } => colors,
        }
    }

    /// The same layout with every colour mapped by `f`.
    pub fn map(&self, f: impl Fn([f32; 4]) -> [f32; 4]) -> ColorSource {
        let all = |c: &[[f32; 4]]| c.iter().map(|&c| f(c)).collect();
        match self {
            ColorSource::Uniform(c) => ColorSource::Uniform(f(*c)),
            ColorSource::PerGroup(c) => ColorSource::PerGroup(all(c)),
            ColorSource::PerInstance(c) => ColorSource::PerInstance(all(c)),
            ColorSource::PerInstanceGroup { groups, colors } => ColorSource::PerInstanceGroup {
                groups: *groups,
                colors: all(colors),
            },
        }
    }

    /// Where the colour of `group` in `instance` sits in the colour list (0 for uniform).
    pub fn index(&self, instance: u32, group: u32) -> usize {
        let (i, g) = (instance as usize, group as usize);
        match self {
            ColorSource::Uniform(_) => 0,
            ColorSource::PerGroup(c) => g.min(c.len().saturating_sub(1)),
            ColorSource::PerInstance(c) => i.min(c.len().saturating_sub(1)),
            ColorSource::PerInstanceGroup { groups, colors } => {
                let n = (*groups as usize).max(1);
                let last = colors.len().saturating_sub(1);
                (i.min(last / n) * n + g.min(n - 1)).min(last)
            }
        }
    }
}

/// Physically based material (Mol*'s metalness/roughness model: GGX specular, Schlick
/// Fresnel, energy-conserving Lambert diffuse), with multipliers on each light term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Multiplier on the scene's ambient light.
    pub ambient: f32,
    /// Multiplier on diffuse light.
    pub diffuse: f32,
    /// Multiplier on the specular lobe (1 is physically based, 0 switches highlights off).
    pub specular: f32,
    /// Metalness in `[0, 1]`: 0 dielectric (white 4 % reflectance), 1 metal (no diffuse,
    /// specular tinted by the base colour).
    pub metalness: f32,
    /// Roughness in `[0, 1]`: 0 mirror-like small highlights, 1 matte wide ones (Mol*'s
    /// default).
    pub roughness: f32,
}

impl Default for Material {
    fn default() -> Self {
        // Mol*'s default ("matte"): metalness 0, roughness 1.
        Material {
            ambient: 1.0,
            diffuse: 1.0,
            specular: 1.0,
            metalness: 0.0,
            roughness: 1.0,
        }
    }
}

/// How an object looks, kept apart from its geometry so restyling never touches geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Colour source.
    pub color: ColorSource,
    /// Multiplier on radii (spheres, cylinders) and pixel sizes (points, lines).
    pub size_factor: f32,
    /// Opacity in `[0, 1]`; below 1 the object is drawn in the blended pass.
    pub alpha: f32,
    /// Emissive strength in `[0, 1]`: 1 shows the colour unlit.
    pub emissive: f32,
    /// Lighting material.
    pub material: Material,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            color: ColorSource::Uniform([0.8, 0.8, 0.8, 1.0]),
            size_factor: 1.0,
            alpha: 1.0,
            emissive: 0.0,
            material: Material::default(),
        }
    }
}

impl Style {
    /// A default style with one colour.
    pub fn uniform(rgba: [f32; 4]) -> Style {
        Style {
            color: ColorSource::Uniform(rgba),
            ..Style::default()
        }
    }
}

/// Per-object switches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjectFlags {
    /// Drawn at all.
    pub visible: bool,
    /// Appears in the picking pass.
    pub pickable: bool,
    /// Meshes: shade back faces too (no culling).
    pub double_sided: bool,
    /// Meshes: flat per-triangle normals even when vertex normals exist.
    pub flat_shaded: bool,
    /// Skip lighting; show the colour as is.
    pub unlit: bool,
    /// How the back (interior) faces of a transparent object are drawn (Mol*'s
    /// `transparentBackfaces`).
    pub backfaces: Backfaces,
    /// X-ray shading: opacity from the view angle, so outlines stay and faces fade (Mol*'s
    /// `xrayShaded`); an x-ray object is always drawn transparent.
    pub xray: Xray,
}

/// How back faces of transparent objects are drawn (the exit side of spheres and cylinders,
/// back-facing triangles of meshes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Backfaces {
    /// Not drawn: only the nearest surface of each object shows (Mol*'s default).
    #[default]
    Off,
    /// Drawn transparent like the front faces.
    On,
    /// Drawn opaque: the object looks like a solid seen through a transparent skin.
    Opaque,
}

impl Backfaces {
    /// Every mode's name, in the order of the enum.
    pub const NAMES: [&'static str; 3] = ["off", "on", "opaque"];

    /// The mode called `name` (one of [`Backfaces::NAMES`]).
    pub fn from_name(name: &str) -> Option<Backfaces> {
        match name {
            "off" => Some(Backfaces::Off),
            "on" => Some(Backfaces::On),
            "opaque" => Some(Backfaces::Opaque),
            _ => None,
        }
    }
}

/// X-ray shading of an object: opacity scaled by the angle between normal and view.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Xray {
    /// Plain opacity.
    #[default]
    Off,
    /// Faces towards the viewer fade, silhouettes stay (`alpha · (1 − |n·v|)`).
    On,
    /// Silhouettes fade, faces towards the viewer stay (`alpha · |n·v|`).
    Inverted,
}

impl Xray {
    /// Every mode's name, in the order of the enum.
    pub const NAMES: [&'static str; 3] = ["off", "on", "inverted"];

    /// The mode called `name` (one of [`Xray::NAMES`]).
    pub fn from_name(name: &str) -> Option<Xray> {
        match name {
            "off" => Some(Xray::Off),
            "on" => Some(Xray::On),
            "inverted" => Some(Xray::Inverted),
            _ => None,
        }
    }

    /// Opacity of a surface of opacity `alpha` whose unit normal makes `cos_nv` with the
    /// view direction (Mol*'s falloff 1, kept inside `[0.001, 0.999]` so it stays transparent).
    pub fn alpha(self, alpha: f32, cos_nv: f32) -> f32 {
        let c = cos_nv.abs().min(1.0);
        match self {
            Xray::Off => alpha,
            Xray::On => (alpha * (1.0 - c)).clamp(0.001, 0.999),
            Xray::Inverted => (alpha * c).clamp(0.001, 0.999),
        }
    }
}

impl Default for ObjectFlags {
    fn default() -> Self {
        ObjectFlags {
            visible: true,
            pickable: true,
            double_sided: true,
            flat_shaded: false,
            unlit: false,
            backfaces: Backfaces::Off,
            xray: Xray::Off,
        }
    }
}

/// One render object: a primitive, its instances and its style.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderObject {
    /// Geometry.
    pub primitive: Primitive,
    /// Per-instance transforms; empty means one identity instance.
    pub instances: Vec<Mat4>,
    /// Looks.
    pub style: Style,
    /// Switches.
    pub flags: ObjectFlags,
}

impl RenderObject {
    /// An object with one identity instance, default style and flags.
    pub fn new(primitive: Primitive) -> RenderObject {
        RenderObject {
            primitive,
            instances: Vec::new(),
            style: Style::default(),
            flags: ObjectFlags::default(),
        }
    }

    /// Builder: sets the style.
    pub fn with_style(mut self, style: Style) -> RenderObject {
        self.style = style;
        self
    }

    /// Whether the object is drawn in the transparent passes: opacity below 1 or x-ray.
    pub fn is_transparent(&self) -> bool {
        self.style.alpha < 1.0 || self.flags.xray != Xray::Off
    }

    /// Builder: sets the flags.
    pub fn with_flags(mut self, flags: ObjectFlags) -> RenderObject {
        self.flags = flags;
        self
    }

    /// The instance transforms, with the identity standing in for an empty list.
    pub fn instance_transforms(&self) -> Vec<Mat4> {
        if self.instances.is_empty() {
            vec![math::IDENTITY]
        } else {
            self.instances.clone()
        }
    }

    /// World-space bounds over all instances.
    pub fn bounds(&self) -> Aabb {
        let local = self.primitive.bounds(self.style.size_factor);
        let mut b = Aabb::empty();
        for m in self.instance_transforms() {
            b.union(&local.transformed(&m));
        }
        b
    }
}

/// One directional light, fixed to the camera like Mol*'s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Direction the light travels, in view space (x right, y up, z towards the viewer).
    pub direction: [f32; 3],
    /// Linear RGB colour.
    pub color: [f32; 3],
    /// Intensity multiplier.
    pub intensity: f32,
}

impl DirectionalLight {
    /// A light from Mol*'s spherical angles (degrees), as its `directionFromSpherical` computes.
    pub fn from_spherical(inclination_deg: f32, azimuth_deg: f32, intensity: f32) -> Self {
        let (t, p) = (inclination_deg.to_radians(), azimuth_deg.to_radians());
        DirectionalLight {
            direction: [p.cos() * t.sin(), p.sin() * t.sin(), t.cos()],
            color: [1.0; 3],
            intensity,
        }
    }
}

/// Scene lighting: ambient plus directional lights.
#[derive(Clone, Debug, PartialEq)]
pub struct Lights {
    /// Ambient intensity (Mol*: 0.4).
    pub ambient: f32,
    /// Directional lights (the raster engine uses the first four).
    pub directional: Vec<DirectionalLight>,
}

impl Default for Lights {
    fn default() -> Self {
        // Mol*'s defaults: inclination 150°, azimuth 320°, intensity 0.6; ambient 0.4.
        Lights {
            ambient: 0.4,
            directional: vec![DirectionalLight::from_spherical(150.0, 320.0, 0.6)],
        }
    }
}

/// Linear depth fog between two view-space distances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fog {
    /// Distance from the eye where fog starts.
    pub start: f32,
    /// Distance where the fog colour fully replaces the surface.
    pub end: f32,
    /// Fog colour; `None` uses the background.
    pub color: Option<[f32; 3]>,
}

impl Fog {
    /// Fog like Mol*'s default: clear up to the scene centre, growing towards the back.
    pub fn for_scene(camera: &Camera, bounds: &Aabb) -> Fog {
        let d = math::length(math::sub(bounds.center(), camera.position));
        let r = bounds.radius();
        Fog {
            start: d,
            end: d + 2.0 * r,
            color: None,
        }
    }
}

/// A complete scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Render objects; their index is the object id that picking reports.
    pub objects: Vec<RenderObject>,
    /// Camera.
    pub camera: Camera,
    /// Lights.
    pub lights: Lights,
    /// Background RGBA.
    pub background: [f32; 4],
    /// Optional depth fog.
    pub fog: Option<Fog>,
    /// Gradient, image or skybox drawn where no object is; `None`: the flat `background`
    /// (which fog still fades to, and which lights the path tracer's environment).
    pub backdrop: Option<Background>,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            objects: Vec::new(),
            camera: Camera::default(),
            lights: Lights::default(),
            background: [1.0, 1.0, 1.0, 1.0],
            fog: None,
            backdrop: None,
        }
    }
}

impl Scene {
    /// World bounds of all visible objects.
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::empty();
        for o in self.objects.iter().filter(|o| o.flags.visible) {
            b.union(&o.bounds());
        }
        b
    }

    /// Frames the camera on the scene bounds for an image of aspect `width / height`.
    pub fn fit_camera(&mut self, aspect: f32) {
        let b = self.bounds();
        if !b.is_empty() {
            self.camera.fit_bounds(&b, aspect);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ColorSource;

    #[test]
    fn colour_index_clamps_like_the_engines() {
        let c = |n: usize| vec![[0.0; 4]; n];
        assert_eq!(ColorSource::Uniform([1.0; 4]).index(5, 7), 0);
        assert_eq!(ColorSource::PerGroup(c(3)).index(9, 1), 1);
        assert_eq!(ColorSource::PerGroup(c(3)).index(0, 8), 2);
        assert_eq!(ColorSource::PerInstance(c(2)).index(4, 0), 1);
        let ig = ColorSource::PerInstanceGroup {
            groups: 3,
            colors: c(6),
        };
        assert_eq!(ig.index(0, 2), 2);
        assert_eq!(ig.index(1, 0), 3);
        // Group ids past the copy's colours take its last, copies past the end the last copy.
        assert_eq!(ig.index(0, 9), 2);
        assert_eq!(ig.index(7, 1), 4);
        assert_eq!(ig.colors().len(), 6);
        let bad = ColorSource::PerInstanceGroup {
            groups: 0,
            colors: c(2),
        };
        assert_eq!(bad.index(1, 1), 1);
    }
}
