//! Impostor depth correctness against an analytic CPU ray caster, and projected disc sizes.

mod common;

use common::raycast::{expected, Shape};
use common::*;
use ferromol_data::scene::*;
use ferromol_render::{PostSettings, Renderer};

const RED: [f32; 4] = [0.9, 0.1, 0.1, 1.0];
const GREEN: [f32; 4] = [0.1, 0.8, 0.1, 1.0];
const BLUE: [f32; 4] = [0.1, 0.2, 0.9, 1.0];

/// Compares every confidently judged pixel with the analytic answer; `colors[i]` is the
/// dominant channel of shape `i`. Returns the pixels judged per shape where another shape
/// was also hit (the contested pixels that prove the depth test).
fn compare(scene: &Scene, shapes: &[Shape], colors: &[usize], w: u32, h: u32) -> Vec<usize> {
    let ctx = match context() {
        Some(c) => c,
        None => return vec![usize::MAX; shapes.len()],
    };
    let mut r = Renderer::new(&ctx).unwrap();
    // Geometry against the analytic answer: the raw colour pass, no screen-space effects.
    r.set_post(PostSettings::off());
    let img = r.render_scene(scene, w, h).unwrap();
    let cam = &scene.camera;
    let px_world = 2.0 * cam.half_height_at_target() as f64 / h as f64;
    let mut wrong = Vec::new();
    let mut contested = vec![0; shapes.len()];
    for y in 0..h {
        for x in 0..w {
            let (want, margin) = expected(cam, w, h, x, y, shapes);
            if margin < 1.5 * px_world {
                continue;
            }
            let p = img.pixel(x, y);
            let ok = match want {
                None => is_background(p),
                Some(i) => !is_background(p) && dominant(p) == colors[i],
            };
            if !ok {
                wrong.push((x, y, want, p));
            }
            if let Some(i) = want {
                let (o, d) = raycast::pixel_ray(cam, w, h, x, y);
                let others = shapes
                    .iter()
                    .enumerate()
                    .filter(|(j, s)| *j != i && raycast::hit(o, d, s).is_some())
                    .count();
                if others > 0 {
                    contested[i] += 1;
                }
            }
        }
    }
    if !wrong.is_empty() {
        let out = output_dir().join("depth.actual.png");
        ferromol_render::write_png(&out, &img, None).unwrap();
        panic!(
            "{} pixels disagree with the analytic ray cast, first: {:?} (image in {})",
            wrong.len(),
            &wrong[..wrong.len().min(10)],
            out.display()
        );
    }
    contested
}

