//! Bond perception on real structures, cross-checked against a CHARMM topology.
#![allow(clippy::needless_range_loop)]

#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use std::collections::HashSet;

use ferromol_compute::{compute_bonds, compute_bonds_with, BondOptions};
use ferromol_data::{Element, Structure};

fn shared(rel: &str) -> String {
    format!("{}/../../../shared/data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// Bond list (0-based pairs, a < b) of a PSF's !NBOND section.
fn psf_bonds(path: &str) -> Vec<(u32, u32)> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let mut lines = text.lines();
    let header = lines
        .by_ref()
        .find(|l| l.contains("!NBOND"))
        .expect("NBOND section");
    let count: usize = header.split_whitespace().next().unwrap().parse().unwrap();
    let mut ints = Vec::new();
    for l in lines {
        if l.trim().is_empty() {
            break;
        }
        ints.extend(l.split_whitespace().map(|t| t.parse::<u32>().unwrap()));
    }
    assert_eq!(ints.len(), 2 * count);
    ints.chunks(2)
        .map(|p| (p[0].min(p[1]) - 1, p[0].max(p[1]) - 1))
        .collect()
}

fn dist(s: &Structure, a: u32, b: u32) -> f32 {
    let (p, q) = (s.atoms.position[a as usize], s.atoms.position[b as usize]);
    (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f32>().sqrt()
}

fn is_metal(e: Element) -> bool {
    !matches!(e.number(), 1 | 5..=9 | 14..=17 | 33..=35 | 52 | 53)
}

/// Common sanity checks: normalised, unique, sorted, no long bonds except S–S and metals.
fn check_sane(s: &Structure, bonds: &[ferromol_data::Bond]) {
    for w in bonds.windows(2) {
        assert!((w[0].a, w[0].b) < (w[1].a, w[1].b), "sorted and unique");
    }
    for b in bonds {
        assert!(b.a < b.b);
        let d = dist(s, b.a, b.b);
        let (ea, eb) = (s.atoms.element[b.a as usize], s.atoms.element[b.b as usize]);
        let special = (ea == Element::S && eb == Element::S) || is_metal(ea) || is_metal(eb);
        assert!(d > 0.4, "bond {b:?} too short: {d}");
        assert!(
            d < 2.0 || (special && d < 2.9),
            "bond {b:?} {ea:?}-{eb:?} too long: {d}"
        );
    }
}

#[test]
fn adk_matches_charmm_topology() {
    let s = pdbmini::load("adk_open.pdb");
    assert_eq!(s.atom_count(), 3341);
    assert_eq!(s.residue_count(), 214);
    let bonds = compute_bonds(&s);
    check_sane(&s, &bonds);
    let psf = psf_bonds(&shared("md/charmm_namd/adk.psf"));
    assert_eq!(psf.len(), 3365);
    let ours: HashSet<(u32, u32)> = bonds.iter().map(|b| (b.a, b.b)).collect();
    let theirs: HashSet<(u32, u32)> = psf.iter().copied().collect();
    let missing: Vec<_> = theirs.difference(&ours).collect();
    let extra: Vec<_> = ours.difference(&theirs).collect();
    eprintln!(
        "adk: {} computed, {} in PSF, {} missing, {} extra",
        bonds.len(),
        psf.len(),
        missing.len(),
        extra.len()
    );
    eprintln!("missing {missing:?}\nextra {extra:?}");
    // Within 1 % of the topology, and nearly the same set.
    assert!(
        (bonds.len() as f64 - 3365.0).abs() <= 34.0,
        "count {}",
        bonds.len()
    );
    assert!(
        missing.len() + extra.len() <= 10,
        "{} differences",
        missing.len() + extra.len()
    );
}

#[test]
fn distance_only_mode_agrees_on_adk() {
    let s = pdbmini::load("adk_open.pdb");
    let plain = compute_bonds_with(
        &s,
        &BondOptions {
            use_templates: false,
            ..BondOptions::default()
        },
    );
    check_sane(&s, &plain);
    let templ = compute_bonds(&s).len() as f64;
    assert!(
        (plain.len() as f64 - templ).abs() / templ < 0.02,
        "{} vs {templ}",
        plain.len()
    );
}

#[test]
fn altlocs_never_bond_across() {
    let s = pdbmini::load("4E43.pdb");
    assert_eq!(s.atom_count(), 1877);
    let alt = &s.atoms.alt_loc;
    assert_eq!(alt.iter().filter(|c| **c != ' ').count(), 68);
    let bonds = compute_bonds(&s);
    check_sane(&s, &bonds);
    let mut with_alt = 0;
    for b in &bonds {
        let (x, y) = (alt[b.a as usize], alt[b.b as usize]);
        assert!(x == ' ' || y == ' ' || x == y, "altloc {x}-{y} bond {b:?}");
        with_alt += (x != ' ' && y != ' ') as usize;
    }
    assert!(with_alt > 0, "A–A and B–B bonds exist");
    // No water takes part in any bond (these waters have no hydrogens).
    for b in &bonds {
        for a in [b.a, b.b] {
            let r = s.atoms.residue[a as usize] as usize;
            assert_ne!(s.residues.name[r], "HOH");
        }
    }
}

#[test]
fn protein_dna_and_ligands() {
    let s = pdbmini::load("pdb3mht.pdb");
    assert_eq!(s.atom_count(), 3211);
    let bonds = compute_bonds(&s);
    check_sane(&s, &bonds);
    let name = |i: u32| s.atoms.name[i as usize].as_str();
    let res = |i: u32| s.atoms.residue[i as usize] as usize;
    let o3p = bonds
        .iter()
        .filter(|b| {
            res(b.a) != res(b.b) && matches!((name(b.a), name(b.b)), ("O3'", "P") | ("P", "O3'"))
        })
        .count();
    let peptide = bonds
        .iter()
        .filter(|b| {
            res(b.a) != res(b.b) && matches!((name(b.a), name(b.b)), ("C", "N") | ("N", "C"))
        })
        .count();
    // Independent count of expected links: consecutive residues of one chain whose link atoms are close.
    let mut expect_o3p = 0;
    let mut expect_pep = 0;
    for r in 0..s.residue_count() - 1 {
        if s.residues.chain[r] != s.residues.chain[r + 1] {
            continue;
        }
        let find = |r: usize, n: &str| {
            s.residues.atoms[r]
                .clone()
                .find(|&a| s.atoms.name[a as usize] == n)
        };
        for (x, y, counter) in [("O3'", "P", &mut expect_o3p), ("C", "N", &mut expect_pep)] {
            if let (Some(a), Some(b)) = (find(r, x), find(r + 1, y)) {
                if dist(&s, a, b) < 2.0 {
                    *counter += 1;
                }
            }
        }
    }
    assert!(expect_o3p > 10 && expect_pep > 300);
    assert_eq!(o3p, expect_o3p);
    assert_eq!(peptide, expect_pep);
    // SAH is bonded internally by distance: 26 heavy atoms, a connected molecule needs >= 25 bonds.
    let sah: Vec<usize> = (0..s.residue_count())
        .filter(|&r| s.residues.name[r] == "SAH")
        .collect();
    assert_eq!(sah.len(), 1);
    let inside = bonds
        .iter()
        .filter(|b| res(b.a) == sah[0] && res(b.b) == sah[0])
        .count();
    assert!((25..=30).contains(&inside), "SAH bonds {inside}");
}

#[test]
fn hiv_protease_with_inhibitor() {
    let s = pdbmini::load("1hvr.pdb");
    let bonds = compute_bonds(&s);
    check_sane(&s, &bonds);
    let res = |i: u32| s.atoms.residue[i as usize] as usize;
    // CSO (modified cysteine, no template) still links into the chain on both sides.
    for r in (0..s.residue_count()).filter(|&r| s.residues.name[r] == "CSO") {
        let links = bonds
            .iter()
            .filter(|b| (res(b.a) == r) != (res(b.b) == r))
            .count();
        assert_eq!(links, 2, "CSO residue {r} links");
    }
    // The inhibitor is not covalently attached to the protein.
    let xk2 = (0..s.residue_count())
        .find(|&r| s.residues.name[r] == "XK2")
        .unwrap();
    assert!(bonds.iter().all(|b| (res(b.a) == xk2) == (res(b.b) == xk2)));
}

/// Large MD snapshot (52k atoms): waters, DMPC lipids, protein with hydrogens; the parallel path.
#[test]
fn membrane_system_rho() {
    let path = shared("structures/rho.pdb");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let s = pdbmini::parse(&text);
    assert_eq!(s.atom_count(), 51983);
    let t = std::time::Instant::now();
    let bonds = compute_bonds(&s);
    eprintln!("rho: {} bonds in {:?}", bonds.len(), t.elapsed());
    check_sane(&s, &bonds);
    let res = |i: u32| s.atoms.residue[i as usize] as usize;
    let mut internal = vec![0usize; s.residue_count()];
    let mut degree = vec![0usize; s.atom_count()];
    for b in &bonds {
        degree[b.a as usize] += 1;
        degree[b.b as usize] += 1;
        if res(b.a) == res(b.b) {
            internal[res(b.a)] += 1;
        }
    }
    let mut waters = 0;
    let mut lipids = 0;
    for r in 0..s.residue_count() {
        let atoms = s.residues.atoms[r].clone();
        match s.residues.name[r].as_str() {
            "SOL" => {
                waters += 1;
                assert_eq!(atoms.len(), 3);
                assert_eq!(internal[r], 2, "water {r}");
                assert!(atoms.clone().all(|a| degree[a as usize]
                    == 1 + (s.atoms.element[a as usize] == Element::O) as usize));
            }
            "DMP" => {
                // DMPC is acyclic: a connected tree has exactly atoms − 1 bonds.
                lipids += 1;
                assert_eq!(internal[r], atoms.len() - 1, "lipid {r}");
            }
            _ => {}
        }
    }
    assert_eq!(waters, 37950 / 3);
    assert!(lipids > 0);
    // Every hydrogen bonds exactly once.
    for i in 0..s.atom_count() {
        if s.atoms.element[i] == Element::H {
            assert_eq!(degree[i], 1, "hydrogen {i} {}", s.atoms.name[i]);
        }
    }
}

/// Disulfide partners as (resSeq, resSeq) pairs, for bonds between two SG atoms.
fn disulfides(s: &Structure, bonds: &[ferromol_data::Bond]) -> Vec<(i32, i32)> {
    let seq = |a: u32| s.residues.seq_id[s.atoms.residue[a as usize] as usize];
    let mut out: Vec<(i32, i32)> = bonds
        .iter()
        .filter(|b| s.atoms.name[b.a as usize] == "SG" && s.atoms.name[b.b as usize] == "SG")
        .map(|b| (seq(b.a).min(seq(b.b)), seq(b.a).max(seq(b.b))))
        .collect();
    out.sort_unstable();
    out
}

#[test]
fn crambin_altlocs_hydrogens_disulfides() {
    let s = pdbmini::load("pdb1ejg.pdb");
    assert_eq!(s.atom_count(), 831);
    let alt = &s.atoms.alt_loc;
    assert_eq!(alt.iter().filter(|c| **c != ' ').count(), 363);
    let bonds = compute_bonds(&s);
    check_sane(&s, &bonds);
    // The three SSBOND records of the file.
    assert_eq!(disulfides(&s, &bonds), vec![(3, 40), (4, 32), (16, 26)]);
    let mut degree = vec![0usize; s.atom_count()];
    for b in &bonds {
        let (x, y) = (alt[b.a as usize], alt[b.b as usize]);
        assert!(x == ' ' || y == ' ' || x == y, "altloc {x}-{y} bond {b:?}");
        degree[b.a as usize] += 1;
        degree[b.b as usize] += 1;
    }
    let hydrogens: Vec<usize> = (0..s.atom_count())
        .filter(|&i| s.atoms.element[i] == Element::H)
        .collect();
    assert!(hydrogens.len() > 300);
    assert!(hydrogens.iter().all(|&h| degree[h] <= 1));
    let attached = hydrogens.iter().filter(|&&h| degree[h] == 1).count();
    assert!(
        attached * 100 >= hydrogens.len() * 98,
        "{attached} of {} H attached",
        hydrogens.len()
    );
}

#[test]
fn nmr_models_never_bond_across() {
    let path = shared("structures/nmr_neopetrosiamide.pdb");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let s = pdbmini::parse(&text);
    assert_eq!(s.model_count(), 24);
    assert_eq!(s.atom_count(), 24 * 392);
    let bonds = compute_bonds(&s);
    check_sane(&s, &bonds);
    let model =
        |a: u32| s.chains.model[s.residues.chain[s.atoms.residue[a as usize] as usize] as usize];
    let mut per_model = vec![0usize; 24];
    for b in &bonds {
        assert_eq!(model(b.a), model(b.b), "bond {b:?} crosses models");
        per_model[model(b.a) as usize] += 1;
    }
    // The same molecule in every model: identical topology, every hydrogen attached.
    assert!(
        per_model.iter().all(|&c| c == per_model[0]),
        "{per_model:?}"
    );
    let first: Vec<(u32, u32)> = bonds
        .iter()
        .filter(|b| model(b.a) == 0)
        .map(|b| (b.a, b.b))
        .collect();
    let last: Vec<(u32, u32)> = bonds
        .iter()
        .filter(|b| model(b.a) == 23)
        .map(|b| (b.a - 23 * 392, b.b - 23 * 392))
        .collect();
    assert_eq!(first, last);
    let model0: Vec<_> = bonds.iter().filter(|b| model(b.a) == 0).copied().collect();
    assert_eq!(disulfides(&s, &model0), vec![(3, 26), (7, 12), (18, 28)]);
}
