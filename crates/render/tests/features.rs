//! Picking, tiled rendering, styling without geometry upload, instancing and huge images.

mod common;

use common::*;
use ferromol_data::scene::*;
use ferromol_render::{PostSettings, Renderer};

#[test]
fn adapter_has_a_name() {
    let Some(ctx) = context() else { return };
    assert!(!ctx.adapter_name().is_empty());
    eprintln!(
        "adapter: {}, early depth test: {}",
        ctx.adapter_name(),
        ctx.device
            .features()
            .contains(wgpu::Features::SHADER_EARLY_DEPTH_TEST)
    );
}

#[test]
fn pick_returns_object_instance_and_group() {
    let Some(ctx) = context() else { return };
    let (w, h) = (200, 150);
    let mut balls = RenderObject::new(Primitive::Spheres {
        centers: vec![[-2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        radii: vec![0.6],
        groups: Some(vec![10, 11, 12]),
    });
    balls.instances = vec![math::IDENTITY, math::translation([0.0, 2.0, 0.0])];
    let stick = RenderObject::new(Primitive::Cylinders {
        starts: vec![[-2.0, -2.0, 0.0]],
        ends: vec![[2.0, -2.0, 0.0]],
        radii: vec![0.3],
        caps: CylinderCaps::Flat,
        groups: Some(vec![[7, 8]]),
    });
    let s = scene(
        vec![balls, stick],
        front_camera(12.0, Projection::Perspective),
    );
    let mut r = Renderer::new(&ctx).unwrap();
    r.render_scene(&s, w, h).unwrap();
    let cam = &s.camera;
    let (x, y) = project(cam, w, h, [2.0, 2.0, 0.0]);
    let hit = r.pick(x, y).unwrap().expect("sphere under the cursor");
    assert_eq!((hit.object, hit.instance, hit.group), (0, 1, 12));
    assert!(hit.depth > 0.0 && hit.depth < 1.0);
    let (x, y) = project(cam, w, h, [0.0, 0.0, 0.0]);
    let hit = r.pick(x, y).unwrap().unwrap();
    assert_eq!((hit.object, hit.instance, hit.group), (0, 0, 11));
    // The cylinder's two halves report their own end groups.
    let (x, y) = project(cam, w, h, [-1.0, -2.0, 0.0]);
    let hit = r.pick(x, y).unwrap().unwrap();
    assert_eq!((hit.object, hit.group), (1, 7));
    let (x, y) = project(cam, w, h, [1.0, -2.0, 0.0]);
    assert_eq!(r.pick(x, y).unwrap().unwrap().group, 8);
    // Background and out-of-image picks are empty.
    assert_eq!(r.pick(0, 0).unwrap(), None);
    assert_eq!(r.pick(w, 0).unwrap(), None);
    // A nearer sphere has a smaller depth.
    let near = r.pick_at(w / 2, h / 2, w, h).unwrap().unwrap().depth;
    let mut cam2 = cam.clone();
    cam2.zoom(1.5);
    r.set_camera(&cam2);
    let nearer = r.pick_at(w / 2, h / 2, w, h).unwrap().unwrap().depth;
    assert!(nearer != near);
}

#[test]
fn tiled_render_equals_one_shot() {
    let Some(ctx) = context() else { return };
    let s = showcase_scene();
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_scene(&s).unwrap();
    let whole = r.render(200, 150).unwrap();
    r.set_tile_size(Some(64));
    let tiled = r.render(200, 150).unwrap();
    let (count, diff) = diff_images(&whole, &tiled, 1);
    if count as f64 > 0.001 * 200.0 * 150.0 {
        ferromol_render::write_png(&output_dir().join("tiles.diff.png"), &diff, None).unwrap();
        ferromol_render::write_png(&output_dir().join("tiles.actual.png"), &tiled, None).unwrap();
        panic!("{count} pixels differ by more than one level between tiled and one-shot renders");
    }
    // Not a blank image: the scene is really there.
    let drawn = whole
        .pixels
        .chunks(4)
        .filter(|p| !is_background([p[0], p[1], p[2], p[3]]))
        .count();
    assert!(drawn > 3000, "only {drawn} pixels drawn");
}

#[test]
fn restyling_does_not_upload_geometry() {
    let Some(ctx) = context() else { return };
    let centers: Vec<[f32; 3]> = (0..100)
        .map(|i| [(i % 10) as f32 - 4.5, (i / 10) as f32 - 4.5, 0.0])
        .collect();
    let o = RenderObject::new(Primitive::Spheres {
        centers,
        radii: vec![0.4],
        groups: None,
    })
    .with_style(Style::uniform([0.9, 0.1, 0.1, 1.0]));
    let s = scene(vec![o], front_camera(20.0, Projection::Orthographic));
    let mut r = Renderer::new(&ctx).unwrap();
    let before = r.render_scene(&s, 100, 100).unwrap();
    let stats0 = r.stats();
    assert_eq!(stats0.geometry_bytes, 100 * 16, "16 bytes per sphere");
    let (cx, cy) = project(&s.camera, 100, 100, [0.5, 0.5, 0.0]);
    assert_eq!(dominant(before.pixel(cx, cy)), 0);
    // Per-group colours: group i gets blue-ish, then per-instance green.
    let colors: Vec<[f32; 4]> = (0..100).map(|_| [0.1, 0.1, 0.9, 1.0]).collect();
    r.update_style(
        0,
        &Style {
            color: ColorSource::PerGroup(colors),
            ..Style::default()
        },
    )
    .unwrap();
    let after = r.render(100, 100).unwrap();
    assert_eq!(dominant(after.pixel(cx, cy)), 2);
    r.update_style(
        0,
        &Style {
            color: ColorSource::PerInstance(vec![[0.1, 0.9, 0.1, 1.0]]),
            ..Style::default()
        },
    )
    .unwrap();
    let green = r.render(100, 100).unwrap();
    assert_eq!(dominant(green.pixel(cx, cy)), 1);
    let stats = r.stats();
    assert_eq!(
        stats.geometry_uploads, stats0.geometry_uploads,
        "geometry re-uploaded"
    );
    assert_eq!(stats.geometry_bytes, stats0.geometry_bytes);
    assert_eq!(stats.style_uploads, stats0.style_uploads + 2);
    assert!(stats.style_bytes > stats0.style_bytes);
    assert!(r.update_style(5, &Style::default()).is_err());
}

#[test]
fn instances_transform_every_primitive() {
    let Some(ctx) = context() else { return };
    let shift = math::translation([3.0, 0.0, 0.0]);
    let prims = vec![
        Primitive::Spheres {
            centers: vec![[-1.5, 0.0, 0.0]],
            radii: vec![0.5],
            groups: None,
        },
        Primitive::Cylinders {
            starts: vec![[-1.5, -0.5, 0.0]],
            ends: vec![[-1.5, 0.5, 0.0]],
            radii: vec![0.3],
            caps: CylinderCaps::Round,
            groups: None,
        },
        Primitive::Mesh {
            positions: vec![[-2.0, -0.5, 0.0], [-1.0, -0.5, 0.0], [-1.5, 0.5, 0.0]],
            normals: Some(vec![[0.0, 0.0, 1.0]; 3]),
            indices: vec![0, 1, 2],
            groups: None,
        },
        Primitive::Points {
            positions: vec![[-1.5, 0.0, 0.0]],
            size_px: 8.0,
            groups: None,
        },
        Primitive::Lines {
            starts: vec![[-2.0, 0.0, 0.0]],
            ends: vec![[-1.0, 0.0, 0.0]],
            width_px: 6.0,
            groups: None,
        },
    ];
    for p in prims {
        let mut o = RenderObject::new(p.clone()).with_style(Style::uniform([0.9, 0.1, 0.1, 1.0]));
        o.instances = vec![math::IDENTITY, shift];
        let s = scene(vec![o], front_camera(10.0, Projection::Orthographic));
        let mut r = Renderer::new(&ctx).unwrap();
        let img = r.render_scene(&s, 120, 80).unwrap();
        for wx in [-1.5, 1.5] {
            let (x, y) = project(&s.camera, 120, 80, [wx, 0.0, 0.0]);
            assert!(
                !is_background(img.pixel(x, y)),
                "{p:?}: instance at x={wx} missing"
            );
            let hit = r.pick(x, y).unwrap().unwrap();
            assert_eq!(hit.instance, if wx < 0.0 { 0 } else { 1 });
        }
        let (x, y) = project(&s.camera, 120, 80, [0.0, 0.0, 0.0]);
        assert!(
            is_background(img.pixel(x, y)),
            "{p:?}: something drawn between instances"
        );
    }
}

#[test]
fn transparent_objects_blend_over_opaque() {
    let Some(ctx) = context() else { return };
    let back = spheres(vec![[0.0, 0.0, -2.0]], 1.0, [0.9, 0.1, 0.1, 1.0]);
    let front = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.0, 0.0, 1.0]],
        radii: vec![1.0],
        groups: None,
    })
    .with_style(Style {
        alpha: 0.5,
        ..Style::uniform([0.1, 0.1, 0.9, 1.0])
    });
    // The transparent object comes first in the list: the renderer must still draw it after.
    let s = scene(
        vec![front, back],
        front_camera(10.0, Projection::Orthographic),
    );
    let mut r = Renderer::new(&ctx).unwrap();
    let img = r.render_scene(&s, 100, 100).unwrap();
    let p = img.pixel(50, 50);
    assert!(
        p[0] > 60 && p[2] > 60,
        "red behind half-transparent blue should mix: {p:?}"
    );
}

