//! The fused Gaussian surface (`gaussian_surface`, `gaussian_mesh`: density planes fed to
//! marching cubes as they are made) is bit for bit the mesh of marching cubes on the full
//! density grid, on any number of threads.

#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use ferromol_compute::surface::{
    gaussian_density, gaussian_mesh, gaussian_surface, marching_cubes, structure_density,
    GaussianParams,
};
use ferromol_data::Mesh;

/// A mesh as raw bits: positions, normals, triangles, groups.
fn bits(m: &Mesh) -> [Vec<u32>; 4] {
    let p = m.positions.iter().flatten().map(|v| v.to_bits()).collect();
    let n = m
        .normals
        .iter()
        .flatten()
        .flatten()
        .map(|v| v.to_bits())
        .collect();
    let t = m.triangles.iter().flatten().copied().collect();
    [p, n, t, m.groups.clone().unwrap_or_default()]
}

fn assert_same(fused: &Mesh, grid: &Mesh, what: &str) {
    assert!(!grid.triangles.is_empty(), "{what}: empty mesh");
    let names = ["positions", "normals", "triangles", "groups"];
    for ((f, g), name) in bits(fused).iter().zip(bits(grid).iter()).zip(names) {
        let diff = f.iter().zip(g).filter(|(a, b)| a != b).count();
        assert!(
            f.len() == g.len() && diff == 0,
            "{what} {name}: {} vs {} values, {diff} differ",
            f.len(),
            g.len()
        );
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
}

#[test]
fn fused_surface_is_the_grid_surface_on_any_thread_count() {
    for (file, res) in [("adk_open.pdb", 0.5), ("1hvr.pdb", 1.0), ("1orc.pdb", 0.7)] {
        let s = pdbmini::load(file);
        let p = GaussianParams {
            resolution: res,
            ..Default::default()
        };
        let (v, ids) = structure_density(&s, &p);
        let grid = marching_cubes(&v, p.iso_level(), Some(&ids));
        for threads in [1, 2, 3, 7] {
            let fused = pool(threads).install(|| gaussian_surface(&s, &p));
            assert_same(&fused, &grid, &format!("{file} {res} Å, {threads} threads"));
        }
    }
}

#[test]
fn fused_surface_of_small_and_odd_inputs() {
    let p = GaussianParams {
        resolution: 0.4,
        ..Default::default()
    };
    // One atom (a grid only a few cells deep), two far apart (empty planes between), and a
    // rod along z (many thin ranges).
    let rod: Vec<[f32; 3]> = (0..60).map(|i| [0.1, -0.3, i as f32 * 1.1]).collect();
    let cases: [(&str, Vec<[f32; 3]>); 3] = [
        ("one atom", vec![[0.3, -1.2, 4.0]]),
        ("two apart", vec![[0.0, 0.0, 0.0], [1.0, 2.0, 17.0]]),
        ("rod", rod),
    ];
    for (name, pos) in cases {
        let radii: Vec<f32> = (0..pos.len()).map(|i| 1.5 + 0.1 * (i % 3) as f32).collect();
        let (v, ids) = gaussian_density(&pos, &radii, &p);
        let grid = marching_cubes(&v, p.iso_level(), Some(&ids));
        for threads in [1, 2, 5] {
            let fused = pool(threads).install(|| gaussian_mesh(&pos, &radii, &p));
            assert_same(&fused, &grid, &format!("{name}, {threads} threads"));
        }
    }
    assert!(gaussian_mesh(&[], &[], &p).triangles.is_empty());
}
