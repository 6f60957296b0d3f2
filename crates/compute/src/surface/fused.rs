//! The Gaussian surface in one pass: each z plane of the density (and of its dominant-atom
//! ids) is made just before marching cubes needs it, into a ring of the last four planes,
//! so the whole grid (8 bytes per voxel, 12 MB for adk at 0.5 Å) and MC's inside bits for it
//! are never written to fresh memory and read back; the ring, its bits and MC's edge indices
//! (~0.6 MB for adk) stay in the core's caches.
//!
//! The mesh is the one [`super::marching_cubes`] makes from [`super::gaussian_density`]'s
//! grid, bit for bit: the planes hold the same values, and marching cubes runs the same
//! steps (`Ctx::plane`, `Ctx::z_edges`, `Ctx::cells`) in the same order. Threads take
//! contiguous ranges of cell layers; vertex and triangle order do not depend on the split,
//! since each range makes its vertices in the global order (plane by plane) and refers to the
//! next range's first vertices by their position there. A range recomputes the density of the
//! three planes it shares with its neighbours (one below, two above, for the gradients).

use ferromol_data::Mesh;
use rayon::prelude::*;
use std::cell::RefCell;
use std::mem::MaybeUninit;
use std::sync::Mutex;

use super::density::{DensityPlan, GaussianParams, PlaneScratch, MAX_VOXELS};
use super::marching_cubes::{Ctx, Field, Shape, Sink};
use super::mc_bits::{fill_row, words_per_row, Bits};

/// Planes kept: the gradients at a z edge's ends read the plane below and the plane above.
const RING: usize = 4;

/// Ranges of cell layers per rayon thread (more balance the load on a busy machine, but each
/// costs three extra density planes).
const RANGES_PER_THREAD: usize = 2;

/// One range's vertices and triangles, indices counted from the range's first vertex.
#[derive(Default)]
struct Part {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    groups: Vec<u32>,
    triangles: Vec<[u32; 3]>,
}

impl Part {
    /// Room for `vertices` vertices and twice as many triangles.
    fn with_capacity(vertices: usize) -> Part {
        Part {
            positions: Vec::with_capacity(vertices),
            normals: Vec::with_capacity(vertices),
            groups: Vec::with_capacity(vertices),
            triangles: Vec::with_capacity(2 * vertices),
        }
    }

    /// The part as a mesh. Its spare capacity (under 2× for a protein, see
    /// `DensityPlan::vertex_estimate`) is not returned: shrinking moved each vector into a
    /// small chunk, after which glibc handed the next call fresh pages every time (~1000 for
    /// adk, ~3 ms here); unshrunk, a freed mesh's memory serves the next one.
    fn into_mesh(self) -> Mesh {
        Mesh {
            positions: self.positions,
            normals: Some(self.normals),
            triangles: self.triangles,
            groups: Some(self.groups),
            colors: None,
        }
    }

    fn clear(&mut self) {
        self.positions.clear();
        self.normals.clear();
        self.groups.clear();
        self.triangles.clear();
    }

    /// Bytes held.
    fn bytes(&self) -> usize {
        24 * self.positions.capacity() + 4 * self.groups.capacity() + 12 * self.triangles.capacity()
    }
}

/// Parts of earlier calls, reused: growing fresh vectors to a mesh's size cost a copy per
/// doubling and a page fault per 4 KiB touched, more than copying the parts out once.
static PARTS: Mutex<Vec<Part>> = Mutex::new(Vec::new());

/// Bytes of parts kept in [`PARTS`] between calls.
const POOL_BYTES: usize = 64 << 20;

impl Sink for Part {
    #[inline(always)]
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3], group: Option<u32>) -> u32 {
        let i = self.positions.len() as u32;
        self.positions.push(p);
        self.normals.push(n);
        if let Some(g) = group {
            self.groups.push(g);
        }
        i
    }

    #[inline(always)]
    fn next_index(&self) -> u32 {
        self.positions.len() as u32
    }

    #[inline(always)]
    fn triangle(&mut self, t: [u32; 3]) {
        self.triangles.push(t);
    }

    #[inline(always)]
    fn normals_from(&mut self, first: u32) -> &mut [[f32; 3]] {
        &mut self.normals[first as usize..]
    }
}

