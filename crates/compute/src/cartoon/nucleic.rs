//! Nucleotide bases as blocks: a short stick from the backbone trace to C1' and a flat slab
//! from C1' across the base to its Watson–Crick edge (N1 of purines, N3 of pyrimidines).

use super::profile::Part;
use super::spline::{add, cross, dot, length, normalize, scale, sub, V3};
use super::trace::find_atom;
use super::{CartoonParams, Segment};
use ferromol_data::Structure;

/// Full width of a base slab in the base plane (Å).
pub const BASE_WIDTH: f32 = 1.6;
/// Full thickness of a base slab across the base plane (Å).
pub const BASE_THICKNESS: f32 = 0.5;
/// Sides of the stick from the trace atom to C1'.
const STICK_SIDES: usize = 8;

/// Adds one block per nucleotide of `seg` whose base atoms are present.
pub(crate) fn add_base_blocks(s: &Structure, seg: &Segment, p: &CartoonParams, part: &mut Part) {
    for t in &seg.residues {
        let r = t.residue as usize;
        let pos = |a: u32| s.atoms.position[a as usize];
        let Some(c1) = find_atom(s, r, &["C1'", "C1*"]) else {
            continue;
        };
        // Purines attach through N9 and reach to N1; pyrimidines through N1 to N3.
        let (root, far, side) = if let Some(n9) = find_atom(s, r, &["N9"]) {
            (
                n9,
                find_atom(s, r, &["N1"]),
                find_atom(s, r, &["C5", "C4", "N7"]),
            )
        } else if let Some(n1) = find_atom(s, r, &["N1"]) {
            (
                n1,
                find_atom(s, r, &["N3"]),
                find_atom(s, r, &["C5", "C6", "C4"]),
            )
        } else {
            continue;
        };
        let Some(far) = far else { continue };
        let (from, to) = (pos(c1), pos(far));
        let Some(axis) = normalize(sub(to, from)) else {
            continue;
        };
        // The base plane from the ring atoms; its normal sets the slab's thin direction.
        let plane = [side.map(pos), Some(pos(root))]
            .into_iter()
            .flatten()
            .find_map(|q| normalize(cross(axis, sub(q, from))))
            .unwrap_or_else(|| super::spline::any_perpendicular(axis));
        let across = cross(plane, axis);
        block(part, from, to, across, plane, t.atom);
        stick(part, t.position, from, p.tube_radius * 0.8, t.atom);
        part.base_blocks.push(t.residue);
    }
}

/// A box face: its normal and four corners as (along, across, up) box coordinates.
type Face = (V3, [(f32, f32, f32); 4]);

/// A box from `from` to `to`, `BASE_WIDTH` along `across` and `BASE_THICKNESS` along `up`,
/// with flat faces (four vertices each).
fn block(part: &mut Part, from: V3, to: V3, across: V3, up: V3, group: u32) {
    let along = sub(to, from);
    let Some(dir) = normalize(along) else { return };
    let (w, h) = (0.5 * BASE_WIDTH, 0.5 * BASE_THICKNESS);
    let corner = |a: f32, x: f32, y: f32| {
        add(
            add(from, scale(along, a)),
            add(scale(across, x * w), scale(up, y * h)),
        )
    };
    // (normal, four corners counter-clockwise seen from outside)
    let faces: [Face; 6] = [
        (
            up,
            [(0., -1., 1.), (0., 1., 1.), (1., 1., 1.), (1., -1., 1.)],
        ),
        (
            scale(up, -1.0),
            [(0., -1., -1.), (1., -1., -1.), (1., 1., -1.), (0., 1., -1.)],
        ),
        (
            across,
            [(0., 1., -1.), (1., 1., -1.), (1., 1., 1.), (0., 1., 1.)],
        ),
        (
            scale(across, -1.0),
            [(0., -1., -1.), (0., -1., 1.), (1., -1., 1.), (1., -1., -1.)],
        ),
        (
            dir,
            [(1., -1., -1.), (1., -1., 1.), (1., 1., 1.), (1., 1., -1.)],
        ),
        (
            scale(dir, -1.0),
            [(0., -1., -1.), (0., 1., -1.), (0., 1., 1.), (0., -1., 1.)],
        ),
    ];
    for (n, quad) in faces {
        let pts = quad.map(|(a, x, y)| corner(a, x, y));
        // Keep the winding consistent with the normal whatever the frame's handedness.
        let face = cross(sub(pts[1], pts[0]), sub(pts[2], pts[0]));
        let order = if dot(face, n) >= 0.0 {
            [0, 1, 2, 3]
        } else {
            [0, 3, 2, 1]
        };
        let base = part.positions.len() as u32;
        for k in order {
            part.vertex(pts[k], n, group);
        }
        part.triangles.push([base, base + 1, base + 2]);
        part.triangles.push([base, base + 2, base + 3]);
    }
}

/// An open prism of radius `r` from `a` to `b`.
fn stick(part: &mut Part, a: V3, b: V3, r: f32, group: u32) {
    let Some(dir) = normalize(sub(b, a)) else {
        return;
    };
    if length(sub(b, a)) < 1e-3 {
        return;
    }
    let u = super::spline::any_perpendicular(dir);
    let v = cross(dir, u);
    let base = part.positions.len() as u32;
    for end in [a, b] {
        for k in 0..STICK_SIDES {
            let (sn, cs) = (k as f32 * std::f32::consts::TAU / STICK_SIDES as f32).sin_cos();
            let n = add(scale(u, cs), scale(v, sn));
            part.vertex(add(end, scale(n, r)), n, group);
        }
    }
    let m = STICK_SIDES as u32;
    for k in 0..m {
        let k1 = (k + 1) % m;
        part.triangles.push([base + k, base + k1, base + m + k1]);
        part.triangles.push([base + k, base + m + k1, base + m + k]);
    }
}
