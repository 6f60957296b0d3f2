//! Selection language on real structures, every count cross-checked by direct inspection.

mod common;

use common::pdbmini;
use ferromol_data::select::{select, SelectError, Selection};
use ferromol_data::Structure;

fn count(s: &Structure, text: &str) -> usize {
    Selection::parse(text)
        .unwrap_or_else(|e| panic!("{text}: {e}"))
        .count(s)
}

/// Independent count of atoms satisfying a predicate over (atom index, residue index).
fn brute(s: &Structure, f: impl Fn(usize, usize) -> bool) -> usize {
    (0..s.atom_count())
        .filter(|&i| f(i, s.atoms.residue[i] as usize))
        .count()
}

const AMINO: &[&str] = &[
    "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HIS", "ILE", "LEU", "LYS", "MET",
    "PHE", "PRO", "SER", "THR", "TRP", "TYR", "VAL", "CSO", "HSD", "HSE", "HSP",
];

fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum()
}

#[test]
fn hiv_protease_1hvr() {
    let s = pdbmini::load("1hvr.pdb");
    assert_eq!(s.atom_count(), 1890);
    let resname = |r: usize| s.residues.name[r].as_str();
    let name = |i: usize| s.atoms.name[i].as_str();
    let protein = brute(&s, |_, r| AMINO.contains(&resname(r)));
    assert_eq!(count(&s, "protein"), protein);
    assert_eq!(protein, 1890 - 46);
    assert_eq!(count(&s, "not protein"), 46);
    assert_eq!(count(&s, "water"), 0);
    assert_eq!(count(&s, "all"), 1890);
    assert_eq!(count(&s, "none"), 0);
    assert_eq!(count(&s, "name CA"), 198);
    assert_eq!(count(&s, "protein and name CA"), 198);
    let backbone = brute(&s, |i, r| {
        AMINO.contains(&resname(r)) && ["N", "CA", "C", "O", "OXT"].contains(&name(i))
    });
    assert_eq!(count(&s, "backbone"), backbone);
    assert_eq!(
        count(&s, "sidechain"),
        brute(&s, |i, r| {
            AMINO.contains(&resname(r))
                && !["N", "CA", "C", "O", "OXT", "H", "H1", "H2", "H3", "HA"].contains(&name(i))
        })
    );
    let hetero = brute(&s, |_, r| s.residues.hetero[r]);
    assert_eq!(hetero, 18 + 46);
    assert_eq!(count(&s, "hetero"), hetero);
    // Residue ranges in every spelling: 11 residues in each of the two chains.
    for text in [
        "resid 10:20 and name CA",
        "resid 10-20 and name CA",
        "resid 10 to 20 and name CA",
        "name CA and resnum 10:15 16 17-18 19 to 20",
    ] {
        assert_eq!(count(&s, text), 22, "{text}");
    }
    assert_eq!(count(&s, "resid 10:20 and name CA and chain B"), 11);
    assert_eq!(count(&s, "chain A"), 968);
    assert_eq!(count(&s, "chain A B"), 1890);
    assert_eq!(count(&s, "index 0:9"), 10);
    assert_eq!(count(&s, "index 0 5 1889 1890"), 3);
    assert_eq!(
        count(&s, "serial 1 2"),
        brute(&s, |i, _| [1, 2].contains(&s.atoms.serial[i]))
    );
    assert_eq!(count(&s, "model 1"), 1890);
    assert_eq!(count(&s, "model 2"), 0);
    assert_eq!(
        count(&s, "name C*"),
        brute(&s, |i, _| name(i).starts_with('C'))
    );
    assert_eq!(
        count(&s, "name ?A"),
        brute(&s, |i, _| name(i).len() == 2 && name(i).ends_with('A'))
    );
    assert_eq!(
        count(&s, "name CA CB"),
        brute(&s, |i, _| ["CA", "CB"].contains(&name(i)))
    );
    assert_eq!(
        count(&s, "element N O"),
        brute(&s, |i, _| [7, 8].contains(&s.atoms.element[i].number()))
    );
    assert_eq!(count(&s, "element n"), count(&s, "element N"));
    let hydrogens = brute(&s, |i, _| s.atoms.element[i].number() == 1);
    assert_eq!(hydrogens, 330);
    assert_eq!(count(&s, "hydrogen"), hydrogens);
    assert_eq!(count(&s, "element H"), hydrogens);
    let beta = brute(&s, |i, _| s.atoms.b_factor[i] > 30.0);
    assert!(beta > 0 && beta < 1890);
    assert_eq!(count(&s, "beta > 30"), beta);
    assert_eq!(count(&s, "prop beta > 30"), beta);
    assert_eq!(count(&s, "beta <= 30"), 1890 - beta);
    assert_eq!(
        count(&s, "bfactor 20:30"),
        brute(&s, |i, _| (20.0..=30.0).contains(&s.atoms.b_factor[i]))
    );
    assert_eq!(
        count(&s, "x < 0 and y >= 10 or z == 5"),
        brute(&s, |i, _| {
            let p = s.atoms.position[i];
            (p[0] < 0.0 && p[1] >= 10.0) || p[2] == 5.0
        })
    );
    assert_eq!(
        count(&s, "occupancy < 1"),
        brute(&s, |i, _| s.atoms.occupancy[i] < 1.0)
    );

    // Spatial: brute-force distances.
    let ligand: Vec<usize> = (0..1890)
        .filter(|&i| resname(s.atoms.residue[i] as usize) == "XK2")
        .collect();
    assert_eq!(ligand.len(), 46);
    let near = |i: usize, d: f32| {
        ligand
            .iter()
            .any(|&j| dist2(s.atoms.position[i], s.atoms.position[j]) <= d * d)
    };
    let within5 = brute(&s, |i, _| near(i, 5.0));
    assert_eq!(count(&s, "within 5 of resname XK2"), within5);
    assert!(within5 > 46 + 50);
    assert_eq!(count(&s, "exwithin 5 of resname XK2"), within5 - 46);
    assert_eq!(count(&s, "around 5 resname XK2"), within5 - 46);
    assert_eq!(
        count(&s, "protein and within 5 of resname XK2"),
        within5 - 46
    );
    // Whole residues that touch the ligand.
    let mut touching = vec![false; s.residue_count()];
    for i in 0..1890 {
        if near(i, 4.0) {
            touching[s.atoms.residue[i] as usize] = true;
        }
    }
    let byres = brute(&s, |_, r| touching[r]);
    assert_eq!(count(&s, "same residue as within 4 of resname XK2"), byres);
    assert_eq!(count(&s, "byres within 4 of resname XK2"), byres);
    // `byres` extends to the right: the `and` belongs to its operand.
    assert_eq!(
        count(&s, "byres (within 4 of resname XK2) and name CA"),
        count(&s, "byres ((within 4 of resname XK2) and name CA)")
    );
    assert_eq!(
        count(&s, "name CA and byres (within 4 of resname XK2)"),
        brute(&s, |i, r| touching[r] && name(i) == "CA")
    );
    // The ligand's HETATM records after chain B open a second chain record with id A.
    assert_eq!(s.chain_count(), 3);
    assert_eq!(
        count(&s, "same chain as resid 1 and chain A"),
        brute(&s, |_, r| s.residues.chain[r] == 0)
    );
    assert_eq!(count(&s, "same chain as resid 1 and chain A"), 968 - 46);
    assert_eq!(
        count(&s, "bychain (resname XK2)"),
        brute(&s, |_, r| s.residues.chain[r]
            == s.residues.chain[s.atoms.residue[ligand[0]] as usize])
    );
    // Precedence: not binds tighter than and, and tighter than or.
    assert_eq!(count(&s, "not protein and name C1"), 1);
    assert_eq!(
        count(&s, "name CA or name CB and chain A"),
        198 + brute(&s, |i, r| name(i) == "CB" && s.residues.chain[r] == 0)
    );
    assert_eq!(
        count(&s, "(name CA or name CB) and chain A"),
        99 + brute(&s, |i, r| name(i) == "CB" && s.residues.chain[r] == 0)
    );
    assert_eq!(select(&s, "resname XK2").unwrap().len(), 1890);
    assert_eq!(Selection::parse("name CA").unwrap().indices(&s).len(), 198);
}

