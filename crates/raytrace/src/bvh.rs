//! A bounding volume hierarchy built with binned SAH (in parallel with rayon at the top
//! levels) as compact 32-byte binary nodes, then collapsed into 8-wide nodes for traversal.

use crate::vec3::V3;
pub use crate::wide::{collapse, Bvh, RayBox, WideNode};

/// Number of SAH bins per axis.
pub const BINS: usize = 16;
/// Largest leaf; larger ranges always split.
pub const MAX_LEAF: usize = 8;
/// Ranges at least this large bin along their widest axis only.
const WIDEST_AXIS_ONLY: usize = 512;
/// Ranges at least this large split into parallel rayon tasks.
const PAR_THRESHOLD: usize = 32 * 1024;
/// Ranges at least this large bin their primitives in parallel.
const PAR_BIN_THRESHOLD: usize = 256 * 1024;
/// Past this depth nodes split at the median, bounding the traversal stack.
const MEDIAN_DEPTH: usize = 32;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: V3,
    /// Largest corner.
    pub max: V3,
}

impl Bounds {
    /// The empty box.
    pub const EMPTY: Bounds = Bounds {
        min: V3 {
            x: f32::INFINITY,
            y: f32::INFINITY,
            z: f32::INFINITY,
        },
        max: V3 {
            x: f32::NEG_INFINITY,
            y: f32::NEG_INFINITY,
            z: f32::NEG_INFINITY,
        },
    };

    /// Grows to hold `o`.
    #[inline(always)]
    pub fn union(&mut self, o: &Bounds) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }

    /// Grows to hold point `p`.
    #[inline(always)]
    pub fn add(&mut self, p: V3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// The centre.
    #[inline(always)]
    pub fn center(&self) -> V3 {
        (self.min + self.max) * 0.5
    }

    /// Half the surface area (the SAH only needs ratios); 0 when empty.
    #[inline(always)]
    pub fn half_area(&self) -> f32 {
        let d = self.max - self.min;
        if d.x < 0.0 {
            0.0
        } else {
            d.x * d.y + d.y * d.z + d.z * d.x
        }
    }
}

/// A binary build node: bounds, then either (inner) the right child's index with the left
/// child right after this node, or (leaf, `count > 0`) the first primitive and their count.
/// Only the builder keeps these; traversal uses their 8-wide collapse ([`Bvh`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BinNode {
    /// Box minimum.
    pub min: [f32; 3],
    /// Box maximum.
    pub max: [f32; 3],
    /// Right child (inner) or first primitive (leaf).
    pub index: u32,
    /// Primitive count; 0 marks an inner node.
    pub count: u32,
}

const _: () = assert!(std::mem::size_of::<BinNode>() == 32);

/// What the builder needs to know about the primitives.
pub trait Primitives: Sync {
    /// Number of primitives.
    fn count(&self) -> usize;
    /// Bounds of primitive `i`.
    fn bounds(&self, i: usize) -> Bounds;
}

/// Four lanes (x, y, z, spare) kept 16-byte aligned so the box arithmetic of the hot build
/// loops compiles to packed SSE instructions instead of per-component scalar code.
#[repr(C, align(16))]
#[derive(Clone, Copy)]
struct F4([f32; 4]);

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::{
    __m128, _mm_add_ps, _mm_cvttps_epi32, _mm_load_ps, _mm_max_ps, _mm_min_ps, _mm_mul_ps,
    _mm_set1_ps, _mm_store_ps, _mm_storeu_si128, _mm_sub_ps,
};

