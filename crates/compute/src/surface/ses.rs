//! Solvent-excluded surface (SES) as Mol* computes it (`mol-math/geometry/molecular-surface`,
//! after AstexViewer and NGL): a distance field on a grid, then marching cubes at the probe
//! radius.
//!
//! Every atom is enlarged to `R = vdW + probe` (its solvent-accessible sphere). The field starts
//! at `-1001` ("outside, unvisited") and is built in two passes:
//!
//! 1. For each grid point inside some enlarged sphere the value turns positive, and for each
//!    sphere containing it whose surface point nearest to it (the projection) is not buried in
//!    another enlarged sphere, the value becomes at most `R - d`: the distance to the exposed
//!    part of the solvent-accessible surface, where probe centres can be.
//! 2. Where two enlarged spheres meet, `probe_positions` probe centres on their circle of
//!    intersection are tested; each that no third sphere buries lowers the positive values of
//!    the grid points near it to their distance from it (the re-entrant, toroidal part). Mol*
//!    updates a box of `max(5, 2 + ⌊probe / res⌋)` cells around the probe; ferromol only the
//!    points within `probe + 1.05 · res` of it, which gives the same isosurface (see
//!    `project_torii`).
//!
//! A point is inside the SES when it is farther than the probe radius from every probe centre:
//! the surface is the isosurface at `probe`, inside above. Per point the id is the atom whose
//! projection (pass 1) or the nearer atom of the pair (pass 2) set the value.
//!
//! Both passes run over z-slabs in parallel (see `slabs`); the buried-point tests use
//! per-atom neighbour lists that hold exactly the spheres able to bury a point of that sphere.

use rayon::prelude::*;

use super::density::NO_ATOM;
use super::slabs::{fill, Grid, Slab, SlabOp};
use crate::simd::{Balls, BLOCK};
use crate::NeighbourGrid;
use ferromol_data::Volume;

/// Parameters of the SES and SAS (Mol*'s molecular-surface defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MolecularSurfaceParams {
    /// Grid spacing in Å.
    pub resolution: f32,
    /// Solvent probe radius in Å.
    pub probe_radius: f32,
    /// Probe positions tested on each circle where two enlarged spheres meet.
    pub probe_positions: usize,
}

impl Default for MolecularSurfaceParams {
    fn default() -> Self {
        MolecularSurfaceParams {
            resolution: 0.5,
            probe_radius: 1.4,
            probe_positions: 30,
        }
    }
}

/// Value of grid points no enlarged sphere reaches (Mol*'s `-1001`).
const UNVISITED: f32 = -1001.0;

/// Enlarged spheres and, per sphere, the others that intersect it.
pub(crate) struct Spheres<'a> {
    pub centres: &'a [[f32; 3]],
    /// Enlarged radius of each sphere.
    pub radii: Vec<f32>,
    /// `start[i]..start[i + 1]` indexes sphere `i`'s neighbours in `nb`.
    start: Vec<u32>,
    /// Neighbour centres and squared enlarged radii, for the buried tests; each sphere's run
    /// is padded to whole blocks with spheres that bury nothing.
    nb: Balls,
    /// Neighbour index, parallel to `nb` (`u32::MAX` for padding).
    nb_index: Vec<u32>,
}