#[test]
fn altlocs_and_waters_4e43() {
    let s = pdbmini::load("4E43.pdb");
    assert_eq!(s.atom_count(), 1877);
    assert_eq!(count(&s, "altloc A"), 34);
    assert_eq!(count(&s, "altloc B"), 34);
    assert_eq!(count(&s, "altloc A B"), 68);
    assert_eq!(count(&s, "altloc \"\""), 1877 - 68);
    let water_res = (0..s.residue_count())
        .filter(|&r| s.residues.name[r] == "HOH")
        .count();
    assert_eq!(water_res, 188);
    assert_eq!(
        count(&s, "water"),
        brute(&s, |_, r| s.residues.name[r] == "HOH")
    );
    assert_eq!(count(&s, "resname GOL DMS BME ACT"), 60 + 16 + 4 + 4);
    assert_eq!(count(&s, "hetero and not water"), 84);
    assert_eq!(
        count(&s, "resname G*"),
        brute(&s, |_, r| s.residues.name[r].starts_with('G'))
    );
    // Waters near the protein: same model, brute force.
    let protein: Vec<usize> = (0..1877)
        .filter(|&i| AMINO.contains(&s.residues.name[s.atoms.residue[i] as usize].as_str()))
        .collect();
    let expect = brute(&s, |i, r| {
        s.residues.name[r] == "HOH"
            && protein
                .iter()
                .any(|&j| dist2(s.atoms.position[i], s.atoms.position[j]) <= 3.5 * 3.5)
    });
    assert_eq!(count(&s, "water and within 3.5 of protein"), expect);
}