/// A thread's buffers, kept across calls: the density's plane buffers, the ring of the last
/// planes' values, ids and inside bits, and marching cubes' edge vertex indices.
#[derive(Default)]
struct Scratch {
    plane: PlaneScratch,
    data: Vec<f32>,
    ids: Vec<u32>,
    bits: Vec<u64>,
    ev: Vec<u32>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = Default::default();
}

/// `s` as slots to overwrite. Callers only ever write initialised values through it.
fn as_uninit<T>(s: &mut [T]) -> &mut [MaybeUninit<T>] {
    // SAFETY: `MaybeUninit<T>` has `T`'s layout, and the slots stay initialised because
    // every write through the result stores a `T`.
    unsafe { &mut *(s as *mut [T] as *mut [MaybeUninit<T>]) }
}

/// The Gaussian surface of spheres `(positions[i], radii[i] + radius_offset)` at the iso
/// level `p.iso_level()`, vertex groups being atom indices: the same mesh as
/// [`super::marching_cubes`] of [`super::gaussian_density`], without building the grid.
///
/// Panics when `positions` and `radii` differ in length.
pub fn gaussian_mesh(positions: &[[f32; 3]], radii: &[f32], p: &GaussianParams) -> Mesh {
    let Some(plan) = DensityPlan::new(positions, radii, p, MAX_VOXELS) else {
        return Mesh::default();
    };
    let [nx, ny, nz] = plan.dims;
    if nx < 2 || ny < 2 || nz < 2 {
        return Mesh::default();
    }
    let res = plan.resolution();
    let axes = [[res, 0.0, 0.0], [0.0, res, 0.0], [0.0, 0.0, res]];
    let shape = Shape::new(p.iso_level(), plan.dims, plan.origin(), axes);
    let threads = rayon::current_num_threads().max(1);
    let costs = plan.plane_costs();
    // One thread: one range, no planes computed twice and no copy into the mesh.
    let wanted = if threads == 1 {
        1
    } else {
        threads * RANGES_PER_THREAD
    };
    let ranges = split(&costs, nz - 1, wanted);
    if ranges.len() == 1 {
        // Written straight into the mesh's vectors, reserved to the estimate (pages never
        // touched cost nothing). Fresh pages cost ~3 µs each here; populating them in batches
        // or asking for 2 MiB pages did not help, reusing freed memory does.
        let mut part = Part::with_capacity(plan.vertex_estimate());
        SCRATCH.with(|sc| {
            let r = (0, nz - 1, false);
            range_dispatch(&plan, &shape, r, &mut sc.borrow_mut(), &mut part);
        });
        return part.into_mesh();
    }
    let mut parts: Vec<Part> = {
        let mut pool = PARTS.lock().unwrap_or_else(|e| e.into_inner());
        let keep = pool.len().saturating_sub(ranges.len());
        let mut parts = pool.split_off(keep);
        parts.resize_with(ranges.len(), Part::default);
        parts
    };
    let jobs = parts.par_iter_mut().zip(ranges.par_iter()).enumerate();
    jobs.for_each(|(s, (part, &(k0, k1)))| {
        part.clear();
        SCRATCH.with(|sc| {
            let r = (k0, k1, s + 1 < ranges.len());
            range_dispatch(&plan, &shape, r, &mut sc.borrow_mut(), part);
        });
    });
    let mesh = gather(&parts, plan.vertex_estimate());
    let mut pool = PARTS.lock().unwrap_or_else(|e| e.into_inner());
    pool.extend(parts);
    // Kept up to POOL_BYTES in all, so a huge surface does not pin its size in memory.
    let mut total = 0;
    pool.retain(|p| {
        total += p.bytes();
        total <= POOL_BYTES
    });
    mesh
}