fn intersecting_spheres(projection: Projection) {
    let a = RenderObject::new(Primitive::Spheres {
        centers: vec![[-0.5, 0.0, 0.0]],
        radii: vec![1.0],
        groups: None,
    })
    .with_style(Style::uniform(RED));
    let b = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.6, 0.1, 0.3]],
        radii: vec![0.9],
        groups: None,
    })
    .with_style(Style::uniform(GREEN));
    let mut cam = Camera::look_at([0.3, 4.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    cam.projection = projection;
    let s = scene(vec![a, b], cam);
    let shapes = [
        Shape::Sphere([-0.5, 0.0, 0.0], 1.0),
        Shape::Sphere([0.6, 0.1, 0.3], 0.9),
    ];
    let contested = compare(&s, &shapes, &[0, 1], 240, 180);
    // Pixels on both sides of the intersection circle's projection were judged.
    assert!(
        contested.iter().all(|&c| c > 100),
        "too few contested pixels: {contested:?}"
    );
}

#[test]
fn intersecting_spheres_meet_on_true_circle_perspective() {
    intersecting_spheres(Projection::Perspective);
}

#[test]
fn intersecting_spheres_meet_on_true_circle_orthographic() {
    intersecting_spheres(Projection::Orthographic);
}

fn pierced_sphere(projection: Projection) {
    let ball = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.0; 3]],
        radii: vec![1.0],
        groups: None,
    })
    .with_style(Style::uniform(BLUE));
    let stick = RenderObject::new(Primitive::Cylinders {
        starts: vec![[-2.5, 0.0, 0.0]],
        ends: vec![[2.5, 0.0, 0.0]],
        radii: vec![0.35],
        caps: CylinderCaps::Flat,
        groups: None,
    })
    .with_style(Style::uniform(RED));
    let mut cam = Camera::look_at([1.5, 2.0, 6.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    cam.projection = projection;
    let s = scene(vec![ball, stick], cam);
    let shapes = [
        Shape::Sphere([0.0; 3], 1.0),
        Shape::Cylinder([-2.5, 0.0, 0.0], [2.5, 0.0, 0.0], 0.35),
    ];
    let contested = compare(&s, &shapes, &[2, 0], 240, 180);
    // The cylinder is hidden inside the sphere: the sphere wins where both are hit.
    assert!(contested[0] > 100, "contested pixels {contested:?}");
    // ...and it shows on both sides of the sphere.
    let cam = &s.camera;
    let (mut left, mut right) = (0, 0);
    for y in 0..180 {
        for x in 0..240 {
            if let (Some(1), m) = expected(cam, 240, 180, x, y, &shapes) {
                let (o, d) = raycast::pixel_ray(cam, 240, 180, x, y);
                let t = raycast::hit(o, d, &shapes[1]).unwrap();
                let wx = o[0] + t * d[0];
                if m > 0.05 && wx < -1.0 {
                    left += 1;
                } else if m > 0.05 && wx > 1.0 {
                    right += 1;
                }
            }
        }
    }
    assert!(
        left > 100 && right > 100,
        "cylinder pixels left {left}, right {right}"
    );
}

#[test]
fn sphere_pierced_by_cylinder_perspective() {
    pierced_sphere(Projection::Perspective);
}

#[test]
fn sphere_pierced_by_cylinder_orthographic() {
    pierced_sphere(Projection::Orthographic);
}

#[test]
fn wide_angle_spheres_near_the_edges_are_not_clipped() {
    // A 100° field of view stretches off-axis silhouettes into ellipses much wider than r.
    let centers = vec![
        [-3.2, 2.0, 0.0],
        [3.4, -2.2, -1.0],
        [0.0, 0.0, 0.0],
        [3.0, 2.3, 1.0],
    ];
    let radii = vec![0.9, 1.1, 0.7, 0.8];
    let o = RenderObject::new(Primitive::Spheres {
        centers: centers.clone(),
        radii: radii.clone(),
        groups: None,
    })
    .with_style(Style::uniform(GREEN));
    let mut cam = Camera::look_at([0.0, 0.0, 4.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    cam.fov_y_deg = 100.0;
    let s = scene(vec![o], cam);
    let shapes: Vec<Shape> = centers
        .iter()
        .zip(&radii)
        .map(|(c, r)| Shape::Sphere(*c, *r))
        .collect();
    compare(&s, &shapes, &[1, 1, 1, 1], 240, 180);
}

/// Radius in pixels of the disc: from the centre row's extent and from the area.
fn disc_radius(projection: Projection) -> Option<(f64, f64, f64)> {
    let ctx = context()?;
    let (w, h) = (320u32, 240u32);
    let mut cam = front_camera(10.0, projection);
    cam.fov_y_deg = 30.0;
    let s = scene(vec![spheres(vec![[0.0; 3]], 1.5, RED)], cam.clone());
    let mut r = Renderer::new(&ctx).unwrap();
    // Geometry against the analytic answer: the raw colour pass, no screen-space effects.
    r.set_post(PostSettings::off());
    let img = r.render_scene(&s, w, h).unwrap();
    let half_fov = (cam.fov_y_deg as f64 / 2.0).to_radians();
    let expect = match projection {
        // Silhouette cone half-angle asin(r/d), on the image plane at focal length f.
        Projection::Perspective => (h as f64 / 2.0) * (1.5f64 / 10.0).asin().tan() / half_fov.tan(),
        Projection::Orthographic => (h as f64 / 2.0) * 1.5 / (10.0 * half_fov.tan()),
    };
    let row = h / 2;
    let cols: Vec<u32> = (0..w)
        .filter(|&x| !is_background(img.pixel(x, row)))
        .collect();
    let extent = (cols.last().unwrap() - cols.first().unwrap() + 1) as f64 / 2.0;
    let area = img
        .pixels
        .chunks(4)
        .filter(|p| !is_background([p[0], p[1], p[2], p[3]]))
        .count() as f64;
    Some((expect, extent, (area / std::f64::consts::PI).sqrt()))
}

#[test]
fn perspective_disc_has_analytic_radius() {
    if let Some((expect, extent, area)) = disc_radius(Projection::Perspective) {
        assert!(
            (extent - expect).abs() <= 1.5,
            "row extent radius {extent} vs {expect}"
        );
        assert!(
            (area - expect).abs() <= 1.5,
            "area radius {area} vs {expect}"
        );
    }
}

#[test]
fn orthographic_disc_has_analytic_radius() {
    if let Some((expect, extent, area)) = disc_radius(Projection::Orthographic) {
        assert!(
            (extent - expect).abs() <= 1.5,
            "row extent radius {extent} vs {expect}"
        );
        assert!(
            (area - expect).abs() <= 1.5,
            "area radius {area} vs {expect}"
        );
    }
}

#[test]
fn sphere_cut_by_an_oblique_mesh_plane() {
    // A tilted square through the sphere: the sphere shows only on the plane's near side.
    let quad = [
        [-3.0, -2.0, -3.0],
        [3.0, -2.0, 3.0],
        [3.0, 2.0, 3.0],
        [-3.0, 2.0, -3.0],
    ];
    let plane = RenderObject::new(Primitive::Mesh {
        positions: quad.to_vec(),
        normals: None,
        indices: vec![0, 1, 2, 0, 2, 3],
        groups: None,
    })
    .with_style(Style::uniform(GREEN));
    let ball = spheres(vec![[0.0, 0.0, 0.2]], 1.0, RED);
    for projection in [Projection::Perspective, Projection::Orthographic] {
        let mut cam = Camera::look_at([0.5, 1.0, 7.0], [0.0; 3], [0.0, 1.0, 0.0]);
        cam.projection = projection;
        let s = scene(vec![plane.clone(), ball.clone()], cam);
        let shapes = [
            Shape::Triangle([quad[0], quad[1], quad[2]]),
            Shape::Triangle([quad[0], quad[2], quad[3]]),
            Shape::Sphere([0.0, 0.0, 0.2], 1.0),
        ];
        let contested = compare(&s, &shapes, &[1, 1, 0], 240, 180);
        assert!(
            contested[2] > 100 && contested[0] + contested[1] > 100,
            "{contested:?}"
        );
    }
}
