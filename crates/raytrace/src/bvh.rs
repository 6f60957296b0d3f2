//! A bounding volume hierarchy built as compact 32-byte binary nodes (Morton-code splits
//! after one radix sort for the large upper ranges, binned SAH below them, in parallel with
//! rayon at the top levels), then collapsed into 8-wide nodes for traversal.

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
/// Ranges larger than this split at their Morton cell's midplane (after one radix sort of
/// all centroids) instead of by binned SAH: on dense sets SAH picks nearly the same planes
/// there, and the sort replaces a binning and a partition pass per level.
const MORTON_ABOVE: usize = 256;
/// Morton code bits per axis.
const MORTON_BITS: u32 = 10;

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
    // Clamping in float first (the same bin as clamping the truncated index; NaN goes to
    // bin 0 like a saturating cast) leaves a plain truncation without the cast's fixups.
    let t = crate::vec3::fmin(crate::vec3::fmax((c - lo) * scale, 0.0), (nb - 1) as f32);
    // SAFETY: `t` is finite and within 0..nb.
    unsafe { t.to_int_unchecked::<u32>() as usize }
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

/// Primitive bounds and centroid bounds of a range.
type RangeBounds = (Bounds, Bounds);

/// Partitions `src` into `dst` by `pred` (true first), growing each side's bounds on the way
/// so the children need no extra pass. Returns the left count and both sides' bounds.
/// Branch-free: every element is written at both cursors and only its side's cursor moves,
/// so the unpredictable side test costs no mispredictions.
#[inline(always)]
fn partition(src: &[PrimRef], dst: &mut [PrimRef], pred: impl Fn(&PrimRef) -> bool) -> Cut {
    let n = src.len();
    assert!(dst.len() == n);
    let (mut l, mut r) = (0usize, n);
    let mut sides = [(Bounds::EMPTY, Bounds::EMPTY); 2];
    for x in src {
        let p = pred(x);
        // SAFETY: after i elements l + (n - r) == i < n, so l < r <= n and both writes
        // land in `dst`; the one not kept is overwritten later or is the same element.
        unsafe {
            *dst.get_unchecked_mut(l) = *x;
            *dst.get_unchecked_mut(r - 1) = *x;
        }
        l += p as usize;
        r -= !p as usize;
        let b = x.bounds();
        let side = &mut sides[!p as usize];
        side.0.union(&b);
        side.1.add(b.center());
    }
    let [lb, rb] = sides;
    (l, lb, rb)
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

/// A range's primitives and its scratch range: partitions move the primitives between the
/// two instead of copying back, and leaves copy theirs home (at most [`MAX_LEAF`]).
struct Buf<'a> {
    home: &'a mut [PrimRef],
    other: &'a mut [PrimRef],
    in_other: bool,
}

impl<'a> Buf<'a> {
    fn len(&self) -> usize {
        self.home.len()
    }
    /// Where the primitives are now, and the other range.
    fn cur(&mut self) -> (&mut [PrimRef], &mut [PrimRef]) {
        if self.in_other {
            (&mut *self.other, &mut *self.home)
        } else {
            (&mut *self.home, &mut *self.other)
        }
    }
    fn split_at(self, k: usize) -> (Buf<'a>, Buf<'a>) {
        let (hl, hr) = self.home.split_at_mut(k);
        let (ol, or) = self.other.split_at_mut(k);
        let b = |home, other| Buf {
            home,
            other,
            in_other: self.in_other,
        };
        (b(hl, ol), b(hr, or))
    }
    /// Moves the primitives home (leaves).
    fn settle(&mut self) {
        if self.in_other {
            self.home.copy_from_slice(self.other);
            self.in_other = false;
        }
    }
}

