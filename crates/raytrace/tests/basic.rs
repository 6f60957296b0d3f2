//! Intersections against analytic answers, BVH against brute force, instancing,
//! determinism, transparency, accumulation and streamed PNG output.

use ferromol_data::scene::*;
use ferromol_raytrace::geom::{cylinder_hit, sphere_t, triangle_hit, Cyl, LocalRay};
use ferromol_raytrace::vec3::{v3, V3};
use ferromol_raytrace::*;

fn rng(seed: u64) -> impl FnMut() -> f32 {
    let mut s = seed | 1;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    }
}

fn ray(o: [f32; 3], d: [f32; 3]) -> LocalRay {
    LocalRay {
        o: V3::from(o),
        d: V3::from(d).normalize(),
    }
}

#[test]
fn sphere_nearest_root_only() {
    let r = ray([0.0, 0.0, 10.0], [0.0, 0.0, -1.0]);
    let t = sphere_t(&r, v3(0.0, 0.0, 0.0), 2.0, 0.0, 100.0).unwrap();
    assert!((t - 8.0).abs() < 1e-5);
    // From inside, the impostor shows nothing.
    let inside = ray([0.0, 0.0, 0.5], [0.0, 0.0, -1.0]);
    assert!(sphere_t(&inside, v3(0.0, 0.0, 0.0), 2.0, 0.0, 100.0).is_none());
    // A grazing miss.
    let miss = ray([2.01, 0.0, 10.0], [0.0, 0.0, -1.0]);
    assert!(sphere_t(&miss, v3(0.0, 0.0, 0.0), 2.0, 0.0, 100.0).is_none());
}

#[test]
fn cylinder_caps_and_halves() {
    let c = Cyl {
        a: [0.0, 0.0, 0.0],
        b: [4.0, 0.0, 0.0],
        r: 1.0,
        groups: [7, 9],
    };
    // Side hits: left half → start group, right half → end group.
    let r = ray([1.0, 0.0, 10.0], [0.0, 0.0, -1.0]);
    let (t, n, side) = cylinder_hit(&r, &c, CylinderCaps::Flat, 0.0, 100.0).unwrap();
    assert!((t - 9.0).abs() < 1e-4 && (n.z - 1.0).abs() < 1e-4 && side == 0);
    let r = ray([3.0, 0.5, 10.0], [0.0, 0.0, -1.0]);
    assert_eq!(
        cylinder_hit(&r, &c, CylinderCaps::Flat, 0.0, 100.0)
            .unwrap()
            .2,
        1
    );
    // End-on along the axis: flat cap at x = 4, hemisphere tip at x = 5, open tube: nothing.
    let r = ray([10.0, 0.2, 0.0], [-1.0, 0.0, 0.0]);
    let (t, n, side) = cylinder_hit(&r, &c, CylinderCaps::Flat, 0.0, 100.0).unwrap();
    assert!((t - 6.0).abs() < 1e-4 && (n.x - 1.0).abs() < 1e-5 && side == 1);
    let (t, _, side) = cylinder_hit(&r, &c, CylinderCaps::Round, 0.0, 100.0).unwrap();
    assert!((t - (10.0 - 4.0 - (1.0f32 - 0.04).sqrt())).abs() < 1e-4 && side == 1);
    let axis = ray([10.0, 0.0, 0.0], [-1.0, 0.0, 0.0]);
    assert!(cylinder_hit(&axis, &c, CylinderCaps::None, 0.0, 100.0).is_none());
    // Through an open end at a slant the inner (back) wall is seen.
    let slant = ray([6.0, 0.0, 0.0], [-1.0, 0.0, 0.3]);
    let (t, _, _) = cylinder_hit(&slant, &c, CylinderCaps::None, 0.0, 100.0).unwrap();
    let p = slant.o + slant.d * t;
    assert!((p.z - 1.0).abs() < 1e-4 && p.x < 4.0);
}

