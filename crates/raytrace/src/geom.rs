//! Per-object geometry in object space, each with its own BVH: spheres, capped cylinders
//! and triangle meshes, with the exact intersections the raster engine's impostors use.

use crate::bvh::{self, Bounds, Bvh, Primitives, RayBox};
use crate::simd::{self, avx2_dispatch, SphereLanes};
use crate::vec3::{v3, V3};
use crate::wide::WIDTH;
use ferromol_data::scene::{radius_at, CylinderCaps, Primitive};
use rayon::prelude::*;

/// A ray in object space with a unit direction; distances along it are object units.
#[derive(Clone, Copy, Debug)]
pub struct LocalRay {
    /// Origin.
    pub o: V3,
    /// Unit direction.
    pub d: V3,
}

/// The nearest hit inside one object.
#[derive(Clone, Copy, Debug)]
pub struct LocalHit {
    /// Distance along the local ray.
    pub t: f32,
    /// Object-space normal (unit, not yet facing the viewer).
    pub normal: V3,
    /// Group id of the element (for cylinders: of the nearer end half).
    pub group: u32,
    /// Index of the element in this geometry's (BVH leaf) order.
    pub element: u32,
}

/// No element hint for [`Geometry::occluded_near`].
pub const NO_ELEMENT: u32 = u32::MAX;

/// How many spheres each side of a hinted one are tested before the hierarchy.
const NEAR_WINDOW: usize = 8;

/// Ray–sphere, nearest root only (like the impostor: a sphere containing the origin is
/// not seen from inside). Returns t in `(tmin, tmax)`.
#[inline(always)]
pub fn sphere_t(r: &LocalRay, c: V3, rad: f32, tmin: f32, tmax: f32) -> Option<f32> {
    let oc = r.o - c;
    let b = oc.dot(r.d);
    // |oc - b d|² is the squared distance of the centre from the line, accurate far away.
    let q = oc - r.d * b;
    let h = rad * rad - q.dot(q);
    if h < 0.0 {
        return None;
    }
    let t = -b - h.sqrt();
    (t > tmin && t < tmax).then_some(t)
}

/// Spheres (radii already scaled by the style's size factor), reordered to BVH leaf order
/// and stored lane-wise so a leaf's spheres are tested together.
pub struct Spheres {
    /// Centres and radii, lane-wise.
    pub data: SphereLanes,
    /// Group id per sphere.
    pub groups: Vec<u32>,
    /// Hierarchy over `data`.
    pub bvh: Bvh,
}

struct SphereBounds<'a>(&'a [[f32; 4]]);

impl Primitives for SphereBounds<'_> {
    fn count(&self) -> usize {
        self.0.len()
    }
    #[inline(always)]
    fn bounds(&self, i: usize) -> Bounds {
        let s = self.0[i];
        let (c, r) = (v3(s[0], s[1], s[2]), s[3].abs());
        Bounds {
            min: c - v3(r, r, r),
            max: c + v3(r, r, r),
        }
    }
}

impl Spheres {
    /// Builds from scene arrays.
    pub fn new(centers: &[[f32; 3]], radii: &[f32], groups: Option<&[u32]>, size: f32) -> Self {
        let data: Vec<[f32; 4]> = centers
            .par_iter()
            .enumerate()
            .map(|(i, c)| [c[0], c[1], c[2], radius_at(radii, i) * size])
            .collect();
        Self::from_data(data, groups)
    }

    /// Builds from packed centre + radius data.
    pub fn from_data(data: Vec<[f32; 4]>, groups: Option<&[u32]>) -> Self {
        let (bvh, order) = bvh::build(&SphereBounds(&data));
        let sorted: Vec<[f32; 4]> = order.par_iter().map(|&i| data[i as usize]).collect();
        drop(data);
        let lanes = SphereLanes::new(&sorted);
        drop(sorted);
        let groups = match groups {
            Some(g) => order.par_iter().map(|&i| g[i as usize]).collect(),
            None => order,
        };
        Spheres {
            data: lanes,
            groups,
            bvh,
        }
    }