#[test]
fn protein_dna_3mht() {
    let s = pdbmini::load("pdb3mht.pdb");
    assert_eq!(s.atom_count(), 3211);
    let nuc = ["DA", "DC", "DG", "DT"];
    let nucleic = brute(&s, |_, r| nuc.contains(&s.residues.name[r].as_str()));
    assert_eq!(count(&s, "nucleic"), nucleic);
    assert!(nucleic > 400);
    assert_eq!(count(&s, "protein and nucleic"), 0);
    assert_eq!(
        count(&s, "protein or nucleic or water or resname SAH"),
        3211
    );
    let phosphates = brute(&s, |i, r| {
        nuc.contains(&s.residues.name[r].as_str()) && s.atoms.name[i] == "P"
    });
    assert_eq!(count(&s, "nucleic and name P"), phosphates);
    assert_eq!(
        count(&s, "name O3' C3'"),
        brute(&s, |i, _| ["O3'", "C3'"]
            .contains(&s.atoms.name[i].as_str()))
    );
    assert_eq!(
        count(&s, "name *'"),
        brute(&s, |i, _| s.atoms.name[i].ends_with('\''))
    );
    let nucleic_backbone = brute(&s, |i, r| {
        nuc.contains(&s.residues.name[r].as_str())
            && ["P", "OP1", "OP2", "OP3", "O5'", "C5'", "C4'", "C3'", "O3'"]
                .contains(&s.atoms.name[i].as_str())
    });
    assert_eq!(count(&s, "nucleic and backbone"), nucleic_backbone);
    let residues_with_p = (0..s.residue_count())
        .filter(|&r| {
            s.residues.atoms[r]
                .clone()
                .any(|a| s.atoms.name[a as usize] == "P")
        })
        .map(|r| s.residues.atoms[r].len())
        .sum::<usize>();
    assert_eq!(count(&s, "byres name P"), residues_with_p);
}

#[test]
fn charmm_adk_segments_and_hydrogens() {
    let s = pdbmini::load("adk_open.pdb");
    assert_eq!(s.atom_count(), 3341);
    assert_eq!(count(&s, "segid 4AKE"), 3341);
    assert_eq!(count(&s, "segid 4A*"), 3341);
    assert_eq!(count(&s, "same segid as index 0"), 3341);
    let h = brute(&s, |i, _| s.atoms.name[i].starts_with('H'));
    assert_eq!(count(&s, "hydrogen"), h);
    assert_eq!(count(&s, "protein and not hydrogen"), 3341 - h);
    assert_eq!(count(&s, "name CA"), 214);
    assert_eq!(count(&s, "backbone"), 214 * 4 + 1); // N CA C O per residue, OT2 at the C terminus (OT1 for O is absent)
    assert_eq!(
        count(&s, "resname HSD HSE HSP and name CA"),
        brute(&s, |i, r| s.atoms.name[i] == "CA"
            && s.residues.name[r].starts_with("HS"))
    );
}

fn err(text: &str) -> SelectError {
    match Selection::parse(text) {
        Ok(_) => panic!("`{text}` should not parse"),
        Err(e) => e,
    }
}