impl<'a> Spheres<'a> {
    /// Spheres `(centres[i], radii[i])`; neighbours are the pairs closer than `rᵢ + rⱼ`.
    pub fn new(centres: &'a [[f32; 3]], radii: Vec<f32>) -> Spheres<'a> {
        let rmax = radii.iter().copied().fold(0.0f32, f32::max);
        let grid = NeighbourGrid::new(centres, 2.0 * rmax);
        let pairs: Vec<(u32, u32)> = grid.pairs_within_map(2.0 * rmax, |i, j, d2| {
            let r = radii[i as usize] + radii[j as usize];
            (d2 < r * r).then_some((i, j))
        });
        let n = centres.len();
        let mut count = vec![0u32; n + 1];
        for &(i, j) in &pairs {
            count[i as usize + 1] += 1;
            count[j as usize + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut at = count.clone();
        let mut nb_index = vec![0u32; pairs.len() * 2];
        for &(i, j) in &pairs {
            nb_index[at[i as usize] as usize] = j;
            at[i as usize] += 1;
            nb_index[at[j as usize] as usize] = i;
            at[j as usize] += 1;
        }
        // Per sphere, neighbours nearest first: they bury the largest caps, so the search for
        // a burying sphere usually ends in the first block (ties by index, so every run
        // visits them alike).
        // Sorted as keys `d² bits · 2³² + j`: a non-negative f32 orders as its bits, so this is
        // the (d², index) order with each distance computed once.
        let mut keys = Vec::new();
        for i in 0..n {
            let c = centres[i];
            let run = &mut nb_index[count[i] as usize..count[i + 1] as usize];
            keys.clear();
            keys.extend(run.iter().map(|&j| {
                let q = centres[j as usize];
                let d2 = (q[0] - c[0]).powi(2) + (q[1] - c[1]).powi(2) + (q[2] - c[2]).powi(2);
                (u64::from(d2.to_bits()) << 32) | u64::from(j)
            }));
            keys.sort_unstable();
            for (slot, k) in run.iter_mut().zip(&keys) {
                *slot = *k as u32;
            }
        }
        // Runs padded to whole blocks, so every block test is one full-width vector.
        let mut start = vec![0u32; n + 1];
        let mut nb = Balls::default();
        let mut index = Vec::with_capacity(nb_index.len() + n * BLOCK / 2);
        for i in 0..n {
            for &j in &nb_index[count[i] as usize..count[i + 1] as usize] {
                let r = radii[j as usize];
                nb.push(centres[j as usize], r * r);
                index.push(j);
            }
            nb.pad();
            index.resize(nb.len(), u32::MAX);
            start[i + 1] = nb.len() as u32;
        }
        Spheres {
            centres,
            radii,
            start,
            nb,
            nb_index: index,
        }
    }

    /// Neighbour range of sphere `i`.
    #[inline]
    fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.start[i] as usize..self.start[i + 1] as usize
    }

    /// Whether `p` lies strictly inside a neighbour of sphere `i` other than neighbour slot
    /// `skip` (`usize::MAX`: none);
    /// `hint` is the neighbour slot that buried the last point, tried first and updated.
    #[inline(always)]
    fn buried(&self, i: usize, p: [f32; 3], skip: usize, hint: &mut usize) -> bool {
        let r = self.range(i);
        if r.contains(hint) && *hint != skip && self.nb.inside(*hint, p) {
            return true;
        }
        match self.nb.find(r, p, skip) {
            Some(slot) => {
                *hint = slot;
                true
            }
            None => false,
        }
    }
}

impl Spheres<'_> {
    /// Whether the projection onto sphere `i` of the point at offset `w` (length `d`) from its
    /// centre is exposed (in no neighbour); a point at the centre projects nowhere and counts
    /// as exposed, as in Mol*.
    #[inline(always)]
    fn exposed(&self, i: usize, w: [f32; 3], d: f32, hint: &mut usize) -> bool {
        d == 0.0 || {
            let (c, k) = (self.centres[i], self.radii[i] / d);
            let q = [c[0] + w[0] * k, c[1] + w[1] * k, c[2] + w[2] * k];
            !self.buried(i, q, usize::MAX, hint)
        }
    }

    /// Whether one neighbour of sphere `i` (not `skip`) contains the whole circle of centre
    /// `mid`, unit normal `axis` and radius `r`: then every probe position on it is buried, and
    /// one test replaces `probe_positions` of them. The farthest point of the circle from a
    /// centre `q` is at squared distance `h² + (ρ + r)²`, `h` and `ρ` being `q - mid` along
    /// and across the axis.
    fn circle_buried(&self, i: usize, mid: [f32; 3], axis: [f32; 3], r: f32, skip: usize) -> bool {
        let q = &self.nb;
        self.range(i).any(|o| {
            let w = [q.x[o] - mid[0], q.y[o] - mid[1], q.z[o] - mid[2]];
            let h = w[0] * axis[0] + w[1] * axis[1] + w[2] * axis[2];
            let rho2 = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - h * h).max(0.0);
            let far = rho2.sqrt() + r;
            // A margin keeps the shortcut for circles clearly inside: on the border the
            // per-point tests decide, exactly as Mol* does (padding: NaN or ∞, never true).
            o != skip && h * h + far * far < q.r2[o] * 0.999
        })
    }
}

/// A free probe position on the circle where spheres `a < b` meet.
struct Probe {
    p: [f32; 3],
    /// Unit vector from `a` to `b`, to give each grid point the nearer of the two atoms.
    axis: [f32; 3],
    a: u32,
    b: u32,
}

