//! Marching cubes: the isosurface of a [`Volume`] as an indexed, closed, outward-facing mesh.
//!
//! Inside is where the value exceeds the iso level; triangles are counter-clockwise seen from
//! the lower-valued side and normals are the negated, normalised field gradient (central
//! differences, interpolated along the edge). Every grid edge's vertex is made once.
//!
//! Work is split into slabs of cell layers run in parallel. Each slab scans its planes in
//! memory order (x innermost), keeping vertex indices of the current and next plane's x/y
//! edges and the layer's z edges. Crossing edges and non-trivial cells are found a row at a
//! time from precomputed inside bits ([`RowBits`]), so empty space costs a few word operations
//! per row, and the bits also count each slab's vertices beforehand: every slab writes its
//! vertices straight into the final arrays at known offsets, and knows the final indices of
//! its top plane's vertices (the next slab's first ones, made there in the same order).

use ferromol_data::{Mesh, Volume};
use rayon::prelude::*;
use std::mem::MaybeUninit;

use super::density::NO_ATOM;
use super::mc_bits::{low_bits, window, Bits, RowBits, CHUNK};
use super::mc_tables::TABLES;

/// Where a slab's vertices and triangles go.
pub(super) trait Sink {
    /// Stores a vertex (with its group when the field has ids) and returns its final index.
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3], group: Option<u32>) -> u32;
    /// Final index of the next vertex stored.
    fn next_index(&self) -> u32;
    /// Stores a triangle (final vertex indices).
    fn triangle(&mut self, t: [u32; 3]);
    /// Normals of the vertices stored with final index `first` or later.
    fn normals_from(&mut self, first: u32) -> &mut [[f32; 3]];
}

/// One slab's share of the output: the slots of the vertices it owns in the final arrays,
/// and its triangles (with final vertex indices).
struct SlabOut<'a> {
    positions: &'a mut [MaybeUninit<[f32; 3]>],
    normals: &'a mut [MaybeUninit<[f32; 3]>],
    /// Empty without ids.
    groups: &'a mut [MaybeUninit<u32>],
    /// Slots filled so far.
    next: usize,
    /// Final index of the slab's first vertex.
    base: u32,
    triangles: Vec<[u32; 3]>,
}

impl Sink for SlabOut<'_> {
    #[inline(always)]
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3], group: Option<u32>) -> u32 {
        let slot = self.next;
        self.next += 1;
        self.positions[slot].write(p);
        self.normals[slot].write(n);
        if let Some(g) = group {
            self.groups[slot].write(g);
        }
        self.base + slot as u32
    }

    #[inline(always)]
    fn next_index(&self) -> u32 {
        self.base + self.next as u32
    }

    #[inline(always)]
    fn triangle(&mut self, t: [u32; 3]) {
        self.triangles.push(t);
    }

    #[inline(always)]
    fn normals_from(&mut self, first: u32) -> &mut [[f32; 3]] {
        let made = &mut self.normals[(first - self.base) as usize..self.next];
        // SAFETY: slots below `next` have been written (`vertex`), and `MaybeUninit<T>` has
        // the layout of `T`.
        unsafe { &mut *(made as *mut [MaybeUninit<[f32; 3]>] as *mut [[f32; 3]]) }
    }
}

/// Scales each normal to unit length (zero ones stay zero). A separate pass over a plane's
/// new vertices rather than per vertex, so that the square roots and divisions run eight
/// to an AVX2 instruction; each lane does the scalar operations, so the bits are the same.
#[inline(always)]
fn normalise(ns: &mut [[f32; 3]]) {
    const LANES: usize = 8;
    let mut chunks = ns.chunks_exact_mut(LANES);
    for c in &mut chunks {
        // Lengths first, into a contiguous array, so the root and division vectorise.
        let mut inv = [0f32; LANES];
        for (l, n) in inv.iter_mut().zip(c.iter()) {
            *l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        }
        // Multiplying by 1 leaves a zero (or NaN) normal as it was, like skipping it.
        for l in &mut inv {
            *l = if *l > 0.0 { 1.0 / *l } else { 1.0 };
        }
        for (n, &l) in c.iter_mut().zip(&inv) {
            *n = n.map(|x| x * l);
        }
    }
    for n in chunks.into_remainder() {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len > 0.0 {
            // One division instead of three.
            let inv = 1.0 / len;
            *n = n.map(|c| c * inv);
        }
    }
}

