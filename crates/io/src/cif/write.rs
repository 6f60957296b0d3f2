//! mmCIF writer: atom_site plus cell, entities, secondary structure, bonds and assemblies.

use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt::Write as _;

use ferromol_data::{BondOrder, SecondaryStructure, Structure};

/// A value quoted as CIF 1.1 needs it (`.` for empty strings).
pub fn quote(s: &str) -> Cow<'_, str> {
    if s.is_empty() {
        return Cow::Borrowed(".");
    }
    let first = s.as_bytes()[0];
    let lower = s.to_ascii_lowercase();
    let needs = s.contains(|c: char| c.is_whitespace())
        || matches!(
            first,
            b'_' | b'#' | b'$' | b'\'' | b'"' | b';' | b'[' | b']'
        )
        || s == "."
        || s == "?"
        || ["data_", "loop_", "save_", "global_", "stop_"]
            .iter()
            .any(|k| lower.starts_with(k));
    if !needs {
        return Cow::Borrowed(s);
    }
    let closes = |q: char| {
        let b = s.as_bytes();
        (0..b.len())
            .any(|i| b[i] == q as u8 && b.get(i + 1).is_some_and(|c| c.is_ascii_whitespace()))
    };
    if !s.contains('\n') && !s.contains('\r') {
        if !closes('\'') {
            return Cow::Owned(format!("'{s}'"));
        }
        if !closes('"') {
            return Cow::Owned(format!("\"{s}\""));
        }
    }
    Cow::Owned(format!("\n;{s}\n;\n"))
}

/// Writes `s` as an mmCIF data block.
pub fn write_mmcif(s: &Structure) -> String {
    let mut o = String::with_capacity(s.atom_count() * 110 + 4096);
    let id: String = s
        .title
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .take(16)
        .collect();
    let id = if id.is_empty() {
        "ferromol".to_string()
    } else {
        id
    };
    let _ = writeln!(o, "data_{id}\n#\n_entry.id {}", quote(&id));
    if !s.title.is_empty() {
        let _ = writeln!(o, "_struct.title {}", quote(&s.title));
    }
    if let Some(c) = &s.cell {
        let _ = writeln!(
            o,
            "#\n_cell.length_a {}\n_cell.length_b {}\n_cell.length_c {}\n_cell.angle_alpha {}\n_cell.angle_beta {}\n_cell.angle_gamma {}",
            c.lengths[0], c.lengths[1], c.lengths[2], c.angles[0], c.angles[1], c.angles[2]
        );
        let _ = writeln!(
            o,
            "#\n_symmetry.space_group_name_H-M {}",
            quote(&c.space_group)
        );
    }
    if !s.entities.is_empty() {
        o.push_str("#\nloop_\n_entity.id\n_entity.type\n_entity.pdbx_description\n");
        for e in &s.entities {
            let _ = writeln!(
                o,
                "{} {} {}",
                quote(&e.id),
                quote(&e.kind),
                quote(&e.description)
            );
        }
    }
    let labels = unique_labels(s);
    write_atoms(&mut o, s, &labels);
    write_secondary(&mut o, s, &labels);
    write_bonds(&mut o, s, &labels);
    write_assemblies(&mut o, s);
    o.push_str("#\n");
    o
}

/// Writes `s` as an mmCIF data block into `w`.
pub fn write_mmcif_to(s: &Structure, w: &mut impl std::io::Write) -> std::io::Result<()> {
    w.write_all(write_mmcif(s).as_bytes())
}

/// Label asym ids made unique within each model, as mmCIF requires.
fn unique_labels(s: &Structure) -> Vec<String> {
    let mut out = Vec::with_capacity(s.chain_count());
    for m in 0..s.model_count() {
        let mut used: HashSet<String> = HashSet::new();
        for c in s.models.chains[m].clone() {
            let c = c as usize;
            let base = if s.chains.label[c].is_empty() {
                if s.chains.author[c].is_empty() {
                    "A".to_string()
                } else {
                    s.chains.author[c].clone()
                }
            } else {
                s.chains.label[c].clone()
            };
            let mut name = base.clone();
            let mut k = 2;
            while used.contains(&name) {
                name = format!("{base}{k}");
                k += 1;
            }
            used.insert(name.clone());
            out.push(name);
        }
    }
    out
}

