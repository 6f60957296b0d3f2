//! Molecular surfaces on real structures and analytic fields: closedness, orientation,
//! measures, and agreement with exact areas and volumes.

#[path = "common/mesh_checks.rs"]
mod mesh_checks;
#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;
use mesh_checks::assert_closed;

use std::collections::HashMap;
use std::f64::consts::PI;

use ferromol_compute::surface::{
    gaussian_density, gaussian_surface, laplacian_smooth, marching_cubes, smooth_colors,
    structure_density, GaussianParams,
};
use ferromol_compute::NeighbourGrid;
use ferromol_data::{Mesh, Structure, Volume};

/// A field sampled on a cube grid of `n³` points spanning `[-half, half]³`.
fn field(n: usize, half: f32, f: impl Fn([f32; 3]) -> f32) -> Volume {
    let h = 2.0 * half / (n - 1) as f32;
    let mut data = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                data.push(f([i, j, k].map(|c| -half + c as f32 * h)));
            }
        }
    }
    let mut v = Volume {
        dims: [n, n, n],
        data,
        origin: [-half; 3],
        axes: [[h, 0.0, 0.0], [0.0, h, 0.0], [0.0, 0.0, h]],
        ..Default::default()
    };
    v.compute_stats();
    v
}

fn len(p: [f32; 3]) -> f32 {
    (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn sphere_field_volume_and_area() {
    let r = 10.0f32;
    let v = field(64, 12.0, |p| r - len(p));
    let m = marching_cubes(&v, 0.0, None);
    assert_closed(&m, "sphere");
    let (area, vol) = (m.area(), m.enclosed_volume());
    let (a0, v0) = (
        4.0 * PI * (r as f64).powi(2),
        4.0 / 3.0 * PI * (r as f64).powi(3),
    );
    assert!(rel(vol, v0) < 0.01, "volume {vol} vs {v0}");
    assert!(rel(area, a0) < 0.02, "area {area} vs {a0}");
    // Gradient normals point outward, along the radius.
    let n = m.normals.as_ref().unwrap();
    for (p, n) in m.positions.iter().zip(n) {
        let d: f32 = (0..3).map(|k| p[k] * n[k]).sum::<f32>() / len(*p);
        assert!(d > 0.99, "normal {n:?} at {p:?}");
    }
    // Vertices lie on the sphere.
    assert!(m.positions.iter().all(|p| (len(*p) - r).abs() < 0.05));
}

#[test]
fn torus_field_volume_and_area() {
    let (big, small) = (7.0f32, 2.5f32);
    let v = field(80, 11.0, |p| {
        let q = (p[0] * p[0] + p[1] * p[1]).sqrt() - big;
        small - (q * q + p[2] * p[2]).sqrt()
    });
    let m = marching_cubes(&v, 0.0, None);
    assert_closed(&m, "torus");
    let (b, s) = (big as f64, small as f64);
    let (a0, v0) = (4.0 * PI * PI * b * s, 2.0 * PI * PI * b * s * s);
    assert!(
        rel(m.enclosed_volume(), v0) < 0.01,
        "volume {} vs {v0}",
        m.enclosed_volume()
    );
    assert!(rel(m.area(), a0) < 0.02, "area {} vs {a0}", m.area());
}

#[test]
fn skewed_grid_keeps_geometry() {
    // The same sphere sampled on a sheared grid: positions and normals follow the axes.
    let r = 6.0f32;
    let n = 48;
    let axes = [[0.3, 0.0, 0.0], [0.1, 0.3, 0.0], [0.05, 0.08, 0.3]];
    // Centre the sheared grid on the sphere.
    let origin: [f32; 3] =
        std::array::from_fn(|c| -0.5 * (n - 1) as f32 * (axes[0][c] + axes[1][c] + axes[2][c]));
    let mut data = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p: [f32; 3] = std::array::from_fn(|c| {
                    origin[c]
                        + i as f32 * axes[0][c]
                        + j as f32 * axes[1][c]
                        + k as f32 * axes[2][c]
                });
                data.push(r - len(p));
            }
        }
    }
    let v = Volume {
        dims: [n, n, n],
        data,
        origin,
        axes,
        ..Default::default()
    };
    let m = marching_cubes(&v, 0.0, None);
    assert_closed(&m, "skewed sphere");
    let v0 = 4.0 / 3.0 * PI * (r as f64).powi(3);
    assert!(rel(m.enclosed_volume(), v0) < 0.01);
    let good = m
        .positions
        .iter()
        .zip(m.normals.as_ref().unwrap())
        .filter(|(p, n)| (0..3).map(|k| p[k] * n[k]).sum::<f32>() / len(**p) > 0.98)
        .count();
    assert_eq!(good, m.positions.len());
}