#[test]
fn triangles_are_watertight_on_shared_edges() {
    // A 10×10 grid of quads split into triangles, rays aimed exactly at the edges.
    let n = 10;
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            positions.push([i as f32 * 0.1, j as f32 * 0.1, 0.0]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            indices.extend([a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
        }
    }
    let scene = Scene {
        objects: vec![RenderObject::new(Primitive::Mesh {
            positions,
            normals: None,
            indices: indices.iter().map(|&i| i as u32).collect(),
            groups: None,
        })],
        ..Scene::default()
    };
    let tr = Tracer::new(&scene);
    let mut misses = 0;
    for k in 0..=200 {
        let s = 0.05 + 0.9 * k as f32 / 200.0;
        for (x, y) in [(s, s), (s, 0.5), (0.5, s), (0.3, s), (s, 0.7)] {
            if tr
                .intersect(v3(x, y, 1.0), v3(0.0, 0.0, -1.0), 0.0, 10.0, false)
                .is_none()
            {
                misses += 1;
            }
        }
    }
    assert_eq!(misses, 0);
    let r = ray([0.3, 0.3, 5.0], [0.0, 0.0, -1.0]);
    let (t, _, _) = triangle_hit(
        &r,
        v3(0.0, 0.0, 0.0),
        v3(1.0, 0.0, 0.0),
        v3(0.0, 1.0, 0.0),
        0.0,
        100.0,
    )
    .unwrap();
    assert!((t - 5.0).abs() < 1e-5);
}

#[test]
fn bvh_matches_brute_force() {
    let mut r = rng(7);
    let n = 20_000;
    let centers: Vec<[f32; 3]> = (0..n)
        .map(|_| [r() * 50.0, r() * 50.0, r() * 50.0])
        .collect();
    let radii: Vec<f32> = (0..n).map(|_| 0.2 + r() * 0.8).collect();
    let scene = Scene {
        objects: vec![RenderObject::new(Primitive::Spheres {
            centers: centers.clone(),
            radii: radii.clone(),
            groups: None,
        })],
        ..Scene::default()
    };
    let tr = Tracer::new(&scene);
    for _ in 0..500 {
        let o = v3(r() * 50.0, r() * 50.0, -10.0);
        let d = v3(r() - 0.5, r() - 0.5, 1.0).normalize();
        let lr = LocalRay { o, d };
        let mut best = (f32::INFINITY, u32::MAX);
        for (i, c) in centers.iter().enumerate() {
            if let Some(t) = sphere_t(&lr, V3::from(*c), radii[i], 0.0, best.0) {
                best = (t, i as u32);
            }
        }
        let got = tr.intersect(o, d, 0.0, f32::INFINITY, false);
        match got {
            None => assert!(best.0.is_infinite()),
            Some(h) => {
                assert_eq!(h.group, best.1);
                assert!((h.t - best.0).abs() < 1e-3);
            }
        }
        assert_eq!(tr.occluded(o, d, 0.0, f32::INFINITY), best.0.is_finite());
    }
}

#[test]
fn instances_transform_rays_and_report_indices() {
    let mut obj = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.0, 0.0, 0.0]],
        radii: vec![1.0],
        groups: Some(vec![42]),
    });
    obj.instances = vec![
        math::translation([-5.0, 0.0, 0.0]),
        math::mul(
            &math::translation([5.0, 0.0, 0.0]),
            &math::uniform_scale(2.0),
        ),
    ];
    let scene = Scene {
        objects: vec![obj],
        ..Scene::default()
    };
    let tr = Tracer::new(&scene);
    let h = tr
        .intersect(v3(5.0, 0.0, 10.0), v3(0.0, 0.0, -1.0), 0.0, 100.0, false)
        .unwrap();
    assert_eq!((h.instance, h.group), (1, 42));
    assert!((h.t - 8.0).abs() < 1e-4, "{}", h.t);
    assert!((h.normal.z - 1.0).abs() < 1e-4);
    let h = tr
        .intersect(v3(-5.0, 0.5, 10.0), v3(0.0, 0.0, -1.0), 0.0, 100.0, false)
        .unwrap();
    assert_eq!(h.instance, 0);
    assert!(tr
        .intersect(v3(0.0, 0.0, 10.0), v3(0.0, 0.0, -1.0), 0.0, 100.0, false)
        .is_none());
}

fn small_scene() -> Scene {
    let mut r = rng(3);
    let centers: Vec<[f32; 3]> = (0..300)
        .map(|_| [r() * 10.0, r() * 10.0, r() * 10.0])
        .collect();
    let mut scene = Scene {
        objects: vec![
            RenderObject::new(Primitive::Spheres {
                centers,
                radii: vec![0.9],
                groups: None,
            })
            .with_style(Style {
                color: ColorSource::PerGroup(vec![[0.9, 0.3, 0.2, 1.0], [0.2, 0.5, 0.9, 1.0]]),
                ..Style::default()
            }),
            RenderObject::new(Primitive::Cylinders {
                starts: vec![[0.0, 0.0, 0.0]],
                ends: vec![[10.0, 10.0, 10.0]],
                radii: vec![0.5],
                caps: CylinderCaps::Round,
                groups: None,
            }),
        ],
        ..Scene::default()
    };
    scene.fit_camera(4.0 / 3.0);
    scene
}

#[test]
fn deterministic_across_tilings_and_seeds_matter() {
    let scene = small_scene();
    let tr = Tracer::new(&scene);
    let opts = RenderOptions {
        mode: Mode::AmbientOcclusion {
            samples: 4,
            distance: 0.0,
        },
        shadows: Shadows::Soft {
            angle_deg: 5.0,
            samples: 2,
        },
        samples_per_pixel: 2,
        seed: 11,
        tile_size: 64,
    };
    let a = tr.render(160, 120, &opts, None);
    let b = tr.render(
        160,
        120,
        &RenderOptions {
            tile_size: 17,
            ..opts
        },
        None,
    );
    assert_eq!(a, b);
    let c = tr.render(160, 120, &RenderOptions { seed: 12, ..opts }, None);
    assert_ne!(a, c);
    let fg = a
        .pixels
        .chunks(4)
        .filter(|p| p[..3] != [255, 255, 255])
        .count();
    assert!(fg > 160 * 120 / 10, "foreground {fg}");
}

