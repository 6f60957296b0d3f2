//! A bounding volume hierarchy built with binned SAH (in parallel with rayon at the top
//! levels), stored as compact 32-byte nodes in depth-first order.

use crate::vec3::{v3, V3};

/// Number of SAH bins per axis.
pub const BINS: usize = 16;
/// Largest leaf; larger ranges always split.
pub const MAX_LEAF: usize = 8;
/// Ranges this small never split.
const MIN_SPLIT: usize = 2;
/// SAH cost of visiting a node relative to intersecting one primitive.
const TRAVERSAL_COST: f32 = 2.0;
/// Ranges at least this large split into parallel rayon tasks.
const PAR_THRESHOLD: usize = 32 * 1024;
/// Ranges at least this large bin their primitives in parallel.
const PAR_BIN_THRESHOLD: usize = 256 * 1024;
/// Past this depth nodes split at the median, bounding the traversal stack.
const MEDIAN_DEPTH: usize = 32;
/// Traversal stack size (the median rule keeps trees well below it).
const STACK: usize = 96;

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

/// A BVH node: bounds, then either (inner) the right child's index with the left child
/// right after this node, or (leaf, `count > 0`) the first primitive and their count.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Box minimum.
    pub min: [f32; 3],
    /// Box maximum.
    pub max: [f32; 3],
    /// Right child (inner) or first primitive (leaf).
    pub index: u32,
    /// Primitive count; 0 marks an inner node.
    pub count: u32,
}

const _: () = assert!(std::mem::size_of::<Node>() == 32);

/// What the builder needs to know about the primitives.
pub trait Primitives: Sync {
    /// Number of primitives.
    fn count(&self) -> usize;
    /// Bounds of primitive `i`.
    fn bounds(&self, i: usize) -> Bounds;
}

/// A built hierarchy: the nodes and the primitive order its leaves refer to.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// Nodes, root first, depth-first order.
    pub nodes: Vec<Node>,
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
fn bin_of(c: f32, lo: f32, scale: f32) -> usize {
    (((c - lo) * scale) as usize).min(BINS - 1)
}

