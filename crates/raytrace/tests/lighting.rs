//! Shadows, ambient occlusion and the path tracer on a sphere above a ground plane, judged
//! at pixels whose expected lighting is known from the geometry.

use ferromol_data::scene::*;
use ferromol_raytrace::*;

const W: u32 = 200;
const H: u32 = 200;

/// A 20 × 20 ground quad at y = 0, a unit sphere at height `y`, the camera looking down.
fn scene(y: f32, lights: Lights, background: [f32; 4]) -> Scene {
    let ground = RenderObject::new(Primitive::Mesh {
        positions: vec![
            [-10.0, 0.0, -10.0],
            [10.0, 0.0, -10.0],
            [10.0, 0.0, 10.0],
            [-10.0, 0.0, 10.0],
        ],
        normals: None,
        indices: vec![0, 1, 2, 0, 2, 3],
        groups: None,
    })
    .with_style(Style::uniform([0.8, 0.8, 0.8, 1.0]));
    let ball = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.0, y, 0.0]],
        radii: vec![1.0],
        groups: None,
    })
    .with_style(Style::uniform([0.9, 0.3, 0.2, 1.0]));
    let mut camera = Camera::look_at([0.0, 12.0, 0.0], [0.0; 3], [0.0, 0.0, -1.0]);
    camera.near = 1.0;
    camera.far = 50.0;
    Scene {
        objects: vec![ground, ball],
        camera,
        lights,
        background,
        fog: None,
        backdrop: None,
    }
}

/// Mean brightness of the 3 × 3 pixels around the image of world point `p`.
fn brightness(tr: &Tracer, img: &Image, p: [f32; 3]) -> f32 {
    let cam = tr.camera_rays(W, H);
    let c = math::transform_vec4(&cam.view_proj, [p[0], p[1], p[2], 1.0]);
    let x = ((c[0] / c[3] * 0.5 + 0.5) * W as f32) as u32;
    let y = ((0.5 - c[1] / c[3] * 0.5) * H as f32) as u32;
    assert!(
        (1..W - 1).contains(&x) && (1..H - 1).contains(&y),
        "{p:?} -> {c:?}"
    );
    let mut s = 0.0;
    for dy in 0..3 {
        for dx in 0..3 {
            let px = img.pixel(x + dx - 1, y + dy - 1);
            s += (px[0] as f32 + px[1] as f32 + px[2] as f32) / 3.0;
        }
    }
    s / 9.0
}

fn tilted_light() -> Lights {
    // View space: x right = world x, -z forward = world -y; this light travels +x and down.
    Lights {
        ambient: 0.3,
        directional: vec![DirectionalLight {
            direction: [1.0, 0.0, -1.0],
            color: [1.0; 3],
            intensity: 0.7,
        }],
    }
}

#[test]
fn hard_and_soft_shadows_darken_only_the_shadowed_ground() {
    let s = scene(2.0, tilted_light(), [1.0; 4]);
    let tr = Tracer::new(&s);
    let render = |shadows| {
        tr.render(
            W,
            H,
            &RenderOptions {
                shadows,
                ..RenderOptions::default()
            },
            None,
        )
    };
    let off = render(Shadows::Off);
    let hard = render(Shadows::Hard);
    let soft = render(Shadows::Soft {
        angle_deg: 8.0,
        samples: 16,
    });
    let (shadow, lit) = ([2.0, 0.0, 0.0], [-3.0, 0.0, 2.0]);
    let (b_off, b_hard, b_soft) = (
        brightness(&tr, &off, shadow),
        brightness(&tr, &hard, shadow),
        brightness(&tr, &soft, shadow),
    );
    assert!(
        b_hard < 0.6 * b_off,
        "shadow {b_hard} vs unshadowed {b_off}"
    );
    assert!(
        (b_soft - b_hard).abs() < 0.1 * b_off,
        "umbra soft {b_soft} hard {b_hard}"
    );
    assert_eq!(brightness(&tr, &off, lit), brightness(&tr, &hard, lit));
    // The soft shadow has a penumbra: some pixels strictly between shadow and light.
    let between = off
        .pixels
        .chunks(4)
        .zip(hard.pixels.chunks(4).zip(soft.pixels.chunks(4)))
        .filter(|(o, (h, s))| (h[0] as i32) + 8 < s[0] as i32 && (s[0] as i32) + 8 < o[0] as i32)
        .count();
    assert!(between > 20, "penumbra pixels: {between}");
}

#[test]
fn ambient_occlusion_darkens_the_ground_near_the_ball() {
    let lights = Lights {
        ambient: 1.0,
        directional: Vec::new(),
    };
    let s = scene(1.0, lights, [1.0; 4]);
    let tr = Tracer::new(&s);
    let ao = tr.render(
        W,
        H,
        &RenderOptions {
            mode: Mode::AmbientOcclusion {
                samples: 64,
                distance: 3.0,
            },
            ..RenderOptions::default()
        },
        None,
    );
    let shaded = tr.render(W, H, &RenderOptions::default(), None);
    let (near, far) = ([1.15, 0.0, 0.0], [-3.5, 0.0, 3.5]);
    assert_eq!(
        brightness(&tr, &shaded, near),
        brightness(&tr, &shaded, far)
    );
    let (bn, bf) = (brightness(&tr, &ao, near), brightness(&tr, &ao, far));
    assert!(bn < 0.8 * bf, "near {bn} far {bf}");
    assert!((bf - brightness(&tr, &shaded, far)).abs() < 2.0);
}

#[test]
fn path_tracer_lights_the_ground_from_an_emissive_ball() {
    let lights = Lights {
        ambient: 0.0,
        directional: Vec::new(),
    };
    let mut s = scene(1.5, lights, [0.0, 0.0, 0.0, 1.0]);
    s.objects[1].style = Style {
        emissive: 1.0,
        ..Style::uniform([1.0, 1.0, 1.0, 1.0])
    };
    let tr = Tracer::new(&s);
    let opts = RenderOptions {
        mode: Mode::PathTrace {
            samples_per_pass: 8,
            max_bounces: 2,
        },
        ..RenderOptions::default()
    };
    let mut acc = Accumulator::new(W, H);
    for _ in 0..4 {
        acc.add_pass(&tr, &opts);
    }
    let img = acc.image();
    let (near, far) = (
        brightness(&tr, &img, [1.6, 0.0, 0.0]),
        brightness(&tr, &img, [-4.0, 0.0, 4.0]),
    );
    assert!(near > 20.0 && near > 4.0 * far, "near {near} far {far}");
    // The ball itself shows its emission.
    assert!(brightness(&tr, &img, [0.0, 2.5, 0.0]) > 240.0);
}
