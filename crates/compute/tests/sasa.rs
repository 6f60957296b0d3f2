//! Shrake–Rupley SASA against freesasa and against closed-form areas.

use std::f64::consts::PI;
use std::path::Path;

use ferromol_compute::sasa::{sasa, sasa_with, SasaOptions};
use ferromol_data::{Element, NewAtom, Structure, StructureBuilder};

const STRUCTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/structures");
const SHARED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/structures"
);

fn load(path: &Path) -> Structure {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    ferromol_io::pdb::read(&bytes, path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

// freesasa 2.2.1 (PyPI), default classifier (ProtOr), Shrake–Rupley, 100 points, probe 1.4 Å:
//   s = freesasa.Structure(path)   # defaults: no HETATM, no hydrogens
//   freesasa.calc(s, freesasa.Parameters({'algorithm': freesasa.ShrakeRupley,
//                                         'n-points': 100, 'probe-radius': 1.4})).totalArea()
// 1hvr.pdb: 1500 ATOM heavy atoms. adk_open.pdb has no element column, which makes freesasa
// misread hydrogens as Hg/He, so it got the file's 1656 heavy ATOM records with the element
// written in columns 77–78 (first letter of the atom name), same coordinates.
const FREESASA_1HVR: f64 = 9675.83;
const FREESASA_ADK_OPEN: f64 = 11595.80;

/// Agreement is exact to 0.01 Å² (same spiral, same radii); 0.1 % leaves room for summation order.
fn within(ours: f64, reference: f64, tol: f64) -> bool {
    ((ours - reference) / reference).abs() <= tol
}

#[test]
fn matches_freesasa_1hvr() {
    let s = load(&Path::new(STRUCTURES).join("1hvr.pdb"));
    let r = sasa(&s, 1.4, 100);
    let counted = r.per_atom.iter().filter(|&&a| a > 0.0).count();
    println!(
        "1hvr: {:.2} Å² (freesasa {FREESASA_1HVR}), {counted} exposed atoms",
        r.total
    );
    assert!(within(r.total, FREESASA_1HVR, 0.001), "{}", r.total);
    let per_res: f64 = r.per_residue.iter().map(|&v| v as f64).sum();
    assert!((per_res - r.total).abs() < 1e-2 * r.total);
}

#[test]
fn matches_freesasa_adk_open() {
    let s = load(&Path::new(SHARED).join("adk_open.pdb"));
    let r = sasa(&s, 1.4, 100);
    println!("adk_open: {:.2} Å² (freesasa {FREESASA_ADK_OPEN})", r.total);
    assert!(within(r.total, FREESASA_ADK_OPEN, 0.001), "{}", r.total);
    // Hydrogens only add area when asked for.
    let with_h = sasa_with(
        &s,
        &SasaOptions {
            include_hydrogens: true,
            ..SasaOptions::default()
        },
    );
    assert!(with_h.total != r.total);
}

/// More freesasa 2.2.1 totals, obtained as above: DNA–protein (3mht), alternate locations
/// and microheterogeneity (1ejg), NMR models of which freesasa takes the first (neopetrosiamide).
#[test]
fn matches_freesasa_more() {
    let cases = [
        ("pdb3mht.pdb", 17154.62),
        ("1orc.pdb", 4508.29),
        ("4E43.pdb", 9729.63),
        ("pdb1ejg.pdb", 2930.98),
        ("nmr_neopetrosiamide.pdb", 2514.58),
    ];
    for (name, reference) in cases {
        let s = load(&Path::new(SHARED).join(name));
        let r = sasa(&s, 1.4, 100);
        println!("{name}: {:.2} Å² (freesasa {reference})", r.total);
        assert!(within(r.total, reference, 0.001), "{name}: {}", r.total);
    }
    // Every model on its own: 24 NMR models, each about as exposed as the first.
    let s = load(&Path::new(SHARED).join("nmr_neopetrosiamide.pdb"));
    let all = sasa_with(
        &s,
        &SasaOptions {
            all_models: true,
            ..SasaOptions::default()
        },
    );
    assert_eq!(s.model_count(), 24);
    let per_model = all.total / 24.0;
    assert!(within(per_model, 2514.58, 0.2), "{per_model}");
}

fn atoms(points: &[([f32; 3], &str)]) -> Structure {
    let mut b = StructureBuilder::with_capacity(points.len());
    b.begin_chain("A", "A", "", None);
    for (i, (p, name)) in points.iter().enumerate() {
        b.begin_residue("LIG", i as i32 + 1, ' ', false);
        b.add_atom(NewAtom {
            position: *p,
            element: Element::from_symbol(&name[..1]).unwrap_or_default(),
            name,
            alt_loc: ' ',
            occupancy: 1.0,
            b_factor: 0.0,
            formal_charge: 0,
            serial: i as i64 + 1,
        });
    }
    b.finish()
}

#[test]
fn isolated_atom_is_a_full_sphere() {
    let s = atoms(&[([0.0, 0.0, 0.0], "C")]);
    let r = sasa(&s, 1.4, 100);
    let expected = 4.0 * PI * (1.70f64 + 1.4).powi(2);
    assert!(
        (r.total - expected).abs() < 1e-3 * expected,
        "{} vs {expected}",
        r.total
    );
}

#[test]
fn two_overlapping_spheres_lose_their_caps() {
    // Spheres of radius R = r + p at distance d: each loses a cap of area 2πR·(R − d/2).
    let d = 3.0f64;
    let s = atoms(&[([0.0, 0.0, 0.0], "C"), ([d as f32, 0.0, 0.0], "C")]);
    let r = sasa(&s, 1.4, 2000);
    let big_r = 1.70f64 + 1.4;
    let expected = 2.0 * (4.0 * PI * big_r * big_r - 2.0 * PI * big_r * (big_r - d / 2.0));
    assert!(
        (r.total - expected).abs() < 0.01 * expected,
        "{} vs {expected}",
        r.total
    );
}

#[test]
fn degenerate_inputs_do_not_panic() {
    assert_eq!(sasa(&Structure::default(), 1.4, 100).total, 0.0);
    let s = atoms(&[([0.0, 0.0, 0.0], "C"), ([f32::NAN, 0.0, 0.0], "O")]);
    assert!(sasa(&s, 1.4, 0).total == 0.0);
    assert!(sasa(&s, f32::NAN, 10).total.is_finite());
}
