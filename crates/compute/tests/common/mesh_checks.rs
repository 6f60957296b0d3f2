//! Mesh checks shared by the surface tests: closedness, orientation, self-intersection.
#![allow(dead_code)]

use std::collections::HashMap;

use ferromol_data::Mesh;

/// Asserts every undirected edge is used by exactly two triangles, once in each direction
/// (closed and consistently oriented), no triangle repeats an index and every vertex is used.
pub fn assert_closed(m: &Mesh, what: &str) {
    assert!(m.is_consistent(), "{what}: consistent");
    assert!(!m.triangles.is_empty(), "{what}: has triangles");
    let mut edges: HashMap<(u32, u32), (u32, i32)> = HashMap::with_capacity(m.triangles.len() * 2);
    for t in &m.triangles {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
            "{what}: repeated index {t:?}"
        );
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let e = edges.entry((a.min(b), a.max(b))).or_default();
            e.0 += 1;
            e.1 += if a < b { 1 } else { -1 };
        }
    }
    let open = edges.values().filter(|e| e.0 != 2).count();
    let flipped = edges.values().filter(|e| e.0 == 2 && e.1 != 0).count();
    assert_eq!(
        open,
        0,
        "{what}: {open} of {} edges not shared by two triangles",
        edges.len()
    );
    assert_eq!(
        flipped, 0,
        "{what}: {flipped} edges with inconsistent orientation"
    );
    let mut used = vec![false; m.positions.len()];
    m.triangles
        .iter()
        .flatten()
        .for_each(|&i| used[i as usize] = true);
    assert!(used.iter().all(|&u| u), "{what}: unused vertices");
}

type P = [f64; 3];

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Sign of the volume of tetrahedron (a, b, c, d).
fn orient(a: P, b: P, c: P, d: P) -> f64 {
    let (u, v, w) = (sub(b, a), sub(c, a), sub(d, a));
    u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
        + u[2] * (v[0] * w[1] - v[1] * w[0])
}

/// Whether segment pq properly crosses triangle abc (strictly: touching does not count).
fn segment_crosses(p: P, q: P, [a, b, c]: [P; 3]) -> bool {
    let (sp, sq) = (orient(a, b, c, p), orient(a, b, c, q));
    if !(sp > 0.0 && sq < 0.0 || sp < 0.0 && sq > 0.0) {
        return false;
    }
    let (s1, s2, s3) = (orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a));
    s1 > 0.0 && s2 > 0.0 && s3 > 0.0 || s1 < 0.0 && s2 < 0.0 && s3 < 0.0
}

/// Whether two triangles cross: an edge of one passes through the other.
fn triangles_cross(t: [P; 3], u: [P; 3]) -> bool {
    (0..3).any(|k| segment_crosses(t[k], t[(k + 1) % 3], u))
        || (0..3).any(|k| segment_crosses(u[k], u[(k + 1) % 3], t))
}

/// Pairs of triangles that share no vertex and cross each other, found through a uniform grid
/// of triangle bounding boxes (each pair is tested once, in the cell holding the low corner of
/// the overlap of their boxes).
pub fn self_intersections(m: &Mesh, cell: f64) -> Vec<(usize, usize)> {
    let tri: Vec<[P; 3]> = m
        .triangles
        .iter()
        .map(|t| t.map(|i| m.positions[i as usize].map(f64::from)))
        .collect();
    let bbox = |t: &[P; 3]| -> (P, P) {
        let lo = std::array::from_fn(|k| t[0][k].min(t[1][k]).min(t[2][k]));
        let hi = std::array::from_fn(|k| t[0][k].max(t[1][k]).max(t[2][k]));
        (lo, hi)
    };
    let key = |p: P| p.map(|v| (v / cell).floor() as i64);
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, t) in tri.iter().enumerate() {
        let (lo, hi) = bbox(t);
        let (a, b) = (key(lo), key(hi));
        for x in a[0]..=b[0] {
            for y in a[1]..=b[1] {
                for z in a[2]..=b[2] {
                    cells.entry([x, y, z]).or_default().push(i);
                }
            }
        }
    }
    let mut found = Vec::new();
    for (c, list) in &cells {
        for (n, &i) in list.iter().enumerate() {
            let (li, hi_) = bbox(&tri[i]);
            for &j in &list[n + 1..] {
                let (lj, hj) = bbox(&tri[j]);
                if (0..3).any(|k| li[k] > hj[k] || lj[k] > hi_[k]) {
                    continue;
                }
                let low: P = std::array::from_fn(|k| li[k].max(lj[k]));
                if key(low) != *c {
                    continue;
                }
                let (ti, tj) = (m.triangles[i], m.triangles[j]);
                if ti.iter().any(|v| tj.contains(v)) {
                    continue;
                }
                if triangles_cross(tri[i], tri[j]) {
                    found.push((i.min(j), i.max(j)));
                }
            }
        }
    }
    found.sort_unstable();
    found
}