impl F4 {
    const INF: F4 = F4([f32::INFINITY; 4]);
    const NEG_INF: F4 = F4([f32::NEG_INFINITY; 4]);
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn m(self) -> __m128 {
        // SAFETY: `F4` is 16-byte aligned and four f32 wide.
        unsafe { _mm_load_ps(self.0.as_ptr()) }
    }
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn of(v: __m128) -> F4 {
        let mut o = F4([0.0; 4]);
        // SAFETY: as in `m`.
        unsafe { _mm_store_ps(o.0.as_mut_ptr(), v) };
        o
    }
    /// Lane-wise `a < b ? a : b` (the scalar fallback matches `minps`).
    #[inline(always)]
    fn min(self, o: F4) -> F4 {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: SSE2 is part of the x86_64 baseline.
        return F4::of(unsafe { _mm_min_ps(self.m(), o.m()) });
        #[cfg(not(target_arch = "x86_64"))]
        F4(std::array::from_fn(|k| {
            crate::vec3::fmin(self.0[k], o.0[k])
        }))
    }
    /// Lane-wise `a > b ? a : b`.
    #[inline(always)]
    fn max(self, o: F4) -> F4 {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `min`.
        return F4::of(unsafe { _mm_max_ps(self.m(), o.m()) });
        #[cfg(not(target_arch = "x86_64"))]
        F4(std::array::from_fn(|k| {
            crate::vec3::fmax(self.0[k], o.0[k])
        }))
    }
    /// The midpoint of `self` and `o`, computed as `(a + b) * 0.5` like [`Bounds::center`].
    #[inline(always)]
    fn mid(self, o: F4) -> F4 {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `min`.
        return F4::of(unsafe { _mm_mul_ps(_mm_add_ps(self.m(), o.m()), _mm_set1_ps(0.5)) });
        #[cfg(not(target_arch = "x86_64"))]
        F4(std::array::from_fn(|k| (self.0[k] + o.0[k]) * 0.5))
    }
    fn from_v3(v: V3, w: f32) -> F4 {
        F4([v.x, v.y, v.z, w])
    }
    fn v3(self) -> V3 {
        V3::from([self.0[0], self.0[1], self.0[2]])
    }
}

/// A box in [`F4`] lanes (the spare lane is ignored).
#[derive(Clone, Copy)]
struct Box4 {
    lo: F4,
    hi: F4,
}

impl Box4 {
    const EMPTY: Box4 = Box4 {
        lo: F4::INF,
        hi: F4::NEG_INF,
    };
    #[inline(always)]
    fn union(&mut self, lo: F4, hi: F4) {
        self.lo = self.lo.min(lo);
        self.hi = self.hi.max(hi);
    }
    #[inline(always)]
    fn merge(&mut self, o: &Box4) {
        self.union(o.lo, o.hi);
    }
    fn bounds(&self) -> Bounds {
        Bounds {
            min: self.lo.v3(),
            max: self.hi.v3(),
        }
    }
    fn from_bounds(b: &Bounds) -> Box4 {
        Box4 {
            lo: F4::from_v3(b.min, 0.0),
            hi: F4::from_v3(b.max, 0.0),
        }
    }
}

/// A primitive's bounds with its index in the spare lane of `lo` (as bits), moved around
/// while building: 32 aligned bytes, two packed loads per visit.
#[derive(Clone, Copy)]
struct PrimRef {
    lo: F4,
    hi: F4,
}

impl PrimRef {
    #[inline(always)]
    fn index(&self) -> u32 {
        self.lo.0[3].to_bits()
    }
    /// The centroid, bit for bit [`Bounds::center`] of the primitive's box.
    #[inline(always)]
    fn center(&self) -> F4 {
        self.lo.mid(self.hi)
    }
}

const _: () = assert!(std::mem::size_of::<PrimRef>() == 32);

/// Primitive bounds (`b`) and centroid bounds (`c`) of a range.
#[derive(Clone, Copy)]
struct RangeBounds {
    b: Box4,
    c: Box4,
}

