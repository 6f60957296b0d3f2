//! Text labels on lavapipe: a reference image (world- and pixel-sized labels, with and
//! without background boxes, over spheres they must stay in front of), and picking.

mod common;

use common::*;
use ferromol_data::scene::*;
use ferromol_render::Renderer;

const W: u32 = 320;
const H: u32 = 240;

/// Spheres with labels just in front of them, in three styles.
pub fn label_scene() -> Scene {
    let centers = vec![[-3.0, 1.5, 0.0], [3.0, 1.5, 0.0], [0.0, -1.5, 0.0]];
    let balls = spheres(centers.clone(), 1.2, [0.3, 0.5, 0.9, 1.0]);
    let label = |i: usize, t: &str| Label {
        position: centers[i],
        text: t.to_string(),
    };
    let world = RenderObject::new(Primitive::Text {
        labels: vec![label(0, "ALA 12"), label(1, "Cα")],
        size: TextSize::World(1.0),
        offset: [0.0, 0.0, 1.5],
        background: None,
        padding: 0.0,
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(vec![[0.9, 0.1, 0.1, 1.0], [0.1, 0.6, 0.1, 1.0]]),
        ..Style::default()
    });
    let boxed = RenderObject::new(Primitive::Text {
        labels: vec![label(2, "chain B")],
        size: TextSize::Pixels(28.0),
        offset: [0.0, 0.0, 1.5],
        background: Some([1.0, 0.95, 0.6, 1.0]),
        padding: 0.2,
        groups: Some(vec![7]),
    })
    .with_style(Style::uniform([0.05, 0.05, 0.05, 1.0]));
    scene(
        vec![balls, world, boxed],
        front_camera(14.0, Projection::Perspective),
    )
}

fn render(s: &Scene) -> Option<(Renderer, ferromol_render::RgbaImage)> {
    let ctx = context()?;
    let mut r = Renderer::new(&ctx).unwrap();
    let img = r.render_scene(s, W, H).unwrap();
    Some((r, img))
}

#[test]
fn labels_reference() {
    let s = label_scene();
    if let Some((_, img)) = render(&s) {
        check_reference("labels", &img, 8, 0.005);
    }
}

#[test]
fn labels_are_drawn_in_front_and_pick_their_group() {
    let s = label_scene();
    let Some((mut r, img)) = render(&s) else {
        return;
    };
    // The boxed label's box covers the sphere centre behind it: its colour, not the sphere's.
    let (x, y) = project(&s.camera, W, H, [0.0, -1.5, 0.0]);
    let (bx, by) = (x, y + 12);
    let p = img.pixel(bx, by);
    assert!(
        p[0] > 200 && p[1] > 180 && p[2] < 190,
        "box colour {p:?} at {bx},{by}"
    );
    // Red ink of `ALA 12` appears around the first sphere; no red anywhere else.
    let red = |p: [u8; 4]| p[0] > 150 && p[1] < 90 && p[2] < 90;
    let (ax, ay) = project(&s.camera, W, H, [-3.0, 1.5, 0.0]);
    let mut near = 0;
    let mut far = 0;
    for yy in 0..H {
        for xx in 0..W {
            if red(img.pixel(xx, yy)) {
                if xx.abs_diff(ax) < 60 && yy.abs_diff(ay) < 20 {
                    near += 1;
                } else {
                    far += 1;
                }
            }
        }
    }
    assert!(near > 80, "red text pixels near the label: {near}");
    assert_eq!(far, 0);
    let hit = r.pick(bx, by).unwrap().expect("box picks");
    assert_eq!((hit.object, hit.group), (2, 7));
}

#[test]
fn tiled_labels_match_the_single_pass() {
    let s = label_scene();
    let Some((mut r, whole)) = render(&s) else {
        return;
    };
    r.set_tile_size(Some(100));
    let tiled = r.render_scene(&s, W, H).unwrap();
    let (count, _) = diff_images(&whole, &tiled, 8);
    assert!(
        count < 20,
        "{count} pixels differ between tiled and whole renders"
    );
}