#[test]
fn single_atom_isosurface_is_its_vdw_sphere() {
    // exp(-α d²/r²) = exp(-α) at d = r: a lone atom's surface is its sphere.
    let r = 1.7f32;
    let p = GaussianParams {
        resolution: 0.1,
        ..Default::default()
    };
    let (v, ids) = gaussian_density(&[[0.3, -1.2, 4.0]], &[r], &p);
    let m = marching_cubes(&v, p.iso_level(), Some(&ids));
    assert_closed(&m, "single atom");
    let a0 = 4.0 * PI * (r as f64).powi(2);
    assert!(rel(m.area(), a0) < 0.02, "area {} vs {a0}", m.area());
    let v0 = 4.0 / 3.0 * PI * (r as f64).powi(3);
    assert!(
        rel(m.enclosed_volume(), v0) < 0.02,
        "volume {} vs {v0}",
        m.enclosed_volume()
    );
    assert!(m.groups.as_ref().unwrap().iter().all(|&g| g == 0));
    // The grid is padded by 2r + resolution around the atom.
    assert!((v.origin[0] - (0.3 - 2.0 * r - 0.1)).abs() < 1e-5);
}

fn surface_checks(s: &Structure, name: &str) -> Mesh {
    let p = GaussianParams::default();
    let m = gaussian_surface(s, &p);
    assert_closed(&m, name);
    let (area, vol) = (m.area(), m.enclosed_volume());
    assert!(vol > 0.0, "{name}: outward orientation");
    // Plausibility: between the volume of the atoms' vdW spheres without overlap correction
    // (an upper bound, overlap is large) and a tenth of it.
    let spheres: f64 = s
        .atoms
        .element
        .iter()
        .map(|e| 4.0 / 3.0 * PI * (e.vdw_radius() as f64).powi(3))
        .sum();
    assert!(
        vol < spheres && vol > 0.1 * spheres,
        "{name}: volume {vol} vs spheres {spheres}"
    );
    // Sphere of the same volume has the smallest area; a protein's is a few times larger.
    let min_area = (36.0 * PI * vol * vol).cbrt();
    assert!(
        area > min_area && area < 6.0 * min_area,
        "{name}: area {area} vs {min_area}"
    );
    // Normals point away from the nearest atom centre, groups name a nearby atom.
    let grid = NeighbourGrid::new(&s.atoms.position, 4.0);
    let normals = m.normals.as_ref().unwrap();
    let groups = m.groups.as_ref().unwrap();
    let mut away = 0;
    for ((p, n), &g) in m.positions.iter().zip(normals).zip(groups) {
        let (a, _) = grid.k_nearest(*p, 1)[0];
        let c = s.atoms.position[a as usize];
        if (0..3).map(|k| (p[k] - c[k]) * n[k]).sum::<f32>() > 0.0 {
            away += 1;
        }
        let gc = s.atoms.position[g as usize];
        let d = len([0, 1, 2].map(|k| p[k] - gc[k]));
        assert!(
            d < 2.0 * s.atoms.element[g as usize].vdw_radius(),
            "{name}: group {g} at {d} Å"
        );
    }
    let frac = away as f64 / m.positions.len() as f64;
    assert!(
        frac > 0.95,
        "{name}: {frac} of normals point away from the nearest atom"
    );
    println!(
        "{name}: {} atoms, {} vertices, {} triangles, area {area:.0} Å², volume {vol:.0} Å³",
        s.atom_count(),
        m.positions.len(),
        m.triangles.len()
    );
    m
}