impl RangeBounds {
    const EMPTY: RangeBounds = RangeBounds {
        b: Box4::EMPTY,
        c: Box4::EMPTY,
    };
    #[inline(always)]
    fn grow(&mut self, p: &PrimRef) {
        self.b.union(p.lo, p.hi);
        let c = p.center();
        self.c.union(c, c);
    }
    fn merge(mut self, o: &RangeBounds) -> RangeBounds {
        self.b.merge(&o.b);
        self.c.merge(&o.c);
        self
    }
}

/// Per-axis bins: boxes and counts.
#[derive(Clone, Copy)]
struct Binned {
    b: [[Box4; BINS]; 3],
    n: [[u32; BINS]; 3],
}

impl Binned {
    fn new() -> Binned {
        Binned {
            b: [[Box4::EMPTY; BINS]; 3],
            n: [[0; BINS]; 3],
        }
    }
    fn merge(mut self, o: &Binned) -> Binned {
        for k in 0..3 {
            for i in 0..BINS {
                self.b[k][i].merge(&o.b[k][i]);
                self.n[k][i] += o.n[k][i];
            }
        }
        self
    }
}

struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
}

/// The bin grid of a range: centroid minimum and bins per unit, per axis.
#[derive(Clone, Copy)]
struct Grid {
    lo: F4,
    scale: F4,
    last: f32,
}

