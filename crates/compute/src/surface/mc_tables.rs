//! Marching-cubes case tables, derived from the cube's geometry instead of typed in.
//!
//! Corner `c` of a cell sits at offset `(c & 1, (c >> 1) & 1, (c >> 2) & 1)`. The twelve edges
//! are numbered by direction: 0–3 run along x (at `(dy, dz)` = id bits), 4–7 along y (at
//! `(dx, dz)`), 8–11 along z (at `(dx, dy)`). A case is the 8-bit mask of corners *inside*
//! (value above the iso level).
//!
//! The triangles of each case come from the classic construction: on each of the six faces
//! the crossing points are joined by segments that keep the inside corners on one side; the
//! segments chain into closed loops on the cube surface, and each loop is fanned into
//! triangles. Faces with two diagonal inside corners (the ambiguous faces) always join the
//! inside corners. Because that decision depends only on the face, two cells sharing a face
//! cut it the same way, so the surface is closed and crack-free.

use std::sync::LazyLock;

/// The two corners joined by each edge, lower corner first.
pub const EDGE_CORNERS: [[u8; 2]; 12] = {
    let mut e = [[0u8; 2]; 12];
    let mut id = 0;
    while id < 4 {
        // x-edges: dy = bit 0, dz = bit 1 of the id.
        let a = ((id & 1) << 1) | ((id >> 1) << 2);
        e[id] = [a as u8, (a | 1) as u8];
        // y-edges: dx = bit 0, dz = bit 1.
        let b = (id & 1) | ((id >> 1) << 2);
        e[4 + id] = [b as u8, (b | 2) as u8];
        // z-edges: dx = bit 0, dy = bit 1.
        e[8 + id] = [id as u8, (id | 4) as u8];
        id += 1;
    }
    e
};

/// Case tables: per case the crossed-edge mask and the triangles as edge-id triples.
pub struct Tables {
    /// Bit `e` set when edge `e` has a crossing in this case.
    pub edge_mask: [u16; 256],
    /// Start of each case's triangle list in `tris` (257 entries).
    pub offsets: [u16; 257],
    /// Triangles (three edge ids each, counter-clockwise seen from outside).
    pub tris: Vec<[u8; 3]>,
}

/// The tables, built once on first use.
pub static TABLES: LazyLock<Tables> = LazyLock::new(build);

fn corner_pos(c: usize) -> [i32; 3] {
    [(c & 1) as i32, ((c >> 1) & 1) as i32, ((c >> 2) & 1) as i32]
}

/// Edge id joining two corners that differ in one bit.
fn edge_of(a: usize, b: usize) -> u8 {
    let (lo, hi) = (a.min(b), a.max(b));
    EDGE_CORNERS
        .iter()
        .position(|e| e[0] as usize == lo && e[1] as usize == hi)
        .expect("corners share an edge") as u8
}

/// The six faces, each as four corners counter-clockwise seen from outside the cube.
fn faces() -> [[usize; 4]; 6] {
    let mut out = [[0usize; 4]; 6];
    let mut f = 0;
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in 0..2 {
            let corner = |du: usize, dv: usize| (side << axis) | (du << u) | (dv << v);
            let mut q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
            // (u, v, axis) is a right-handed cycle, so this order is CCW seen from +axis;
            // the low face is seen from -axis and needs the reverse.
            if side == 0 {
                q.reverse();
            }
            out[f] = q;
            f += 1;
        }
    }
    out
}

fn build() -> Tables {
    let faces = faces();
    let mut edge_mask = [0u16; 256];
    let mut offsets = [0u16; 257];
    let mut tris = Vec::new();
    for case in 0..256usize {
        let inside = |c: usize| case >> c & 1 == 1;
        // next[e] = edge the loop goes to after crossing e (each crossing starts one segment).
        let mut next = [u8::MAX; 12];
        for q in &faces {
            let mut cross = Vec::with_capacity(4);
            for i in 0..4 {
                let (a, b) = (q[i], q[(i + 1) % 4]);
                if inside(a) != inside(b) {
                    // (edge, true when walking from inside to outside)
                    cross.push((edge_of(a, b), inside(a), i));
                }
            }
            match cross.len() {
                2 => {
                    let (from, to) = if cross[0].1 {
                        (cross[0].0, cross[1].0)
                    } else {
                        (cross[1].0, cross[0].0)
                    };
                    next[from as usize] = to;
                }
                4 => {
                    // Join the inside corners: cut off each outside corner, from the crossing
                    // entering it (inside→outside) to the one leaving it.
                    for i in 0..4 {
                        if !inside(q[i]) {
                            let incoming = edge_of(q[(i + 3) % 4], q[i]);
                            let outgoing = edge_of(q[i], q[(i + 1) % 4]);
                            next[incoming as usize] = outgoing;
                        }
                    }
                }
                _ => {}
            }
        }
        let mut mask = 0u16;
        for (e, &[a, b]) in EDGE_CORNERS.iter().enumerate() {
            if inside(a as usize) != inside(b as usize) {
                mask |= 1 << e;
            }
        }
        edge_mask[case] = mask;
        let mut used = 0u16;
        for start in 0..12u8 {
            if mask >> start & 1 == 0 || used >> start & 1 == 1 {
                continue;
            }
            let mut lp = Vec::new();
            let mut e = start;
            while used >> e & 1 == 0 {
                used |= 1 << e;
                lp.push(e);
                e = next[e as usize];
            }
            debug_assert_eq!(e, start, "loop closes");
            // Inside lies left of each face segment seen from outside the cube, so the loop
            // turns counter-clockwise seen from the inside region: reverse it.
            lp.reverse();
            let before = tris.len();
            if !triangulate(&lp, &mut tris) {
                tris.truncate(before);
                for i in 1..lp.len() - 1 {
                    tris.push([lp[0], lp[i], lp[i + 1]]);
                }
            }
        }
        offsets[case + 1] = tris.len() as u16;
    }
    Tables {
        edge_mask,
        offsets,
        tris,
    }
}