    #[inline(always)]
    pub(crate) fn intersect_impl<const AVX: bool>(
        &self,
        r: &LocalRay,
        tmin: f32,
        mut tmax: f32,
    ) -> Option<LocalHit> {
        let rb = RayBox::new(r.o, r.d);
        let mut best = None;
        self.bvh
            .traverse_with::<AVX>(&rb, tmin, &mut tmax, |f, c, tmax| {
                let (f, c) = (f as usize, c as usize);
                let hit = if AVX {
                    simd::spheres_nearest_avx2(&self.data, r.o, r.d, f, c, tmin, *tmax)
                } else {
                    simd::spheres_nearest_scalar(&self.data, r.o, r.d, f, c, tmin, *tmax)
                };
                if let Some((t, i)) = hit {
                    *tmax = t;
                    best = Some((t, i));
                }
                false
            });
        best.map(|(t, i)| self.local_hit(r, t, i))
    }

    /// The hit of `r` at distance `t` on sphere `i` (BVH order).
    #[inline(always)]
    pub(crate) fn local_hit(&self, r: &LocalRay, t: f32, i: usize) -> LocalHit {
        let (c, rad) = self.data.get(i);
        let p = r.o + r.d * t;
        LocalHit {
            t,
            normal: ((p - c) * (1.0 / rad)).normalize(),
            group: self.groups[i],
            element: i as u32,
        }
    }

    #[inline(always)]
    pub(crate) fn occluded_impl<const AVX: bool>(
        &self,
        r: &LocalRay,
        tmin: f32,
        mut tmax: f32,
        near: u32,
    ) -> bool {
        // Rays leaving a sphere's surface are mostly blocked by its neighbours, which the
        // leaf order keeps next to it: testing those first ends most AO and shadow rays
        // before any traversal. Any-hit, so the answer is the same either way.
        if near != NO_ELEMENT {
            let n = self.data.len();
            let lo = (near as usize).saturating_sub(NEAR_WINDOW);
            for start in [lo, lo + WIDTH] {
                let count = WIDTH.min(n.saturating_sub(start));
                if count > 0
                    && simd::spheres_any::<AVX>(&self.data, r.o, r.d, start, count, tmin, tmax)
                {
                    return true;
                }
            }
        }
        let rb = RayBox::new(r.o, r.d);
        let mut hit = false;
        self.bvh
            .traverse_with::<AVX>(&rb, tmin, &mut tmax, |f, c, tmax| {
                hit = simd::spheres_any::<AVX>(
                    &self.data, r.o, r.d, f as usize, c as usize, tmin, *tmax,
                );
                hit
            });
        hit
    }

    avx2_dispatch!(pub(crate) fn intersect / intersect_avx2 / intersect_impl
        (&self, r: &LocalRay, tmin: f32, tmax: f32) -> Option<LocalHit>);
    avx2_dispatch!(pub(crate) fn occluded / occluded_avx2 / occluded_impl
        (&self, r: &LocalRay, tmin: f32, tmax: f32, near: u32) -> bool);
}

/// One cylinder as stored: start, end, radius, the two end groups.
#[derive(Clone, Copy, Debug)]
pub struct Cyl {
    /// Start point.
    pub a: [f32; 3],
    /// End point.
    pub b: [f32; 3],
    /// Radius (size factor applied).
    pub r: f32,
    /// Groups of the start and end halves.
    pub groups: [u32; 2],
}

/// Capped cylinders in BVH leaf order.
pub struct Cylinders {
    /// Cylinders.
    pub data: Vec<Cyl>,
    /// End closure.
    pub caps: CylinderCaps,
    /// Hierarchy over `data`.
    pub bvh: Bvh,
}

struct CylBounds<'a>(&'a [Cyl]);

impl Primitives for CylBounds<'_> {
    fn count(&self) -> usize {
        self.0.len()
    }
    fn bounds(&self, i: usize) -> Bounds {
        let c = &self.0[i];
        let r = c.r.abs();
        let (a, b) = (V3::from(c.a), V3::from(c.b));
        let e = v3(r, r, r);
        Bounds {
            min: a.min(b) - e,
            max: a.max(b) + e,
        }
    }
}