/// Decides how to split `buf` with bounds `rb`: `None` makes a leaf.
fn split_range(buf: &mut Buf, rb: &RangeBounds, depth: usize) -> Option<Cut> {
    let n = buf.len();
    let (_, cb) = rb;
    // The 8-wide collapse turns every subtree of at most `MAX_LEAF` primitives into one
    // leaf anyway, so splitting such ranges only costs build passes.
    if n <= MAX_LEAF {
        return None;
    }
    let (idx, spare) = buf.cur();
    if depth >= MEDIAN_DEPTH {
        return Some(median(idx, cb));
    }
    let axes = bin_axes(n, cb);
    // Fewer bins than primitives buy nothing; small nodes are most nodes.
    let nb = n.clamp(4, BINS);
    let binned = bin_prims(idx, cb, axes, nb);
    let Some(s) = best_split(&binned, cb, axes, nb) else {
        return Some(median(idx, cb));
    };
    let ext = cb.max.at(s.axis) - cb.min.at(s.axis);
    let scale = nb as f32 / ext;
    let lo = cb.min.at(s.axis);
    let cut = partition(idx, spare, |r| {
        bin_of(r.center2(s.axis) * 0.5, lo, scale, nb) < s.bin
    });
    // The primitives now live in the other range.
    buf.in_other = !buf.in_other;
    if cut.0 == 0 || cut.0 == n {
        return Some(median(buf.cur().0, cb));
    }
    Some(cut)
}

fn build_seq(mut buf: Buf, rb: &RangeBounds, start: usize, depth: usize, nodes: &mut Vec<BinNode>) {
    match split_range(&mut buf, rb, depth) {
        None => {
            buf.settle();
            nodes.push(leaf(&rb.0, start, buf.len()));
        }
        Some((k, lb, rbb)) => {
            let me = nodes.len();
            nodes.push(leaf(&rb.0, 0, 0));
            let (l, r) = buf.split_at(k);
            build_seq(l, &lb, start, depth + 1, nodes);
            nodes[me].index = nodes.len() as u32;
            nodes[me].count = 0;
            build_seq(r, &rbb, start + k, depth + 1, nodes);
        }
    }
}

fn build_par(mut buf: Buf, rb: &RangeBounds, start: usize, depth: usize) -> Vec<BinNode> {
    if buf.len() < PAR_THRESHOLD {
        let mut nodes = Vec::with_capacity(buf.len() / 2 + 1);
        build_seq(buf, rb, start, depth, &mut nodes);
        return nodes;
    }
    let b = rb.0;
    let Some((k, lb, rbb)) = split_range(&mut buf, rb, depth) else {
        buf.settle();
        return vec![leaf(&b, start, buf.len())];
    };
    let (l, r) = buf.split_at(k);
    let (ln, rn) = rayon::join(
        || build_par(l, &lb, start, depth + 1),
        || build_par(r, &rbb, start + k, depth + 1),
    );
    join_nodes(&b, ln, rn)
}

/// Spreads the low [`MORTON_BITS`] bits of `x` to every third bit.
fn spread(x: u32) -> u32 {
    let x = (x | (x << 16)) & 0x0300_00ff;
    let x = (x | (x << 8)) & 0x0300_f00f;
    let x = (x | (x << 4)) & 0x030c_30c3;
    (x | (x << 2)) & 0x0924_9249
}

/// Sorts `refs` by the Morton code of their centroids within centroid bounds `cb`
/// (LSD radix sort, stable); returns the sorted codes.
fn morton_sort(refs: &mut Vec<PrimRef>, cb: &Bounds) -> Vec<u32> {
    use rayon::prelude::*;
    let cells = (1u32 << MORTON_BITS) as f32;
    // Cubic cells (one scale for all axes), so flat sets split across their wide axes
    // first as SAH would.
    let ext = cb.max - cb.min;
    let edge = ext.x.max(ext.y).max(ext.z);
    let scale = if edge > 0.0 { cells / edge } else { 0.0 };
    let q = |c: f32, k: usize| (((c - cb.min.at(k)) * scale) as u32).min((1 << MORTON_BITS) - 1);
    // Code in the high half, position in the low half: sorting moves both.
    let mut keys: Vec<u64> = refs
        .par_iter()
        .enumerate()
        .map(|(i, r)| {
            let c = r.bounds().center();
            let code = spread(q(c.x, 0)) << 2 | spread(q(c.y, 1)) << 1 | spread(q(c.z, 2));
            (code as u64) << 32 | i as u64
        })
        .collect();
    let mut tmp = vec![0u64; keys.len()];
    const DIGIT: u32 = 10;
    for pass in 0..(3 * MORTON_BITS).div_ceil(DIGIT) {
        let shift = 32 + pass * DIGIT;
        let digit = |k: u64| ((k >> shift) & ((1 << DIGIT) - 1)) as usize;
        let mut at = [0usize; 1 << DIGIT];
        for &k in &keys {
            at[digit(k)] += 1;
        }
        let mut sum = 0;
        for a in at.iter_mut() {
            (*a, sum) = (sum, sum + *a);
        }
        for &k in &keys {
            let d = digit(k);
            tmp[at[d]] = k;
            at[d] += 1;
        }
        std::mem::swap(&mut keys, &mut tmp);
    }
    drop(tmp);
    *refs = keys.par_iter().map(|&k| refs[k as u32 as usize]).collect();
    keys.par_iter().map(|&k| (k >> 32) as u32).collect()
}