/// Mol*'s SES distance field of atoms `positions` with van der Waals radii `vdw`, and per grid
/// point the atom that set its value (or [`NO_ATOM`]). Its isosurface at `probe_radius` (inside
/// above) is the SES. The grid is Mol*'s: the atom bounds padded by `max(vdW) + resolution`
/// (the SES never reaches past the vdW spheres' bounds, so the border lies outside it) and
/// one more point at the top of each axis (Mol*'s `ceil` can leave less there), coarsened like the Gaussian density's when it would exceed its voxel limit.
///
/// Panics when `positions` and `vdw` differ in length.
pub fn ses_field(
    positions: &[[f32; 3]],
    vdw: &[f32],
    p: &MolecularSurfaceParams,
) -> (Volume, Vec<u32>) {
    assert_eq!(positions.len(), vdw.len(), "one radius per position");
    let Some((lo, hi)) = ferromol_data::structure::bounds_of(positions) else {
        return (Volume::default(), Vec::new());
    };
    let probe = p.probe_radius.max(0.0);
    let radii: Vec<f32> = vdw.iter().map(|r| r.clamp(1e-3, 1e3) + probe).collect();
    let vdw_max = radii.iter().copied().fold(0.0f32, f32::max) - probe;
    let grid = Grid::around(lo, hi, p.resolution, |res| vdw_max + res).with_top_layer();
    let spheres = Spheres::new(positions, radii);
    let mut data = vec![UNVISITED; grid.len()];
    let mut ids = vec![NO_ATOM; grid.len()];
    project_points(&grid, &spheres, &mut data, &mut ids);
    let probes = free_probes(&spheres, p.probe_positions.max(1));
    project_torii(&grid, probe, &probes, &mut data, &mut ids);
    (grid.into_volume(data), ids)
}

/// Pass 1: distance to the exposed part of each enlarged sphere.
fn project_points(grid: &Grid, s: &Spheres, data: &mut [f32], ids: &mut [u32]) {
    let atoms: Vec<u32> = (0..s.centres.len() as u32).collect();
    fill(
        grid,
        &atoms,
        |&a| grid.span(2, s.centres[a as usize][2], s.radii[a as usize]),
        data,
        ids,
        &Project { grid, s },
    );
}

/// Pass 1's per-atom work.
struct Project<'a> {
    grid: &'a Grid,
    s: &'a Spheres<'a>,
}

impl SlabOp<u32> for Project<'_> {
    #[inline(always)]
    fn apply(&self, &a: &u32, slab: &mut Slab) {
        let (grid, s) = (self.grid, self.s);
        let [nx, ny, _] = grid.dims;
        let i = a as usize;
        let c = s.centres[i];
        let rad = s.radii[i];
        let r2 = rad * rad;
        let (zb, ze) = grid.span(2, c[2], rad);
        let (yb, ye) = grid.span(1, c[1], rad);
        let mut hint = usize::MAX;
        for z in zb.max(slab.z0)..ze.min(slab.z1) {
            let dz = grid.coord(2, z) - c[2];
            for y in yb..ye {
                let dy = grid.coord(1, y) - c[1];
                let dyz2 = dy * dy + dz * dz;
                if dyz2 >= r2 {
                    continue;
                }
                let (xb, xe) = grid.span(0, c[0], (r2 - dyz2).sqrt());
                let row = ((z - slab.z0) * ny + y) * nx;
                #[cfg(target_arch = "x86_64")]
                if nx >= LANES && crate::simd::wide_vectors() {
                    // Windows of eight points: the sign flips and the `dd < v` tests in
                    // vectors, the projections only for the points that pass.
                    let mut x0 = xb;
                    while x0 < xe {
                        let base = x0.min(nx - LANES);
                        let vals: &mut [f32; LANES] = (&mut slab.data
                            [row + base..row + base + LANES])
                            .try_into()
                            .unwrap();
                        let mut dd = [0.0f32; LANES];
                        let w = Window {
                            base,
                            live: x0..xe,
                            dyz2,
                            dyz_axis: 0.0,
                        };
                        // SAFETY: AVX2 was detected (`wide_vectors`).
                        let mut cand =
                            unsafe { sphere_window_avx2(grid, c[0], rad, &w, vals, &mut dd) };
                        while cand != 0 {
                            let k = cand.trailing_zeros() as usize;
                            cand &= cand - 1;
                            let x = base + k;
                            let dx = grid.coord(0, x) - c[0];
                            if s.exposed(i, [dx, dy, dz], (dx * dx + dyz2).sqrt(), &mut hint) {
                                vals[k] = dd[k];
                                slab.ids[row + x] = a;
                            }
                        }
                        x0 = base + LANES;
                    }
                    continue;
                }
                for x in xb..xe {
                    let dx = grid.coord(0, x) - c[0];
                    let d2 = dx * dx + dyz2;
                    if d2 >= r2 {
                        continue;
                    }
                    let v = &mut slab.data[row + x];
                    if *v < 0.0 {
                        *v = -*v;
                    }
                    let d = d2.sqrt();
                    let dd = rad - d;
                    if dd >= *v {
                        continue;
                    }
                    if s.exposed(i, [dx, dy, dz], d, &mut hint) {
                        *v = dd;
                        slab.ids[row + x] = a;
                    }
                }
            }
        }
    }
}