/// Ray–capped-cylinder exactly as the impostor: tube (both walls), then flat discs or
/// hemispheres competing for the nearest t. Returns (t, normal, end half 0/1).
#[inline]
pub fn cylinder_hit(
    r: &LocalRay,
    c: &Cyl,
    caps: CylinderCaps,
    tmin: f32,
    tmax: f32,
) -> Option<(f32, V3, u32)> {
    let (a, b, rad) = (V3::from(c.a), V3::from(c.b), c.r);
    let ba = b - a;
    let baba = ba.dot(ba);
    if baba <= 0.0 || rad <= 0.0 {
        return None;
    }
    let oc = r.o - a;
    let bard = ba.dot(r.d);
    let baoc = ba.dot(oc);
    let mut best = tmax;
    let mut normal = v3(0.0, 0.0, 1.0);
    let mut side = 0;
    let mut found = false;
    let k2 = baba - bard * bard;
    if k2 > 1e-7 * baba {
        let k1 = baba * oc.dot(r.d) - baoc * bard;
        let k0 = baba * oc.dot(oc) - baoc * baoc - rad * rad * baba;
        let h = k1 * k1 - k2 * k0;
        if h >= 0.0 {
            let h = h.sqrt();
            for t in [(-k1 - h) / k2, (-k1 + h) / k2] {
                let y = baoc + t * bard;
                if t > tmin && t < best && y >= 0.0 && y <= baba {
                    best = t;
                    normal = (oc + r.d * t - ba * (y / baba)) * (1.0 / rad);
                    side = u32::from(y > 0.5 * baba);
                    found = true;
                }
            }
        }
    }
    match caps {
        CylinderCaps::None => {}
        CylinderCaps::Flat => {
            let n = ba * (1.0 / baba.sqrt());
            for (e, p, nn) in [(0u32, a, -n), (1u32, b, n)] {
                let den = r.d.dot(nn);
                if den.abs() > 1e-8 {
                    let t = (p - r.o).dot(nn) / den;
                    let q = r.o + r.d * t - p;
                    if t > tmin && t < best && q.dot(q) <= rad * rad {
                        best = t;
                        normal = nn;
                        side = e;
                        found = true;
                    }
                }
            }
        }
        CylinderCaps::Round => {
            for (e, p) in [(0u32, a), (1u32, b)] {
                if let Some(t) = sphere_t(r, p, rad, tmin, best) {
                    best = t;
                    normal = (r.o + r.d * t - p) * (1.0 / rad);
                    side = e;
                    found = true;
                }
            }
        }
    }
    found.then_some((best, normal, side))
}

impl Cylinders {
    /// Builds from scene arrays.
    pub fn new(
        starts: &[[f32; 3]],
        ends: &[[f32; 3]],
        radii: &[f32],
        caps: CylinderCaps,
        groups: Option<&[[u32; 2]]>,
        size: f32,
    ) -> Self {
        let data: Vec<Cyl> = starts
            .iter()
            .zip(ends)
            .enumerate()
            .map(|(i, (s, e))| Cyl {
                a: *s,
                b: *e,
                r: radius_at(radii, i) * size,
                groups: groups.map_or([i as u32; 2], |g| g[i]),
            })
            .collect();
        let (bvh, order) = bvh::build(&CylBounds(&data));
        let data = order.iter().map(|&i| data[i as usize]).collect();
        Cylinders { data, caps, bvh }
    }

    #[inline(always)]
    fn leaf(
        &self,
        r: &LocalRay,
        first: u32,
        count: u32,
        tmin: f32,
        mut tmax: f32,
    ) -> Option<LocalHit> {
        let mut best = None;
        for i in first as usize..(first + count) as usize {
            let c = &self.data[i];
            if let Some((t, n, side)) = cylinder_hit(r, c, self.caps, tmin, tmax) {
                tmax = t;
                best = Some(LocalHit {
                    t,
                    normal: n.normalize(),
                    group: c.groups[side as usize],
                    element: i as u32,
                });
            }
        }
        best
    }

    #[inline(always)]
    fn intersect_impl<const AVX: bool>(
        &self,
        r: &LocalRay,
        tmin: f32,
        mut tmax: f32,
    ) -> Option<LocalHit> {
        let rb = RayBox::new(r.o, r.d);
        let mut best = None;
        self.bvh
            .traverse_with::<AVX>(&rb, tmin, &mut tmax, |f, c, tmax| {
                if let Some(h) = self.leaf(r, f, c, tmin, *tmax) {
                    *tmax = h.t;
                    best = Some(h);
                }
                false
            });
        best
    }

