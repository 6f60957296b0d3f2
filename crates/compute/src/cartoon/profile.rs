//! Cross-section profiles along the curve (tube, helix ribbon, strand ribbon and arrowhead) and
//! the triangle strips swept from them.

use super::spline::{self, add, cross, flip_consistent, normalize, scale, Curve, Frame, V3};
use super::{profile_class, AxisSample, CartoonParams, Segment};
use ferromol_data::SecondaryStructure;

/// Cross-section class of a residue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Class {
    /// Round tube (coil, turn, bend, bridge, nucleic backbone).
    Tube,
    /// Flat elliptical ribbon (α, 3₁₀ and π helices).
    Helix,
    /// Flat strand ribbon, ending in an arrow.
    Sheet,
}

/// The geometry of one piece (or of base blocks), before concatenation.
#[derive(Debug, Default)]
pub(crate) struct Part {
    pub positions: Vec<V3>,
    pub normals: Vec<V3>,
    pub groups: Vec<u32>,
    pub triangles: Vec<[u32; 3]>,
    pub arrowheads: Vec<u32>,
    pub base_blocks: Vec<u32>,
    pub axis: Vec<AxisSample>,
}

impl Part {
    /// Appends a vertex and returns its index.
    pub fn vertex(&mut self, position: V3, normal: V3, group: u32) -> u32 {
        self.positions.push(position);
        self.normals.push(normal);
        self.groups.push(group);
        (self.positions.len() - 1) as u32
    }

    /// An elliptical ring of `trig.len()` vertices around `f`, half-axes `(hw, ht)` (width,
    /// thickness) changing by `slope` per Å along the tangent; `flat` replaces the outward
    /// normals by one normal for the whole ring.
    fn ring(
        &mut self,
        f: &Frame,
        (hw, ht): (f32, f32),
        slope: (f32, f32),
        trig: &[(f32, f32)],
        group: u32,
        flat: Option<V3>,
    ) -> u32 {
        let first = self.positions.len() as u32;
        let (hw_s, ht_s) = (hw.max(1e-4), ht.max(1e-4));
        for &(sn, cs) in trig {
            let p = add(
                f.position,
                add(scale(f.width_dir, hw * cs), scale(f.normal, ht * sn)),
            );
            // The gradient of (x/hw)² + (y/ht)² with hw, ht varying along the tangent: tapers
            // (the arrowhead) tilt their normals forwards.
            let n = flat.unwrap_or_else(|| {
                let along = -(cs * cs * slope.0 / hw_s + sn * sn * slope.1 / ht_s);
                normalize(add(
                    add(scale(f.width_dir, cs / hw_s), scale(f.normal, sn / ht_s)),
                    scale(f.tangent, along),
                ))
                .unwrap_or(f.width_dir)
            });
            self.vertex(p, n, group);
        }
        first
    }

    /// Triangles between two rings of `m` vertices (outward for rings ordered along the tangent).
    fn strip(&mut self, a: u32, b: u32, m: usize) {
        let m32 = m as u32;
        for k in 0..m32 {
            let k1 = (k + 1) % m32;
            self.triangles.push([a + k, a + k1, b + k1]);
            self.triangles.push([a + k, b + k1, b + k]);
        }
    }

    /// Closes a ring with a fan, facing backwards (`forward = false`) or forwards.
    fn cap(&mut self, f: &Frame, hw: f32, ht: f32, trig: &[(f32, f32)], group: u32, forward: bool) {
        let n = if forward {
            f.tangent
        } else {
            scale(f.tangent, -1.0)
        };
        let ring = self.ring(f, (hw, ht), (0.0, 0.0), trig, group, Some(n));
        let centre = self.vertex(f.position, n, group);
        let m32 = trig.len() as u32;
        for k in 0..m32 {
            let k1 = (k + 1) % m32;
            if forward {
                self.triangles.push([centre, ring + k, ring + k1]);
            } else {
                self.triangles.push([centre, ring + k1, ring + k]);
            }
        }
    }
}

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