/// Grid shape and iso level of one extraction.
#[derive(Clone, Copy)]
pub(super) struct Shape {
    iso: f32,
    nx: usize,
    ny: usize,
    nz: usize,
    origin: [f32; 3],
    axes: [[f32; 3]; 3],
    /// Inverse transpose of the grid axes: maps an index-space gradient to Cartesian.
    grad_map: [[f32; 3]; 3],
}

impl Shape {
    /// The isosurface at `iso` of a grid of `dims` points, point (i, j, k) at
    /// `origin + i · axes[0] + j · axes[1] + k · axes[2]`.
    pub fn new(iso: f32, dims: [usize; 3], origin: [f32; 3], axes: [[f32; 3]; 3]) -> Shape {
        let [nx, ny, nz] = dims;
        Shape {
            iso,
            nx,
            ny,
            nz,
            origin,
            axes,
            grad_map: inverse_transpose(&axes),
        }
    }

    /// The iso level.
    pub fn iso(&self) -> f32 {
        self.iso
    }
}

/// The field as marching cubes reads it: plane `k` of the values (and ids) starts at
/// `(k & mask) · nx · ny`, and of the bits at slot `k & mask` too, so one code serves a whole
/// volume (`mask` all ones) and a ring of the last few planes (`mask` = ring size − 1).
#[derive(Clone, Copy)]
pub(super) struct Field<'a> {
    /// Values, `nx · ny` per plane slot.
    pub data: &'a [f32],
    /// Dominant atom per voxel, laid out like `data` (vertex groups), if any.
    pub ids: Option<&'a [u32]>,
    /// Inside bits of the same planes.
    pub bits: Bits<'a>,
    /// Plane `k` is in slot `k & mask`.
    pub mask: usize,
}

/// Shared, read-only context of one extraction step.
pub(super) struct Ctx<'a> {
    /// Grid and iso level.
    pub s: Shape,
    /// Where the planes are read.
    pub f: Field<'a>,
}