    #[inline(always)]
    fn occluded_impl<const AVX: bool>(&self, r: &LocalRay, tmin: f32, mut tmax: f32) -> bool {
        let rb = RayBox::new(r.o, r.d);
        let mut hit = false;
        self.bvh
            .traverse_with::<AVX>(&rb, tmin, &mut tmax, |f, c, tmax| {
                hit = self.leaf(r, f, c, tmin, *tmax).is_some();
                hit
            });
        hit
    }

    avx2_dispatch!(fn intersect / intersect_avx2 / intersect_impl
        (&self, r: &LocalRay, tmin: f32, tmax: f32) -> Option<LocalHit>);
    avx2_dispatch!(fn occluded / occluded_avx2 / occluded_impl
        (&self, r: &LocalRay, tmin: f32, tmax: f32) -> bool);
}

/// A triangle mesh; triangles reordered to BVH leaf order.
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals, if smooth shading applies.
    pub normals: Option<Vec<[f32; 3]>>,
    /// Group per vertex (`None`: the vertex index).
    pub groups: Option<Vec<u32>>,
    /// Vertex indices per triangle.
    pub tris: Vec<[u32; 3]>,
    /// Hierarchy over `tris`.
    pub bvh: Bvh,
}

struct TriBounds<'a>(&'a [[f32; 3]], &'a [[u32; 3]]);

impl Primitives for TriBounds<'_> {
    fn count(&self) -> usize {
        self.1.len()
    }
    fn bounds(&self, i: usize) -> Bounds {
        let mut b = Bounds::EMPTY;
        for &v in &self.1[i] {
            b.add(V3::from(self.0[v as usize]));
        }
        b
    }
}

/// Möller–Trumbore, two-sided, with a hair of barycentric slack so shared edges leave no
/// cracks. Returns (t, u, v).
#[inline(always)]
pub fn triangle_hit(
    r: &LocalRay,
    p0: V3,
    p1: V3,
    p2: V3,
    tmin: f32,
    tmax: f32,
) -> Option<(f32, f32, f32)> {
    const SLACK: f32 = 1e-6;
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pv = r.d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-20 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = r.o - p0;
    let u = tv.dot(pv) * inv;
    if !(-SLACK..=1.0 + SLACK).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = r.d.dot(qv) * inv;
    if v < -SLACK || u + v > 1.0 + SLACK {
        return None;
    }
    let t = e2.dot(qv) * inv;
    (t > tmin && t < tmax).then_some((t, u, v))
}

impl Mesh {
    /// Builds from scene arrays; `flat` drops the vertex normals.
    pub fn new(
        positions: &[[f32; 3]],
        normals: Option<&[[f32; 3]]>,
        indices: &[u32],
        groups: Option<&[u32]>,
        flat: bool,
    ) -> Self {
        let n = positions.len() as u32;
        let tris: Vec<[u32; 3]> = indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .filter(|t| t.iter().all(|&i| i < n))
            .collect();
        let (bvh, order) = bvh::build(&TriBounds(positions, &tris));
        let tris = order.iter().map(|&i| tris[i as usize]).collect();
        Mesh {
            positions: positions.to_vec(),
            normals: if flat {
                None
            } else {
                normals.map(|n| n.to_vec())
            },
            groups: groups.map(|g| g.to_vec()),
            tris,
            bvh,
        }
    }

    #[inline(always)]
    fn tri(&self, i: usize) -> (V3, V3, V3) {
        let t = self.tris[i];
        (
            V3::from(self.positions[t[0] as usize]),
            V3::from(self.positions[t[1] as usize]),
            V3::from(self.positions[t[2] as usize]),
        )
    }

    #[inline(always)]
    fn leaf(
        &self,
        r: &LocalRay,
        first: u32,
        count: u32,
        tmin: f32,
        mut tmax: f32,
    ) -> Option<(f32, usize, f32, f32)> {
        let mut best = None;
        for i in first as usize..(first + count) as usize {
            let (a, b, c) = self.tri(i);
            if let Some((t, u, v)) = triangle_hit(r, a, b, c, tmin, tmax) {
                tmax = t;
                best = Some((t, i, u, v));
            }
        }
        best
    }