/// A unit vector perpendicular to `v` (Mol*'s `normalToLine`, normalised).
fn normal_to(v: [f32; 3]) -> [f32; 3] {
    let mut n = [1.0f32; 3];
    if v[0] != 0.0 {
        n[0] = (v[1] + v[2]) / -v[0];
    } else if v[1] != 0.0 {
        n[1] = (v[0] + v[2]) / -v[1];
    } else if v[2] != 0.0 {
        n[2] = (v[0] + v[1]) / -v[2];
    }
    normalize(n)
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l > 0.0 {
        v.map(|c| c / l)
    } else {
        v
    }
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Probe centres on every intersection circle that no third sphere buries.
fn free_probes(s: &Spheres, positions: usize) -> Vec<Probe> {
    let step = 2.0 * std::f64::consts::PI / positions as f64;
    let (cos, sin): (Vec<f32>, Vec<f32>) = (0..positions)
        .map(|i| {
            let t = i as f64 * step;
            (t.cos() as f32, t.sin() as f32)
        })
        .unzip();
    let per_atom: Vec<Vec<Probe>> = (0..s.centres.len())
        .into_par_iter()
        .map(|a| {
            let mut out = Vec::new();
            let ca = s.centres[a];
            let ra = s.radii[a];
            let mut hint = usize::MAX;
            for slot in s.range(a) {
                let b = s.nb_index[slot] as usize;
                // Padding slots hold u32::MAX.
                if b <= a || b == u32::MAX as usize {
                    continue;
                }
                let rb = s.radii[b];
                let cb = s.centres[b];
                let ab = [cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]];
                let d2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
                let d = d2.sqrt();
                if d == 0.0 {
                    continue;
                }
                // Distance from a along a→b to the plane of the circle (cosine rule).
                let along = (ra * ra + d2 - rb * rb) / (2.0 * d);
                let r_int2 = ra * ra - along * along;
                // One sphere inside the other: no circle (Mol*'s NaN radius, nothing drawn).
                if r_int2.is_nan() || r_int2 < 0.0 {
                    continue;
                }
                let r_int = r_int2.sqrt();
                let axis = ab.map(|v| v / d);
                let n1 = normal_to(axis);
                let n2 = normalize(cross(axis, n1));
                let mid = std::array::from_fn::<f32, 3, _>(|k| ca[k] + axis[k] * along);
                if s.circle_buried(a, mid, axis, r_int, slot) {
                    continue;
                }
                let probe = |p| Probe {
                    p,
                    axis,
                    a: a as u32,
                    b: b as u32,
                };
                let at = |t: usize| -> [f32; 3] {
                    let (co, si) = (cos[t], sin[t]);
                    std::array::from_fn(|k| mid[k] + r_int * (co * n1[k] + si * n2[k]))
                };
                #[cfg(target_arch = "x86_64")]
                if positions <= CIRCLE && crate::simd::wide_vectors() {
                    let mut ring = Ring::default();
                    for t in 0..positions {
                        let p = at(t);
                        (ring.x[t], ring.y[t], ring.z[t]) = (p[0], p[1], p[2]);
                    }
                    // SAFETY: AVX2 was detected (`wide_vectors`).
                    let hit =
                        unsafe { ring_buried_avx2(&s.nb, s.range(a), slot, &ring, positions) };
                    for t in (0..positions).filter(|t| hit & 1 << t == 0) {
                        out.push(probe([ring.x[t], ring.y[t], ring.z[t]]));
                    }
                    continue;
                }
                for t in 0..positions {
                    let p = at(t);
                    if !s.buried(a, p, slot, &mut hint) {
                        out.push(probe(p));
                    }
                }
            }
            out
        })
        .collect();
    per_atom.into_iter().flatten().collect()
}

