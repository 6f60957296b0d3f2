//! DSSP's pattern rules: n-turns, helices, bridges, ladders with β-bulges, turns and bends.

use ferromol_data::SecondaryStructure as Ss;

use super::hbond::Backbone;

/// A bend is a Cα(i−2)–Cα(i)–Cα(i+2) direction change above this (degrees).
const BEND_ANGLE: f32 = 70.0;

/// Parallel or antiparallel bridge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BridgeKind {
    Parallel,
    Antiparallel,
}

/// A ladder: consecutive bridges of one kind (`i` ascending, `j` as the partner residues).
#[derive(Debug, Clone)]
struct Ladder {
    kind: BridgeKind,
    chain: u32,
    i: Vec<u32>,
    j: Vec<u32>,
}

/// H-bond lookups over each donor's sorted acceptor list.
struct Bonds<'a> {
    acc: &'a [Vec<u32>],
}

impl Bonds<'_> {
    /// Whether N–H of `donor` bonds to C=O of `acceptor` (DSSP's `TestBond`).
    fn test(&self, donor: usize, acceptor: usize) -> bool {
        self.acc
            .get(donor)
            .is_some_and(|v| v.binary_search(&(acceptor as u32)).is_ok())
    }

    /// H-bond partners of every residue in either role.
    fn partners(&self) -> Vec<Vec<u32>> {
        let mut partners: Vec<Vec<u32>> = vec![Vec::new(); self.acc.len()];
        for (d, list) in self.acc.iter().enumerate() {
            for &a in list {
                partners[d].push(a);
                partners[a as usize].push(d as u32);
            }
        }
        partners
    }

    /// Bridge candidates `j` of residue `i`: residues next to a partner of `i-1..=i+1`.
    fn candidates(&self, partners: &[Vec<u32>], i: usize, out: &mut Vec<u32>) {
        out.clear();
        let hi = (i + 2).min(partners.len());
        for list in &partners[i.saturating_sub(1).min(hi)..hi] {
            for &p in list {
                out.extend(p.saturating_sub(1)..=p + 1);
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// Assigns classes as pydssp and MDAnalysis's DSSP do (three-state at heart): all H-bonds count,
/// no chain-break tests, helices as in DSSP but 3₁₀/π only blocked by an α helix at their first
/// two residues, and every residue in a bridge is a strand (no bulges, no B).
pub fn assign_pydssp(bb: &Backbone, acc: &[Vec<u32>]) -> Vec<Ss> {
    let n = bb.len();
    let bonds = Bonds { acc };
    let turn = |k: usize, i: usize| i + k < n && bonds.test(i + k, i);
    let start = |k: usize, i: usize| i >= 1 && turn(k, i - 1) && turn(k, i);
    let mut ss = vec![Ss::Coil; n];
    let mut alpha = vec![false; n];
    for i in 1..n {
        if start(4, i) {
            alpha[i..(i + 4).min(n)].fill(true);
        }
    }
    for (s, &a) in ss.iter_mut().zip(&alpha) {
        if a {
            *s = Ss::Helix;
        }
    }
    for (k, class) in [(3, Ss::Helix310), (5, Ss::HelixPi)] {
        for i in 1..n {
            if start(k, i) && !alpha[i] && !(i + 1 < n && alpha[i + 1]) {
                for s in &mut ss[i..(i + k).min(n)] {
                    if *s == Ss::Coil {
                        *s = class;
                    }
                }
            }
        }
    }
    let partners = bonds.partners();
    let mut strand = vec![false; n];
    let mut cand = Vec::new();
    for i in 1..n.saturating_sub(1) {
        bonds.candidates(&partners, i, &mut cand);
        for &j in &cand {
            let j = j as usize;
            if j != i && j >= 1 && j + 1 < n && pattern(&bonds, i, j).is_some() {
                strand[i] = true;
                strand[j] = true;
            }
        }
    }
    for (s, &e) in ss.iter_mut().zip(&strand) {
        if e && *s == Ss::Coil {
            *s = Ss::Strand;
        }
    }
    ss
}

/// Assigns DSSP classes to the backbone residues from their H-bonds (mkdssp's rules).
pub fn assign(bb: &Backbone, acc: &[Vec<u32>], pi_priority: bool) -> Vec<Ss> {
    let n = bb.len();
    let mut ss = vec![Ss::Coil; n];
    if n == 0 {
        return ss;
    }
    let bonds = Bonds { acc };
    beta(bb, &bonds, &mut ss);
    let turns = turns(bb, &bonds);
    helices(&turns, &mut ss, pi_priority);
    turns_and_bends(bb, &turns, &mut ss);
    ss
}

/// `turns[k][i]`: an (k+3)-turn starts at `i` (C=O(i) bonded to N–H(i+k+3), no break between).
fn turns(bb: &Backbone, bonds: &Bonds) -> [Vec<bool>; 3] {
    let n = bb.len();
    let mut out = [vec![false; n], vec![false; n], vec![false; n]];
    for (k, t) in out.iter_mut().enumerate() {
        let stride = k + 3;
        for (i, turn) in t.iter_mut().enumerate().take(n.saturating_sub(stride)) {
            *turn = bb.no_break(i, i + stride) && bonds.test(i + stride, i);
        }
    }
    out
}

/// α (H), 3₁₀ (G) and π (I) helices from consecutive n-turns; H overrides strands.
fn helices(turns: &[Vec<bool>; 3], ss: &mut [Ss], pi_priority: bool) {
    let n = ss.len();
    let [t3, t4, t5] = turns;
    for i in 1..n.saturating_sub(4) {
        if t4[i] && t4[i - 1] {
            ss[i..i + 4].fill(Ss::Helix);
        }
    }
    for i in 1..n.saturating_sub(3) {
        if t3[i]
            && t3[i - 1]
            && ss[i..i + 3]
                .iter()
                .all(|&s| matches!(s, Ss::Coil | Ss::Helix310))
        {
            ss[i..i + 3].fill(Ss::Helix310);
        }
    }
    for i in 1..n.saturating_sub(5) {
        if t5[i]
            && t5[i - 1]
            && ss[i..i + 5]
                .iter()
                .all(|&s| matches!(s, Ss::Coil | Ss::HelixPi) || (pi_priority && s == Ss::Helix))
        {
            ss[i..i + 5].fill(Ss::HelixPi);
        }
    }
}

/// Turns (T) inside n-turns and bends (S) on residues still unassigned.
fn turns_and_bends(bb: &Backbone, turns: &[Vec<bool>; 3], ss: &mut [Ss]) {
    let n = ss.len();
    for i in 1..n.saturating_sub(1) {
        if ss[i] != Ss::Coil {
            continue;
        }
        let is_turn =
            (3..=5usize).any(|stride| (1..stride).any(|k| i >= k && turns[stride - 3][i - k]));
        if is_turn {
            ss[i] = Ss::Turn;
        } else if is_bend(bb, i) {
            ss[i] = Ss::Bend;
        }
    }
}

/// Whether residue `i` is a bend: Cα(i−2)→Cα(i) and Cα(i)→Cα(i+2) differ by more than 70°.
fn is_bend(bb: &Backbone, i: usize) -> bool {
    if i < 2 || i + 2 >= bb.len() || !bb.no_break(i - 2, i + 2) {
        return false;
    }
    let a = bb.ca[i - 2];
    let b = bb.ca[i];
    let c = bb.ca[i + 2];
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - b[0], c[1] - b[1], c[2] - b[2]];
    let nu = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let nv = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if nu == 0.0 || nv == 0.0 {
        return false;
    }
    let cos = ((u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (nu * nv)).clamp(-1.0, 1.0);
    cos.acos().to_degrees() > BEND_ANGLE
}

/// The bridge type of residues `i` and `j` (DSSP's `TestBridge`), if any.
fn bridge(bb: &Backbone, bonds: &Bonds, i: usize, j: usize) -> Option<BridgeKind> {
    if i == 0 || j == 0 || i + 1 >= bb.len() || j + 1 >= bb.len() {
        return None;
    }
    if !bb.no_break(i - 1, i + 1) || !bb.no_break(j - 1, j + 1) {
        return None;
    }
    pattern(bonds, i, j)
}

/// The H-bond pattern of a bridge between `i` and `j` (both with neighbours on each side).
fn pattern(bonds: &Bonds, i: usize, j: usize) -> Option<BridgeKind> {
    let (a, b, c, d, e, f) = (i - 1, i, i + 1, j - 1, j, j + 1);
    // Bond(x, y): N–H of x to C=O of y.
    let t = |x, y| bonds.test(x, y);
    if (t(c, e) && t(e, a)) || (t(f, b) && t(b, d)) {
        Some(BridgeKind::Parallel)
    } else if (t(c, d) && t(f, a)) || (t(e, b) && t(b, e)) {
        Some(BridgeKind::Antiparallel)
    } else {
        None
    }
}

/// `b - a` as C's unsigned arithmetic gives it: a negative difference is huge.
fn udiff(b: u32, a: u32) -> u64 {
    if b >= a {
        (b - a) as u64
    } else {
        u64::MAX
    }
}

/// Bridges, ladders (with β-bulges) and the E/B labels they give.
fn beta(bb: &Backbone, bonds: &Bonds, ss: &mut [Ss]) {
    let n = bb.len();
    let partners = bonds.partners();
    let mut ladders: Vec<Ladder> = Vec::new();
    // Ladders that ended at residue i-1, in creation order: the only ones i can extend.
    let mut open_prev: Vec<usize> = Vec::new();
    let mut open_cur: Vec<usize> = Vec::new();
    let mut cand: Vec<u32> = Vec::new();
    for i in 1..n.saturating_sub(4) {
        bonds.candidates(&partners, i, &mut cand);
        cand.retain(|&q| q as usize >= i + 3 && (q as usize) + 1 < n);
        open_cur.clear();
        for &j in &cand {
            let Some(kind) = bridge(bb, bonds, i, j as usize) else {
                continue;
            };
            let i32_ = i as u32;
            let mut found = false;
            for &l in &open_prev {
                let lad = &mut ladders[l];
                if lad.kind != kind || lad.i.last() != Some(&(i32_ - 1)) {
                    continue;
                }
                if kind == BridgeKind::Parallel && lad.j.last().map(|&x| x + 1) == Some(j) {
                    lad.i.push(i32_);
                    lad.j.push(j);
                    found = true;
                } else if kind == BridgeKind::Antiparallel
                    && lad.j.first().map(|&x| x.wrapping_sub(1)) == Some(j)
                {
                    lad.i.push(i32_);
                    lad.j.insert(0, j);
                    found = true;
                }
                if found {
                    open_cur.push(l);
                    break;
                }
            }
            if !found {
                open_cur.push(ladders.len());
                ladders.push(Ladder {
                    kind,
                    chain: bb.chain[i],
                    i: vec![i32_],
                    j: vec![j],
                });
            }
        }
        open_cur.sort_unstable();
        std::mem::swap(&mut open_prev, &mut open_cur);
    }
    merge_bulges(bb, &mut ladders);
    for lad in &ladders {
        let label = if lad.i.len() > 1 {
            Ss::Strand
        } else {
            Ss::Bridge
        };
        for range in [span(&lad.i), span(&lad.j)] {
            for s in &mut ss[range] {
                if *s != Ss::Strand {
                    *s = label;
                }
            }
        }
    }
}

/// Residue index span `min..=max` of a ladder side.
fn span(v: &[u32]) -> std::ops::RangeInclusive<usize> {
    let lo = v.iter().copied().min().unwrap_or(0) as usize;
    let hi = v.iter().copied().max().unwrap_or(0) as usize;
    lo..=hi
}

/// Joins ladders separated by β-bulges: a gap of at most 1 residue on one strand and 4 on the other.
fn merge_bulges(bb: &Backbone, ladders: &mut Vec<Ladder>) {
    ladders.sort_by_key(|l| (l.chain, l.i[0]));
    let chain = |k: u32| bb.chain[k as usize];
    let mut a = 0;
    while a < ladders.len() {
        let mut b = a + 1;
        while b < ladders.len() {
            let (la, lb) = (&ladders[a], &ladders[b]);
            let (ibi, iei) = (la.i[0], *la.i.last().unwrap_or(&la.i[0]));
            let (jbi, jei) = (la.j[0], *la.j.last().unwrap_or(&la.j[0]));
            let (ibj, iej) = (lb.i[0], *lb.i.last().unwrap_or(&lb.i[0]));
            let (jbj, jej) = (lb.j[0], *lb.j.last().unwrap_or(&lb.j[0]));
            let skip = la.kind != lb.kind
                || chain(ibi.min(ibj)) != chain(iei.max(iej))
                || chain(jbi.min(jbj)) != chain(jei.max(jej))
                || udiff(ibj, iei) >= 6
                || (iei >= ibj && ibi <= iej);
            if skip {
                b += 1;
                continue;
            }
            let bulge = if la.kind == BridgeKind::Parallel {
                (udiff(jbj, jei) < 6 && udiff(ibj, iei) < 3) || udiff(jbj, jei) < 3
            } else {
                (udiff(jbi, jej) < 6 && udiff(ibj, iei) < 3) || udiff(jbi, jej) < 3
            };
            if !bulge {
                b += 1;
                continue;
            }
            let lb = ladders.remove(b);
            let la = &mut ladders[a];
            la.i.extend_from_slice(&lb.i);
            if la.kind == BridgeKind::Parallel {
                la.j.extend_from_slice(&lb.j);
            } else {
                la.j.splice(0..0, lb.j);
            }
        }
        a += 1;
    }
}