    #[inline(always)]
    fn intersect_impl<const AVX: bool>(
        &self,
        r: &LocalRay,
        tmin: f32,
        mut tmax: f32,
    ) -> Option<LocalHit> {
        let rb = RayBox::new(r.o, r.d);
        let mut best = None;
        self.bvh
            .traverse_with::<AVX>(&rb, tmin, &mut tmax, |f, c, tmax| {
                if let Some(h) = self.leaf(r, f, c, tmin, *tmax) {
                    *tmax = h.0;
                    best = Some(h);
                }
                false
            });
        best.map(|(t, i, u, v)| {
            let (a, b, c) = self.tri(i);
            let flat = (b - a).cross(c - a).normalize();
            let tri = self.tris[i];
            let normal = match &self.normals {
                Some(ns) => {
                    let n = |k: usize| V3::from(ns[tri[k] as usize]);
                    let s = n(0) * (1.0 - u - v) + n(1) * u + n(2) * v;
                    if s.dot(s) < 1e-12 {
                        flat
                    } else {
                        s.normalize()
                    }
                }
                None => flat,
            };
            // Flat interpolation takes the first (provoking) vertex's group.
            let group = self.groups.as_ref().map_or(tri[0], |g| g[tri[0] as usize]);
            LocalHit {
                t,
                normal,
                group,
                element: i as u32,
            }
        })
    }

    #[inline(always)]
    fn occluded_impl<const AVX: bool>(&self, r: &LocalRay, tmin: f32, mut tmax: f32) -> bool {
        let rb = RayBox::new(r.o, r.d);
        let mut hit = false;
        self.bvh
            .traverse_with::<AVX>(&rb, tmin, &mut tmax, |f, c, tmax| {
                hit = self.leaf(r, f, c, tmin, *tmax).is_some();
                hit
            });
        hit
    }

    avx2_dispatch!(fn intersect / intersect_avx2 / intersect_impl
        (&self, r: &LocalRay, tmin: f32, tmax: f32) -> Option<LocalHit>);
    avx2_dispatch!(fn occluded / occluded_avx2 / occluded_impl
        (&self, r: &LocalRay, tmin: f32, tmax: f32) -> bool);
}

/// The traceable geometry of one render object.
pub enum Geometry {
    /// Spheres.
    Spheres(Spheres),
    /// Cylinders.
    Cylinders(Cylinders),
    /// Triangles.
    Mesh(Mesh),
    /// Nothing traceable (pixel-sized points and lines, empty objects).
    Empty,
}

impl Geometry {
    /// Builds the geometry of `p` with radii times `size`; `flat` forces flat mesh normals.
    pub fn new(p: &Primitive, size: f32, flat: bool) -> Geometry {
        match p {
            Primitive::Spheres {
                centers,
                radii,
                groups,
            } if !centers.is_empty() => {
                Geometry::Spheres(Spheres::new(centers, radii, groups.as_deref(), size))
            }
            Primitive::Cylinders {
                starts,
                ends,
                radii,
                caps,
                groups,
            } if !starts.is_empty() => Geometry::Cylinders(Cylinders::new(
                starts,
                ends,
                radii,
                *caps,
                groups.as_deref(),
                size,
            )),
            Primitive::Mesh {
                positions,
                normals,
                indices,
                groups,
            } if indices.len() >= 3 => Geometry::Mesh(Mesh::new(
                positions,
                normals.as_deref(),
                indices,
                groups.as_deref(),
                flat,
            )),
            _ => Geometry::Empty,
        }
    }

    fn bvh(&self) -> Option<&Bvh> {
        match self {
            Geometry::Spheres(s) => Some(&s.bvh),
            Geometry::Cylinders(c) => Some(&c.bvh),
            Geometry::Mesh(m) => Some(&m.bvh),
            Geometry::Empty => None,
        }
    }

    /// Object-space bounds (empty for nothing traceable).
    pub fn bounds(&self) -> Bounds {
        self.bvh().map_or(Bounds::EMPTY, |b| b.bounds)
    }

