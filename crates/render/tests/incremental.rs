//! Incremental scene updates (`Renderer::sync_scene`: only changed objects are uploaded) and
//! the non-blocking pick the browser client uses (`Renderer::pick_async`).

mod common;

use common::*;
use ferromol_data::scene::*;
use ferromol_render::{PostSettings, Renderer};

fn row(x: f32, n: usize, rgba: [f32; 4]) -> RenderObject {
    spheres(
        (0..n).map(|i| [x, i as f32 * 1.2 - 3.0, 0.0]).collect(),
        0.5,
        rgba,
    )
}

const RED: [f32; 4] = [0.9, 0.1, 0.1, 1.0];
const GREEN: [f32; 4] = [0.1, 0.9, 0.1, 1.0];
const BLUE: [f32; 4] = [0.1, 0.1, 0.9, 1.0];

#[test]
fn sync_scene_uploads_only_new_objects_and_matches_a_full_upload() {
    let Some(ctx) = context() else { return };
    let cam = front_camera(20.0, Projection::Orthographic);
    let a = scene(
        vec![row(-4.0, 5, RED), row(0.0, 5, GREEN), row(4.0, 5, BLUE)],
        cam.clone(),
    );
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_post(PostSettings::off());
    r.render_scene(&a, 120, 120).unwrap();
    let s0 = r.stats();
    // Blue moves to the front of the list, green is rebuilt with more spheres, red moves last.
    let b = scene(
        vec![row(4.0, 5, BLUE), row(0.0, 6, GREEN), row(-4.0, 5, RED)],
        cam,
    );
    r.sync_scene(&b, &[Some(2), None, Some(0)]).unwrap();
    let s1 = r.stats();
    assert_eq!(s1.geometry_bytes - s0.geometry_bytes, 6 * 16, "only green");
    assert_eq!(s1.geometry_uploads - s0.geometry_uploads, 1);
    assert_eq!(
        s1.style_uploads - s0.style_uploads,
        2,
        "moved objects get new pick ids"
    );
    let incremental = r.render(120, 120).unwrap();
    let mut fresh = Renderer::new(&ctx).unwrap();
    fresh.set_post(PostSettings::off());
    let full = fresh.render_scene(&b, 120, 120).unwrap();
    let (bad, diff) = diff_images(&incremental, &full, 0);
    if bad > 0 {
        ferromol_render::write_png(&output_dir().join("sync_scene.diff.png"), &diff, None).ok();
    }
    assert_eq!(bad, 0, "incremental and full uploads draw the same");
    // The mark buffers follow the new list: the rebuilt green row can be selected.
    assert_eq!(
        r.group_counts(),
        vec![5, 6, 5],
        "marks sized for the new objects"
    );
    r.set_marks(1, &[ferromol_render::MARK_SELECT; 6]).unwrap();
    let marked = r.render(120, 120).unwrap();
    assert!(
        diff_images(&marked, &full, 0).0 > 0,
        "the selected row is drawn marked"
    );
    r.clear_marks();
    // Picks name the new indices; the non-blocking pick agrees with the blocking one.
    let (rx, ry) = project(&b.camera, 120, 120, [-4.0, 0.6, 0.0]);
    let hit = r.pick(rx, ry).unwrap().expect("red sphere");
    assert_eq!(hit.object, 2);
    let pending = r.pick_async(rx, ry, 120, 120).unwrap().expect("inside");
    assert_eq!(pending.wait(&ctx.device).unwrap(), Some(hit));
    let (gx, gy) = project(&b.camera, 120, 120, [0.0, 0.6, 0.0]);
    let pending = r.pick_async(gx, gy, 120, 120).unwrap().expect("inside");
    assert_eq!(
        pending.wait(&ctx.device).unwrap().map(|h| h.object),
        Some(1)
    );
    assert!(r.pick_async(200, 5, 120, 120).unwrap().is_none());
    // Bad maps are refused, not panicked on.
    assert!(r.sync_scene(&b, &[Some(0), Some(0), None]).is_err());
    assert!(r.sync_scene(&b, &[None]).is_err());
    let again = r.render(120, 120).unwrap();
    assert_eq!(
        diff_images(&again, &full, 0).0,
        0,
        "a refused map changes nothing"
    );
}
