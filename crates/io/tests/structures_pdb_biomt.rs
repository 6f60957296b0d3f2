//! `REMARK 350` biological assemblies of real PDB files (4E43, 1HVR from shared data) read
//! into the mmCIF assembly model, built with `build_assembly`, and malformed BIOMT records
//! failing with the line they are on.

use ferromol_data::symmetry::{build_assembly, AssemblySpec};
use ferromol_data::Structure;
use std::path::Path;

fn shared_text(name: &str) -> String {
    let path = format!(
        "{}/../../../shared/data/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("missing {path}: {e}"))
}

fn read(name: &str, text: &str) -> ferromol_io::Result<Structure> {
    ferromol_io::pdb::read(text.as_bytes(), Path::new(name))
}

const IDENTITY: [[f32; 4]; 3] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];

#[test]
fn remark_350_assemblies_of_real_files() {
    let s = read("4E43.pdb", &shared_text("4E43.pdb")).unwrap();
    assert_eq!(s.assemblies.len(), 1);
    let a = &s.assemblies[0];
    assert_eq!(a.id, "1");
    assert_eq!(a.details, "TRIMERIC");
    assert_eq!(a.generators.len(), 1);
    assert_eq!(a.generators[0].chains, ["A", "B", "C"]);
    assert_eq!(a.generators[0].operators, [("1".to_string(), IDENTITY)]);
    let built = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    assert_eq!(built.instancing.as_ref().unwrap().operators.len(), 1);
    let s = read("1hvr.pdb", &shared_text("1hvr.pdb")).unwrap();
    assert_eq!(s.assemblies[0].generators[0].chains, ["A", "B"]);
}

/// 1HVR's REMARK 350 block rewritten: the `APPLY` chains split over an `AND CHAINS` line, a
/// second operator (a 2-fold about z with a shift), and a second biomolecule for chain B.
fn two_operator_1hvr() -> String {
    let text = shared_text("1hvr.pdb");
    let extra = "\
REMARK 350   BIOMT1   2 -1.000000  0.000000  0.000000       10.00000
REMARK 350   BIOMT2   2  0.000000 -1.000000  0.000000        0.00000
REMARK 350   BIOMT3   2  0.000000  0.000000  1.000000        0.00000
REMARK 350 BIOMOLECULE: 2
REMARK 350 APPLY THE FOLLOWING TO CHAINS: B
REMARK 350   BIOMT1   1  1.000000  0.000000  0.000000        0.00000
REMARK 350   BIOMT2   1  0.000000  1.000000  0.000000        0.00000
REMARK 350   BIOMT3   1  0.000000  0.000000  1.000000        0.00000
";
    let text = text.replacen(
        "REMARK 350 APPLY THE FOLLOWING TO CHAINS: A, B",
        "REMARK 350 APPLY THE FOLLOWING TO CHAINS: A,\nREMARK 350                    AND CHAINS: B",
        1,
    );
    let last = text
        .lines()
        .rfind(|l| l.starts_with("REMARK 350   BIOMT3"))
        .unwrap()
        .to_string();
    text.replacen(&last, &format!("{last}\n{}", extra.trim_end()), 1)
}

#[test]
fn multi_operator_biomt_blocks_build_instances() {
    let s = read("1hvr.pdb", &two_operator_1hvr()).unwrap();
    assert_eq!(s.assemblies.len(), 2);
    let g = &s.assemblies[0].generators[0];
    assert_eq!(g.chains, ["A", "B"]);
    assert_eq!(g.operators.len(), 2);
    assert_eq!(g.operators[1].0, "2");
    assert_eq!(g.operators[1].1[0], [-1.0, 0.0, 0.0, 10.0]);
    let built = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    let inst = built.instancing.as_ref().expect("instanced");
    assert_eq!(inst.operators.len(), 2);
    let b = build_assembly(&s, &AssemblySpec::Id("2".into())).unwrap();
    assert_eq!(b.chain_count(), 1);
    assert_eq!(b.chains.label[0], "B");
}

#[test]
fn malformed_biomt_records_name_their_line() {
    let good = two_operator_1hvr();
    let line_of =
        |text: &str, needle: &str| text.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
    let cases: [(&str, &str, &str); 4] = [
        // (line to break, replacement, expected message part)
        (
            "REMARK 350   BIOMT2   2",
            "REMARK 350   BIOMT2   2  0.000000 -1.0x0000  0.000000        0.00000",
            "invalid number `-1.0x0000`",
        ),
        (
            "REMARK 350   BIOMT3   2",
            "REMARK 350   BIOMT3   2  0.000000  0.000000",
            "4 numbers expected, found 2",
        ),
        (
            "REMARK 350   BIOMT2   2",
            "REMARK 350   BIOMT2   3  0.000000 -1.000000  0.000000        0.00000",
            "out of order",
        ),
        (
            "REMARK 350   BIOMT1   2",
            "REMARK 350   BIOMT7   2 -1.000000  0.000000  0.000000       10.00000",
            "`BIOMT7` is not BIOMT1",
        ),
    ];
    for (needle, replacement, message) in cases {
        let no = line_of(&good, needle);
        let broken: Vec<String> = good
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i + 1 == no {
                    replacement.to_string()
                } else {
                    l.to_string()
                }
            })
            .collect();
        let e = read("1hvr.pdb", &broken.join("\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(message) && e.contains(&format!("1hvr.pdb:{no}:")),
            "{needle}: {e}"
        );
    }
    // An operator cut short by the next record names the line of its first row.
    let no = line_of(&good, "REMARK 350   BIOMT3   2");
    let cut: Vec<&str> = good
        .lines()
        .enumerate()
        .filter(|(i, _)| i + 1 != no)
        .map(|(_, l)| l)
        .collect();
    let e = read("1hvr.pdb", &cut.join("\n")).unwrap_err().to_string();
    assert!(
        e.contains("has 2 of its 3 rows") && e.contains(&format!("1hvr.pdb:{}:", no - 2)),
        "{e}"
    );
}
