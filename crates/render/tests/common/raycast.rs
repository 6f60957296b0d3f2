//! A tiny CPU ray caster giving the analytic answer the GPU impostors must match.
#![allow(dead_code)]

use ferromol_data::scene::{math, Camera};

/// An analytic shape with an id (which colour it should show).
pub enum Shape {
    /// Sphere: centre, radius.
    Sphere([f32; 3], f32),
    /// Flat-capped cylinder: start, end, radius.
    Cylinder([f32; 3], [f32; 3], f32),
    /// Triangle: three corners.
    Triangle([[f32; 3]; 3]),
}

/// The world-space ray through the centre of pixel `(px, py)`.
pub fn pixel_ray(cam: &Camera, w: u32, h: u32, px: u32, py: u32) -> ([f64; 3], [f64; 3]) {
    let vp = math::mul(
        &cam.projection_matrix(w as f32 / h as f32),
        &cam.view_matrix(),
    );
    let inv = math::invert(&vp).unwrap();
    let nx = (px as f32 + 0.5) / w as f32 * 2.0 - 1.0;
    let ny = 1.0 - (py as f32 + 0.5) / h as f32 * 2.0;
    let a = math::transform_vec4(&inv, [nx, ny, 0.0, 1.0]);
    let b = math::transform_vec4(&inv, [nx, ny, 1.0, 1.0]);
    let a = [a[0] / a[3], a[1] / a[3], a[2] / a[3]].map(|v| v as f64);
    let b = [b[0] / b[3], b[1] / b[3], b[2] / b[3]].map(|v| v as f64);
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    (a, [d[0] / l, d[1] / l, d[2] / l])
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn f(a: [f32; 3]) -> [f64; 3] {
    a.map(|v| v as f64)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// First hit distance of the ray with `shape`, or `None`.
pub fn hit(o: [f64; 3], d: [f64; 3], shape: &Shape) -> Option<f64> {
    match *shape {
        Shape::Sphere(c, r) => {
            let (c, r) = (f(c), r as f64);
            let oc = sub(o, c);
            let b = dot(oc, d);
            let h = b * b - (dot(oc, oc) - r * r);
            let t = -b - h.max(0.0).sqrt();
            (h >= 0.0 && t > 0.0).then_some(t)
        }
        Shape::Cylinder(a, b, r) => {
            let (a, b, r) = (f(a), f(b), r as f64);
            let ba = sub(b, a);
            let baba = dot(ba, ba);
            let oc = sub(o, a);
            let bard = dot(ba, d);
            let baoc = dot(ba, oc);
            let k2 = baba - bard * bard;
            let k1 = baba * dot(oc, d) - baoc * bard;
            let k0 = baba * dot(oc, oc) - baoc * baoc - r * r * baba;
            let h = k1 * k1 - k2 * k0;
            let mut best = f64::INFINITY;
            if h >= 0.0 && k2 > 0.0 {
                let t = (-k1 - h.sqrt()) / k2;
                let y = baoc + t * bard;
                if t > 0.0 && y > 0.0 && y < baba {
                    best = t;
                }
            }
            // Flat caps.
            for (p, t) in cap_hits(o, d, a, b) {
                let q = sub([o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]], p);
                if t > 0.0 && dot(q, q) <= r * r {
                    best = best.min(t);
                }
            }
            best.is_finite().then_some(best)
        }
        Shape::Triangle(v) => triangle_hit(o, d, v).map(|(t, _)| t),
    }
}

/// Möller–Trumbore: distance and the smallest barycentric coordinate (edge closeness).
fn triangle_hit(o: [f64; 3], d: [f64; 3], v: [[f32; 3]; 3]) -> Option<(f64, f64)> {
    let (a, b, c) = (f(v[0]), f(v[1]), f(v[2]));
    let e1 = sub(b, a);
    let e2 = sub(c, a);
    let p = cross(d, e2);
    let det = dot(e1, p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = sub(o, a);
    let u = dot(s, p) / det;
    let q = cross(s, e1);
    let w = dot(d, q) / det;
    let t = dot(e2, q) / det;
    let bary = u.min(w).min(1.0 - u - w);
    (t > 0.0 && bary >= 0.0).then_some((t, bary))
}

/// Ray parameters where the ray crosses the two end planes, with the plane's centre point.
fn cap_hits(o: [f64; 3], d: [f64; 3], a: [f64; 3], b: [f64; 3]) -> Vec<([f64; 3], f64)> {
    let ba = sub(b, a);
    let den = dot(d, ba);
    if den.abs() < 1e-12 {
        return Vec::new();
    }
    [a, b]
        .iter()
        .map(|p| (*p, dot(sub(*p, o), ba) / den))
        .collect()
}

/// How far (world units) the ray passes from the shape's silhouette; small means an edge pixel.
fn silhouette_margin(o: [f64; 3], d: [f64; 3], shape: &Shape) -> f64 {
    match *shape {
        Shape::Sphere(c, r) => {
            let oc = sub(o, f(c));
            let b = dot(oc, d);
            let dist = (dot(oc, oc) - b * b).max(0.0).sqrt();
            (dist - r as f64).abs()
        }
        Shape::Cylinder(a, b, r) => {
            let (a, b) = (f(a), f(b));
            let ba = sub(b, a);
            let n = cross(d, ba);
            let ln = dot(n, n).sqrt();
            let oc = sub(o, a);
            let dist = if ln > 1e-12 {
                dot(oc, n).abs() / ln
            } else {
                0.0
            };
            let mut m = (dist - r as f64).abs();
            // Closest approach along the axis, to keep away from the end outlines.
            let l = dot(ba, ba).sqrt();
            if let Some(t) = hit(o, d, shape) {
                let p = [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]];
                let y = dot(sub(p, a), ba) / l;
                m = m.min(y.abs()).min((l - y).abs());
            }
            // The caps' rims.
            for (p, t) in cap_hits(o, d, a, b) {
                if t > 0.0 {
                    let q = sub([o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]], p);
                    m = m.min((dot(q, q).sqrt() - r as f64).abs());
                }
            }
            m
        }
        Shape::Triangle(v) => {
            // Edge closeness in barycentric units scaled by the triangle size.
            let size = dot(sub(f(v[1]), f(v[0])), sub(f(v[1]), f(v[0]))).sqrt();
            triangle_hit(o, d, v).map_or(f64::INFINITY, |(_, b)| b * size)
        }
    }
}

/// Which shape the pixel shows (`None`: background) and a confidence margin in world units
/// (distance to any silhouette or to a depth tie); edge pixels have a small margin.
pub fn expected(
    cam: &Camera,
    w: u32,
    h: u32,
    px: u32,
    py: u32,
    shapes: &[Shape],
) -> (Option<usize>, f64) {
    let (o, d) = pixel_ray(cam, w, h, px, py);
    let mut hits: Vec<(f64, usize)> = shapes
        .iter()
        .enumerate()
        .filter_map(|(i, s)| hit(o, d, s).map(|t| (t, i)))
        .collect();
    hits.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut margin = shapes
        .iter()
        .map(|s| silhouette_margin(o, d, s))
        .fold(f64::INFINITY, f64::min);
    if hits.len() > 1 {
        margin = margin.min(hits[1].0 - hits[0].0);
    }
    (hits.first().map(|h| h.1), margin)
}
