//! Renders a small scene with every primitive to a PNG: `cargo run -p ferromol-render --example showcase -- out.png`.

use ferromol_data::scene::*;
use ferromol_render::{write_png, RenderContext, Renderer};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "showcase.png".into());
    let mut scene = showcase_scene();
    scene.fit_camera(4.0 / 3.0);
    let ctx = RenderContext::new_headless()?;
    println!("adapter: {}", ctx.adapter_name());
    let mut r = Renderer::new(&ctx)?;
    let img = r.render_scene(&scene, 640, 480)?;
    write_png(std::path::Path::new(&out), &img, Some("-- showcase"))?;
    Ok(())
}

/// Spheres, ball-and-stick cylinders, a mesh, points and lines.
pub fn showcase_scene() -> Scene {
    let atoms = vec![
        [-3.0, 0.0, 0.0],
        [-1.5, 1.0, 0.5],
        [0.0, 0.0, 0.0],
        [1.5, 1.0, -0.5],
    ];
    let colors = vec![
        [0.9, 0.2, 0.2, 1.0],
        [0.2, 0.4, 0.9, 1.0],
        [0.9, 0.9, 0.9, 1.0],
        [0.2, 0.8, 0.3, 1.0],
    ];
    let balls = RenderObject::new(Primitive::Spheres {
        centers: atoms.clone(),
        radii: vec![0.45],
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors.clone()),
        ..Style::default()
    });
    let sticks = RenderObject::new(Primitive::Cylinders {
        starts: atoms[..3].to_vec(),
        ends: atoms[1..].to_vec(),
        radii: vec![0.18],
        caps: CylinderCaps::Flat,
        groups: Some(vec![[0, 1], [1, 2], [2, 3]]),
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors),
        ..Style::default()
    });
    let mesh = RenderObject::new(Primitive::Mesh {
        positions: vec![
            [-4.0, -2.0, -2.0],
            [4.0, -2.0, -2.0],
            [4.0, -2.0, 2.0],
            [-4.0, -2.0, 2.0],
        ],
        normals: None,
        indices: vec![0, 1, 2, 0, 2, 3],
        groups: None,
    })
    .with_style(Style::uniform([0.95, 0.8, 0.4, 1.0]));
    let points = RenderObject::new(Primitive::Points {
        positions: (0..20).map(|i| [-4.0 + i as f32 * 0.4, 2.5, 0.0]).collect(),
        size_px: 6.0,
        groups: None,
    })
    .with_style(Style::uniform([0.5, 0.0, 0.5, 1.0]));
    let lines = RenderObject::new(Primitive::Lines {
        starts: vec![[-4.0, -1.5, 0.0], [-4.0, -1.0, 0.0]],
        ends: vec![[4.0, -1.5, 0.0], [4.0, 2.0, 0.0]],
        width_px: 3.0,
        groups: None,
    })
    .with_style(Style::uniform([0.1, 0.1, 0.1, 1.0]));
    let mut glass = RenderObject::new(Primitive::Spheres {
        centers: vec![[3.0, 0.0, 0.0]],
        radii: vec![1.0],
        groups: None,
    })
    .with_style(Style {
        alpha: 0.4,
        ..Style::uniform([0.2, 0.6, 1.0, 1.0])
    });
    glass.instances = vec![math::IDENTITY, math::translation([0.0, 0.0, -3.0])];
    Scene {
        objects: vec![mesh, balls, sticks, points, lines, glass],
        ..Scene::default()
    }
}