/// Whether two edges lie on a common face of the cube.
fn share_face(a: u8, b: u8) -> bool {
    let (pa, pb) = (edge_midpoint(a), edge_midpoint(b));
    (0..3).any(|k| pa[k] == pb[k] && pa[k] != 0.5)
}

/// Triangulates a loop so that no inner diagonal joins two crossings of one face.
///
/// Such a diagonal could also be chosen by the cell across that face, and the edge would then
/// carry four triangles; diagonals between edges without a common face belong to one cell
/// only. Returns false when no such triangulation exists.
fn triangulate(lp: &[u8], out: &mut Vec<[u8; 3]>) -> bool {
    let n = lp.len();
    if n < 3 {
        return n == 0;
    }
    if n == 3 {
        out.push([lp[0], lp[1], lp[2]]);
        return true;
    }
    // The triangle on side (0, 1) has some apex k; both pieces must triangulate.
    for k in 2..n {
        let ok = (k == 2 || !share_face(lp[1], lp[k])) && (k == n - 1 || !share_face(lp[k], lp[0]));
        if !ok {
            continue;
        }
        let mark = out.len();
        out.push([lp[0], lp[1], lp[k]]);
        let right: Vec<u8> = lp[1..=k].to_vec();
        let mut left: Vec<u8> = lp[k..].to_vec();
        left.push(lp[0]);
        let r_ok = right.len() < 3 || triangulate(&right, out);
        let l_ok = r_ok && (left.len() < 3 || triangulate(&left, out));
        if l_ok {
            return true;
        }
        out.truncate(mark);
    }
    false
}

/// Position of an edge's midpoint in cell units (for tests and diagnostics).
pub fn edge_midpoint(e: u8) -> [f32; 3] {
    let [a, b] = EDGE_CORNERS[e as usize];
    let (pa, pb) = (corner_pos(a as usize), corner_pos(b as usize));
    [0, 1, 2].map(|k| (pa[k] + pb[k]) as f32 * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn every_case_is_a_closed_patch_on_the_cube() {
        let t = &*TABLES;
        let mut max_tris = 0;
        for case in 0..256 {
            let tr = &t.tris[t.offsets[case] as usize..t.offsets[case + 1] as usize];
            max_tris = max_tris.max(tr.len());
            let mut used = 0u16;
            // Directed segments: interior ones cancel, the rest lie on faces.
            let mut seg: HashMap<(u8, u8), i32> = HashMap::new();
            for tri in tr {
                for k in 0..3 {
                    used |= 1 << tri[k];
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    *seg.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
                }
            }
            assert_eq!(
                used, t.edge_mask[case],
                "case {case} uses exactly its crossings"
            );
            for (&(a, b), &n) in &seg {
                assert!(n.abs() <= 1, "case {case}: segment {a}-{b} counted {n}");
                if n == 0 {
                    assert!(
                        !share_face(a, b),
                        "case {case}: inner diagonal {a}-{b} on a face"
                    );
                } else {
                    // A boundary segment joins two crossings of one face.
                    let (pa, pb) = (edge_midpoint(a), edge_midpoint(b));
                    let same_face = (0..3).any(|k| pa[k] == pb[k] && pa[k] != 0.5);
                    assert!(
                        same_face,
                        "case {case}: boundary segment {a}-{b} off the faces"
                    );
                }
            }
        }
        assert_eq!(t.offsets[0], 0);
        assert_eq!(t.offsets[1], t.offsets[0]);
        assert!(
            max_tris <= 6,
            "at most six triangles per cell, got {max_tris}"
        );
    }

    #[test]
    fn single_corner_faces_away_from_it() {
        let t = &*TABLES;
        for c in 0..8 {
            for case in [1usize << c, 255 ^ (1 << c)] {
                let tr = &t.tris[t.offsets[case] as usize..t.offsets[case + 1] as usize];
                assert_eq!(tr.len(), 1);
                let [a, b, d] = tr[0].map(edge_midpoint);
                let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let v = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
                let n = [
                    u[1] * v[2] - u[2] * v[1],
                    u[2] * v[0] - u[0] * v[2],
                    u[0] * v[1] - u[1] * v[0],
                ];
                // Outward = towards lower values; for a lone inside corner that is away from it.
                let p = corner_pos(c).map(|x| x as f32);
                let away: f32 = (0..3).map(|k| n[k] * (a[k] - p[k])).sum();
                let expect = if case == 1 << c { 1.0 } else { -1.0 };
                assert!(away * expect > 0.0, "case {case} orientation");
            }
        }
    }
}