/// Most probe positions per circle tested at once (four AVX2 vectors).
const CIRCLE: usize = 32;

/// The probe positions of one circle, by coordinate.
#[derive(Default)]
struct Ring {
    x: [f32; CIRCLE],
    y: [f32; CIRCLE],
    z: [f32; CIRCLE],
}

/// Bit `t` set for each of the first `n` positions of `ring` that a sphere of `range` other
/// than slot `skip` contains (the test of `Balls::inside`, in its order of operations), all
/// positions against one sphere at a time; stops once every position is buried.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn ring_buried_avx2(
    nb: &Balls,
    range: std::ops::Range<usize>,
    skip: usize,
    ring: &Ring,
    n: usize,
) -> u32 {
    use std::arch::x86_64::*;
    let all = if n >= 32 { u32::MAX } else { (1u32 << n) - 1 };
    let load = |a: &[f32; CIRCLE], k: usize| {
        // SAFETY: k < 4, so the eight lanes lie within the array.
        unsafe { _mm256_loadu_ps(a.as_ptr().add(8 * k)) }
    };
    let px: [__m256; 4] = std::array::from_fn(|k| load(&ring.x, k));
    let py: [__m256; 4] = std::array::from_fn(|k| load(&ring.y, k));
    let pz: [__m256; 4] = std::array::from_fn(|k| load(&ring.z, k));
    let mut hit = 0u32;
    for o in range {
        if o == skip {
            continue;
        }
        let (qx, qy, qz) = (
            _mm256_set1_ps(nb.x[o]),
            _mm256_set1_ps(nb.y[o]),
            _mm256_set1_ps(nb.z[o]),
        );
        let r2 = _mm256_set1_ps(nb.r2[o]);
        for k in 0..4 {
            let dx = _mm256_sub_ps(px[k], qx);
            let dy = _mm256_sub_ps(py[k], qy);
            let dz = _mm256_sub_ps(pz[k], qz);
            let d2 = _mm256_add_ps(
                _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)),
                _mm256_mul_ps(dz, dz),
            );
            let m = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(d2, r2)) as u32;
            hit |= m << (8 * k);
        }
        if hit & all == all {
            break;
        }
    }
    hit & all
}

/// Pass 2: distance to the free probe centres near each point.
///
/// Only points within `reach` of a probe are updated, not Mol*'s whole box of
/// `max(5, 2 + ⌊probe / res⌋)` cells: a grid point whose value comes from a probe closer than
/// the probe radius (outside the SES) has its axis neighbours within `probe + resolution` of
/// that probe, so every value on an edge the isosurface crosses is kept; points farther than
/// that from every probe are inside the SES either way. The sphere is a sixth of the box.
fn project_torii(grid: &Grid, probe: f32, probes: &[Probe], data: &mut [f32], ids: &mut [u32]) {
    let ng = 5usize.max(2 + (probe / grid.res).floor() as usize);
    let reach = (ng as f32 * grid.res).min(probe + 1.05 * grid.res);
    let op = Torus {
        grid,
        inv: 1.0 / grid.res,
        ng,
        reach2: reach * reach,
    };
    fill(grid, probes, |pr| op.range(pr.p[2], 2), data, ids, &op);
}

/// Pass 2's per-probe work.
struct Torus<'a> {
    grid: &'a Grid,
    inv: f32,
    ng: usize,
    reach2: f32,
}

impl Torus<'_> {
    /// Mol*'s box along axis `k`: from the cell holding the probe, ng cells down and ng + 1
    /// up.
    #[inline(always)]
    fn range(&self, c: f32, k: usize) -> (usize, usize) {
        let grid = self.grid;
        let i = super::density::floor((c - grid.min[k]) * self.inv) as i64;
        let b = (i - self.ng as i64).max(0) as usize;
        let e = (i + self.ng as i64 + 2).clamp(0, grid.dims[k] as i64) as usize;
        (b.min(grid.dims[k]), e)
    }
}