/// Builds the levels above [`MORTON_ABOVE`] primitives by splitting each range of the
/// Morton-sorted `buf` (codes `codes`) where its highest differing code bit flips, then
/// hands smaller ranges to the SAH builder. Returns the nodes and the range's bounds.
fn build_morton(
    refs: &mut [PrimRef],
    codes: &[u32],
    start: usize,
    depth: usize,
    above: usize,
) -> (Vec<Vec<BinNode>>, RangeBounds) {
    let n = refs.len();
    if codes[0] == codes[n - 1] && n >= PAR_THRESHOLD {
        // One crowded cell (or all centroids equal): parallel SAH over it.
        let rb = range_bounds(refs);
        let mut tmp = refs.to_vec();
        let buf = Buf {
            home: refs,
            other: &mut tmp,
            in_other: false,
        };
        return (vec![build_par(buf, &rb, start, depth)], rb);
    }
    if n < PAR_THRESHOLD {
        let mut nodes = Vec::with_capacity(n / 2 + 1);
        let mut scratch = Vec::new();
        let rb = morton_seq(refs, codes, start, depth, above, &mut scratch, &mut nodes);
        return (vec![nodes], rb);
    }
    let k = morton_split(codes);
    let (l, r) = refs.split_at_mut(k);
    let (cl, cr) = codes.split_at(k);
    let ((lp, lb), (rp, rb)) = rayon::join(
        || build_morton(l, cl, start, depth + 1, above),
        || build_morton(r, cr, start + k, depth + 1, above),
    );
    let both = union_rb(&lb, &rb);
    // The pieces are concatenated once at the end: joining node arrays level by level
    // would copy every node once per parallel level.
    let left_len: usize = lp.iter().map(Vec::len).sum();
    let mut pieces = Vec::with_capacity(1 + lp.len() + rp.len());
    pieces.push(vec![leaf(&both.0, 1 + left_len, 0)]);
    pieces.extend(lp);
    pieces.extend(rp);
    (pieces, both)
}

/// Concatenates subtree pieces (each indexed from its own start, in tree order).
fn concat_pieces(pieces: Vec<Vec<BinNode>>) -> Vec<BinNode> {
    let mut nodes = Vec::with_capacity(pieces.iter().map(Vec::len).sum());
    for p in pieces {
        let off = nodes.len() as u32;
        nodes.extend(p.iter().map(|&n| shifted(n, off)));
    }
    nodes
}

/// Where sorted `codes` (not all equal) flip their highest differing bit.
fn morton_split(codes: &[u32]) -> usize {
    let bit = 1u32 << (31 - (codes[0] ^ codes[codes.len() - 1]).leading_zeros());
    // The range shares every code bit above `bit`, so the sort put its 0s first.
    codes.partition_point(|c| c & bit == 0)
}

fn union_rb(a: &RangeBounds, b: &RangeBounds) -> RangeBounds {
    let mut u = *a;
    u.0.union(&b.0);
    u.1.union(&b.1);
    u
}

/// [`build_morton`] below the parallel levels, appending to `nodes`; returns the bounds.
/// SAH ranges partition through `scratch` (grown on demand, so the Morton levels need no
/// scratch copy of everything).
fn morton_seq(
    refs: &mut [PrimRef],
    codes: &[u32],
    start: usize,
    depth: usize,
    above: usize,
    scratch: &mut Vec<PrimRef>,
    nodes: &mut Vec<BinNode>,
) -> RangeBounds {
    let n = refs.len();
    if n <= above || codes[0] == codes[n - 1] {
        let rb = range_bounds(refs);
        if scratch.len() < n {
            scratch.resize(n, refs[0]);
        }
        let buf = Buf {
            home: refs,
            other: &mut scratch[..n],
            in_other: false,
        };
        build_seq(buf, &rb, start, depth, nodes);
        return rb;
    }
    let k = morton_split(codes);
    let me = nodes.len();
    nodes.push(BinNode::default());
    let (l, r) = refs.split_at_mut(k);
    let (cl, cr) = codes.split_at(k);
    let lb = morton_seq(l, cl, start, depth + 1, above, scratch, nodes);
    let right = nodes.len();
    let rb = morton_seq(r, cr, start + k, depth + 1, above, scratch, nodes);
    let both = union_rb(&lb, &rb);
    nodes[me] = leaf(&both.0, right, 0);
    both
}

