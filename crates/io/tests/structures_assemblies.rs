//! Biological assemblies and crystal symmetry from real mmCIF files: operator and atom counts
//! as the files (and RCSB) state them, the built-in space-group table against the files'
//! own symmetry operators, unit cells, and clear errors.

use ferromol_data::scene::math;
use ferromol_data::symmetry::{
    build_assembly, crystal_operators, operator_matrix, space_group_operators, AssemblySpec,
};
use ferromol_data::volume::cell_vectors;
use ferromol_data::Structure;
use std::path::Path;

fn shared(name: &str) -> String {
    format!(
        "{}/../../../shared/data/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn read_text(name: &str, text: &str) -> Structure {
    ferromol_io::cif::read_mmcif(text.as_bytes(), Path::new(name))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn read(name: &str) -> (Structure, String) {
    let path = shared(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("missing {path}: {e}"));
    (read_text(name, &text), text)
}

fn atoms_of_chains(s: &Structure, chains: &[&str]) -> usize {
    (0..s.chain_count())
        .filter(|&c| s.chains.model[c] == 0 && chains.contains(&s.chains.label[c].as_str()))
        .map(|c| {
            let r = s.chains.residues[c].clone();
            (s.residues.atoms[r.start as usize].start..s.residues.atoms[r.end as usize - 1].end)
                .len()
        })
        .sum()
}

/// Each Cartesian operator, taken to fractional coordinates, is one of the space group's
/// operators up to a whole-cell translation.
fn assert_operators_in_group(s: &Structure, ops: &[math::Mat4]) {
    let cell = s.cell.as_ref().unwrap();
    let v = cell_vectors(cell.lengths, cell.angles);
    let mut c = math::IDENTITY;
    for (k, row) in v.iter().enumerate() {
        c[k] = [row[0], row[1], row[2], 0.0];
    }
    let ci = math::invert(&c).unwrap();
    let group: Vec<math::Mat4> = space_group_operators(&cell.space_group)
        .unwrap_or_else(|| panic!("{} not in the table", cell.space_group))
        .iter()
        .map(operator_matrix)
        .collect();
    for m in ops {
        let f = math::mul(&ci, &math::mul(m, &c));
        let found = group.iter().any(|g| {
            (0..3).all(|col| (0..3).all(|row| (f[col][row] - g[col][row]).abs() < 1e-3))
                && (0..3).all(|row| {
                    let d = f[3][row] - g[3][row];
                    (d - d.round()).abs() < 1e-3
                })
        });
        assert!(
            found,
            "operator {m:?} (fractional {f:?}) not in {}",
            cell.space_group
        );
    }
}

#[test]
fn three_jqh_assembly_is_a_24_mer_of_its_crystal_symmetry() {
    let (s, _) = read("3JQH.cif");
    let a = build_assembly(&s, &AssemblySpec::parse("1").unwrap()).unwrap();
    let inst = a.instancing.as_ref().expect("instanced");
    // RCSB / the file: 24-meric, operators 1–24 applied to asym ids A, B.
    assert_eq!(inst.operators.len(), 24);
    assert_eq!(inst.operators[12].name, "13");
    assert_eq!(a.atom_count(), atoms_of_chains(&s, &["A", "B"]));
    assert_eq!(a.atom_count(), 238);
    assert_eq!(a.atom_count() * inst.operators.len(), 238 * 24);
    assert_operators_in_group(&s, &inst.transforms());
}

#[test]
fn binary_cif_carries_the_same_assembly() {
    let path = shared("3jqh.bcif.gz");
    let bytes = ferromol_io::read_bytes(Path::new(&path)).unwrap();
    let s = ferromol_io::cif::read(&bytes, Path::new(&path)).unwrap();
    let (text, _) = read("3JQH.cif");
    let a = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    let b = build_assembly(&text, &AssemblySpec::Id("1".into())).unwrap();
    assert_eq!(a.atom_count(), b.atom_count());
    assert_eq!(a.instancing, b.instancing);
}

#[test]
fn five_i55_and_1yjp_assemblies() {
    let (s, _) = read("5i55.cif");
    let a = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    let inst = a.instancing.as_ref().unwrap();
    assert_eq!(inst.operators.len(), 20, "eicosameric");
    assert_eq!(a.atom_count(), atoms_of_chains(&s, &["A", "B", "C", "D"]));
    assert_eq!(a.atom_count(), 218);
    assert_operators_in_group(&s, &inst.transforms());
    let (s, _) = read("1YJP.cif");
    let a = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    assert_eq!(a.instancing.as_ref().unwrap().operators.len(), 2, "dimeric");
    assert_eq!(a.atom_count(), 66);
    assert_operators_in_group(&s, &a.instancing.unwrap().transforms());
}

#[test]
fn unit_cell_and_supercell_of_3jqh() {
    let (s, _) = read("3JQH.cif");
    let cell = build_assembly(&s, &AssemblySpec::UnitCell).unwrap();
    let inst = cell.instancing.as_ref().unwrap();
    // P 4 21 2 has 8 general positions (Z = 8 in the file).
    assert_eq!(inst.operators.len(), 8);
    assert_eq!(inst.operators[0].name, "1_555");
    let c = s.cell.as_ref().unwrap().lengths;
    let center = {
        let p = &s.atoms.position;
        let mut m = [0.0f32; 3];
        for q in p {
            for k in 0..3 {
                m[k] += q[k] / p.len() as f32;
            }
        }
        m
    };
    for op in &inst.operators {
        let q = math::transform_point(&op.matrix, center);
        for k in 0..3 {
            assert!(
                q[k] >= -1e-3 && q[k] < c[k] + 1e-3,
                "{} centre {q:?}",
                op.name
            );
        }
    }
    let sup = build_assembly(&s, &AssemblySpec::Supercell).unwrap();
    assert_eq!(sup.instancing.unwrap().operators.len(), 8 * 27);
    let sym = build_assembly(&s, &AssemblySpec::parse("symmetry:5").unwrap()).unwrap();
    let n = sym.instancing.unwrap().operators.len();
    assert!(n > 8 && n < 8 * 125, "{n}");
}

#[test]
fn file_operators_win_over_the_table_and_bad_ones_name_the_line() {
    let (s, text) = read("1YJP.cif");
    assert!(s.crystal_operators.is_empty());
    assert_eq!(crystal_operators(&s).unwrap().len(), 2);
    let with_ops = format!(
        "{text}\nloop_\n_space_group_symop.id\n_space_group_symop.operation_xyz\n1 'x,y,z'\n2 '-x,y+1/2,-z'\n3 'x+1/2,y,z'\n"
    );
    let s2 = read_text("1YJP-ops.cif", &with_ops);
    assert_eq!(s2.crystal_operators.len(), 3);
    let cell = build_assembly(&s2, &AssemblySpec::UnitCell).unwrap();
    assert_eq!(cell.instancing.unwrap().operators.len(), 3);
    let bad = format!(
        "{text}\nloop_\n_space_group_symop.id\n_space_group_symop.operation_xyz\n1 'x,y,z'\n2 'x,w,z'\n"
    );
    let e = ferromol_io::cif::read_mmcif(bad.as_bytes(), Path::new("bad.cif"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.cif") && e.contains("operation_xyz"), "{e}");
}

#[test]
fn generators_with_different_operators_are_instanced_per_generator() {
    let (_, text) = read("1YJP.cif");
    // Chain A once, chain B (its waters) twice.
    let edited = text.replace(
        "_pdbx_struct_assembly_gen.assembly_id       1 \n_pdbx_struct_assembly_gen.oper_expression   1,2 \n_pdbx_struct_assembly_gen.asym_id_list      A,B \n",
        "loop_\n_pdbx_struct_assembly_gen.assembly_id\n_pdbx_struct_assembly_gen.oper_expression\n_pdbx_struct_assembly_gen.asym_id_list\n1 1 A\n1 1,2 B\n",
    );
    assert_ne!(edited, text, "the edit applies");
    let s = read_text("1YJP-gen.cif", &edited);
    let (a_atoms, b_atoms) = (atoms_of_chains(&s, &["A"]), atoms_of_chains(&s, &["B"]));
    let out = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    // One copy of the coordinates; the copies are instances.
    assert_eq!(out.atom_count(), a_atoms + b_atoms);
    assert_eq!(out.model_count(), 1);
    let inst = out.instancing.as_ref().expect("instanced");
    assert_eq!(inst.parts.len(), 2);
    assert_eq!(inst.parts[0].chains, ["A"]);
    assert_eq!(inst.parts[0].operators.len(), 1);
    assert_eq!(inst.parts[1].chains, ["B"]);
    assert_eq!(inst.parts[1].operators.len(), 2);
    assert_eq!(inst.operators.len(), 3);
}

#[test]
fn cartesian_product_generators_are_instanced_per_generator() {
    let (_, text) = read("3JQH.cif");
    let ops: String = (1..=24)
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let row = format!(
        "_pdbx_struct_assembly_gen.assembly_id       1 \n_pdbx_struct_assembly_gen.oper_expression   {ops} \n_pdbx_struct_assembly_gen.asym_id_list      A,B \n"
    );
    assert!(text.contains(&row), "3JQH's generator row");
    // Chain A by the product (1-4)(5-6) (8 copies), chain B by operators 1 and 2.
    let edited = text.replace(
        &row,
        "loop_\n_pdbx_struct_assembly_gen.assembly_id\n_pdbx_struct_assembly_gen.oper_expression\n_pdbx_struct_assembly_gen.asym_id_list\n1 '(1-4)(5-6)' A\n1 1,2 B\n",
    );
    let s = read_text("3JQH-product.cif", &edited);
    let out = build_assembly(&s, &AssemblySpec::Id("1".into())).unwrap();
    let inst = out.instancing.as_ref().expect("instanced");
    let counts: Vec<(Vec<String>, usize)> = inst
        .parts
        .iter()
        .map(|p| (p.chains.clone(), p.operators.len()))
        .collect();
    assert_eq!(
        counts,
        [(vec!["A".to_string()], 8), (vec!["B".to_string()], 2)]
    );
    assert_eq!(inst.operators.len(), 10);
    assert_eq!(
        out.atom_count(),
        atoms_of_chains(&s, &["A"]) + atoms_of_chains(&s, &["B"])
    );
}

#[test]
fn clear_errors() {
    let (s, _) = read("3JQH.cif");
    let e = build_assembly(&s, &AssemblySpec::Id("7".into())).unwrap_err();
    assert!(
        e.0.contains("no assembly `7`") && e.0.contains("1"),
        "{}",
        e.0
    );
    let mut odd = s.clone();
    odd.cell.as_mut().unwrap().space_group = "P 63 2 2".into();
    let e = build_assembly(&odd, &AssemblySpec::UnitCell).unwrap_err();
    assert!(
        e.0.contains("P 63 2 2") && e.0.contains("P212121"),
        "{}",
        e.0
    );
    assert!(AssemblySpec::parse("symmetry:-3").is_err());
}

/// Fraction of protein atoms with an atom of another copy closer than `min` Å (a spatial
/// hash over every copy): real crystal neighbours touch but never interpenetrate, so wrong
/// operators show up as clashes.
fn clash_fraction(s: &Structure, ops: &[math::Mat4], min: f32) -> f64 {
    use std::collections::HashMap;
    let protein: Vec<usize> = (0..s.atom_count())
        .filter(|&a| {
            !s.residues.hetero[s.atoms.residue[a] as usize]
                && s.atoms.element[a] != ferromol_data::Element::H
        })
        .collect();
    let cell = |p: [f32; 3]| p.map(|v| (v / min).floor() as i32);
    let mut grid: HashMap<[i32; 3], Vec<(u32, [f32; 3])>> = HashMap::new();
    let mut all = Vec::new();
    for (k, m) in ops.iter().enumerate() {
        for &a in &protein {
            let p = math::transform_point(m, s.atoms.position[a]);
            grid.entry(cell(p)).or_default().push((k as u32, p));
            all.push((k as u32, p));
        }
    }
    let clashing = all
        .iter()
        .filter(|(k, p)| {
            let c = cell(*p);
            (-1..=1).any(|dx| {
                (-1..=1).any(|dy| {
                    (-1..=1).any(|dz| {
                        grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz])
                            .is_some_and(|v| {
                                v.iter()
                                    .any(|(j, q)| j != k && math::length(math::sub(*p, *q)) < min)
                            })
                    })
                })
            })
        })
        .count();
    clashing as f64 / all.len().max(1) as f64
}

#[test]
fn crystal_neighbours_from_the_table_touch_without_clashing() {
    for (file, group, per_cell) in [
        ("1hvr.pdb", "P 61", 6),
        ("1orc.pdb", "P 21 21 21", 4),
        ("4E43.pdb", "P 21 21 2", 4),
        ("pdb1ejg.pdb", "P 1 21 1", 2),
    ] {
        let path = format!(
            "{}/../../testdata/structures/{file}",
            env!("CARGO_MANIFEST_DIR")
        );
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let s = ferromol_io::pdb::read(&bytes, Path::new(&path)).unwrap();
        assert_eq!(s.cell.as_ref().unwrap().space_group.trim(), group, "{file}");
        let sup = build_assembly(&s, &AssemblySpec::Supercell).unwrap();
        let ops = sup.instancing.as_ref().unwrap().transforms();
        assert_eq!(ops.len(), per_cell * 27, "{file}");
        let clash = clash_fraction(&sup, &ops, 1.5);
        // Copies do touch: some atoms of other copies lie within 4 Å.
        let contact = clash_fraction(&sup, &ops, 4.0);
        eprintln!("{file}: clashes {clash:.5}, contacts {contact:.4}");
        assert!(clash < 1e-3, "{file}: {clash} of atoms clash");
        assert!(contact > 0.01, "{file}: copies do not touch ({contact})");
    }
    // The check has teeth: 1HVR (P 61) packed as its enantiomorph P 65 interpenetrates.
    let path = format!(
        "{}/../../testdata/structures/1hvr.pdb",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut s = ferromol_io::pdb::read(&std::fs::read(&path).unwrap(), Path::new(&path)).unwrap();
    s.cell.as_mut().unwrap().space_group = "P 65".into();
    let wrong = build_assembly(&s, &AssemblySpec::Supercell).unwrap();
    let clash = clash_fraction(
        &wrong,
        &wrong.instancing.as_ref().unwrap().transforms(),
        1.5,
    );
    assert!(clash > 0.01, "P 65 for 1HVR: only {clash} clash");
}