#[test]
fn syntax_errors_point_at_the_token() {
    let e = err("name");
    assert_eq!((e.position, e.token.as_str()), (4, "end of input"));
    assert!(e.message.contains("expected a value"), "{e}");
    let e = err("name CA and");
    assert_eq!(e.position, 11);
    let e = err("protein and foo");
    assert_eq!((e.position, e.token.as_str()), (12, "foo"));
    assert!(e.message.contains("unknown keyword"));
    let e = err("(protein or water");
    assert_eq!(e.position, 17);
    assert!(e.message.contains("`)`"));
    let e = err("protein) and water");
    assert_eq!((e.position, e.token.as_str()), (7, ")"));
    let e = err("resid 10:abc");
    assert_eq!((e.position, e.token.as_str()), (6, "10:abc"));
    let e = err("resid 1 to x");
    assert_eq!((e.position, e.token.as_str()), (11, "x"));
    let e = err("within of protein");
    assert_eq!((e.position, e.token.as_str()), (7, "of"));
    let e = err("within 5 protein");
    assert_eq!((e.position, e.token.as_str()), (9, "protein"));
    let e = err("beta >");
    assert_eq!(e.position, 6);
    let e = err("name CA or or name CB");
    assert_eq!((e.position, e.token.as_str()), (11, "or"));
    let e = err("same foo as protein");
    assert_eq!((e.position, e.token.as_str()), (5, "foo"));
    let e = err("protein water");
    assert_eq!((e.position, e.token.as_str()), (8, "water"));
    let e = err("name \"CA");
    assert_eq!(e.position, 5);
    let e = err("");
    assert!(e.message.contains("empty"));
    let e = err("chain x");
    assert!(e.message.contains("quote"), "{e}");
    let e = err("résidu 5");
    assert_eq!((e.position, e.column("résidu 5")), (0, 1));
    let e = err("name CA and ésidu 5");
    assert_eq!((e.position, e.column("name CA and ésidu 5")), (12, 13));
    assert!(e.to_string().contains("byte 12"));
}

#[test]
fn random_inputs_never_panic() {
    let s = pdbmini::load("1hvr.pdb");
    let empty = Structure::default();
    let words = [
        "name",
        "CA",
        "C*",
        "?A",
        "and",
        "or",
        "not",
        "(",
        ")",
        "within",
        "5",
        "of",
        "same",
        "residue",
        "as",
        "byres",
        "resid",
        "10:20",
        "10-",
        "to",
        "-3",
        "beta",
        ">",
        "<=",
        "!=",
        "=",
        "\"",
        "\"x y\"",
        "protein",
        "water",
        "x",
        "1e9",
        "nan",
        "around",
        "chain",
        "A",
        "index",
        "99999999999999999999",
        "model",
        "altloc",
        "element",
        "é",
        "'",
        "prop",
        "segid",
    ];
    let mut seed = 0x1234_5678_9abc_def0u64;
    for _ in 0..3000 {
        let mut text = String::new();
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let len = (seed % 9) as usize;
        for k in 0..len {
            let w = words[((seed >> (k * 6)) % words.len() as u64) as usize];
            text.push_str(w);
            if (seed >> (k + 3)) & 3 != 0 {
                text.push(' ');
            }
        }
        match Selection::parse(&text) {
            Ok(sel) => {
                assert_eq!(sel.evaluate(&s).len(), 1890);
                assert!(sel.evaluate(&empty).is_empty());
            }
            Err(e) => {
                assert!(e.position <= text.len(), "{text:?}: {e}");
                assert!(text.is_char_boundary(e.position));
            }
        }
    }
}

#[test]
fn nmr_models() {
    let path = format!(
        "{}/../../../shared/data/structures/nmr_neopetrosiamide.pdb",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let s = pdbmini::parse(&text);
    assert_eq!(s.model_count(), 24);
    assert_eq!(count(&s, "model 5"), 392);
    assert_eq!(count(&s, "model 1:3 24"), 4 * 392);
    assert_eq!(count(&s, "same model as index 400"), 392);
    assert_eq!(count(&s, "name CA and model 2"), count(&s, "name CA") / 24);
    // `within` only looks inside the model of each atom.
    let one = count(&s, "model 1 and within 4 of (model 1 and resid 5)");
    assert_eq!(count(&s, "within 4 of (model 1 and resid 5)"), one);
    let positions: Vec<[f32; 3]> = s
        .atoms
        .position
        .iter()
        .map(|p| [p[0] + 100.0, p[1], p[2]])
        .collect();
    let sel = Selection::parse("x > 100").unwrap();
    assert_eq!(
        sel.evaluate_at(&s, &positions)
            .iter()
            .filter(|f| **f)
            .count(),
        count(&s, "x > 0")
    );
}

#[test]
fn large_membrane_system() {
    let path = format!(
        "{}/../../../shared/data/structures/rho.pdb",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let s = pdbmini::parse(&text);
    assert_eq!(s.atom_count(), 51983);
    let t = std::time::Instant::now();
    assert_eq!(count(&s, "water"), 37950);
    assert_eq!(count(&s, "resname SOL and name OW"), 37950 / 3);
    let shell = count(&s, "same residue as (water and within 3.5 of protein)");
    eprintln!(
        "rho: {shell} atoms in the hydration shell residues, {:?}",
        t.elapsed()
    );
    assert_eq!(shell % 3, 0);
    assert!(shell > 0);
    assert_eq!(
        count(
            &s,
            "resname DMP and not hydrogen and not within 0 of protein"
        ),
        brute(&s, |i, r| s.residues.name[r] == "DMP"
            && s.atoms.element[i].number() != 1)
    );
}