/// A parent over subtrees `ln` and `rn` (each root first), laid out parent, left, right.
fn join_nodes(b: &Bounds, ln: Vec<BinNode>, rn: Vec<BinNode>) -> Vec<BinNode> {
    let mut nodes = Vec::with_capacity(1 + ln.len() + rn.len());
    let mut root = leaf(b, 0, 0);
    root.index = (1 + ln.len()) as u32;
    nodes.push(root);
    nodes.extend(ln.iter().map(|&n| shifted(n, 1)));
    drop(ln);
    let off = nodes.len() as u32;
    nodes.extend(rn.iter().map(|&n| shifted(n, off)));
    nodes
}

/// Node `n` of a subtree moved `off` places on (inner nodes' child index follows).
fn shifted(mut n: BinNode, off: u32) -> BinNode {
    if n.count == 0 {
        n.index += off;
    }
    n
}

/// Builds a BVH over `p` (binary SAH, then collapsed 8-wide); returns it with the primitive
/// order (leaf ranges index into it).
pub fn build<P: Primitives>(p: &P) -> (Bvh, Vec<u32>) {
    build_with(p, MORTON_ABOVE)
}

/// [`build`] with the Morton levels above `morton_above` primitives (`usize::MAX`: SAH all
/// the way, which the tests compare against).
fn build_with<P: Primitives>(p: &P, morton_above: usize) -> (Bvh, Vec<u32>) {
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
    let codes = if n > morton_above {
        morton_sort(&mut refs, &rb.1)
    } else {
        Vec::new()
    };
    let nodes = if codes.is_empty() {
        // Scratch for the partitions, split alongside `refs`.
        let mut tmp = refs.clone();
        let buf = Buf {
            home: &mut refs,
            other: &mut tmp,
            in_other: false,
        };
        build_par(buf, &rb, 0, 0)
    } else {
        let nodes = concat_pieces(build_morton(&mut refs, &codes, 0, 0, morton_above).0);
        drop(codes);
        nodes
    };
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

    /// `n` points uniform in 100 × 100 × `100 · flat` (xorshift from `seed`).
    fn random_centres(n: usize, flat: f32, seed: u32) -> Vec<V3> {
        let mut s = seed;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            (s as f32 / u32::MAX as f32) * 100.0
        };
        (0..n).map(|_| v3(rnd(), rnd(), rnd() * flat)).collect()
    }

    fn random_points(n: usize, flat: f32) -> Pts {
        Pts(random_centres(n, flat, 7))
    }

    #[test]
    fn morton_top_levels_keep_the_sah_cost() {
        for flat in [1.0, 0.05] {
            let p = random_points(300_000, flat);
            let sah = build_with(&p, usize::MAX).0.sah_cost();
            let morton = build_with(&p, MORTON_ABOVE).0.sah_cost();
            eprintln!("flat {flat}: SAH cost {sah:.1}, with Morton top levels {morton:.1}");
            assert!(morton < sah * 1.03, "{morton} vs {sah}");
        }
    }

    #[test]
    fn every_primitive_in_exactly_one_enclosing_leaf() {
        let mut pts = random_centres(100_000, 0.01, 1);
        // Duplicates exercise the degenerate-centroid fallback, and this many a Morton
        // cell too crowded to split by codes.
        pts.extend(std::iter::repeat_n(v3(5.0, 5.0, 5.0), 40_000));
        let p = Pts(pts);
        // With Morton top levels (the default) and binned SAH throughout.
        for above in [MORTON_ABOVE, usize::MAX] {
            let (bvh, order) = build_with(&p, above);
            let mut seen = vec![false; p.0.len()];
            check(&bvh.nodes, 0, bvh.bounds, &order, &p, &mut seen);
            assert!(seen.iter().all(|&s| s));
            assert!(bvh.nodes.len() * 2 < p.0.len());
        }
    }
}