fn write_atoms(o: &mut String, s: &Structure, labels: &[String]) {
    o.push_str("#\nloop_\n");
    for f in [
        "group_PDB",
        "id",
        "type_symbol",
        "label_atom_id",
        "label_alt_id",
        "label_comp_id",
        "label_asym_id",
        "label_entity_id",
        "label_seq_id",
        "pdbx_PDB_ins_code",
        "Cartn_x",
        "Cartn_y",
        "Cartn_z",
        "occupancy",
        "B_iso_or_equiv",
        "pdbx_formal_charge",
        "auth_seq_id",
        "auth_asym_id",
        "pdbx_PDB_model_num",
    ] {
        let _ = writeln!(o, "_atom_site.{f}");
    }
    let mut serial = 0i64;
    for m in 0..s.model_count() {
        let number = s.models.number[m];
        for c in s.models.chains[m].clone() {
            let c = c as usize;
            let label = quote(&labels[c]);
            let author = quote(&s.chains.author[c]);
            let entity = s.chains.entity[c]
                .and_then(|e| s.entities.get(e as usize))
                .map_or(Cow::Borrowed("."), |e| quote(&e.id));
            for r in s.chains.residues[c].clone() {
                let r = r as usize;
                let het = s.residues.hetero[r];
                let group = if het { "HETATM" } else { "ATOM" };
                let rname = quote(&s.residues.name[r]);
                let seq = s.residues.seq_id[r];
                let label_seq = if het {
                    ".".to_string()
                } else {
                    seq.to_string()
                };
                let ic = match s.residues.insertion_code[r] {
                    ' ' | '\0' => "?".to_string(),
                    c => quote(&c.to_string()).into_owned(),
                };
                for a in s.residues.atoms[r].clone() {
                    let a = a as usize;
                    serial += 1;
                    let el = s.atoms.element[a];
                    let sym = if el.0 == 0 { "X" } else { el.symbol() };
                    let alt = match s.atoms.alt_loc[a] {
                        ' ' | '\0' => ".".to_string(),
                        c => quote(&c.to_string()).into_owned(),
                    };
                    let p = s.atoms.position[a];
                    let _ = writeln!(
                        o,
                        "{group} {serial} {sym} {} {alt} {rname} {label} {entity} {label_seq} {ic} {:.3} {:.3} {:.3} {:.2} {:.2} {} {seq} {author} {number}",
                        quote(&s.atoms.name[a]),
                        p[0],
                        p[1],
                        p[2],
                        s.atoms.occupancy[a],
                        s.atoms.b_factor[a],
                        s.atoms.formal_charge[a],
                    );
                }
            }
        }
    }
}

fn ins(c: char) -> String {
    match c {
        ' ' | '\0' => "?".into(),
        c => quote(&c.to_string()).into_owned(),
    }
}

fn write_secondary(o: &mut String, s: &Structure, labels: &[String]) {
    let residues = s.model_residues(0);
    let mut helices = Vec::new();
    let mut strands = Vec::new();
    let mut r = residues.start as usize;
    while r < residues.end as usize {
        let kind = s.residues.secondary[r];
        let chain = s.residues.chain[r];
        let mut e = r;
        while e + 1 < residues.end as usize
            && s.residues.secondary[e + 1] == kind
            && s.residues.chain[e + 1] == chain
        {
            e += 1;
        }
        match kind {
            SecondaryStructure::Strand => strands.push((r, e)),
            SecondaryStructure::Coil => {}
            _ => helices.push((r, e, kind)),
        }
        r = e + 1;
    }
    let ends = |r: usize, e: usize| {
        let c = s.residues.chain[r] as usize;
        format!(
            "{l} {} {} {l} {} {}",
            s.residues.seq_id[r],
            ins(s.residues.insertion_code[r]),
            s.residues.seq_id[e],
            ins(s.residues.insertion_code[e]),
            l = quote(&labels[c]),
        )
    };
    if !helices.is_empty() {
        o.push_str("#\nloop_\n_struct_conf.conf_type_id\n_struct_conf.id\n_struct_conf.pdbx_PDB_helix_class\n_struct_conf.beg_label_asym_id\n_struct_conf.beg_auth_seq_id\n_struct_conf.pdbx_beg_PDB_ins_code\n_struct_conf.end_label_asym_id\n_struct_conf.end_auth_seq_id\n_struct_conf.pdbx_end_PDB_ins_code\n");
        for (k, &(r, e, kind)) in helices.iter().enumerate() {
            let (ty, class) = match kind {
                SecondaryStructure::Helix310 => ("HELX_RH_3T_P", "5"),
                SecondaryStructure::HelixPi => ("HELX_RH_PI_P", "3"),
                SecondaryStructure::Turn => ("TURN_P", "?"),
                SecondaryStructure::Bend => ("BEND", "?"),
                SecondaryStructure::Bridge => ("STRN", "?"),
                _ => ("HELX_P", "1"),
            };
            let _ = writeln!(o, "{ty} {ty}{} {class} {}", k + 1, ends(r, e));
        }
    }
    if !strands.is_empty() {
        o.push_str("#\nloop_\n_struct_sheet_range.sheet_id\n_struct_sheet_range.id\n_struct_sheet_range.beg_label_asym_id\n_struct_sheet_range.beg_auth_seq_id\n_struct_sheet_range.pdbx_beg_PDB_ins_code\n_struct_sheet_range.end_label_asym_id\n_struct_sheet_range.end_auth_seq_id\n_struct_sheet_range.pdbx_end_PDB_ins_code\n");
        for (k, &(r, e)) in strands.iter().enumerate() {
            let _ = writeln!(o, "S{} {} {}", k + 1, k + 1, ends(r, e));
        }
    }
}

