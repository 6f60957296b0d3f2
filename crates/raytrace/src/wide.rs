//! The traversal form of a hierarchy: the binary SAH tree collapsed into 8-wide nodes
//! whose child boxes are stored lane-wise, so one SIMD pass tests a ray against all eight
//! children (AVX2 when the CPU has it, a scalar loop otherwise).

use crate::bvh::{BinNode, Bounds, MAX_LEAF};
use crate::simd;
use crate::vec3::{v3, V3};
use std::mem::MaybeUninit;

/// Children per node.
pub const WIDTH: usize = 8;
/// Traversal stack entries: at most 7 pushes per level and the builder bounds the depth
/// well below 64 levels.
const STACK: usize = 512;

/// An 8-wide node: the boxes of up to eight children and what each child is.
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WideNode {
    /// Child boxes lane-wise: min x, max x, min y, max y, min z, max z. Empty slots hold
    /// an inverted box (min +∞, max −∞) that no ray hits.
    pub b: [[f32; WIDTH]; 6],
    /// Inner child: its node index; leaf child: its first primitive.
    pub child: [u32; WIDTH],
    /// Leaf child: its primitive count; 0 for inner children and empty slots.
    pub count: [u32; WIDTH],
}

const _: () = assert!(std::mem::size_of::<WideNode>() == 256);

impl WideNode {
    const EMPTY: WideNode = WideNode {
        b: [
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [0; WIDTH],
        count: [0; WIDTH],
    };

    /// The box of child slot `i`.
    pub fn child_bounds(&self, i: usize) -> Bounds {
        Bounds {
            min: v3(self.b[0][i], self.b[2][i], self.b[4][i]),
            max: v3(self.b[1][i], self.b[3][i], self.b[5][i]),
        }
    }

    fn set(&mut self, i: usize, n: &BinNode) {
        for k in 0..3 {
            self.b[2 * k][i] = n.min[k];
            self.b[2 * k + 1][i] = n.max[k];
        }
        self.count[i] = n.count;
        self.child[i] = n.index;
    }
}

/// A built hierarchy in traversal form.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// 8-wide nodes, root first.
    pub nodes: Vec<WideNode>,
    /// Bounds of everything in it (empty when it holds nothing).
    pub bounds: Bounds,
}

impl Default for Bounds {
    fn default() -> Bounds {
        Bounds::EMPTY
    }
}