#[test]
fn transparency_blends_front_to_back() {
    let sphere = |z: f32, c: [f32; 4], alpha: f32| {
        let mut o = RenderObject::new(Primitive::Spheres {
            centers: vec![[0.0, 0.0, z]],
            radii: vec![1.0],
            groups: None,
        })
        .with_style(Style {
            alpha,
            emissive: 1.0,
            ..Style::uniform(c)
        });
        o.flags.unlit = true;
        o
    };
    let mut scene = Scene {
        objects: vec![
            sphere(0.0, [1.0, 0.0, 0.0, 1.0], 1.0),
            sphere(3.0, [0.0, 0.0, 1.0, 1.0], 0.5),
        ],
        camera: Camera::look_at([0.0, 0.0, 10.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ..Scene::default()
    };
    scene.camera.far = 100.0;
    let tr = Tracer::new(&scene);
    let img = tr.render(33, 33, &RenderOptions::default(), None);
    let p = img.pixel(16, 16);
    assert!(
        (p[0] as i32 - 128).abs() <= 1 && p[1] == 0 && (p[2] as i32 - 128).abs() <= 1,
        "{p:?}"
    );
    // Picking sees the transparent sphere; the depth buffer only the opaque one.
    let hit = tr.pick(16, 16, 33, 33).unwrap();
    assert_eq!(hit.object, 1);
    let depth = tr.render_depth(33, 33)[16 * 33 + 16];
    assert!(depth > hit.depth && depth < 1.0);
}

#[test]
fn accumulator_converges_and_path_tracer_lights() {
    let scene = small_scene();
    let tr = Tracer::new(&scene);
    let opts = RenderOptions {
        mode: Mode::PathTrace {
            samples_per_pass: 1,
            max_bounces: 3,
        },
        ..RenderOptions::default()
    };
    let mut acc = Accumulator::new(80, 60);
    acc.add_pass(&tr, &opts);
    let one = acc.image();
    for _ in 0..7 {
        acc.add_pass(&tr, &opts);
    }
    let eight = acc.image();
    assert_eq!(acc.passes(), 8);
    assert_ne!(one, eight);
    let mean =
        |im: &Image| im.pixels.iter().map(|&v| v as f64).sum::<f64>() / im.pixels.len() as f64;
    assert!((mean(&one) - mean(&eight)).abs() < 10.0);
    let lit = eight
        .pixels
        .chunks(4)
        .filter(|p| p[..3] != [255, 255, 255] && p[0] > 20)
        .count();
    assert!(lit > 200, "lit {lit}");
}

#[test]
fn png_streams_with_project_chunk() {
    let scene = small_scene();
    let tr = Tracer::new(&scene);
    let dir = std::env::temp_dir().join(format!("ferromol-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.png");
    let opts = RenderOptions::default();
    render_to_png(&tr, 130, 70, &opts, &path, Some("graph = 1"), None).unwrap();
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let text = reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .find(|t| t.keyword == PROJECT_KEYWORD)
        .map(|t| t.text.clone());
    assert_eq!(text.as_deref(), Some("graph = 1"));
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    assert_eq!(buf, tr.render(130, 70, &opts, None).pixels);
    // The scene-level convenience writes the same file.
    let again = dir.join("u.png");
    render_scene_to_png(&scene, 130, 70, &opts, &again, Some("graph = 1")).unwrap();
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&again).unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn large_png_streams_in_bands() {
    // 32 bands of 64 rows, an odd width, and a progress callback that sees every tile.
    let mut scene = Scene {
        objects: vec![RenderObject::new(Primitive::Spheres {
            centers: vec![[0.0, 0.0, 0.0], [1.5, 0.5, 0.0]],
            radii: vec![1.0],
            groups: None,
        })],
        ..Scene::default()
    };
    scene.fit_camera(1.0);
    let tr = Tracer::new(&scene);
    let dir = std::env::temp_dir().join(format!("ferromol-rt-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.png");
    let (w, h) = (2047u32, 2048u32);
    let tiles = std::sync::atomic::AtomicUsize::new(0);
    let cb = |_: usize, total: usize| {
        assert_eq!(total, 32 * 32);
        tiles.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    render_to_png(&tr, w, h, &RenderOptions::default(), &path, None, Some(&cb)).unwrap();
    assert_eq!(tiles.into_inner(), 32 * 32);
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (w, h));
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    // The centre pixel shows the sphere; a corner shows the background.
    let px = |x: usize, y: usize| &buf[(y * w as usize + x) * 4..][..4];
    assert_ne!(px(w as usize / 2, h as usize / 2), [255, 255, 255, 255]);
    assert_eq!(px(0, 0), [255, 255, 255, 255]);
    std::fs::remove_dir_all(&dir).ok();
}