fn write_bonds(o: &mut String, s: &Structure, labels: &[String]) {
    let m0 = s.model_atoms(0);
    let bonds: Vec<_> = s
        .bonds
        .iter()
        .filter(|b| m0.contains(&b.a) && m0.contains(&b.b))
        .collect();
    if bonds.is_empty() {
        return;
    }
    o.push_str(
        "#\nloop_\n_struct_conn.id\n_struct_conn.conn_type_id\n_struct_conn.pdbx_value_order\n",
    );
    for k in [1, 2] {
        for f in ["label_asym_id", "auth_seq_id", "label_atom_id"] {
            let _ = writeln!(o, "_struct_conn.ptnr{k}_{f}");
        }
        let _ = writeln!(o, "_struct_conn.pdbx_ptnr{k}_PDB_ins_code");
        let _ = writeln!(o, "_struct_conn.pdbx_ptnr{k}_label_alt_id");
    }
    let partner = |a: u32| {
        let a = a as usize;
        let r = s.atoms.residue[a] as usize;
        let c = s.residues.chain[r] as usize;
        let alt = match s.atoms.alt_loc[a] {
            ' ' | '\0' => "?".to_string(),
            c => quote(&c.to_string()).into_owned(),
        };
        format!(
            "{} {} {} {} {alt}",
            quote(&labels[c]),
            s.residues.seq_id[r],
            quote(&s.atoms.name[a]),
            ins(s.residues.insertion_code[r])
        )
    };
    for (k, b) in bonds.iter().enumerate() {
        let order = match b.order {
            BondOrder::Single => "sing",
            BondOrder::Double => "doub",
            BondOrder::Triple => "trip",
            BondOrder::Aromatic => "arom",
            BondOrder::Unknown => "?",
        };
        let _ = writeln!(
            o,
            "c{} covale {order} {} {}",
            k + 1,
            partner(b.a),
            partner(b.b)
        );
    }
}

fn write_assemblies(o: &mut String, s: &Structure) {
    if s.assemblies.is_empty() {
        return;
    }
    o.push_str("#\nloop_\n_pdbx_struct_assembly.id\n_pdbx_struct_assembly.details\n");
    for a in &s.assemblies {
        let _ = writeln!(o, "{} {}", quote(&a.id), quote(&a.details));
    }
    o.push_str("#\nloop_\n_pdbx_struct_assembly_gen.assembly_id\n_pdbx_struct_assembly_gen.oper_expression\n_pdbx_struct_assembly_gen.asym_id_list\n");
    let mut ops: Vec<(&str, &ferromol_data::Operator)> = Vec::new();
    for a in &s.assemblies {
        for g in &a.generators {
            let ids: Vec<&str> = g.operators.iter().map(|(id, _)| id.as_str()).collect();
            for (id, m) in &g.operators {
                if !ops.iter().any(|(i, _)| i == id) {
                    ops.push((id, m));
                }
            }
            let _ = writeln!(
                o,
                "{} {} {}",
                quote(&a.id),
                quote(&ids.join(",")),
                quote(&g.chains.join(","))
            );
        }
    }
    o.push_str("#\nloop_\n_pdbx_struct_oper_list.id\n");
    for i in 1..=3 {
        for j in 1..=3 {
            let _ = writeln!(o, "_pdbx_struct_oper_list.matrix[{i}][{j}]");
        }
        let _ = writeln!(o, "_pdbx_struct_oper_list.vector[{i}]");
    }
    for (id, m) in ops {
        let _ = write!(o, "{}", quote(id));
        for row in m {
            for v in row {
                let _ = write!(o, " {v}");
            }
        }
        o.push('\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting() {
        assert_eq!(quote("CA"), "CA");
        assert_eq!(quote("O5'"), "O5'");
        assert_eq!(quote(""), ".");
        assert_eq!(quote("."), "'.'");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's here"), "'it's here'");
        assert_eq!(quote("it' s"), "\"it' s\"");
        assert_eq!(quote("_x"), "'_x'");
        assert_eq!(quote("data_x"), "'data_x'");
        assert!(quote("a' \" b").starts_with("\n;"));
        assert!(quote("two\nlines").starts_with("\n;"));
    }
}
