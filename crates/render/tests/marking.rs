//! Marking: a selected group is tinted and outlined, a hovered one tinted in the highlight
//! colour, unmarked groups and objects stay as they were, and marking writes neither
//! geometry nor styling.

mod common;

use common::{check_reference, context, front_camera, is_background, scene, spheres};
use ferromol_data::scene::{Camera, Primitive, RenderObject, Style};
use ferromol_render::{MarkingSettings, PostSettings, Renderer, MARK_HIGHLIGHT, MARK_SELECT};

const W: u32 = 240;
const H: u32 = 160;

fn marked_scene() -> ferromol_data::scene::Scene {
    let row = RenderObject::new(Primitive::Spheres {
        centers: vec![[-2.5, 0.0, 0.0], [0.0, 0.0, 0.0], [2.5, 0.0, 0.0]],
        radii: vec![1.0],
        groups: Some(vec![0, 1, 2]),
    })
    .with_style(Style::uniform([0.6, 0.6, 0.6, 1.0]));
    // A small unmarked sphere in front of the selected one hides part of it.
    let occluder = spheres(vec![[0.0, 0.0, 2.0]], 0.3, [0.3, 0.3, 0.9, 1.0]);
    let cam = front_camera(10.0, Camera::default().projection);
    scene(vec![row, occluder], cam)
}

#[test]
fn selected_group_is_tinted_and_outlined_and_the_rest_unchanged() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_post(PostSettings::off());
    r.set_marking(MarkingSettings {
        edge_scale: 2,
        ..MarkingSettings::default()
    });
    let s = marked_scene();
    r.set_scene(&s).unwrap();
    assert_eq!(r.group_counts(), vec![3, 1]);
    let plain = r.render(W, H).unwrap();
    let before = r.stats();
    r.set_marks(0, &[MARK_HIGHLIGHT, MARK_SELECT, 0]).unwrap();
    let marked = r.render(W, H).unwrap();
    let after = r.stats();
    // Only the mark buffer travelled.
    assert_eq!(after.geometry_uploads, before.geometry_uploads);
    assert_eq!(after.geometry_bytes, before.geometry_bytes);
    assert_eq!(after.style_uploads, before.style_uploads);
    assert!(after.mark_uploads > before.mark_uploads);
    assert!(r.set_marks(5, &[1]).is_err());

    let cam = &s.camera;
    let at = |p| common::project(cam, W, H, p);
    // Selected sphere (beside the occluder): tinted towards green.
    let (sx, sy) = at([0.0, 0.6, 0.0]);
    let (p, m) = (plain.pixel(sx, sy), marked.pixel(sx, sy));
    assert!(
        m[1] as i32 - m[0] as i32 > 30 && (p[1] as i32 - p[0] as i32).abs() < 5,
        "selected: plain {p:?}, marked {m:?}"
    );
    // Hovered sphere: tinted towards pink.
    let (hx, hy) = at([-2.5, 0.0, 0.0]);
    let (p, m) = (plain.pixel(hx, hy), marked.pixel(hx, hy));
    assert!(
        m[0] as i32 - m[1] as i32 > 30,
        "hovered: plain {p:?}, marked {m:?}"
    );
    // Unmarked sphere and the unmarked occluder in front of the selection: unchanged.
    for q in [[2.5, 0.0, 0.0], [0.0, 0.0, 2.0]] {
        let (x, y) = at(q);
        assert_eq!(plain.pixel(x, y), marked.pixel(x, y), "unmarked at {q:?}");
    }
    // Just outside the selected sphere's silhouette: a green outline over the background.
    let (cx, cy) = at([0.0, 0.0, 0.0]);
    let edge = (0..cy)
        .rev()
        .find(|&y| is_background(plain.pixel(cx, y)))
        .expect("background above the sphere");
    let e = marked.pixel(cx, edge);
    assert!(!is_background(e) && e[1] > e[0] + 60, "outline pixel {e:?}");
    assert!(is_background(marked.pixel(cx, edge.saturating_sub(6))));
    // Away from every mark the images agree everywhere.
    let far = (0..W)
        .flat_map(|x| (0..8).map(move |y| (x, y)))
        .all(|(x, y)| plain.pixel(x, y) == marked.pixel(x, y));
    assert!(far, "marking changed pixels far from the marked groups");
    check_reference("marking_selected", &marked, 3, 0.005);

    // Clearing restores the unmarked image exactly.
    r.clear_marks();
    assert_eq!(r.render(W, H).unwrap(), plain);
}

#[test]
fn disabled_marking_draws_nothing() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_post(PostSettings::off());
    r.set_scene(&marked_scene()).unwrap();
    let plain = r.render(W, H).unwrap();
    r.set_marks(0, &[MARK_SELECT; 3]).unwrap();
    r.set_marking(MarkingSettings {
        enabled: false,
        ..MarkingSettings::default()
    });
    assert_eq!(r.render(W, H).unwrap(), plain);
}