/// Cell layers `0..layers` cut into at most `n` contiguous ranges of about equal cost
/// (`costs`: per plane), each at least a few layers deep.
fn split(costs: &[u64], layers: usize, n: usize) -> Vec<(usize, usize)> {
    const MIN_LAYERS: usize = 8;
    let n = n.min(layers / MIN_LAYERS).max(1);
    let total: u64 = costs[..layers].iter().sum();
    let mut ranges = Vec::with_capacity(n);
    let (mut k0, mut acc) = (0, 0u64);
    for (k, &c) in costs[..layers].iter().enumerate() {
        acc += c;
        let done = ranges.len() as u64 + 1;
        let deep = k + 1 - k0 >= MIN_LAYERS && layers - (k + 1) >= MIN_LAYERS;
        if ranges.len() + 1 < n && deep && acc * n as u64 >= total * done {
            ranges.push((k0, k + 1));
            k0 = k + 1;
        }
    }
    ranges.push((k0, layers));
    ranges
}

/// [`range`], compiled for AVX2 + FMA when the CPU has them (so marching cubes' steps inline
/// into the wider function, as in `Ctx::slab_dispatch`).
fn range_dispatch(
    plan: &DensityPlan,
    shape: &Shape,
    r: (usize, usize, bool),
    sc: &mut Scratch,
    out: &mut Part,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::wide_vectors() {
        // SAFETY: AVX2 and FMA were detected (`wide_vectors`).
        return unsafe { range_avx2(plan, shape, r, sc, out) };
    }
    range(plan, shape, r, sc, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn range_avx2(
    plan: &DensityPlan,
    shape: &Shape,
    r: (usize, usize, bool),
    sc: &mut Scratch,
    out: &mut Part,
) {
    range(plan, shape, r, sc, out)
}

/// Cell layers `k0..k1` of `r = (k0, k1, top_borrowed)` into `out` (see `Ctx::slab`), each
/// density plane made when the steps first need it: plane `k + 2` before layer `k`.
#[inline(always)]
fn range(
    plan: &DensityPlan,
    shape: &Shape,
    (k0, k1, top_borrowed): (usize, usize, bool),
    sc: &mut Scratch,
    out: &mut Part,
) {
    let [nx, ny, nz] = plan.dims;
    let plane = nx * ny;
    let words = words_per_row(nx) * ny;
    let Scratch {
        plane: ps,
        data,
        ids,
        bits,
        ev,
    } = sc;
    if data.len() < RING * plane {
        data.resize(RING * plane, 0.0);
        ids.resize(RING * plane, 0);
    }
    if ev.len() < 5 * plane {
        ev.resize(5 * plane, 0);
    }
    if bits.len() < RING * words {
        bits.resize(RING * words, 0);
    }
    let mut fill = |data: &mut [f32], ids: &mut [u32], bits: &mut [u64], z: usize| {
        let s = z % RING;
        let dp = &mut data[s * plane..][..plane];
        plan.plane::<false>(
            ps,
            z,
            as_uninit(dp),
            as_uninit(&mut ids[s * plane..][..plane]),
        );
        let w = words / ny;
        for (w, row) in bits[s * words..][..words].chunks_mut(w).zip(dp.chunks(nx)) {
            fill_row(w, row, shape.iso());
            // The words past the samples are read by the windows as zeros.
            w[nx.div_ceil(64)..].fill(0);
        }
    };
    for z in k0.saturating_sub(1)..=k0 + 1 {
        fill(data, ids, bits, z);
    }
    let ctx = Ctx {
        s: *shape,
        f: ring(data, ids, bits, nx, ny),
    };
    ctx.plane(out, k0, ev, false);
    for k in k0..k1 {
        if k + 2 < nz {
            fill(data, ids, bits, k + 2);
        }
        let ctx = Ctx {
            s: *shape,
            f: ring(data, ids, bits, nx, ny),
        };
        ctx.z_edges(out, k, ev);
        ctx.plane(out, k + 1, ev, top_borrowed && k + 1 == k1);
        ctx.cells(out, k, ev);
    }
}

/// The ring buffers as marching cubes reads them.
#[inline(always)]
fn ring<'a>(data: &'a [f32], ids: &'a [u32], bits: &'a [u64], nx: usize, ny: usize) -> Field<'a> {
    let (plane, words) = (nx * ny, words_per_row(nx) * ny);
    Field {
        data: &data[..RING * plane],
        ids: Some(&ids[..RING * plane]),
        bits: Bits::new(&bits[..RING * words], nx, ny, RING - 1),
        mask: RING - 1,
    }
}