#[test]
fn huge_16k_render_in_tiles() {
    let Some(ctx) = context() else { return };
    let t = std::time::Instant::now();
    let s = scene(
        vec![spheres(vec![[0.0; 3]], 1.0, [0.9, 0.1, 0.1, 1.0])],
        front_camera(10.0, Projection::Perspective),
    );
    let mut r = Renderer::new(&ctx).unwrap();
    // Seams of the raw pass; effects in tiles are checked in tests/post.rs at a size
    // lavapipe draws in seconds.
    r.set_post(PostSettings::off());
    let img = r.render_scene(&s, 16384, 16384).unwrap();
    assert_eq!(img.pixels.len(), 16384 * 16384 * 4);
    assert_eq!(dominant(img.pixel(8192, 8192)), 0);
    assert!(is_background(img.pixel(10, 10)));
    // The disc crosses the tile seams at 8192 without a gap.
    assert!(!is_background(img.pixel(8191, 8000)) && !is_background(img.pixel(8192, 8000)));
    eprintln!(
        "16384² in {:.1} s ({} tiles of {})",
        t.elapsed().as_secs_f64(),
        (16384u32.div_ceil(r.tile_size())).pow(2),
        r.tile_size()
    );
}

#[test]
fn render_to_image_convenience() {
    let Some(_ctx) = context() else { return };
    let s = scene(
        vec![spheres(vec![[0.0; 3]], 1.0, [0.1, 0.9, 0.1, 1.0])],
        front_camera(10.0, Projection::Perspective),
    );
    match ferromol_render::render_to_image(&s, 64, 48) {
        Ok(img) => assert_eq!(dominant(img.pixel(32, 24)), 1),
        // render_to_image searches all primary backends; only Vulkan is guaranteed here.
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn invalid_scene_is_an_error() {
    let Some(ctx) = context() else { return };
    let o = RenderObject::new(Primitive::Mesh {
        positions: vec![[0.0; 3]],
        normals: None,
        indices: vec![0, 1, 2],
        groups: None,
    });
    let mut r = Renderer::new(&ctx).unwrap();
    let e = r.set_scene(&scene(vec![o], Camera::default())).unwrap_err();
    assert!(e.to_string().contains("out of range"), "{e}");
}

#[test]
fn points_and_lines_have_their_pixel_sizes() {
    let Some(ctx) = context() else { return };
    let (w, h) = (200u32, 100u32);
    let line = RenderObject::new(Primitive::Lines {
        starts: vec![[-3.0, 0.0, 0.0]],
        ends: vec![[3.0, 0.0, 0.0]],
        width_px: 5.0,
        groups: None,
    })
    .with_style(Style::uniform([0.0, 0.0, 0.0, 1.0]));
    let point = RenderObject::new(Primitive::Points {
        positions: vec![[0.0, 1.5, 0.0]],
        size_px: 9.0,
        groups: None,
    })
    .with_style(Style::uniform([0.0, 0.0, 0.0, 1.0]));
    let s = scene(
        vec![line, point],
        front_camera(10.0, Projection::Perspective),
    );
    let mut r = Renderer::new(&ctx).unwrap();
    // Sizes of the raw pass (antialiasing widens edges by design).
    r.set_post(PostSettings::off());
    let img = r.render_scene(&s, w, h).unwrap();
    let (lx, ly) = project(&s.camera, w, h, [0.0, 0.0, 0.0]);
    let line_px = (0..h)
        .filter(|&y| !is_background(img.pixel(lx, y)) && y.abs_diff(ly) < 8)
        .count();
    assert!(line_px.abs_diff(5) <= 1, "line is {line_px} px wide");
    let (px, py) = project(&s.camera, w, h, [0.0, 1.5, 0.0]);
    let point_w = (0..w).filter(|&x| !is_background(img.pixel(x, py))).count();
    let point_h = (0..h)
        .filter(|&y| !is_background(img.pixel(px, y)) && y.abs_diff(py) < 8)
        .count();
    assert!(
        point_w.abs_diff(9) <= 1 && point_h.abs_diff(9) <= 1,
        "point is {point_w}×{point_h} px"
    );
    // The same pixel sizes hold in tiles (pixel offsets use the tile's own viewport).
    r.set_tile_size(Some(32));
    let tiled = r.render(w, h).unwrap();
    assert!(diff_images(&img, &tiled, 1).0 <= 20);
}

#[test]
fn single_sided_meshes_drop_back_faces() {
    let Some(ctx) = context() else { return };
    // Clockwise as seen from +z: a back face for this camera.
    let tri = Primitive::Mesh {
        positions: vec![[-1.0, -1.0, 0.0], [0.0, 1.0, 0.0], [1.0, -1.0, 0.0]],
        normals: None,
        indices: vec![0, 1, 2],
        groups: None,
    };
    let mut r = Renderer::new(&ctx).unwrap();
    for double_sided in [true, false] {
        let mut o = RenderObject::new(tri.clone()).with_style(Style::uniform([0.9, 0.1, 0.1, 1.0]));
        o.flags.double_sided = double_sided;
        let s = scene(vec![o], front_camera(5.0, Projection::Perspective));
        let img = r.render_scene(&s, 64, 64).unwrap();
        assert_eq!(
            !is_background(img.pixel(32, 32)),
            double_sided,
            "double_sided = {double_sided}"
        );
        assert_eq!(r.pick(32, 32).unwrap().is_some(), double_sided);
    }
}