    /// Nearest hit in `(tmin, tmax)`.
    #[inline]
    pub fn intersect(&self, r: &LocalRay, tmin: f32, tmax: f32) -> Option<LocalHit> {
        match self {
            Geometry::Spheres(s) => s.intersect(r, tmin, tmax),
            Geometry::Cylinders(c) => c.intersect(r, tmin, tmax),
            Geometry::Mesh(m) => m.intersect(r, tmin, tmax),
            Geometry::Empty => None,
        }
    }

    /// Whether anything lies in `(tmin, tmax)`.
    #[inline]
    pub fn occluded(&self, r: &LocalRay, tmin: f32, tmax: f32) -> bool {
        self.occluded_near(r, tmin, tmax, NO_ELEMENT)
    }

    /// [`Geometry::occluded`] for a ray leaving element `near` (or [`NO_ELEMENT`]), whose
    /// neighbours are tested first.
    #[inline]
    pub fn occluded_near(&self, r: &LocalRay, tmin: f32, tmax: f32, near: u32) -> bool {
        match self {
            Geometry::Spheres(s) => s.occluded(r, tmin, tmax, near),
            Geometry::Cylinders(c) => c.occluded(r, tmin, tmax),
            Geometry::Mesh(m) => m.occluded(r, tmin, tmax),
            Geometry::Empty => false,
        }
    }

    /// Bytes held (element data + hierarchy).
    pub fn bytes(&self) -> usize {
        match self {
            Geometry::Spheres(s) => s.data.bytes() + s.groups.len() * 4 + s.bvh.bytes(),
            Geometry::Cylinders(c) => c.data.len() * std::mem::size_of::<Cyl>() + c.bvh.bytes(),
            Geometry::Mesh(m) => {
                m.positions.len() * 12
                    + m.normals.as_ref().map_or(0, |n| n.len() * 12)
                    + m.groups.as_ref().map_or(0, |g| g.len() * 4)
                    + m.tris.len() * 12
                    + m.bvh.bytes()
            }
            Geometry::Empty => 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar and the dispatched (AVX2 here) kernels agree with brute force.
    #[test]
    fn sphere_kernels_agree_with_brute_force() {
        let mut s = 7u64;
        let mut rnd = || {
            s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let data: Vec<[f32; 4]> = (0..5000)
            .map(|_| [rnd() * 40.0, rnd() * 40.0, rnd() * 40.0, 0.2 + rnd()])
            .collect();
        let sph = Spheres::from_data(data.clone(), None);
        let (mut hits, mut blocked) = (0, 0);
        for _ in 0..4000 {
            let o = v3(rnd() * 40.0, rnd() * 40.0, rnd() * 40.0);
            let d = v3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            let r = LocalRay { o, d };
            let tmax = 3.0 + rnd() * 40.0;
            let brute = data
                .iter()
                .filter_map(|s| sphere_t(&r, v3(s[0], s[1], s[2]), s[3], 0.0, tmax))
                .fold(None, |b: Option<f32>, t| Some(b.map_or(t, |b| b.min(t))));
            for h in [
                sph.intersect_impl::<false>(&r, 0.0, tmax),
                sph.intersect(&r, 0.0, tmax),
            ] {
                match (h, brute) {
                    (Some(h), Some(t)) => assert!((h.t - t).abs() < 1e-4 * t.max(1.0)),
                    (None, None) => {}
                    other => panic!("kernel and brute force disagree: {other:?}"),
                }
            }
            let occ = brute.is_some();
            assert_eq!(sph.occluded_impl::<false>(&r, 0.0, tmax, NO_ELEMENT), occ);
            assert_eq!(sph.occluded(&r, 0.0, tmax, NO_ELEMENT), occ);
            let near = (rnd() * 5000.0) as u32;
            assert_eq!(sph.occluded_impl::<false>(&r, 0.0, tmax, near), occ);
            assert_eq!(sph.occluded(&r, 0.0, tmax, near), occ);
            hits += usize::from(occ);
            blocked += usize::from(!occ);
        }
        assert!(hits > 500 && blocked > 500, "{hits} {blocked}");
    }
}
