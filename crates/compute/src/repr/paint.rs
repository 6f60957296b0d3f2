//! Styling geometry: per-atom colours and per-representation overrides applied to render
//! objects whose group ids are atom indices, leaving the geometry untouched.

use ferromol_data::scene::{ColorSource, RenderObject};

/// A representation's look beyond its colour theme (Mol*'s per-selection overrides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StyleOverrides {
    /// One colour for everything instead of the theme's.
    pub color: Option<[f32; 4]>,
    /// Opacity in `[0, 1]`.
    pub alpha: f32,
    /// Emissive strength in `[0, 1]`.
    pub emissive: f32,
    /// Metalness in `[0, 1]`.
    pub metalness: f32,
    /// Roughness in `[0, 1]`.
    pub roughness: f32,
    /// Flat per-triangle shading of meshes.
    pub flat_shaded: bool,
    /// Colours shown as they are, without lighting.
    pub ignore_light: bool,
    /// X-ray shading (opacity by view angle, Mol*'s `xrayShaded`).
    pub xray: ferromol_data::scene::Xray,
    /// How back faces show when transparent.
    pub backfaces: ferromol_data::scene::Backfaces,
}

impl Default for StyleOverrides {
    fn default() -> Self {
        let m = ferromol_data::scene::Material::default();
        StyleOverrides {
            color: None,
            alpha: 1.0,
            emissive: 0.0,
            metalness: m.metalness,
            roughness: m.roughness,
            flat_shaded: false,
            ignore_light: false,
            xray: Default::default(),
            backfaces: Default::default(),
        }
    }
}

/// Colours `objects` with one colour per atom (their group ids are atom indices) and applies
/// the overrides. Lines and points stay unlit as the engines draw them.
pub fn paint(objects: &mut [RenderObject], atom_colors: &[[f32; 4]], o: &StyleOverrides) {
    for obj in objects {
        obj.style.color = match o.color {
            Some(c) => ColorSource::Uniform(c),
            None => ColorSource::PerGroup(atom_colors.to_vec()),
        };
        obj.style.alpha = o.alpha.clamp(0.0, 1.0);
        obj.style.emissive = o.emissive.clamp(0.0, 1.0);
        obj.style.material.metalness = o.metalness;
        obj.style.material.roughness = o.roughness;
        obj.flags.flat_shaded = o.flat_shaded;
        obj.flags.unlit = o.ignore_light;
        obj.flags.xray = o.xray;
        obj.flags.backfaces = o.backfaces;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferromol_data::scene::Primitive;

    #[test]
    fn paint_sets_style_and_keeps_geometry() {
        let prim = Primitive::Points {
            positions: vec![[0.0; 3], [1.0; 3]],
            size_px: 3.0,
            groups: None,
        };
        let mut objs = vec![RenderObject::new(prim.clone())];
        let o = StyleOverrides {
            alpha: 0.5,
            emissive: 2.0,
            flat_shaded: true,
            ignore_light: true,
            xray: ferromol_data::scene::Xray::Inverted,
            ..Default::default()
        };
        paint(&mut objs, &[[1.0, 0.0, 0.0, 1.0]; 2], &o);
        assert_eq!(objs[0].flags.xray, ferromol_data::scene::Xray::Inverted);
        assert!(
            objs[0].is_transparent(),
            "x-ray objects go to the transparent passes"
        );
        assert_eq!(objs[0].primitive, prim);
        assert_eq!(objs[0].style.alpha, 0.5);
        assert_eq!(objs[0].style.emissive, 1.0);
        assert!(objs[0].flags.flat_shaded && objs[0].flags.unlit);
        assert!(matches!(objs[0].style.color, ColorSource::PerGroup(ref c) if c.len() == 2));
        let o = StyleOverrides {
            color: Some([0.0, 1.0, 0.0, 1.0]),
            ..Default::default()
        };
        paint(&mut objs, &[], &o);
        assert_eq!(
            objs[0].style.color,
            ColorSource::Uniform([0.0, 1.0, 0.0, 1.0])
        );
    }
}