/// The ranges' parts as one mesh, copied in parallel; a part's indices move by the vertices
/// of the parts before it.
fn gather(parts: &[Part], estimate: usize) -> Mesh {
    let nv: usize = parts.iter().map(|p| p.positions.len()).sum();
    let nt: usize = parts.iter().map(|p| p.triangles.len()).sum();
    // The capacity of a single range's mesh (see `Part::into_mesh`).
    let (cv, ct) = (nv.max(estimate), nt.max(2 * estimate));
    let mut positions: Vec<[f32; 3]> = Vec::with_capacity(cv);
    let mut normals: Vec<[f32; 3]> = Vec::with_capacity(cv);
    let mut groups: Vec<u32> = Vec::with_capacity(cv);
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(ct);
    crate::pages::advise_huge(&positions);
    crate::pages::advise_huge(&normals);
    crate::pages::advise_huge(&groups);
    crate::pages::advise_huge(&triangles);
    let mut jobs = Vec::with_capacity(parts.len());
    {
        let (mut p, mut n, mut g, mut t) = (
            &mut positions.spare_capacity_mut()[..nv],
            &mut normals.spare_capacity_mut()[..nv],
            &mut groups.spare_capacity_mut()[..nv],
            &mut triangles.spare_capacity_mut()[..nt],
        );
        let mut base = 0u32;
        for part in parts {
            let (v, m) = (part.positions.len(), part.triangles.len());
            let (pa, pr) = std::mem::take(&mut p).split_at_mut(v);
            let (na, nr) = std::mem::take(&mut n).split_at_mut(v);
            let (ga, gr) = std::mem::take(&mut g).split_at_mut(v);
            let (ta, tr) = std::mem::take(&mut t).split_at_mut(m);
            jobs.push((part, base, pa, na, ga, ta));
            (p, n, g, t) = (pr, nr, gr, tr);
            base += v as u32;
        }
    }
    jobs.into_par_iter().for_each(|(part, base, p, n, g, t)| {
        for (d, s) in p.iter_mut().zip(&part.positions) {
            d.write(*s);
        }
        for (d, s) in n.iter_mut().zip(&part.normals) {
            d.write(*s);
        }
        for (d, s) in g.iter_mut().zip(&part.groups) {
            d.write(*s);
        }
        for (d, s) in t.iter_mut().zip(&part.triangles) {
            d.write(s.map(|i| i + base));
        }
    });
    // SAFETY: the pieces cover `0..nv` and `0..nt` of the buffers, and each was written in
    // full from its part (same lengths: every vertex of a part has its group).
    unsafe {
        positions.set_len(nv);
        normals.set_len(nv);
        groups.set_len(nv);
        triangles.set_len(nt);
    }
    Mesh {
        positions,
        normals: Some(normals),
        triangles,
        groups: Some(groups),
        colors: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_cover_the_layers_in_order() {
        let costs: Vec<u64> = (0..130).map(|k| 1 + (k as u64 % 17) * 3).collect();
        for n in [1, 2, 3, 4, 8, 40] {
            let r = split(&costs, 129, n);
            assert!(r.len() <= n && !r.is_empty());
            assert_eq!(r[0].0, 0);
            assert_eq!(r.last().unwrap().1, 129);
            assert!(r.windows(2).all(|w| w[0].1 == w[1].0));
            assert!(r.iter().all(|&(a, b)| b - a >= 8), "{r:?}");
        }
        assert_eq!(split(&costs[..4], 3, 4), vec![(0, 3)]);
    }
}