#[test]
fn adk_gaussian_surface() {
    let s = pdbmini::load("adk_open.pdb");
    assert_eq!(s.atom_count(), 3341);
    surface_checks(&s, "adk_open");
}

#[test]
fn hiv_protease_gaussian_surface() {
    let s = pdbmini::load("1hvr.pdb");
    surface_checks(&s, "1hvr");
}

#[test]
fn finer_grid_converges() {
    // Halving the spacing changes area and volume by little.
    let s = pdbmini::load("adk_open.pdb");
    let coarse = gaussian_surface(&s, &GaussianParams::default());
    let fine = gaussian_surface(
        &s,
        &GaussianParams {
            resolution: 0.5,
            ..Default::default()
        },
    );
    assert_closed(&fine, "adk 0.5 Å");
    let (vc, vf, ac, af) = (
        coarse.enclosed_volume(),
        fine.enclosed_volume(),
        coarse.area(),
        fine.area(),
    );
    println!("adk volume {vc:.0} / {vf:.0} Å³, area {ac:.0} / {af:.0} Å² at 1 / 0.5 Å");
    // Marching cubes at 1 Å cuts the crevices a little (measured: +3 % volume, -5 % area).
    assert!(rel(vc, vf) < 0.05, "volume {vc} vs {vf}");
    assert!(rel(ac, af) < 0.08, "area {ac} vs {af}");
    assert!(fine.triangles.len() > 3 * coarse.triangles.len());
}

#[test]
fn same_mesh_on_any_thread_count() {
    let s = pdbmini::load("adk_open.pdb");
    let p = GaussianParams {
        resolution: 0.7,
        ..Default::default()
    };
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (v, ids) = structure_density(&s, &p);
            (marching_cubes(&v, p.iso_level(), Some(&ids)), v)
        })
    };
    let (m1, v1) = run(1);
    for t in [3, 8] {
        let (m, v) = run(t);
        assert_eq!(v.data, v1.data, "density with {t} threads");
        assert_eq!(m, m1, "mesh with {t} threads");
    }
}