impl Grid {
    fn new(cb: &Box4, nb: usize) -> Grid {
        let scale = F4(std::array::from_fn(|k| {
            let ext = cb.hi.0[k] - cb.lo.0[k];
            if k < 3 && ext > 0.0 {
                nb as f32 / ext
            } else {
                0.0
            }
        }));
        Grid {
            lo: cb.lo,
            scale,
            last: (nb - 1) as f32,
        }
    }
    /// Bin of centroid `c` along each axis: `((c - lo) * scale)` truncated, clamped to the
    /// grid (clamping before truncating gives the same bin and keeps the lanes packed).
    #[inline(always)]
    fn bins(&self, c: F4) -> [u32; 4] {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE2 is part of the x86_64 baseline; `out` is 16 bytes (unaligned
            // store).
            unsafe {
                let t = _mm_sub_ps(c.m(), self.lo.m());
                let t = _mm_max_ps(_mm_mul_ps(t, self.scale.m()), _mm_set1_ps(0.0));
                let t = _mm_min_ps(t, _mm_set1_ps(self.last));
                let mut out = [0u32; 4];
                _mm_storeu_si128(out.as_mut_ptr().cast(), _mm_cvttps_epi32(t));
                out
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        std::array::from_fn(|k| self.bin(c.0[k], k) as u32)
    }
    /// [`Grid::bins`] along axis `k` only, with the same operations in the same order.
    #[inline(always)]
    fn bin(&self, c: f32, k: usize) -> usize {
        let t = crate::vec3::fmax((c - self.lo.0[k]) * self.scale.0[k], 0.0);
        crate::vec3::fmin(t, self.last) as i32 as usize
    }
}

fn range_bounds(idx: &[PrimRef]) -> RangeBounds {
    let fold = |idx: &[PrimRef]| {
        let mut rb = RangeBounds::EMPTY;
        for r in idx {
            rb.grow(r);
        }
        rb
    };
    if idx.len() >= PAR_BIN_THRESHOLD {
        use rayon::prelude::*;
        idx.par_chunks(64 * 1024)
            .map(fold)
            .reduce(|| RangeBounds::EMPTY, |a, b| a.merge(&b))
    } else {
        fold(idx)
    }
}

/// The axes worth binning: all three for small ranges, only the widest centroid axis for
/// large ones (where the passes are memory-bound and the widest axis nearly always wins).
fn bin_axes(n: usize, cb: &Bounds) -> [bool; 3] {
    let ext = cb.max - cb.min;
    if n < WIDEST_AXIS_ONLY {
        return std::array::from_fn(|k| ext.at(k) > 0.0);
    }
    let k = widest(cb);
    std::array::from_fn(|i| i == k && ext.at(k) > 0.0)
}

fn widest(cb: &Bounds) -> usize {
    let ext = cb.max - cb.min;
    if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    }
}

fn bin_prims(idx: &[PrimRef], grid: &Grid, axes: [bool; 3]) -> Binned {
    let fold = |idx: &[PrimRef]| {
        let mut out = Binned::new();
        // One loop per axis keeps the axis test out of the per-primitive work.
        for k in (0..3).filter(|&k| axes[k]) {
            let (bins, counts) = (&mut out.b[k], &mut out.n[k]);
            for r in idx {
                let i = grid.bins(r.center())[k] as usize;
                bins[i].union(r.lo, r.hi);
                counts[i] += 1;
            }
        }
        out
    };
    if idx.len() >= PAR_BIN_THRESHOLD {
        use rayon::prelude::*;
        idx.par_chunks(64 * 1024)
            .map(fold)
            .reduce(Binned::new, |a, b| a.merge(&b))
    } else {
        fold(idx)
    }
}

fn best_split(binned: &Binned, cb: &Bounds, axes: [bool; 3], nb: usize) -> Option<Split> {
    let mut best: Option<Split> = None;
    for (k, &on) in axes.iter().enumerate() {
        if !on || cb.max.at(k) <= cb.min.at(k) {
            continue;
        }
        let (bins, counts) = (&binned.b[k], &binned.n[k]);
        // Right-to-left suffix areas and counts.
        let mut right_area = [0.0f32; BINS];
        let mut right_n = [0u32; BINS];
        let mut acc = Box4::EMPTY;
        let mut n = 0;
        for i in (1..nb).rev() {
            acc.merge(&bins[i]);
            n += counts[i];
            right_area[i] = acc.bounds().half_area();
            right_n[i] = n;
        }
        let mut acc = Box4::EMPTY;
        let mut n = 0;
        for i in 0..nb - 1 {
            acc.merge(&bins[i]);
            n += counts[i];
            if n == 0 || right_n[i + 1] == 0 {
                continue;
            }
            let cost =
                acc.bounds().half_area() * n as f32 + right_area[i + 1] * right_n[i + 1] as f32;
            if best.as_ref().is_none_or(|b| cost < b.cost) {
                best = Some(Split {
                    axis: k,
                    bin: i + 1,
                    cost,
                });
            }
        }
    }
    best
}

/// Partition by `pred` (true first) through the scratch range `tmp`, growing each side's
/// bounds on the way so the children need no extra pass. Returns the left count and both
/// sides' bounds. Branch-free: every element is written to both cursors and only the right
/// one advances, so the unpredictable side test costs no mispredictions.
#[inline(always)]
fn partition(idx: &mut [PrimRef], tmp: &mut [PrimRef], pred: impl Fn(&PrimRef) -> bool) -> Cut {
    let n = idx.len();
    assert!(tmp.len() == n);
    let (mut l, mut r) = (0usize, n);
    let mut sides = [RangeBounds::EMPTY; 2];
    for x in idx.iter() {
        let p = pred(x);
        // SAFETY: after i elements l + (n - r) == i < n, so l < r <= n and both writes
        // land in `tmp`; the one not kept is overwritten later or is the same element.
        unsafe {
            *tmp.get_unchecked_mut(l) = *x;
            *tmp.get_unchecked_mut(r - 1) = *x;
        }
        l += p as usize;
        r -= !p as usize;
        sides[!p as usize].grow(x);
    }
    idx.copy_from_slice(tmp);
    let [lb, rb] = sides;
    (l, lb, rb)
}

fn leaf(b: &Box4, start: usize, n: usize) -> BinNode {
    BinNode {
        min: [b.lo.0[0], b.lo.0[1], b.lo.0[2]],
        max: [b.hi.0[0], b.hi.0[1], b.hi.0[2]],
        index: start as u32,
        count: n as u32,
    }
}

/// A split: left count and the bounds of both sides.
type Cut = (usize, RangeBounds, RangeBounds);

/// Median along the widest centroid axis (deep nodes and degenerate bins).
fn median(idx: &mut [PrimRef], cb: &Bounds) -> Cut {
    let k = widest(cb);
    let mid = idx.len() / 2;
    idx.select_nth_unstable_by(mid, |a, c| {
        (a.lo.0[k] + a.hi.0[k]).total_cmp(&(c.lo.0[k] + c.hi.0[k]))
    });
    let (l, r) = idx.split_at(mid);
    (mid, range_bounds(l), range_bounds(r))
}

/// Decides how to split `idx` with bounds `rb`: `None` makes a leaf.
fn split_range(
    idx: &mut [PrimRef],
    tmp: &mut [PrimRef],
    rb: &RangeBounds,
    depth: usize,
) -> Option<Cut> {
    let n = idx.len();
    let cb = rb.c.bounds();
    // The 8-wide collapse turns every subtree of at most `MAX_LEAF` primitives into one
    // leaf anyway, so splitting such ranges only costs build passes.
    if n <= MAX_LEAF {
        return None;
    }
    if depth >= MEDIAN_DEPTH {
        return Some(median(idx, &cb));
    }
    let axes = bin_axes(n, &cb);
    // Fewer bins than primitives buy nothing; small nodes are most nodes.
    let nb = n.clamp(4, BINS);
    let grid = Grid::new(&rb.c, nb);
    let binned = bin_prims(idx, &grid, axes);
    let Some(s) = best_split(&binned, &cb, axes, nb) else {
        return Some(median(idx, &cb));
    };
    let (k, bin) = (s.axis, s.bin);
    let cut = partition(idx, tmp, |r| {
        grid.bin((r.lo.0[k] + r.hi.0[k]) * 0.5, k) < bin
    });
    if cut.0 == 0 || cut.0 == n {
        return Some(median(idx, &cb));
    }
    Some(cut)
}

fn build_seq(
    idx: &mut [PrimRef],
    tmp: &mut [PrimRef],
    rb: &RangeBounds,
    start: usize,
    depth: usize,
    nodes: &mut Vec<BinNode>,
) {
    match split_range(idx, tmp, rb, depth) {
        None => nodes.push(leaf(&rb.b, start, idx.len())),
        Some((k, lb, rbb)) => {
            let me = nodes.len();
            nodes.push(leaf(&rb.b, 0, 0));
            let (l, r) = idx.split_at_mut(k);
            let (lt, rt) = tmp.split_at_mut(k);
            build_seq(l, lt, &lb, start, depth + 1, nodes);
            nodes[me].index = nodes.len() as u32;
            nodes[me].count = 0;
            build_seq(r, rt, &rbb, start + k, depth + 1, nodes);
        }
    }
}

fn build_par(
    idx: &mut [PrimRef],
    tmp: &mut [PrimRef],
    rb: &RangeBounds,
    start: usize,
    depth: usize,
) -> Vec<BinNode> {
    if idx.len() < PAR_THRESHOLD {
        let mut nodes = Vec::with_capacity(idx.len() / 2 + 1);
        build_seq(idx, tmp, rb, start, depth, &mut nodes);
        return nodes;
    }
    let b = rb.b;
    let Some((k, lb, rbb)) = split_range(idx, tmp, rb, depth) else {
        return vec![leaf(&b, start, idx.len())];
    };
    let (l, r) = idx.split_at_mut(k);
    let (lt, rt) = tmp.split_at_mut(k);
    let (ln, rn) = rayon::join(
        || build_par(l, lt, &lb, start, depth + 1),
        || build_par(r, rt, &rbb, start + k, depth + 1),
    );
    let mut nodes = Vec::with_capacity(1 + ln.len() + rn.len());
    let mut root = leaf(&b, 0, 0);
    root.index = (1 + ln.len()) as u32;
    nodes.push(root);
    let shift = |mut n: BinNode, off: u32| {
        if n.count == 0 {
            n.index += off;
        }
        n
    };
    nodes.extend(ln.iter().map(|&n| shift(n, 1)));
    drop(ln);
    let off = nodes.len() as u32;
    nodes.extend(rn.iter().map(|&n| shift(n, off)));
    nodes
}

/// Builds a BVH over `p` (binary SAH, then collapsed 8-wide); returns it with the primitive
/// order (leaf ranges index into it).
pub fn build<P: Primitives>(p: &P) -> (Bvh, Vec<u32>) {
    use rayon::prelude::*;
    let n = p.count();
    if n == 0 {
        return (Bvh::default(), Vec::new());
    }
    // Partitioning compact copies of the bounds (not indices into the primitives) keeps
    // every pass over a range sequential in memory.
    let mut refs: Vec<PrimRef> = (0..n as u32)
        .into_par_iter()
        .map(|i| {
            let b = Box4::from_bounds(&p.bounds(i as usize));
            let mut lo = b.lo;
            lo.0[3] = f32::from_bits(i);
            PrimRef { lo, hi: b.hi }
        })
        .collect();
    let rb = range_bounds(&refs);
    // Scratch for the partitions, split alongside `refs`.
    let mut tmp = refs.clone();
    let nodes = build_par(&mut refs, &mut tmp, &rb, 0, 0);
    drop(tmp);
    let order = refs.par_iter().map(|r| r.index()).collect();
    (collapse(&nodes), order)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::v3;

    struct Pts(Vec<V3>);
    impl Primitives for Pts {
        fn count(&self) -> usize {
            self.0.len()
        }
        fn bounds(&self, i: usize) -> Bounds {
            let p = self.0[i];
            Bounds {
                min: p - v3(0.1, 0.1, 0.1),
                max: p + v3(0.1, 0.1, 0.1),
            }
        }
    }

    /// Walks wide node `i` inside `outer`, marking every primitive its leaves reach.
    fn check(
        nodes: &[WideNode],
        i: usize,
        outer: Bounds,
        order: &[u32],
        p: &Pts,
        seen: &mut [bool],
    ) {
        let inside = |b: Bounds, o: &Bounds| {
            (0..3).all(|k| b.min.at(k) >= o.min.at(k) - 1e-6 && b.max.at(k) <= o.max.at(k) + 1e-6)
        };
        let n = &nodes[i];
        for s in 0..crate::wide::WIDTH {
            let cb = n.child_bounds(s);
            if cb.min.x > cb.max.x {
                continue;
            }
            assert!(inside(cb, &outer));
            if n.count[s] > 0 {
                for j in n.child[s]..n.child[s] + n.count[s] {
                    let prim = order[j as usize] as usize;
                    assert!(inside(p.bounds(prim), &cb));
                    assert!(!seen[prim]);
                    seen[prim] = true;
                }
            } else {
                check(nodes, n.child[s] as usize, cb, order, p, seen);
            }
        }
    }

    #[test]
    fn every_primitive_in_exactly_one_enclosing_leaf() {
        let mut s = 1u32;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            (s as f32 / u32::MAX as f32) * 100.0
        };
        let mut pts: Vec<V3> = (0..100_000)
            .map(|_| v3(rnd(), rnd(), rnd() * 0.01))
            .collect();
        // Duplicates exercise the degenerate-centroid fallback.
        pts.extend(std::iter::repeat_n(v3(5.0, 5.0, 5.0), 50));
        let p = Pts(pts);
        let (bvh, order) = build(&p);
        let mut seen = vec![false; p.0.len()];
        check(&bvh.nodes, 0, bvh.bounds, &order, &p, &mut seen);
        assert!(seen.iter().all(|&s| s));
        assert!(bvh.nodes.len() * 2 < p.0.len());
    }
}