impl Ctx<'_> {
    /// Index of voxel (i, j, k) in the field's buffers.
    #[inline(always)]
    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.s.nx * j + self.s.nx * self.s.ny * (k & self.f.mask)
    }

    /// Whether every voxel of the grid indexes into the field's values (and ids): the
    /// condition of the unchecked loads in [`Ctx::vertex`], tested once per plane.
    #[inline(always)]
    fn fits(&self) -> bool {
        let need = (self.f.mask.min(self.s.nz - 1) + 1) * self.s.nx * self.s.ny;
        self.f.data.len() >= need && self.f.ids.is_none_or(|ids| ids.len() >= need)
    }

    #[inline(always)]
    fn at(&self, i: usize, j: usize, k: usize) -> f32 {
        self.f.data[self.index(i, j, k)]
    }

    /// Index-space gradient by central differences (one-sided on the grid border).
    ///
    /// # Safety
    /// (i, j, k) lies in the grid and [`Ctx::fits`] holds.
    #[inline(always)]
    unsafe fn gradient(&self, i: usize, j: usize, k: usize) -> [f32; 3] {
        let (nx, ny, nz) = (self.s.nx, self.s.ny, self.s.nz);
        let at = self.index(i, j, k);
        // SAFETY (every use): the neighbours are clamped to the grid, whose voxels all
        // index into the buffers (`fits`).
        let d = |x: usize| unsafe { *self.f.data.get_unchecked(x) };
        // Dividing by the span (2 inside, 1 on the border) is exactly multiplying by its
        // power-of-two reciprocal, without a division's latency.
        let scale = |c: usize, n: usize| if c > 0 && c + 1 < n { 0.5 } else { 1.0 };
        let diff = |c: usize, n: usize, step: usize| -> f32 {
            let lo = if c > 0 { at - step } else { at };
            let hi = if c + 1 < n { at + step } else { at };
            (d(hi) - d(lo)) * scale(c, n)
        };
        // Along z the neighbouring planes need not be adjacent in memory (a ring).
        let zl = self.index(i, j, if k > 0 { k - 1 } else { k });
        let zh = self.index(i, j, if k + 1 < nz { k + 1 } else { k });
        [
            diff(i, nx, 1),
            diff(j, ny, nx),
            (d(zh) - d(zl)) * scale(k, nz),
        ]
    }

    /// Makes the vertex on the edge from voxel (i, j, k) one step along `axis`.
    ///
    /// # Safety
    /// [`Ctx::fits`] holds.
    #[inline(always)]
    unsafe fn vertex(&self, out: &mut impl Sink, i: usize, j: usize, k: usize, axis: usize) -> u32 {
        let mut b = [i, j, k];
        b[axis] += 1;
        // One test for all the loads below: with both ends in the grid, every voxel they
        // read indexes into the buffers (`fits`).
        assert!(b[0] < self.s.nx && b[1] < self.s.ny && b[2] < self.s.nz);
        let va = self.at(i, j, k);
        let vb = self.at(b[0], b[1], b[2]);
        let mut t = (self.s.iso - va) / (vb - va);
        if !t.is_finite() {
            t = 0.5;
        }
        let mut q = [i as f32, j as f32, k as f32];
        q[axis] += t;
        // `Volume::voxel_to_cartesian`, inlined (same arithmetic).
        let (o, ax) = (&self.s.origin, &self.s.axes);
        let p: [f32; 3] =
            std::array::from_fn(|c| o[c] + (q[0] * ax[0][c] + q[1] * ax[1][c] + q[2] * ax[2][c]));
        // SAFETY: both ends are in the grid (asserted) and the caller checked `fits`.
        let (ga, gb) = unsafe { (self.gradient(i, j, k), self.gradient(b[0], b[1], b[2])) };
        let g: [f32; 3] = std::array::from_fn(|c| ga[c] + t * (gb[c] - ga[c]));
        let m = &self.s.grad_map;
        // Unnormalised: the plane's pass (`normalise`) scales it.
        let n: [f32; 3] =
            std::array::from_fn(|r| -(m[r][0] * g[0] + m[r][1] * g[1] + m[r][2] * g[2]));
        let group = self.f.ids.map(|ids| {
            // Both loaded, then chosen: `t < 0.5` is a coin toss for a branch.
            // SAFETY: both ends are in the grid and `ids` is as long as `data` (`fits`).
            let (va, vb) = unsafe {
                (
                    *ids.get_unchecked(self.index(i, j, k)),
                    *ids.get_unchecked(self.index(b[0], b[1], b[2])),
                )
            };
            let (near, far) = if t < 0.5 { (va, vb) } else { (vb, va) };
            if near == NO_ATOM {
                far
            } else {
                near
            }
        });
        out.vertex(p, n, group)
    }

    /// Vertices on the x and y edges of plane `k`. With `borrowed`, the plane belongs to the
    /// next slab, whose first vertices (from final index `out.next_index()`, as all of this
    /// slab's own vertices are made by then) it holds in the same order: only their indices
    /// are recorded.
    #[inline(always)]
    pub fn plane(&self, out: &mut impl Sink, k: usize, ev: &mut [u32], borrowed: bool) {
        assert!(self.fits(), "marching cubes: field shorter than its grid");
        let first = out.next_index();
        let mut next = first;
        let mut make = |out: &mut _, i: usize, j: usize, axis: usize| {
            if borrowed {
                next += 1;
                next - 1
            } else {
                // SAFETY: `fits` was asserted above.
                unsafe { self.vertex(out, i, j, k, axis) }
            }
        };
        let (nx, ny) = (self.s.nx, self.s.ny);
        let plane = nx * ny;
        let (xe, rest) = ev[ev_slot(0, k) * plane..].split_at_mut(plane);
        let ye = &mut rest[(ev_slot(1, k) - ev_slot(0, k) - 1) * plane..][..plane];
        for j in 0..ny {
            let row = self.f.bits.row(j, k);
            for q in (0..nx - 1).step_by(CHUNK) {
                let w = window(row, q);
                let mut e = (w ^ (w >> 1)) & low_bits((nx - 1 - q).min(CHUNK));
                while e != 0 {
                    let i = q + e.trailing_zeros() as usize;
                    xe[j * nx + i] = make(out, i, j, 0);
                    e &= e - 1;
                }
            }
            if j + 1 < ny {
                // Bits past the row's end are 0 in both rows, so they never cross.
                let up = self.f.bits.row(j + 1, k);
                for (q, (&a, &b)) in row.iter().zip(up).enumerate() {
                    let mut e = a ^ b;
                    while e != 0 {
                        let i = 64 * q + e.trailing_zeros() as usize;
                        ye[j * nx + i] = make(out, i, j, 1);
                        e &= e - 1;
                    }
                }
            }
        }
        if !borrowed {
            normalise(out.normals_from(first));
        }
    }

    /// Vertices on the z edges between planes `k` and `k + 1`, into their plane of `ev`.
    #[inline(always)]
    pub fn z_edges(&self, out: &mut impl Sink, k: usize, ev: &mut [u32]) {
        assert!(self.fits(), "marching cubes: field shorter than its grid");
        let first = out.next_index();
        let (nx, ny) = (self.s.nx, self.s.ny);
        let ze = &mut ev[ev_slot(2, k) * nx * ny..][..nx * ny];
        for j in 0..ny {
            let (lo, hi) = (self.f.bits.row(j, k), self.f.bits.row(j, k + 1));
            for (q, (&a, &b)) in lo.iter().zip(hi).enumerate() {
                let mut e = a ^ b;
                while e != 0 {
                    let i = 64 * q + e.trailing_zeros() as usize;
                    // SAFETY: `fits` was asserted above.
                    ze[j * nx + i] = unsafe { self.vertex(out, i, j, k, 2) };
                    e &= e - 1;
                }
            }
        }
        normalise(out.normals_from(first));
    }

    /// Triangles of cell layer `k`, from the edge vertex indices around it.
    #[inline(always)]
    pub fn cells(&self, out: &mut impl Sink, k: usize, ev: &[u32]) {
        let (nx, ny) = (self.s.nx, self.s.ny);
        let t = &*TABLES;
        let plane = nx * ny;
        // Where each of the 12 cube edges keeps its vertex index in `ev`, relative to the
        // cell's (i, j): one load per edge instead of a branch on the edge's axis.
        // Padded to 16 so that `e & 15` needs no bounds check.
        let off: [usize; 16] = std::array::from_fn(|e| {
            let (a, b) = (e & 1, (e >> 1) & 1);
            match e >> 2 {
                0 => ev_slot(0, k + b) * plane + a * nx,
                1 => ev_slot(1, k + b) * plane + a,
                2 => ev_slot(2, k) * plane + b * nx + a,
                _ => 0,
            }
        });
        // The last cell's farthest edge entry is in `ev`, so the unchecked loads below (cell
        // (i, j) at `j · nx + i`, i ≤ nx − 2, j ≤ ny − 2) are in bounds.
        let reach = (ny - 2) * nx + (nx - 2) + off.iter().max().unwrap_or(&0);
        assert!(
            reach < ev.len(),
            "marching cubes: edge-index buffer too short"
        );
        let bits = &self.f.bits;
        for j in 0..ny - 1 {
            let (ra, rb) = (bits.row(j, k), bits.row(j + 1, k));
            let (rc, rd) = (bits.row(j, k + 1), bits.row(j + 1, k + 1));
            for q in (0..nx - 1).step_by(CHUNK) {
                // Bit t of each window: the corner at x = q + t of the cell's four rows.
                let (a, b, c, d) = (window(ra, q), window(rb, q), window(rc, q), window(rd, q));
                let (any, all) = (a | b | c | d, a & b & c & d);
                // Cells with a corner inside and a corner outside.
                let mut live =
                    (any | any >> 1) & !(all & all >> 1) & low_bits((nx - 1 - q).min(CHUNK));
                while live != 0 {
                    let s = live.trailing_zeros();
                    live &= live - 1;
                    let case = ((a >> s) & 3
                        | ((b >> s) & 3) << 2
                        | ((c >> s) & 3) << 4
                        | ((d >> s) & 3) << 6) as usize;
                    let cell = j * nx + q + s as usize;
                    // SAFETY: `cell` is a cell of the layer (`live` is masked to the row's
                    // cells), so `cell + off[..]` ≤ `reach` < `ev.len()` (asserted above).
                    let edge = |e: u8| -> u32 {
                        unsafe { *ev.get_unchecked(cell + off[e as usize & 15]) }
                    };
                    for tri in &t.tris[t.offsets[case] as usize..t.offsets[case + 1] as usize] {
                        out.triangle(tri.map(edge));
                    }
                }
            }
        }
    }

    /// Runs cell layers `k0..k1` into `out`; with `top_borrowed` plane `k1`'s vertices are the
    /// next slab's (its first ones), otherwise (the last slab) this slab's.
    #[inline(always)]
    fn slab(&self, k0: usize, k1: usize, top_borrowed: bool, out: &mut SlabOut, ev: &mut [u32]) {
        self.plane(out, k0, ev, false);
        for k in k0..k1 {
            self.z_edges(out, k, ev);
            self.plane(out, k + 1, ev, top_borrowed && k + 1 == k1);
            self.cells(out, k, ev);
        }
        debug_assert_eq!(out.next, out.positions.len());
    }
}