impl SlabOp<Probe> for Torus<'_> {
    #[inline(always)]
    fn apply(&self, pr: &Probe, slab: &mut Slab) {
        let grid = self.grid;
        let [nx, ny, _] = grid.dims;
        let reach2 = self.reach2;
        let p = pr.p;
        let (zb, ze) = self.range(p[2], 2);
        let (yb, ye) = self.range(p[1], 1);
        let (xb, xe) = self.range(p[0], 0);
        for z in zb.max(slab.z0)..ze.min(slab.z1) {
            let dz = p[2] - grid.coord(2, z);
            for y in yb..ye {
                let dy = p[1] - grid.coord(1, y);
                let dyz2 = dy * dy + dz * dz;
                if dyz2 >= reach2 {
                    continue;
                }
                let (sb, se) = grid.span(0, p[0], (reach2 - dyz2).sqrt());
                let (sb, se) = (sb.max(xb), se.min(xe));
                if sb >= se {
                    continue;
                }
                let dyz_axis = dy * pr.axis[1] + dz * pr.axis[2];
                let row = ((z - slab.z0) * ny + y) * nx;
                if nx < LANES {
                    for x in sb..se {
                        let (v, id) = (&mut slab.data[row + x], &mut slab.ids[row + x]);
                        torus_point(grid, pr, x, dyz2, dyz_axis, true, v, id);
                    }
                    continue;
                }
                // Whole windows of eight points (a row of the reach sphere is at most eight
                // points at the default 0.5 Å and 1.4 Å), lanes outside `sb..se` masked: a
                // fixed-width body has no scalar remainder loop, which cost more than the
                // vector part on these short rows.
                let mut x0 = sb;
                while x0 < se {
                    let base = x0.min(nx - LANES);
                    let vals: &mut [f32; LANES] = (&mut slab.data[row + base..row + base + LANES])
                        .try_into()
                        .unwrap();
                    let who: &mut [u32; LANES] = (&mut slab.ids[row + base..row + base + LANES])
                        .try_into()
                        .unwrap();
                    let w = Window {
                        base,
                        live: x0..se,
                        dyz2,
                        dyz_axis,
                    };
                    #[cfg(target_arch = "x86_64")]
                    if crate::simd::wide_vectors() {
                        // SAFETY: AVX2 was detected (`wide_vectors`).
                        unsafe { torus_window_avx2(grid, pr, &w, vals, who) };
                        x0 = base + LANES;
                        continue;
                    }
                    for k in 0..LANES {
                        let x = base + k;
                        let live = w.live.contains(&x);
                        torus_point(grid, pr, x, dyz2, dyz_axis, live, &mut vals[k], &mut who[k]);
                    }
                    x0 = base + LANES;
                }
            }
        }
    }
}

/// Points per window of pass 2's rows.
const LANES: usize = 8;

/// Pass 2 at grid point `x` of a row: the probe's distance where it is nearer than the value
/// (and `live`), with the nearer atom of the probe's pair; branch-free so that rows vectorise.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn torus_point(
    grid: &Grid,
    pr: &Probe,
    x: usize,
    dyz2: f32,
    dyz_axis: f32,
    live: bool,
    v: &mut f32,
    id: &mut u32,
) {
    let dx = pr.p[0] - grid.coord(0, x);
    let d2 = dx * dx + dyz2;
    let cur = *v;
    let take = live && cur > 0.0 && d2 < cur * cur;
    // The grid point lies past the probe towards b when (p - g)·(b - a) < 0.
    let near = if dx * pr.axis[0] + dyz_axis < 0.0 {
        pr.b
    } else {
        pr.a
    };
    *v = if take { d2.sqrt() } else { cur };
    *id = if take { near } else { *id };
}

/// A window of [`LANES`] points of one pass-2 row.
struct Window {
    /// First point of the window.
    base: usize,
    /// The points the probe updates.
    live: std::ops::Range<usize>,
    dyz2: f32,
    dyz_axis: f32,
}