fn half_area(n: &BinNode) -> f32 {
    let d = [
        n.max[0] - n.min[0],
        n.max[1] - n.min[1],
        n.max[2] - n.min[2],
    ];
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

/// Collapses the binary tree `bin` (root first, left child after its parent) into 8-wide
/// nodes: each wide node takes a binary node's children and keeps opening its largest inner
/// child until it holds eight.
pub fn collapse(bin: &[BinNode]) -> Bvh {
    let Some(root) = bin.first() else {
        return Bvh::default();
    };
    let bounds = Bounds {
        min: V3::from(root.min),
        max: V3::from(root.max),
    };
    let mut nodes = Vec::with_capacity(bin.len() / 6 + 1);
    nodes.push(WideNode::EMPTY);
    if root.count > 0 {
        nodes[0].set(0, root);
    } else {
        fill(bin, 0, 0, &mut nodes);
    }
    Bvh { nodes, bounds }
}

/// The primitive range `(first, end)` under binary node `i` (leaves are in order).
fn prim_range(bin: &[BinNode], i: usize) -> (u32, u32) {
    let mut l = i;
    while bin[l].count == 0 {
        l += 1;
    }
    let mut r = i;
    while bin[r].count == 0 {
        r = bin[r].index as usize;
    }
    (bin[l].index, bin[r].index + bin[r].count)
}

/// Binary node `k` as a wide child: subtrees of at most [`MAX_LEAF`] primitives become
/// one leaf (a leaf's primitives are tested together, so small subtrees only cost nodes).
fn as_child(bin: &[BinNode], k: usize) -> BinNode {
    let mut n = bin[k];
    if n.count == 0 {
        let (first, end) = prim_range(bin, k);
        if (end - first) as usize <= MAX_LEAF {
            n.index = first;
            n.count = end - first;
        }
    }
    n
}

/// Fills wide node `wi` from the children of binary inner node `bi`, then its inner children.
fn fill(bin: &[BinNode], bi: usize, wi: usize, nodes: &mut Vec<WideNode>) {
    let mut kids = [BinNode::default(); WIDTH];
    let mut at = [0usize; WIDTH];
    for (s, k) in [bi + 1, bin[bi].index as usize].into_iter().enumerate() {
        kids[s] = as_child(bin, k);
        at[s] = k;
    }
    let mut n = 2;
    while n < WIDTH {
        let mut best = None;
        let mut best_area = -1.0f32;
        for (s, k) in kids[..n].iter().enumerate() {
            if k.count == 0 && half_area(k) > best_area {
                best_area = half_area(k);
                best = Some(s);
            }
        }
        let Some(s) = best else { break };
        let k = at[s];
        for (slot, c) in [(s, k + 1), (n, bin[k].index as usize)] {
            kids[slot] = as_child(bin, c);
            at[slot] = c;
        }
        n += 1;
    }
    let first_new = nodes.len();
    let mut inner = [(0usize, 0usize); WIDTH];
    let mut ni = 0;
    for (s, (kid, &k)) in kids[..n].iter().zip(&at).enumerate() {
        nodes[wi].set(s, kid);
        if kid.count == 0 {
            let idx = first_new + ni;
            nodes[wi].child[s] = idx as u32;
            inner[ni] = (k, idx);
            ni += 1;
        }
    }
    nodes.resize(first_new + ni, WideNode::EMPTY);
    for &(k, idx) in &inner[..ni] {
        fill(bin, k, idx, nodes);
    }
}

/// A ray prepared for box tests (`repr(C)`: `Rays::push_lanes` writes `o`, `inv`, `oi` as
/// one block).
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub struct RayBox {
    /// Origin.
    pub o: V3,
    /// Reciprocal direction (zero components nudged to avoid NaN).
    pub inv: V3,
    /// Origin times reciprocal direction (slab distances become one fused multiply-add).
    pub oi: V3,
    /// Per axis, the row of [`WideNode::b`] holding the near planes (min for a positive
    /// direction, max for a negative one); the far row is the other one of the pair.
    pub near: [usize; 3],
}

impl RayBox {
    /// Prepares origin `o` and direction `d`.
    #[inline]
    pub fn new(o: V3, d: V3) -> RayBox {
        let nz = |x: f32| {
            if x.abs() < 1e-30 {
                if x.is_sign_negative() {
                    -1e30
                } else {
                    1e30
                }
            } else {
                1.0 / x
            }
        };
        let inv = v3(nz(d.x), nz(d.y), nz(d.z));
        let row = |k: usize, i: f32| if i >= 0.0 { 2 * k } else { 2 * k + 1 };
        RayBox {
            o,
            inv,
            oi: v3(o.x * inv.x, o.y * inv.y, o.z * inv.z),
            near: [row(0, inv.x), row(1, inv.y), row(2, inv.z)],
        }
    }

    /// The same direction from origin `o`: equal to `RayBox::new(o, d)` bit for bit, without
    /// its three divisions (shadow rays of one light share `d`).
    #[inline]
    pub fn with_origin(&self, o: V3) -> RayBox {
        let inv = self.inv;
        RayBox {
            o,
            inv,
            oi: v3(o.x * inv.x, o.y * inv.y, o.z * inv.z),
            near: self.near,
        }
    }
}

/// One pending child on the traversal stack.
#[derive(Clone, Copy)]
struct Entry {
    child: u32,
    count: u32,
    t: f32,
}

impl Bvh {
    /// Visits the leaves a ray may hit, nearest box first. `leaf(first, count, tmax)` tests
    /// the primitives, may shrink `tmax`, and returns true to stop (shadow rays). `AVX` picks
    /// the AVX2 box test: only call it so from code compiled with AVX2 and FMA enabled.
    #[inline(always)]
    pub fn traverse_with<const AVX: bool>(
        &self,
        ray: &RayBox,
        tmin: f32,
        tmax: &mut f32,
        mut leaf: impl FnMut(u32, u32, &mut f32) -> bool,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        // Left uninitialised: zeroing kilobytes per ray would cost more than many rays.
        let mut stack = [const { MaybeUninit::<Entry>::uninit() }; STACK];
        // SAFETY (every read below): slots below `sp` were written before.
        let get = |s: &[MaybeUninit<Entry>; STACK], j: usize| unsafe { s[j].assume_init() };
        let mut sp = 0usize;
        let mut cur = Entry {
            child: 0,
            count: 0,
            t: 0.0,
        };
        loop {
            if cur.count > 0 {
                if leaf(cur.child, cur.count, tmax) {
                    return;
                }
            } else {
                let node = &self.nodes[cur.child as usize];
                let mut dist = [0.0f32; WIDTH];
                let mask = if AVX {
                    simd::node_hits_avx2(node, ray, tmin, *tmax, &mut dist)
                } else {
                    simd::node_hits_scalar(node, ray, tmin, *tmax, &mut dist)
                };
                if mask != 0 {
                    let i = mask.trailing_zeros() as usize;
                    let rest = mask & (mask - 1);
                    let e = |i: usize| Entry {
                        child: node.child[i],
                        count: node.count[i],
                        t: dist[i],
                    };
                    if rest == 0 {
                        cur = e(i);
                        continue;
                    }
                    // Push every hit child in order of distance, nearest on top.
                    let base = sp;
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros() as usize;
                        m &= m - 1;
                        let x = e(i);
                        let mut j = sp;
                        while j > base && get(&stack, j - 1).t < x.t {
                            stack[j] = stack[j - 1];
                            j -= 1;
                        }
                        stack[j] = MaybeUninit::new(x);
                        sp += 1;
                    }
                    sp -= 1;
                    cur = get(&stack, sp);
                    continue;
                }
            }
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                cur = get(&stack, sp);
                if cur.t <= *tmax {
                    break;
                }
            }
        }
    }

    /// Expected cost of a random ray through the tree by the surface area heuristic: per
    /// node opened its area, per primitive tested its leaf's area, relative to the root box
    /// (comparing trees over the same primitives).
    pub fn sah_cost(&self) -> f64 {
        let area = |b: &Bounds| b.half_area() as f64;
        let root = area(&self.bounds).max(f64::MIN_POSITIVE);
        let mut cost = 1.0;
        for n in &self.nodes {
            for s in 0..WIDTH {
                let b = n.child_bounds(s);
                if b.min.x > b.max.x {
                    continue;
                }
                let w = if n.count[s] > 0 {
                    n.count[s] as f64
                } else {
                    1.0
                };
                cost += w * area(&b) / root;
            }
        }
        cost
    }

    /// Bytes held by the nodes.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<WideNode>()
    }
}