impl Ctx<'_> {
    /// [`Ctx::slab`], compiled for AVX2 + FMA when the CPU has them. (Through
    /// `simd::dispatch` the closure was too large for LLVM to inline into the wider function,
    /// so it ran as baseline code; a `target_feature` function inlines `slab` itself.)
    fn slab_dispatch(&self, k0: usize, k1: usize, top: bool, out: &mut SlabOut, ev: &mut [u32]) {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::wide_vectors() {
            // SAFETY: AVX2 and FMA were detected (`wide_vectors`).
            return unsafe { self.slab_avx2(k0, k1, top, out, ev) };
        }
        self.slab(k0, k1, top, out, ev)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn slab_avx2(&self, k0: usize, k1: usize, top: bool, out: &mut SlabOut, ev: &mut [u32]) {
        self.slab(k0, k1, top, out, ev)
    }
}

/// Plane of a slab's vertex-index buffer holding the vertices of `axis`'s edges (0: x, 1: y,
/// starting in plane `k`; 2: z, between planes `k` and `k + 1`): x and y edges alternate
/// between two planes by parity, so a cell layer sees its bottom and top planes at once.
#[inline(always)]
pub(super) fn ev_slot(axis: usize, k: usize) -> usize {
    match axis {
        0 => k & 1,
        1 => 2 + (k & 1),
        _ => 4,
    }
}

