//! NeighbourGrid against brute force on real protein coordinates and random points.

#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use ferromol_compute::NeighbourGrid;

fn d2(a: [f32; 3], b: [f32; 3]) -> f32 {
    (0..3).map(|k| (a[k] - b[k]) * (a[k] - b[k])).sum()
}

/// Deterministic xorshift points in a box of the given size.
fn random_points(n: usize, size: f32, mut seed: u64) -> Vec<[f32; 3]> {
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| [next() * size, next() * size, next() * size])
        .collect()
}

fn brute_within(points: &[[f32; 3]], p: [f32; 3], r: f32) -> Vec<u32> {
    (0..points.len() as u32)
        .filter(|&i| d2(points[i as usize], p) <= r * r)
        .collect()
}

fn check_queries(points: &[[f32; 3]], cell: f32, radii: &[f32]) {
    let grid = NeighbourGrid::new(points, cell);
    assert_eq!(grid.len(), points.len());
    for (q, p) in points.iter().enumerate().step_by(37) {
        let p = [p[0] + 0.3, p[1] - 0.2, p[2] + 0.1];
        for &r in radii {
            assert_eq!(
                grid.within(p, r),
                brute_within(points, p, r),
                "query {q} r {r}"
            );
            assert_eq!(
                grid.any_within(p, r),
                !brute_within(points, p, r).is_empty()
            );
        }
        for k in [1, 5, 17] {
            let got = grid.k_nearest(p, k);
            let mut all: Vec<(u32, f32)> = (0..points.len() as u32)
                .map(|i| (i, d2(points[i as usize], p)))
                .collect();
            all.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            all.truncate(k);
            assert_eq!(got, all, "k_nearest {k} at query {q}");
        }
    }
}

fn check_pairs(points: &[[f32; 3]], cell: f32, cutoff: f32) {
    let grid = NeighbourGrid::new(points, cell);
    let mut got: Vec<(u32, u32)> = grid.pairs_within_map(cutoff, |i, j, _| Some((i, j)));
    let collected = std::sync::Mutex::new(Vec::new());
    grid.pairs_within(cutoff, |i, j, dd| {
        assert!(i < j);
        assert!((dd - d2(points[i as usize], points[j as usize])).abs() < 1e-3);
        collected.lock().unwrap().push((i, j));
    });
    let mut via_callback = collected.into_inner().unwrap();
    got.sort_unstable();
    via_callback.sort_unstable();
    let mut brute = Vec::new();
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            if d2(points[i], points[j]) <= cutoff * cutoff {
                brute.push((i as u32, j as u32));
            }
        }
    }
    assert_eq!(
        got.len(),
        brute.len(),
        "pair count, cutoff {cutoff} cell {cell}"
    );
    assert_eq!(got, brute);
    assert_eq!(via_callback, brute);
}

#[test]
fn real_protein_queries_match_brute_force() {
    let s = pdbmini::load("1hvr.pdb");
    assert_eq!(s.atom_count(), 1890);
    check_queries(&s.atoms.position, 4.0, &[0.0, 1.5, 4.0, 7.5]);
    check_pairs(&s.atoms.position, 3.0, 3.0);
    // Cutoff larger than the cell: the stencil must widen.
    check_pairs(&s.atoms.position, 2.0, 4.5);
}

#[test]
fn random_points_match_brute_force() {
    let pts = random_points(3000, 30.0, 0x9e3779b97f4a7c15);
    check_queries(&pts, 2.5, &[1.0, 2.5, 6.0]);
    check_pairs(&pts, 2.5, 2.5);
    // Large enough for the parallel path.
    let many = random_points(9000, 60.0, 12345);
    check_pairs(&many, 2.0, 2.0);
}

#[test]
fn degenerate_inputs() {
    let empty = NeighbourGrid::new(&[], 1.0);
    assert!(empty.within([0.0; 3], 5.0).is_empty());
    assert!(empty.k_nearest([0.0; 3], 3).is_empty());
    // Identical points, a NaN and a tiny cell that would otherwise explode the cell count.
    let pts = vec![
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
        [f32::NAN, 0.0, 0.0],
        [1e6, -1e6, 0.0],
    ];
    let g = NeighbourGrid::new(&pts, 1e-6);
    assert!(g.dims().iter().product::<usize>() <= 64);
    assert_eq!(g.within([1.0, 1.0, 1.0], 0.0), vec![0, 1]);
    assert_eq!(g.k_nearest([0.0; 3], 10).len(), 3);
    let pairs: Vec<(u32, u32)> = g.pairs_within_map(1.0, |i, j, _| Some((i, j)));
    assert_eq!(pairs, vec![(0, 1)]);
    assert!(g.within([0.0; 3], f32::NAN).is_empty());
}
