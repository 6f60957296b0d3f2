//! Uploading a scene to the GPU engine, restyling in place when only styles changed: a colour
//! theme or style override change then writes colour tables, never geometry.

use ferromol_data::scene::Scene;
use ferromol_render::{Renderer, Result};
use std::sync::Arc;

/// Whether `new` differs from `old` in object styles (and the camera) only.
fn only_styles_differ(old: &Scene, new: &Scene) -> bool {
    old.objects.len() == new.objects.len()
        && old.lights == new.lights
        && old.background == new.background
        && old.fog == new.fog
        && old.objects.iter().zip(&new.objects).all(|(a, b)| {
            a.flags == b.flags && a.instances == b.instances && a.primitive == b.primitive
        })
}

/// Puts `scene` on the renderer: restyles the changed objects when `last` (the scene the
/// renderer holds) has the same geometry, else uploads everything. Remembers `scene`.
pub fn upload(
    renderer: &mut Renderer,
    last: &mut Option<Arc<Scene>>,
    scene: &Arc<Scene>,
) -> Result<()> {
    match last {
        Some(old) if Arc::ptr_eq(old, scene) => {}
        Some(old) if only_styles_differ(old, scene) => {
            for (i, (a, b)) in old.objects.iter().zip(&scene.objects).enumerate() {
                if a.style != b.style {
                    renderer.update_style(i, &b.style)?;
                }
            }
            renderer.set_camera(&scene.camera);
        }
        _ => renderer.set_scene(scene)?,
    }
    *last = Some(scene.clone());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferromol_data::scene::{Primitive, RenderObject, Style};

    fn scene(color: [f32; 4], x: f32) -> Arc<Scene> {
        let o = RenderObject::new(Primitive::Spheres {
            centers: vec![[x, 0.0, 0.0]],
            radii: vec![1.0],
            groups: None,
        })
        .with_style(Style::uniform(color));
        let mut s = Scene {
            objects: vec![o],
            ..Scene::default()
        };
        s.fit_camera(1.0);
        Arc::new(s)
    }

    #[test]
    fn a_recolour_uploads_styles_only() {
        let ctx = match ferromol_render::RenderContext::new_headless() {
            Ok(c) => c,
            Err(e) => {
                assert!(
                    std::env::var_os("CI").is_none(),
                    "CI without a GPU adapter: {e}"
                );
                eprintln!("\n!!!!!!!! SKIPPING GPU TEST: {e} !!!!!!!!\n");
                return;
            }
        };
        let mut r = Renderer::new(&ctx).unwrap();
        let mut last = None;
        upload(&mut r, &mut last, &scene([1.0, 0.0, 0.0, 1.0], 0.0)).unwrap();
        let red = r.render(16, 16).unwrap();
        let first = r.stats();
        upload(&mut r, &mut last, &scene([0.0, 0.0, 1.0, 1.0], 0.0)).unwrap();
        let blue = r.render(16, 16).unwrap();
        let after = r.stats();
        assert_eq!(
            after.geometry_uploads, first.geometry_uploads,
            "no geometry upload"
        );
        assert_eq!(after.style_uploads, first.style_uploads + 1);
        let centre = |img: &ferromol_render::RgbaImage| {
            let i = ((8 * 16 + 8) * 4) as usize;
            [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
        };
        assert!(centre(&red)[0] > centre(&red)[2] && centre(&blue)[2] > centre(&blue)[0]);
        // Moved geometry uploads again.
        upload(&mut r, &mut last, &scene([0.0, 0.0, 1.0, 1.0], 1.0)).unwrap();
        assert!(r.stats().geometry_uploads > after.geometry_uploads);
    }
}
