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

/// A primitive's bounds and index, moved around while building.
#[derive(Clone, Copy)]
struct PrimRef {
    min: [f32; 3],
    index: u32,
    max: [f32; 3],
}

impl PrimRef {
    #[inline(always)]
    fn bounds(&self) -> Bounds {
        Bounds {
            min: V3::from(self.min),
            max: V3::from(self.max),
        }
    }
    /// Twice the centroid along axis `k` (the halving cancels in comparisons).
    #[inline(always)]
    fn center2(&self, k: usize) -> f32 {
        self.min[k] + self.max[k]
    }
}

#[derive(Clone, Copy)]
struct Bin {
    b: Bounds,
    n: u32,
}

#[derive(Clone, Copy)]
struct Binned {
    bins: [[Bin; BINS]; 3],
}

impl Binned {
    fn new() -> Binned {
        Binned {
            bins: [[Bin {
                b: Bounds::EMPTY,
                n: 0,
            }; BINS]; 3],
        }
    }
    fn merge(mut self, o: &Binned) -> Binned {
        for k in 0..3 {
            for i in 0..BINS {
                self.bins[k][i].b.union(&o.bins[k][i].b);
                self.bins[k][i].n += o.bins[k][i].n;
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

#[inline(always)]
fn bin_of(c: f32, lo: f32, scale: f32, nb: usize) -> usize {
    (((c - lo) * scale) as usize).min(nb - 1)
}

fn range_bounds(idx: &[PrimRef]) -> (Bounds, Bounds) {
    let fold = |idx: &[PrimRef]| {
        let (mut b, mut c) = (Bounds::EMPTY, Bounds::EMPTY);
        for r in idx {
            let pb = r.bounds();
            b.union(&pb);
            c.add(pb.center());
        }
        (b, c)
    };
    if idx.len() >= PAR_BIN_THRESHOLD {
        use rayon::prelude::*;
        idx.par_chunks(64 * 1024).map(fold).reduce(
            || (Bounds::EMPTY, Bounds::EMPTY),
            |mut a, b| {
                a.0.union(&b.0);
                a.1.union(&b.1);
                a
            },
        )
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
    let k = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    std::array::from_fn(|i| i == k && ext.at(k) > 0.0)
}

fn bin_prims(idx: &[PrimRef], cb: &Bounds, axes: [bool; 3], nb: usize) -> Binned {
    let ext = cb.max - cb.min;
    let scale: [f32; 3] = std::array::from_fn(|k| {
        if ext.at(k) > 0.0 {
            nb as f32 / ext.at(k)
        } else {
            0.0
        }
    });
    let fold = |idx: &[PrimRef]| {
        let mut out = Binned::new();
        for r in idx {
            let pb = r.bounds();
            let c = pb.center();
            for (k, bins) in out.bins.iter_mut().enumerate() {
                if !axes[k] {
                    continue;
                }
                let bin = &mut bins[bin_of(c.at(k), cb.min.at(k), scale[k], nb)];
                bin.b.union(&pb);
                bin.n += 1;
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
        let bins = &binned.bins[k];
        // Right-to-left suffix areas and counts.
        let mut right_area = [0.0f32; BINS];
        let mut right_n = [0u32; BINS];
        let mut acc = Bounds::EMPTY;
        let mut n = 0;
        for i in (1..nb).rev() {
            acc.union(&bins[i].b);
            n += bins[i].n;
            right_area[i] = acc.half_area();
            right_n[i] = n;
        }
        let mut acc = Bounds::EMPTY;
        let mut n = 0;
        for i in 0..nb - 1 {
            acc.union(&bins[i].b);
            n += bins[i].n;
            if n == 0 || right_n[i + 1] == 0 {
                continue;
            }
            let cost = acc.half_area() * n as f32 + right_area[i + 1] * right_n[i + 1] as f32;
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

/// In-place partition: elements with `pred` true first; returns their count.
/// Primitive bounds and centroid bounds of a range.
type RangeBounds = (Bounds, Bounds);

/// In-place partition by `pred` (true first), growing each side's bounds on the way so the
/// children need no extra pass. Returns the left count and both sides' bounds.
fn partition(
    idx: &mut [PrimRef],
    pred: impl Fn(&PrimRef) -> bool,
) -> (usize, RangeBounds, RangeBounds) {
    let (mut i, mut j) = (0usize, idx.len());
    let mut l = (Bounds::EMPTY, Bounds::EMPTY);
    let mut r = (Bounds::EMPTY, Bounds::EMPTY);
    let grow = |side: &mut RangeBounds, p: &PrimRef| {
        let b = p.bounds();
        side.0.union(&b);
        side.1.add(b.center());
    };
    // Hoare-style: only misplaced pairs move, each element is classified once.
    loop {
        while i < j && pred(&idx[i]) {
            grow(&mut l, &idx[i]);
            i += 1;
        }
        while i < j && !pred(&idx[j - 1]) {
            grow(&mut r, &idx[j - 1]);
            j -= 1;
        }
        if i >= j {
            break;
        }
        idx.swap(i, j - 1);
        grow(&mut l, &idx[i]);
        grow(&mut r, &idx[j - 1]);
        i += 1;
        j -= 1;
    }
    (i, l, r)
}

fn leaf(b: &Bounds, start: usize, n: usize) -> BinNode {
    BinNode {
        min: b.min.arr(),
        max: b.max.arr(),
        index: start as u32,
        count: n as u32,
    }
}

/// A split: left count and the bounds of both sides.
type Cut = (usize, RangeBounds, RangeBounds);

/// Median along the widest centroid axis (deep nodes and degenerate bins).
fn median(idx: &mut [PrimRef], cb: &Bounds) -> Cut {
    let ext = cb.max - cb.min;
    let k = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = idx.len() / 2;
    idx.select_nth_unstable_by(mid, |a, c| a.center2(k).total_cmp(&c.center2(k)));
    let (l, r) = idx.split_at(mid);
    (mid, range_bounds(l), range_bounds(r))
}

/// Decides how to split `idx` with bounds `rb`: `None` makes a leaf.
fn split_range(idx: &mut [PrimRef], rb: &RangeBounds, depth: usize) -> Option<Cut> {
    let n = idx.len();
    let (_, cb) = rb;
    // The 8-wide collapse turns every subtree of at most `MAX_LEAF` primitives into one
    // leaf anyway, so splitting such ranges only costs build passes.
    if n <= MAX_LEAF {
        return None;
    }
    if depth >= MEDIAN_DEPTH {
        return (n > MAX_LEAF).then(|| median(idx, cb));
    }
    let axes = bin_axes(n, cb);
    // Fewer bins than primitives buy nothing; small nodes are most nodes.
    let nb = n.clamp(4, BINS);
    let binned = bin_prims(idx, cb, axes, nb);
    let Some(s) = best_split(&binned, cb, axes, nb) else {
        return (n > MAX_LEAF).then(|| median(idx, cb));
    };
    let ext = cb.max.at(s.axis) - cb.min.at(s.axis);
    let scale = nb as f32 / ext;
    let lo = cb.min.at(s.axis);
    let cut = partition(idx, |r| {
        bin_of(r.center2(s.axis) * 0.5, lo, scale, nb) < s.bin
    });
    if cut.0 == 0 || cut.0 == n {
        return Some(median(idx, cb));
    }
    Some(cut)
}

fn build_seq(
    idx: &mut [PrimRef],
    rb: &RangeBounds,
    start: usize,
    depth: usize,
    nodes: &mut Vec<BinNode>,
) {
    match split_range(idx, rb, depth) {
        None => nodes.push(leaf(&rb.0, start, idx.len())),
        Some((k, lb, rbb)) => {
            let me = nodes.len();
            nodes.push(leaf(&rb.0, 0, 0));
            let (l, r) = idx.split_at_mut(k);
            build_seq(l, &lb, start, depth + 1, nodes);
            nodes[me].index = nodes.len() as u32;
            nodes[me].count = 0;
            build_seq(r, &rbb, start + k, depth + 1, nodes);
        }
    }
}

fn build_par(idx: &mut [PrimRef], rb: &RangeBounds, start: usize, depth: usize) -> Vec<BinNode> {
    if idx.len() < PAR_THRESHOLD {
        let mut nodes = Vec::with_capacity(idx.len() / 2 + 1);
        build_seq(idx, rb, start, depth, &mut nodes);
        return nodes;
    }
    let b = rb.0;
    let Some((k, lb, rbb)) = split_range(idx, rb, depth) else {
        return vec![leaf(&b, start, idx.len())];
    };
    let (l, r) = idx.split_at_mut(k);
    let (ln, rn) = rayon::join(
        || build_par(l, &lb, start, depth + 1),
        || build_par(r, &rbb, start + k, depth + 1),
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
            let b = p.bounds(i as usize);
            PrimRef {
                min: b.min.arr(),
                index: i,
                max: b.max.arr(),
            }
        })
        .collect();
    let rb = range_bounds(&refs);
    let nodes = build_par(&mut refs, &rb, 0, 0);
    let order = refs.par_iter().map(|r| r.index).collect();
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