/// Inverse transpose of the matrix whose columns are the grid axes (identity if singular).
pub(super) fn inverse_transpose(axes: &[[f32; 3]; 3]) -> [[f32; 3]; 3] {
    // m[r][c] = axes[c][r]: columns are the axis vectors.
    let m: [[f64; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|c| axes[c][r] as f64));
    let cof = |r: usize, c: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
        m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]
    };
    let det = m[0][0] * cof(0, 0) + m[0][1] * cof(0, 1) + m[0][2] * cof(0, 2);
    if det.abs() < 1e-30 {
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    // inverse = adjugate / det = cofᵀ / det, so its transpose is cof / det.
    std::array::from_fn(|r| std::array::from_fn(|c| (cof(r, c) / det) as f32))
}

/// The isosurface of `v` at `iso` (inside = values above `iso`), with gradient normals and,
/// when `ids` (one per voxel, e.g. from [`super::gaussian_density`]) is given, per-vertex
/// groups from the edge's nearer voxel. `ids` of the wrong length are ignored.
pub fn marching_cubes(v: &Volume, iso: f32, ids: Option<&[u32]>) -> Mesh {
    let [nx, ny, nz] = v.dims;
    if nx < 2 || ny < 2 || nz < 2 || v.data.len() != v.len() {
        return Mesh::default();
    }
    let ids = ids.filter(|ids| ids.len() == v.len());
    let rows = RowBits::new(v, iso);
    let ctx = Ctx {
        s: Shape::new(iso, v.dims, v.origin, v.axes),
        f: Field {
            data: &v.data,
            ids,
            bits: rows.view(),
            mask: usize::MAX,
        },
    };
    let layers = nz - 1;
    let threads = rayon::current_num_threads().max(1);
    // A few slabs per thread for balance, each at least a few layers thick.
    let slab = layers.div_ceil(threads * 4).max(8);
    let count = layers.div_ceil(slab);
    // Vertices each slab owns, counted from the inside bits: its planes' x and y edges (the
    // top plane's only in the last slab) and its layers' z edges.
    let bits = &rows;
    let owned: Vec<usize> = (0..count)
        .map(|s| {
            let (k0, k1) = (s * slab, ((s + 1) * slab).min(layers));
            let own: usize = (k0..k1).map(|k| bits.xy[k] + bits.z[k]).sum();
            own + if s + 1 == count { bits.xy[k1] } else { 0 }
        })
        .collect();
    let nv: usize = owned.iter().sum();
    let groups = ids.is_some();
    // Not zeroed: every slot is written once by its slab (checked below before use).
    let mut positions: Vec<[f32; 3]> = Vec::with_capacity(nv);
    let mut normals: Vec<[f32; 3]> = Vec::with_capacity(nv);
    let mut group: Vec<u32> = Vec::with_capacity(if groups { nv } else { 0 });
    for v in [&positions, &normals] {
        crate::pages::advise_huge(v);
    }
    crate::pages::advise_huge(&group);
    // Disjoint output pieces per slab, filled in parallel.
    let mut outs = Vec::with_capacity(count);
    {
        let (mut p, mut n, mut g) = (
            &mut positions.spare_capacity_mut()[..nv],
            &mut normals.spare_capacity_mut()[..nv],
            &mut group.spare_capacity_mut()[..if groups { nv } else { 0 }],
        );
        let mut base = 0;
        for &own in &owned {
            let (pa, pr) = std::mem::take(&mut p).split_at_mut(own);
            let (na, nr) = std::mem::take(&mut n).split_at_mut(own);
            let (ga, gr) = std::mem::take(&mut g).split_at_mut(if groups { own } else { 0 });
            outs.push(SlabOut {
                positions: pa,
                normals: na,
                groups: ga,
                next: 0,
                base: base as u32,
                triangles: Vec::new(),
            });
            (p, n, g) = (pr, nr, gr);
            base += own;
        }
    }
    // Vertex-index planes, reused by the slabs a thread runs: an entry is only read for a
    // crossing edge, which its slab has just written, so stale entries are harmless.
    let scratch = || vec![0u32; 5 * nx * ny];
    let done: Vec<(Vec<[u32; 3]>, bool)> = outs
        .into_par_iter()
        .enumerate()
        .map_init(scratch, |ev, (s, mut out)| {
            let k0 = s * slab;
            let k1 = (k0 + slab).min(layers);
            // About two triangles per vertex on a closed surface.
            out.triangles.reserve(2 * out.positions.len() + 64);
            ctx.slab_dispatch(k0, k1, s + 1 < count, &mut out, ev);
            (out.triangles, out.next == out.positions.len())
        })
        .collect();
    // Each slab made exactly the vertices counted for it, so all `nv` slots are written; a
    // miscount would leave slots unwritten, which must never be exposed.
    assert!(
        done.iter().all(|d| d.1),
        "marching cubes: vertex count mismatch"
    );
    // SAFETY: every slab filled all of its disjoint piece (asserted above), and the pieces
    // cover `0..nv` of each buffer (of `group` only when it has ids).
    unsafe {
        positions.set_len(nv);
        normals.set_len(nv);
        group.set_len(if groups { nv } else { 0 });
    }
    let tris: Vec<Vec<[u32; 3]>> = done.into_iter().map(|d| d.0).collect();
    Mesh {
        positions,
        normals: Some(normals),
        triangles: concat(tris),
        groups: groups.then_some(group),
        colors: None,
    }
}

/// The slabs' triangles, in order, in one vector (copied in parallel).
fn concat(parts: Vec<Vec<[u32; 3]>>) -> Vec<[u32; 3]> {
    let nt = parts.iter().map(Vec::len).sum();
    let mut all: Vec<[u32; 3]> = Vec::with_capacity(nt);
    crate::pages::advise_huge(&all);
    let mut pieces = Vec::with_capacity(parts.len());
    let mut rest = &mut all.spare_capacity_mut()[..nt];
    for p in &parts {
        let (a, r) = std::mem::take(&mut rest).split_at_mut(p.len());
        pieces.push(a);
        rest = r;
    }
    pieces
        .into_par_iter()
        .zip(parts.par_iter())
        .for_each(|(a, p)| {
            for (a, t) in a.iter_mut().zip(p) {
                a.write(*t);
            }
        });
    // SAFETY: the pieces cover `0..nt` and each was written in full from its part (same
    // length).
    unsafe { all.set_len(nt) };
    all
}
