//! Solvent-excluded and solvent-accessible surfaces on real proteins: closed, consistently
//! oriented, free of self-intersections, with plausible measures; SAS area against Shrake–Rupley.

#[path = "common/mesh_checks.rs"]
mod mesh_checks;
#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use std::f64::consts::PI;
use std::path::Path;

use ferromol_compute::sasa::atom_radius;
use ferromol_compute::surface::{
    first_model_atoms, marching_cubes, sas_field, sas_surface, ses_field, ses_surface,
    MolecularSurfaceParams, NO_ATOM,
};
use ferromol_compute::{sasa_with, NeighbourGrid, SasaOptions};
use ferromol_data::{Mesh, Structure};
use mesh_checks::{assert_closed, self_intersections};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

fn shared(name: &str) -> Structure {
    let path = format!(
        "{}/../../../shared/data/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    ferromol_io::read_structure(Path::new(&path)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn lone_atom_ses_is_its_vdw_sphere_and_sas_its_probe_sphere() {
    let r = 1.7f32;
    let p = MolecularSurfaceParams {
        resolution: 0.1,
        ..Default::default()
    };
    let c = [[0.3, -1.2, 4.0]];
    let (v, ids) = ses_field(&c, &[r], &p);
    let ses = marching_cubes(&v, p.probe_radius, Some(&ids));
    assert_closed(&ses, "lone SES");
    let (a0, v0) = (
        4.0 * PI * (r as f64).powi(2),
        4.0 / 3.0 * PI * (r as f64).powi(3),
    );
    assert!(rel(ses.area(), a0) < 0.02, "area {} vs {a0}", ses.area());
    assert!(rel(ses.enclosed_volume(), v0) < 0.02);
    assert!(ses.groups.as_ref().unwrap().iter().all(|&g| g == 0));
    let big = (r + p.probe_radius) as f64;
    let (v, ids) = sas_field(&c, &[r], &p);
    let sas = marching_cubes(&v, 0.0, Some(&ids));
    assert_closed(&sas, "lone SAS");
    assert!(rel(sas.area(), 4.0 * PI * big * big) < 0.02);
    assert!(rel(sas.enclosed_volume(), 4.0 / 3.0 * PI * big.powi(3)) < 0.02);
}

#[test]
fn two_atoms_ses_fills_the_crevice() {
    // Two atoms 3.6 Å apart: a 1.4 Å probe cannot enter the groove between them, so the SES
    // encloses more than their vdW spheres but stays inside their probe-enlarged hull.
    let (r, d) = (1.7f32, 3.6f32);
    let c = [[0.0, 0.0, 0.0], [d, 0.0, 0.0]];
    let p = MolecularSurfaceParams {
        resolution: 0.1,
        ..Default::default()
    };
    let (v, ids) = ses_field(&c, &[r, r], &p);
    let m = marching_cubes(&v, p.probe_radius, Some(&ids));
    assert_closed(&m, "pair SES");
    let sphere = 4.0 / 3.0 * PI * (r as f64).powi(3);
    let vol = m.enclosed_volume();
    assert!(vol > 2.0 * sphere * 1.05, "{vol} vs {}", 2.0 * sphere);
    // The waist: the x = d/2 plane is crossed at the torus' inner radius, between the vdW
    // spheres' (none: 1.7 < 1.8) and the probe-sphere's reach.
    let (rr, pr) = ((r + p.probe_radius) as f64, p.probe_radius as f64);
    let waist = ((rr * rr - (d as f64 / 2.0).powi(2)).sqrt() - pr).max(0.0);
    let near: Vec<f64> = m
        .positions
        .iter()
        .filter(|q| (q[0] - d / 2.0).abs() < 0.05)
        .map(|q| ((q[1] * q[1] + q[2] * q[2]) as f64).sqrt())
        .collect();
    assert!(!near.is_empty());
    for w in near {
        assert!((w - waist).abs() < 0.1, "waist {w} vs {waist}");
    }
    // Each vertex's group is the atom on its side.
    for (q, &g) in m.positions.iter().zip(m.groups.as_ref().unwrap()) {
        if (q[0] - d / 2.0).abs() > 0.3 {
            assert_eq!(g, (q[0] > d / 2.0) as u32, "vertex {q:?}");
        }
    }
}

/// Checks a protein's SES: closed, outward, no self-intersections, measures between the
/// Gaussian surface's and the SAS's, and groups naming a nearby atom.
fn ses_checks(s: &Structure, name: &str) -> Mesh {
    let p = MolecularSurfaceParams::default();
    let m = ses_surface(s, &p);
    assert_closed(&m, name);
    let crossings = self_intersections(&m, 1.0);
    assert!(
        crossings.is_empty(),
        "{name}: {} self-intersecting triangle pairs, first {:?}",
        crossings.len(),
        &crossings[..crossings.len().min(5)]
    );
    let (area, vol) = (m.area(), m.enclosed_volume());
    assert!(vol > 0.0, "{name}: outward orientation");
    let sas = sas_surface(s, &p);
    assert_closed(&sas, &format!("{name} SAS"));
    assert!(
        sas.enclosed_volume() > vol,
        "{name}: SAS encloses the SES ({} vs {vol})",
        sas.enclosed_volume()
    );
    // The SES encloses the atoms' vdW spheres: it is never inside the vdW surface, which a
    // slightly smaller SAS-style union bounds from below.
    let vdw_union = sas_surface(
        s,
        &MolecularSurfaceParams {
            probe_radius: 0.0,
            ..p
        },
    );
    assert!(
        vol > vdw_union.enclosed_volume(),
        "{name}: SES {vol} vs vdW union {}",
        vdw_union.enclosed_volume()
    );
    let min_area = (36.0 * PI * vol * vol).cbrt();
    assert!(
        area > min_area && area < 6.0 * min_area,
        "{name}: area {area}"
    );
    let groups = m.groups.as_ref().unwrap();
    let model = first_model_atoms(s);
    let grid = NeighbourGrid::new(&s.atoms.position[model.clone()], 4.0);
    for (q, &g) in m.positions.iter().zip(groups) {
        assert_ne!(g, NO_ATOM, "{name}: vertex {q:?} has no atom");
        let c = s.atoms.position[g as usize];
        let d = (0..3).map(|k| (q[k] - c[k]).powi(2)).sum::<f32>().sqrt();
        let reach = s.atoms.element[g as usize].vdw_radius() + 2.0 * p.probe_radius + 0.5;
        assert!(d < reach, "{name}: group {g} at {d} Å");
        // Never inside another atom's vdW sphere by more than a grid step.
        let (near, d2) = grid.k_nearest(*q, 1)[0];
        let rv = s.atoms.element[model.start + near as usize].vdw_radius();
        assert!(
            d2.sqrt() > rv - p.resolution,
            "{name}: vertex buried in atom {near}"
        );
    }
    println!(
        "{name}: {} atoms, {} triangles, SES area {area:.0} Å², volume {vol:.0} Å³; SAS area {:.0} Å²",
        s.atom_count(),
        m.triangles.len(),
        sas.area()
    );
    m
}

#[test]
fn adk_ses() {
    ses_checks(&pdbmini::load("adk_open.pdb"), "adk_open");
}

#[test]
fn small_proteins_ses() {
    for name in ["1hvr.pdb", "1orc.pdb", "pdb1ejg.pdb", "4E43.pdb"] {
        ses_checks(&shared(name), name);
    }
}

#[test]
fn more_proteins_ses() {
    for name in [
        "pdb3mht.pdb",
        "1GBT.cif",
        "4ZHL.cif",
        "nmr_neopetrosiamide.pdb",
    ] {
        ses_checks(&shared(name), name);
    }
}

#[test]
fn cif_structures_ses() {
    for name in ["1AS5.cif", "1YJP.cif", "3JQH.cif", "5i55.cif"] {
        ses_checks(&shared(name), name);
    }
}

#[test]
fn sas_area_matches_shrake_rupley() {
    // Same spheres on both sides: every atom with freesasa's radii.
    let s = pdbmini::load("adk_open.pdb");
    let opts = SasaOptions {
        points: 2000,
        include_hydrogens: true,
        include_hetero: true,
        include_water: true,
        ..Default::default()
    };
    let want = sasa_with(&s, &opts).total;
    let radii: Vec<f32> = (0..s.atom_count()).map(|i| atom_radius(&s, i)).collect();
    let area_at = |res: f32| {
        let p = MolecularSurfaceParams {
            resolution: res,
            ..Default::default()
        };
        let (v, ids) = sas_field(&s.atoms.position, &radii, &p);
        let m = marching_cubes(&v, 0.0, Some(&ids));
        assert_closed(&m, "adk SAS");
        m.area()
    };
    let (coarse, fine) = (area_at(0.5), area_at(0.25));
    // Marching cubes cuts the creases where spheres meet, losing area in proportion to the
    // spacing (measured: -4.3 % at 0.5 Å, -2.2 % at 0.25 Å, -1.6 % at 0.18 Å); extrapolating
    // the two grids to zero spacing removes that.
    let extrapolated = 2.0 * fine - coarse;
    println!(
        "adk SAS {coarse:.0} Å² at 0.5 Å, {fine:.0} Å² at 0.25 Å, extrapolated {extrapolated:.0} Å² \
         vs Shrake-Rupley {want:.0} Å²"
    );
    assert!(coarse < fine && fine < want, "converges from below");
    assert!(rel(coarse, want) < 0.05, "0.5 Å: {coarse} vs {want}");
    assert!(rel(fine, want) < 0.03, "0.25 Å: {fine} vs {want}");
    assert!(
        rel(extrapolated, want) < 0.01,
        "extrapolated {extrapolated} vs {want}"
    );
}

#[test]
fn same_field_on_any_thread_count() {
    let s = pdbmini::load("1hvr.pdb");
    let p = MolecularSurfaceParams {
        resolution: 0.6,
        ..Default::default()
    };
    let radii: Vec<f32> = s.atoms.element.iter().map(|e| e.vdw_radius()).collect();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            (
                ses_field(&s.atoms.position, &radii, &p),
                sas_field(&s.atoms.position, &radii, &p),
            )
        })
    };
    let one = run(1);
    for t in [2, 5] {
        assert!(run(t) == one, "{t} threads");
    }
}
