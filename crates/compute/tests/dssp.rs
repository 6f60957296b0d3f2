//! DSSP against the three-state references of MDAnalysis's test set (`shared/data/dssp`, made by
//! MDAnalysis's pydssp port) and against mkdssp 4.2.2's eight-state strings of the same files.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ferromol_compute::dssp::{dssp_codes, dssp_codes_with, three_state, DsspOptions, Flavour};
use ferromol_data::{SecondaryStructure, Structure};

const LOCAL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/dssp");
const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/dssp");

fn load(path: &Path) -> Structure {
    let raw = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let bytes = ferromol_io::compress::decompress(raw, path).expect("decompress");
    ferromol_io::pdb::read(&bytes, path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The `.pdb.gz` files of a folder, sorted; fails when the folder is missing.
fn inputs(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("test data folder {dir} missing: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".pdb.gz"))
        .collect();
    v.sort();
    v
}

/// The reference three-state string beside `NAME.pdb.gz`, if there is one.
fn reference(pdb: &Path) -> Option<String> {
    let name = pdb.to_string_lossy().trim_end_matches(".gz").to_string() + ".dssp";
    let text = std::fs::read_to_string(name).ok()?;
    text.split_whitespace().next().map(str::to_string)
}

/// (agreeing residues, compared residues) of our three-state string against the reference.
fn agreement(ours: &str, reference: &str) -> (usize, usize) {
    let a: Vec<char> = ours.chars().map(three_state).collect();
    let b: Vec<char> = reference.chars().collect();
    let same = a.iter().zip(&b).filter(|(x, y)| x == y).count();
    (same, a.len().max(b.len()))
}

const PYDSSP: DsspOptions = DsspOptions {
    pi_priority: true,
    flavour: Flavour::Pydssp,
};

fn check_folder(dir: &str, min_files: usize, opts: DsspOptions) -> (usize, usize) {
    let files = inputs(dir);
    assert!(
        files.len() >= min_files,
        "{dir}: only {} inputs",
        files.len()
    );
    let (mut same, mut total) = (0, 0);
    let mut worst = (2.0f64, String::new());
    for f in &files {
        let s = load(f);
        let codes = dssp_codes_with(&s, opts);
        let Some(r) = reference(f) else {
            println!(
                "{}: no reference, {} residues assigned",
                f.display(),
                codes.len()
            );
            continue;
        };
        let (a, n) = agreement(&codes, &r);
        let frac = a as f64 / n.max(1) as f64;
        println!(
            "{:<16} {:>4}/{:<4} {:.4}",
            f.file_name().unwrap().to_string_lossy(),
            a,
            n,
            frac
        );
        if frac < worst.0 {
            worst = (frac, f.display().to_string());
        }
        same += a;
        total += n;
    }
    println!(
        "overall {same}/{total} = {:.4}; worst {:.4} ({})",
        same as f64 / total.max(1) as f64,
        worst.0,
        worst.1
    );
    (same, total)
}

#[test]
fn pydssp_flavour_matches_references_local() {
    let (same, total) = check_folder(LOCAL, 4, PYDSSP);
    assert!(total > 0);
    assert!(same as f64 >= 0.98 * total as f64, "{same}/{total}");
}

#[test]
fn pydssp_flavour_matches_references_shared() {
    let (same, total) = check_folder(SHARED, 30, PYDSSP);
    assert!(same as f64 >= 0.98 * total as f64, "{same}/{total}");
}

/// mkdssp's own rules reduce to these references on only ~97 % of residues (mkdssp keeps two
/// H-bonds per donor, fills β-bulges, tests chain breaks and places H differently).
#[test]
fn mkdssp_flavour_three_state_against_references() {
    let (same, total) = check_folder(SHARED, 30, DsspOptions::default());
    assert!(same as f64 >= 0.95 * total as f64, "{same}/{total}");
}

/// mkdssp 4.2.2's eight-state strings (see the header of the file for how they were made).
fn mkdssp_strings() -> HashMap<String, String> {
    let path = Path::new(LOCAL).join("mkdssp-4.2.2.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            Some((it.next()?.to_string(), it.next()?.to_string()))
        })
        .map(|(s, n)| (n, s))
        .collect()
}

#[test]
fn eight_states_match_mkdssp() {
    let refs = mkdssp_strings();
    assert!(refs.len() >= 30);
    let (mut same, mut total) = (0, 0);
    for f in inputs(SHARED) {
        let name = f
            .file_name()
            .unwrap()
            .to_string_lossy()
            .replace(".pdb.gz", "");
        let r = refs
            .get(&name)
            .unwrap_or_else(|| panic!("no mkdssp string for {name}"));
        let ours = dssp_codes(&load(&f));
        let a = ours.chars().zip(r.chars()).filter(|(x, y)| x == y).count();
        let n = ours.len().max(r.len());
        println!("{name:<16} {a:>4}/{n:<4}");
        same += a;
        total += n;
    }
    println!("eight-state agreement with mkdssp 4.2.2: {same}/{total}");
    assert!(same as f64 >= 0.99 * total as f64, "{same}/{total}");
}

#[test]
fn assign_secondary_fills_only_when_empty() {
    let path = Path::new(LOCAL).join("2xdgA.pdb.gz");
    let mut s = load(&path);
    s.residues
        .secondary
        .iter_mut()
        .for_each(|c| *c = SecondaryStructure::Coil);
    ferromol_compute::assign_secondary(&mut s, false);
    let assigned = s.residues.secondary.clone();
    assert!(assigned.contains(&SecondaryStructure::Helix));
    // A file's own assignment stays unless asked to recompute.
    s.residues
        .secondary
        .iter_mut()
        .for_each(|c| *c = SecondaryStructure::Strand);
    ferromol_compute::assign_secondary(&mut s, false);
    assert!(s
        .residues
        .secondary
        .iter()
        .all(|&c| c == SecondaryStructure::Strand));
    ferromol_compute::assign_secondary(&mut s, true);
    assert_eq!(s.residues.secondary, assigned);
}

#[test]
fn awkward_inputs_do_not_panic() {
    let s = load(&Path::new(LOCAL).join("1mr1D_failing.pdb.gz"));
    let codes = dssp_codes(&s);
    assert!(!codes.is_empty());
    assert_eq!(ferromol_compute::dssp(&s).len(), s.residue_count());
    // Empty structure, and one whose atoms are scrambled, missing or NaN.
    assert!(dssp_codes(&Structure::default()).is_empty());
    let mut t = load(&Path::new(LOCAL).join("2xcjA.pdb.gz"));
    let n = t.atom_count();
    for i in (0..n).step_by(7) {
        t.atoms.position[i] = [f32::NAN; 3];
    }
    for i in (3..n).step_by(11) {
        t.atoms.position[i] = t.atoms.position[i - 3];
    }
    for i in (5..n).step_by(13) {
        t.atoms.name[i] = "X".into();
    }
    let _ = dssp_codes(&t);
}

/// mkdssp 4.2.2 strings of further files (multi-chain dimer 1hvr, DNA–protein 3mht, NMR).
#[test]
fn eight_states_match_mkdssp_on_structures() {
    let path = Path::new(LOCAL).join("mkdssp-4.2.2-structures.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/structures"
    );
    let mut checked = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let (reference, name) = line.split_once(' ').expect("STRING NAME");
        let path = Path::new(dir).join(name);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let s = ferromol_io::pdb::read(&bytes, &path).expect("read");
        let ours = dssp_codes(&s);
        // mkdssp reads only the first model; ours has one string per model, in order.
        assert_eq!(
            &ours[..reference.len().min(ours.len())],
            reference,
            "{name}"
        );
        if s.model_count() > 1 {
            assert_eq!(ours.len(), reference.len() * s.model_count(), "{name}");
        }
        checked += 1;
    }
    assert_eq!(checked, 5);
}

/// Chain breaks: 2xdgA without residues 65 and 80, against mkdssp 4.2.2 on the same file
/// (made with the `grep`/`awk` filter below plus HEADER/CRYST1 lines).
#[test]
fn chain_breaks_match_mkdssp() {
    let path = Path::new(LOCAL).join("2xdgA.pdb.gz");
    let raw = std::fs::read(&path).expect("read");
    let bytes = ferromol_io::compress::decompress(raw, &path).expect("gunzip");
    let text = String::from_utf8(bytes).expect("utf8");
    let kept: String = text
        .lines()
        .filter(|l| {
            let atom = l.starts_with("ATOM") || l.starts_with("HETATM");
            let seq = l.get(22..26).and_then(|v| v.trim().parse::<i32>().ok());
            !(atom && matches!(seq, Some(65) | Some(80)))
        })
        .flat_map(|l| [l, "\n"])
        .collect();
    let s = ferromol_io::pdb::read(kept.as_bytes(), &path).expect("parse");
    let want =
        "-HHHHHHHHHHHHTTS-SS-SSB-----SS----B-TTEEEEE----GGGT-SS---EEEEEETTEE---BS-HHHHS---GGGGT-";
    assert_eq!(dssp_codes(&s), want);
}