fn range_bounds<P: Primitives>(p: &P, idx: &[u32]) -> (Bounds, Bounds) {
    let fold = |idx: &[u32]| {
        let (mut b, mut c) = (Bounds::EMPTY, Bounds::EMPTY);
        for &i in idx {
            let pb = p.bounds(i as usize);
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

fn bin_prims<P: Primitives>(p: &P, idx: &[u32], cb: &Bounds) -> Binned {
    let ext = cb.max - cb.min;
    let scale: [f32; 3] = std::array::from_fn(|k| {
        if ext.at(k) > 0.0 {
            BINS as f32 / ext.at(k)
        } else {
            0.0
        }
    });
    let fold = |idx: &[u32]| {
        let mut out = Binned::new();
        for &i in idx {
            let pb = p.bounds(i as usize);
            let c = pb.center();
            for (k, bins) in out.bins.iter_mut().enumerate() {
                let bin = &mut bins[bin_of(c.at(k), cb.min.at(k), scale[k])];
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

fn best_split(binned: &Binned, cb: &Bounds) -> Option<Split> {
    let mut best: Option<Split> = None;
    for k in 0..3 {
        if cb.max.at(k) <= cb.min.at(k) {
            continue;
        }
        let bins = &binned.bins[k];
        // Right-to-left suffix areas and counts.
        let mut right_area = [0.0f32; BINS];
        let mut right_n = [0u32; BINS];
        let mut acc = Bounds::EMPTY;
        let mut n = 0;
        for i in (1..BINS).rev() {
            acc.union(&bins[i].b);
            n += bins[i].n;
            right_area[i] = acc.half_area();
            right_n[i] = n;
        }
        let mut acc = Bounds::EMPTY;
        let mut n = 0;
        for i in 0..BINS - 1 {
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
fn partition(idx: &mut [u32], mut pred: impl FnMut(u32) -> bool) -> usize {
    let (mut i, mut j) = (0usize, idx.len());
    while i < j {
        if pred(idx[i]) {
            i += 1;
        } else {
            j -= 1;
            idx.swap(i, j);
        }
    }
    i
}

fn leaf(b: &Bounds, start: usize, n: usize) -> Node {
    Node {
        min: b.min.arr(),
        max: b.max.arr(),
        index: start as u32,
        count: n as u32,
    }
}

/// Decides how to split `idx`: `None` makes a leaf, `Some(k)` puts the first `k` left.
fn split_range<P: Primitives>(p: &P, idx: &mut [u32], depth: usize) -> (Bounds, Option<usize>) {
    let n = idx.len();
    let (b, cb) = range_bounds(p, idx);
    if n <= 1 {
        return (b, None);
    }
    let median = |idx: &mut [u32]| {
        // Median along the widest centroid axis (also the fallback for degenerate bins).
        let ext = cb.max - cb.min;
        let k = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let mid = n / 2;
        idx.select_nth_unstable_by(mid, |&a, &c| {
            p.bounds(a as usize)
                .center()
                .at(k)
                .total_cmp(&p.bounds(c as usize).center().at(k))
        });
        mid
    };
    if depth >= MEDIAN_DEPTH {
        if n <= MAX_LEAF {
            return (b, None);
        }
        return (b, Some(median(idx)));
    }
    let binned = bin_prims(p, idx, &cb);
    let Some(s) = best_split(&binned, &cb) else {
        if n <= MAX_LEAF {
            return (b, None);
        }
        return (b, Some(median(idx)));
    };
    // SAH with traversal cost 2 and intersection cost 1 per primitive: leaves of a few
    // primitives keep nodes under one per primitive (memory) at little speed cost.
    let area = b.half_area();
    if n <= MIN_SPLIT || (n <= MAX_LEAF && s.cost + TRAVERSAL_COST * area >= n as f32 * area) {
        return (b, None);
    }
    let ext = cb.max.at(s.axis) - cb.min.at(s.axis);
    let scale = BINS as f32 / ext;
    let lo = cb.min.at(s.axis);
    let k = partition(idx, |i| {
        bin_of(p.bounds(i as usize).center().at(s.axis), lo, scale) < s.bin
    });
    if k == 0 || k == n {
        return (b, Some(median(idx)));
    }
    (b, Some(k))
}

fn build_seq<P: Primitives>(
    p: &P,
    idx: &mut [u32],
    start: usize,
    depth: usize,
    nodes: &mut Vec<Node>,
) {
    let (b, split) = split_range(p, idx, depth);
    match split {
        None => nodes.push(leaf(&b, start, idx.len())),
        Some(k) => {
            let me = nodes.len();
            nodes.push(leaf(&b, 0, 0));
            let (l, r) = idx.split_at_mut(k);
            build_seq(p, l, start, depth + 1, nodes);
            nodes[me].index = nodes.len() as u32;
            nodes[me].count = 0;
            build_seq(p, r, start + k, depth + 1, nodes);
        }
    }
}

fn build_par<P: Primitives>(p: &P, idx: &mut [u32], start: usize, depth: usize) -> Vec<Node> {
    if idx.len() < PAR_THRESHOLD {
        let mut nodes = Vec::with_capacity(idx.len() / 2 + 1);
        build_seq(p, idx, start, depth, &mut nodes);
        return nodes;
    }
    let (b, split) = split_range(p, idx, depth);
    let Some(k) = split else {
        return vec![leaf(&b, start, idx.len())];
    };
    let (l, r) = idx.split_at_mut(k);
    let (ln, rn) = rayon::join(
        || build_par(p, l, start, depth + 1),
        || build_par(p, r, start + k, depth + 1),
    );
    let mut nodes = Vec::with_capacity(1 + ln.len() + rn.len());
    let mut root = leaf(&b, 0, 0);
    root.index = (1 + ln.len()) as u32;
    nodes.push(root);
    let shift = |mut n: Node, off: u32| {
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

/// Builds a BVH over `p`; returns it with the primitive order (leaf ranges index into it).
pub fn build<P: Primitives>(p: &P) -> (Bvh, Vec<u32>) {
    let n = p.count();
    let mut idx: Vec<u32> = (0..n as u32).collect();
    if n == 0 {
        return (Bvh { nodes: Vec::new() }, idx);
    }
    let nodes = build_par(p, &mut idx, 0, 0);
    (Bvh { nodes }, idx)
}

/// A ray prepared for box tests.
#[derive(Clone, Copy, Debug)]
pub struct RayBox {
    /// Origin.
    pub o: V3,
    /// Reciprocal direction (zero components nudged to avoid NaN).
    pub inv: V3,
}

impl RayBox {
    /// Prepares origin `o` and direction `d`.
    #[inline]
    pub fn new(o: V3, d: V3) -> RayBox {
        let nz = |x: f32| {
            if x.abs() < 1e-30 {
                1e30
            } else {
                1.0 / x
            }
        };
        RayBox {
            o,
            inv: v3(nz(d.x), nz(d.y), nz(d.z)),
        }
    }

    /// Entry distance into the node's box when it is hit within `[tmin, tmax]`.
    #[inline(always)]
    pub fn hit(&self, n: &Node, tmin: f32, tmax: f32) -> Option<f32> {
        let tx0 = (n.min[0] - self.o.x) * self.inv.x;
        let tx1 = (n.max[0] - self.o.x) * self.inv.x;
        let ty0 = (n.min[1] - self.o.y) * self.inv.y;
        let ty1 = (n.max[1] - self.o.y) * self.inv.y;
        let tz0 = (n.min[2] - self.o.z) * self.inv.z;
        let tz1 = (n.max[2] - self.o.z) * self.inv.z;
        let near = tx0.min(tx1).max(ty0.min(ty1)).max(tz0.min(tz1)).max(tmin);
        let far = tx0.max(tx1).min(ty0.max(ty1)).min(tz0.max(tz1)).min(tmax);
        (near <= far).then_some(near)
    }
}

impl Bvh {
    /// Visits the leaves a ray may hit, nearest box first. `leaf(first, count, tmax)` tests
    /// the primitives, may shrink `tmax`, and returns true to stop (shadow rays).
    #[inline]
    pub fn traverse(
        &self,
        ray: &RayBox,
        tmin: f32,
        tmax: &mut f32,
        mut leaf: impl FnMut(u32, u32, &mut f32) -> bool,
    ) {
        if self.nodes.is_empty() || ray.hit(&self.nodes[0], tmin, *tmax).is_none() {
            return;
        }
        let mut stack = [0u32; STACK];
        let mut sp = 0usize;
        let mut cur = 0u32;
        loop {
            let n = &self.nodes[cur as usize];
            if n.count > 0 {
                if leaf(n.index, n.count, tmax) {
                    return;
                }
            } else {
                let (a, b) = (cur + 1, n.index);
                let ha = ray.hit(&self.nodes[a as usize], tmin, *tmax);
                let hb = ray.hit(&self.nodes[b as usize], tmin, *tmax);
                match (ha, hb) {
                    (Some(ta), Some(tb)) => {
                        let (near, far) = if ta <= tb { (a, b) } else { (b, a) };
                        if sp < STACK {
                            stack[sp] = far;
                            sp += 1;
                        }
                        cur = near;
                        continue;
                    }
                    (Some(_), None) => {
                        cur = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        cur = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next box still worth visiting.
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                cur = stack[sp];
                if ray.hit(&self.nodes[cur as usize], tmin, *tmax).is_some() {
                    break;
                }
            }
        }
    }

    /// Bytes held by the nodes.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    fn check(nodes: &[Node], i: usize, order: &[u32], p: &Pts, seen: &mut Vec<bool>) {
        let n = nodes[i];
        let inside = |b: Bounds| {
            (0..3).all(|k| b.min.at(k) >= n.min[k] - 1e-6 && b.max.at(k) <= n.max[k] + 1e-6)
        };
        if n.count > 0 {
            for j in n.index..n.index + n.count {
                let prim = order[j as usize] as usize;
                assert!(inside(p.bounds(prim)));
                assert!(!seen[prim]);
                seen[prim] = true;
            }
        } else {
            check(nodes, i + 1, order, p, seen);
            check(nodes, n.index as usize, order, p, seen);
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
        check(&bvh.nodes, 0, &order, &p, &mut seen);
        assert!(seen.iter().all(|&s| s));
        assert!(bvh.nodes.len() < p.0.len());
    }
}