fn mix(a: (f32, f32), b: (f32, f32), t: f32) -> (f32, f32) {
    (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
}

/// Half-width and half-thickness of a class.
fn half_size(c: Class, p: &CartoonParams) -> (f32, f32) {
    match c {
        Class::Tube => (p.tube_radius, p.tube_radius),
        Class::Helix => (0.5 * p.helix_width, 0.5 * p.helix_thickness),
        Class::Sheet => (0.5 * p.sheet_width, 0.5 * p.sheet_thickness),
    }
}

/// Builds the swept geometry of one segment; `secondary` is indexed by residue (empty: tubes);
/// axis samples are kept only when `want_axis` is set.
pub(crate) fn build_piece(
    seg: &Segment,
    secondary: &[SecondaryStructure],
    p: &CartoonParams,
    want_axis: bool,
) -> Part {
    let n = seg.residues.len();
    let m = p.radial_segments.max(3);
    let trig: Vec<(f32, f32)> = (0..m)
        .map(|k| (k as f32 * std::f32::consts::TAU / m as f32).sin_cos())
        .collect();
    let steps_per = p.segments_per_residue.max(1) as f32;
    let class: Vec<Class> = seg
        .residues
        .iter()
        .map(|t| {
            secondary
                .get(t.residue as usize)
                .map_or(Class::Tube, |&ss| profile_class(ss))
        })
        .collect();
    let arrow: Vec<bool> = (0..n)
        .map(|i| class[i] == Class::Sheet && (i + 1 == n || class[i + 1] != Class::Sheet))
        .collect();

    // Control points: the trace atoms, with strands smoothed like Mol* ((p₋ + 2p + p₊)/4) so
    // the ribbon runs down the middle of the pleat instead of zigzagging.
    type Controls = (Vec<V3>, Vec<Option<V3>>, Vec<(f32, f32)>);
    let (points, mut dirs, cover): Controls = if n == 1 {
        let t = &seg.residues[0];
        let axis = t
            .axis
            .unwrap_or_else(|| spline::any_perpendicular(t.direction.unwrap_or([0.0, 0.0, 1.0])));
        let half = scale(axis, 0.9);
        (
            vec![spline::sub(t.position, half), add(t.position, half)],
            vec![t.direction; 2],
            vec![(0.0, 1.0)],
        )
    } else {
        let pos: Vec<V3> = seg.residues.iter().map(|t| t.position).collect();
        let points = (0..n)
            .map(|i| {
                if class[i] == Class::Sheet && i > 0 && i + 1 < n {
                    scale(add(add(pos[i - 1], pos[i + 1]), scale(pos[i], 2.0)), 0.25)
                } else {
                    pos[i]
                }
            })
            .collect();
        let last = (n - 1) as f32;
        let cover = (0..n)
            .map(|i| {
                let c = i as f32;
                ((c - 0.5).max(0.0), (c + 0.5).min(last))
            })
            .collect();
        (
            points,
            seg.residues.iter().map(|t| t.direction).collect(),
            cover,
        )
    };
    flip_consistent(&mut dirs);

    // Sample parameters per residue; the first and last of neighbours coincide.
    let mut us = Vec::new();
    let mut ranges = Vec::with_capacity(n);
    for &(lo, hi) in &cover {
        let steps = ((hi - lo) * steps_per).round().max(1.0) as usize;
        let start = us.len();
        us.extend((0..=steps).map(|j| lo + (hi - lo) * j as f32 / steps as f32));
        ranges.push(start..us.len());
    }
    let curve = Curve {
        points: &points,
        tension: 0.5,
    };
    let frames = spline::frames(&curve, &dirs, &us);

    let base = |i: usize| half_size(class[i], p);
    let size_at = |i: usize, u: f32, lo: f32, hi: f32| -> (f32, f32) {
        if arrow[i] {
            // Jump to the arrowhead's full width, then taper to the next element's size.
            let head = (
                0.5 * p.sheet_width * p.arrow_factor,
                0.5 * p.sheet_thickness,
            );
            let tip = if i + 1 < n {
                base(i + 1)
            } else {
                (p.tube_radius, p.tube_radius)
            };
            let s = if hi > lo { (u - lo) / (hi - lo) } else { 1.0 };
            return mix(head, tip, s);
        }
        let c = if n == 1 { lo + 0.5 } else { i as f32 };
        if u < c {
            if i > 0 && !arrow[i - 1] {
                mix(base(i - 1), base(i), smoothstep(u - (c - 1.0)))
            } else {
                base(i)
            }
        } else if i + 1 < n {
            mix(base(i), base(i + 1), smoothstep(u - c))
        } else {
            base(i)
        }
    };

    let verts_per_residue = m * (steps_per as usize + 2);
    let mut part = Part {
        positions: Vec::with_capacity(n * verts_per_residue),
        normals: Vec::with_capacity(n * verts_per_residue),
        groups: Vec::with_capacity(n * verts_per_residue),
        triangles: Vec::with_capacity(n * verts_per_residue * 2),
        ..Default::default()
    };
    let mut last_ring: Option<(usize, (f32, f32))> = None;
    for i in 0..n {
        let group = seg.residues[i].atom;
        let residue = seg.residues[i].residue;
        let (lo, hi) = cover[i];
        let sizes: Vec<(f32, f32)> = ranges[i]
            .clone()
            .map(|j| size_at(i, us[j], lo, hi))
            .collect();
        if arrow[i] {
            part.arrowheads.push(residue);
        }
        let first = ranges[i].start;
        if i == 0 {
            part.cap(&frames[first], sizes[0].0, sizes[0].1, &trig, group, false);
        } else if let Some((j, (hw, ht))) = last_ring.filter(|_| arrow[i]) {
            // The arrowhead's back: a flat annulus from the ribbon out to the barbs.
            let back = spline::scale(frames[j].tangent, -1.0);
            let inner = part.ring(&frames[j], (hw, ht), (0.0, 0.0), &trig, group, Some(back));
            let outer = part.ring(
                &frames[first],
                sizes[0],
                (0.0, 0.0),
                &trig,
                group,
                Some(back),
            );
            part.strip(inner, outer, m);
        }
        let mut prev: Option<u32> = None;
        let count = sizes.len();
        for (k, j) in ranges[i].clone().enumerate() {
            let (hw, ht) = sizes[k];
            // Size change per Å, from the neighbouring samples of the same residue.
            let (lo, hi) = (k.saturating_sub(1), (k + 1).min(count - 1));
            let start = ranges[i].start;
            let ds = spline::length(spline::sub(
                frames[start + hi].position,
                frames[start + lo].position,
            ));
            let slope = if ds > 1e-4 {
                (
                    (sizes[hi].0 - sizes[lo].0) / ds,
                    (sizes[hi].1 - sizes[lo].1) / ds,
                )
            } else {
                (0.0, 0.0)
            };
            let ring = part.ring(&frames[j], (hw, ht), slope, &trig, group, None);
            if let Some(a) = prev {
                part.strip(a, ring, m);
            }
            prev = Some(ring);
            if want_axis {
                part.axis.push(AxisSample {
                    frame: frames[j],
                    half_width: hw,
                    half_thickness: ht,
                    residue,
                    piece: 0,
                });
            }
        }
        let last = ranges[i].end - 1;
        last_ring = Some((last, *sizes.last().expect("at least two samples")));
        if i + 1 == n {
            let (hw, ht) = *sizes.last().expect("at least two samples");
            part.cap(&frames[last], hw, ht, &trig, group, true);
        }
    }
    debug_assert!(frames
        .iter()
        .all(|f| cross(f.tangent, f.width_dir).iter().all(|c| c.is_finite())));
    part
}