#[test]
fn gyroid_128() {
    // sin x cos y + sin y cos z + sin z cos x over four periods per axis on 128³ samples.
    let n = 128;
    let w = 4.0 * 2.0 * std::f32::consts::PI / (n - 1) as f32;
    let mut data = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let (x, y, z) = (i as f32 * w, j as f32 * w, k as f32 * w);
                data.push(x.sin() * y.cos() + y.sin() * z.cos() + z.sin() * x.cos());
            }
        }
    }
    let v = Volume {
        dims: [n; 3],
        data,
        axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ..Default::default()
    };
    let m = marching_cubes(&v, 0.0, None);
    assert!(m.is_consistent());
    let t = m.triangles.len();
    println!("gyroid 128³: {t} triangles, {} vertices", m.positions.len());
    // Mol*'s 128³ gyroid gives 630 k triangles; ours must be of the same order.
    assert!(t > 200_000 && t < 2_000_000, "{t} triangles");
    // The gyroid at level 0 splits space into two congruent halves: zero net volume for a
    // periodic box is not exact (the box clips), but the surface is open only on the border.
    let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
    for tr in &m.triangles {
        for k in 0..3 {
            let (a, b) = (tr[k], tr[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let on_border = |i: u32| {
        let p = m.positions[i as usize];
        p.iter().any(|&c| c < 1e-4 || c > (n - 1) as f32 - 1e-4)
    };
    for (&(a, b), &c) in &edges {
        assert!(
            c == 2 || (c == 1 && on_border(a) && on_border(b)),
            "edge {a}-{b} used {c} times"
        );
    }
}

#[test]
fn laplacian_smoothing_keeps_topology() {
    let s = pdbmini::load("1hvr.pdb");
    let mut m = gaussian_surface(&s, &GaussianParams::default());
    let before = m.clone();
    laplacian_smooth(&mut m, 4, 0.5);
    assert_closed(&m, "smoothed");
    assert_eq!(m.triangles, before.triangles);
    assert_eq!(m.groups, before.groups);
    assert!(m.area() < before.area(), "smoothing reduces area");
    assert!(rel(m.enclosed_volume(), before.enclosed_volume()) < 0.1);
    let n = m.normals.as_ref().unwrap();
    assert!(n.iter().all(|n| (len(*n) - 1.0).abs() < 1e-3));
}

#[test]
fn colour_smoothing_blends_and_preserves_constants() {
    let s = pdbmini::load("1hvr.pdb");
    let m = gaussian_surface(&s, &GaussianParams::default());
    let flat = vec![[0.2, 0.4, 0.6, 1.0]; m.positions.len()];
    for c in smooth_colors(&m, &flat, 2.0, 3) {
        assert!((0..4).all(|k| (c[k] - flat[0][k]).abs() < 1e-4), "{c:?}");
    }
    // Two colours split by a plane: smoothing blends near the plane and keeps far ones.
    let split: Vec<[f32; 4]> = m
        .positions
        .iter()
        .map(|p| {
            if p[0] < 0.0 {
                [1.0, 0.0, 0.0, 1.0]
            } else {
                [0.0, 0.0, 1.0, 1.0]
            }
        })
        .collect();
    let out = smooth_colors(&m, &split, 2.0, 1);
    assert_eq!(out.len(), split.len());
    let mut blended = 0;
    for (p, c) in m.positions.iter().zip(&out) {
        assert!(c.iter().all(|v| (-1e-4..=1.0 + 1e-4).contains(v)));
        if c[0] > 0.05 && c[2] > 0.05 {
            blended += 1;
            assert!(p[0].abs() < 8.0, "blend far from the split at x = {}", p[0]);
        }
        if p[0].abs() > 8.0 {
            let want = if p[0] < 0.0 { 0 } else { 2 };
            assert!(c[want] > 0.99, "far vertex keeps its colour: {c:?}");
        }
    }
    assert!(blended > 0, "some vertices blend");
    // An absurdly fine grid is coarsened rather than allocated.
    assert_eq!(smooth_colors(&m, &flat, 1e-4, 1).len(), flat.len());
}

#[test]
fn only_the_first_model_is_surfaced() {
    let atom = |serial: usize, x: f32| {
        format!(
            "ATOM  {serial:>5}  CA  ALA A   1    {x:>8.3}{:>8.3}{:>8.3}  1.00  0.00           C\n",
            0.0, 0.0
        )
    };
    let text = format!(
        "MODEL        1\n{}ENDMDL\nMODEL        2\n{}ENDMDL\n",
        atom(1, 0.0),
        atom(2, 20.0)
    );
    let s = pdbmini::parse(&text);
    assert_eq!((s.model_count(), s.atom_count()), (2, 2));
    let m = gaussian_surface(
        &s,
        &GaussianParams {
            resolution: 0.2,
            ..Default::default()
        },
    );
    assert_closed(&m, "first model");
    assert!(
        m.positions.iter().all(|p| p[0].abs() < 2.0),
        "only the atom at the origin"
    );
    assert!(m.groups.as_ref().unwrap().iter().all(|&g| g == 0));
    // Surfacing the second model alone: ids are shifted to structure atom indices.
    let mut second = s.clone();
    second.models.chains.remove(0);
    let m2 = gaussian_surface(
        &second,
        &GaussianParams {
            resolution: 0.2,
            ..Default::default()
        },
    );
    assert!(m2.groups.as_ref().unwrap().iter().all(|&g| g == 1));
    assert!(m2.positions.iter().all(|p| (p[0] - 20.0).abs() < 2.0));
}