/// [`torus_point`] on a whole window with AVX2: the same operations in the same order, so the
/// values are bit-identical to the baseline build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn torus_window_avx2(
    grid: &Grid,
    pr: &Probe,
    w: &Window,
    vals: &mut [f32; LANES],
    who: &mut [u32; LANES],
) {
    use std::arch::x86_64::*;
    let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let idx = _mm256_add_epi32(_mm256_set1_epi32(w.base as i32), lane);
    // `grid.coord`: min + i · res.
    let gx = _mm256_add_ps(
        _mm256_set1_ps(grid.min[0]),
        _mm256_mul_ps(_mm256_cvtepi32_ps(idx), _mm256_set1_ps(grid.res)),
    );
    let dx = _mm256_sub_ps(_mm256_set1_ps(pr.p[0]), gx);
    let d2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_set1_ps(w.dyz2));
    // SAFETY: `vals` and `who` hold eight elements each.
    let cur = unsafe { _mm256_loadu_ps(vals.as_ptr()) };
    let ids = unsafe { _mm256_loadu_si256(who.as_ptr().cast()) };
    let live = _mm256_and_si256(
        _mm256_cmpgt_epi32(idx, _mm256_set1_epi32(w.live.start as i32 - 1)),
        _mm256_cmpgt_epi32(_mm256_set1_epi32(w.live.end as i32), idx),
    );
    let take = _mm256_and_ps(
        _mm256_castsi256_ps(live),
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GT_OQ>(cur, _mm256_setzero_ps()),
            _mm256_cmp_ps::<_CMP_LT_OQ>(d2, _mm256_mul_ps(cur, cur)),
        ),
    );
    let side = _mm256_add_ps(
        _mm256_mul_ps(dx, _mm256_set1_ps(pr.axis[0])),
        _mm256_set1_ps(w.dyz_axis),
    );
    let to_b = _mm256_cmp_ps::<_CMP_LT_OQ>(side, _mm256_setzero_ps());
    let near = _mm256_blendv_ps(
        _mm256_castsi256_ps(_mm256_set1_epi32(pr.a as i32)),
        _mm256_castsi256_ps(_mm256_set1_epi32(pr.b as i32)),
        to_b,
    );
    let v = _mm256_blendv_ps(cur, _mm256_sqrt_ps(d2), take);
    let id = _mm256_blendv_ps(_mm256_castsi256_ps(ids), near, take);
    // SAFETY: as above.
    unsafe {
        _mm256_storeu_ps(vals.as_mut_ptr(), v);
        _mm256_storeu_si256(who.as_mut_ptr().cast(), _mm256_castps_si256(id));
    }
}

/// Pass 1's vector part on a window with AVX2, in the baseline's operations and order: flips
/// the sign of the window's points inside sphere `(c, rad)` (x coordinate `cx`), writes
/// `rad - d` to `dd`, and returns the mask of the points inside whose `rad - d` is below their
/// value (those needing the projection test).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn sphere_window_avx2(
    grid: &Grid,
    cx: f32,
    rad: f32,
    w: &Window,
    vals: &mut [f32; LANES],
    dd: &mut [f32; LANES],
) -> u32 {
    use std::arch::x86_64::*;
    let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let idx = _mm256_add_epi32(_mm256_set1_epi32(w.base as i32), lane);
    let gx = _mm256_add_ps(
        _mm256_set1_ps(grid.min[0]),
        _mm256_mul_ps(_mm256_cvtepi32_ps(idx), _mm256_set1_ps(grid.res)),
    );
    let dx = _mm256_sub_ps(gx, _mm256_set1_ps(cx));
    let d2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_set1_ps(w.dyz2));
    let live = _mm256_and_si256(
        _mm256_cmpgt_epi32(idx, _mm256_set1_epi32(w.live.start as i32 - 1)),
        _mm256_cmpgt_epi32(_mm256_set1_epi32(w.live.end as i32), idx),
    );
    let inside = _mm256_and_ps(
        _mm256_castsi256_ps(live),
        _mm256_cmp_ps::<_CMP_LT_OQ>(d2, _mm256_set1_ps(rad * rad)),
    );
    // SAFETY: `vals` and `dd` hold eight elements each.
    let cur = unsafe { _mm256_loadu_ps(vals.as_ptr()) };
    let flip = _mm256_and_ps(
        inside,
        _mm256_cmp_ps::<_CMP_LT_OQ>(cur, _mm256_setzero_ps()),
    );
    let v = _mm256_xor_ps(cur, _mm256_and_ps(flip, _mm256_set1_ps(-0.0)));
    let r = _mm256_sub_ps(_mm256_set1_ps(rad), _mm256_sqrt_ps(d2));
    let cand = _mm256_and_ps(inside, _mm256_cmp_ps::<_CMP_LT_OQ>(r, v));
    // SAFETY: as above.
    unsafe {
        _mm256_storeu_ps(vals.as_mut_ptr(), v);
        _mm256_storeu_ps(dd.as_mut_ptr(), r);
    }
    _mm256_movemask_ps(cand) as u32
}
