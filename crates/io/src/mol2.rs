//! Tripos MOL2 reader: `@<TRIPOS>MOLECULE`, `ATOM`, `BOND`, `SUBSTRUCTURE`, one record per molecule.
//!
//! Residues come from the atoms' substructure id and name (as MDAnalysis does: resid = subst_id,
//! resname = subst_name), chains from the `SUBSTRUCTURE` chain column (`A` when absent).
//! Elements come from the SYBYL type (`C.ar` → C, `Du`/`LP`/`Any` → unknown). Bond types
//! `1`/`2`/`3`/`ar` map to orders; `am` (amide) is a single bond as in RDKit.

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{BondOrder, Element, Structure};

use crate::molcommon::{
    capped, fields, guess_element, parse_count, parse_f32, parse_i64, push_bond, text_of, AtomIn,
    HierarchyBuilder, Lines,
};
use crate::{IoError, Result};

/// One molecule of a MOL2 file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mol2Record {
    /// The molecule; `title` is the MOLECULE name line.
    pub structure: Structure,
    /// Molecule type (`SMALL`, `PROTEIN`…).
    pub mol_type: String,
    /// Charge type (`USER_CHARGES`, `GASTEIGER`, `NO_CHARGES`…).
    pub charge_type: String,
    /// SYBYL atom type per atom (`C.ar`, `N.am`…).
    pub atom_types: Vec<String>,
    /// Partial charge per atom (0 when the column is absent).
    pub partial_charges: Vec<f32>,
}

/// Element from a SYBYL atom type such as `C.ar`, `Cl`, `Du`, `LP`.
pub fn element_from_sybyl(t: &str) -> Option<Element> {
    let base = t.split('.').next().unwrap_or("");
    match base {
        "Du" | "LP" | "Lp" | "Any" | "Hal" | "Het" | "Hev" => None,
        _ => Element::from_symbol(base),
    }
}

fn order_of(t: &str) -> BondOrder {
    match t {
        "1" | "am" => BondOrder::Single,
        "2" => BondOrder::Double,
        "3" => BondOrder::Triple,
        "ar" => BondOrder::Aromatic,
        _ => BondOrder::Unknown,
    }
}

struct AtomRow<'a> {
    id: i64,
    name: &'a str,
    pos: [f32; 3],
    atom_type: &'a str,
    subst_id: i32,
    subst_name: &'a str,
    charge: f32,
}

/// A `@<TRIPOS>` section: its name, header line number and (line number, text) rows.
type SectionRows<'a> = (&'a str, u64, Vec<(u64, &'a str)>);

/// Reads every molecule of a MOL2 file.
pub fn read(bytes: &[u8], path: &Path) -> Result<Vec<Mol2Record>> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let mut out = Vec::new();
    // Section lines of the current record, in order: (section, line no, text).
    let mut pending: Option<usize> = None;
    let mut sections: Vec<SectionRows<'_>> = Vec::new();
    let mut flush = |sections: &mut Vec<SectionRows<'_>>| -> Result<()> {
        if !sections.is_empty() {
            out.push(record(sections, path)?);
            sections.clear();
        }
        Ok(())
    };
    #[allow(clippy::while_let_on_iterator)]
    while let Some(l) = lines.next() {
        let ln = lines.line;
        if let Some(name) = l.trim_start().strip_prefix("@<TRIPOS>") {
            let name = name.trim();
            if name == "MOLECULE" {
                flush(&mut sections)?;
            }
            sections.push((name, ln, Vec::new()));
            pending = Some(sections.len() - 1);
            continue;
        }
        let t = l.trim();
        if t.is_empty() || t.starts_with('#') {
            // Blank lines matter only in MOLECULE, whose fields are positional lines.
            if let (Some(k), true) = (pending, t.is_empty()) {
                if sections[k].0 == "MOLECULE" {
                    sections[k].2.push((ln, ""));
                }
            }
            continue;
        }
        match pending {
            Some(k) => sections[k].2.push((ln, l)),
            None => {
                return Err(IoError::at_line(
                    path,
                    ln,
                    "text before the first @<TRIPOS> section",
                ))
            }
        }
    }
    flush(&mut sections)?;
    if out.is_empty() {
        return Err(IoError::whole(path, "no @<TRIPOS>MOLECULE record found"));
    }
    Ok(out)
}

fn record(sections: &[SectionRows<'_>], path: &Path) -> Result<Mol2Record> {
    let (first, first_ln, _) = &sections[0];
    if *first != "MOLECULE" {
        return Err(IoError::at_line(
            path,
            *first_ln,
            format!("record starts with @<TRIPOS>{first}, not MOLECULE"),
        ));
    }
    let mut rec = Mol2Record::default();
    let mut title = String::new();
    let mut claimed_atoms = 0usize;
    let mut atoms: Vec<AtomRow<'_>> = Vec::new();
    let mut bonds: Vec<(u64, &str, &str, &str)> = Vec::new();
    let mut chain_of: HashMap<i32, &str> = HashMap::new();
    for (name, header_ln, rows) in sections {
        match *name {
            "MOLECULE" => {
                let get = |i: usize| rows.get(i).map_or("", |r| r.1.trim());
                title = get(0).to_string();
                let counts = rows.get(1).ok_or_else(|| {
                    IoError::at_line(path, *header_ln, "MOLECULE section has no counts line")
                })?;
                let f = counts.1.split_whitespace().next().unwrap_or("");
                claimed_atoms = parse_count(f, path, counts.0, "atom count")?;
                rec.mol_type = get(2).to_string();
                rec.charge_type = get(3).to_string();
            }
            "ATOM" => {
                atoms.reserve(capped(claimed_atoms, rows.len(), 1));
                for &(ln, l) in rows {
                    let (f, nf) = fields::<9>(l);
                    if nf < 6 {
                        return Err(IoError::at_line(
                            path,
                            ln,
                            "ATOM line has fewer than 6 fields",
                        ));
                    }
                    atoms.push(AtomRow {
                        id: parse_i64(f[0], path, ln, "atom id")?,
                        name: f[1],
                        pos: [
                            parse_f32(f[2], path, ln, "x coordinate")?,
                            parse_f32(f[3], path, ln, "y coordinate")?,
                            parse_f32(f[4], path, ln, "z coordinate")?,
                        ],
                        atom_type: f[5],
                        subst_id: match f.get(6).filter(|s| !s.is_empty()) {
                            Some(s) => parse_i64(s, path, ln, "substructure id")?
                                .clamp(i32::MIN as i64, i32::MAX as i64)
                                as i32,
                            None => 1,
                        },
                        subst_name: if nf > 7 { f[7] } else { "UNL" },
                        charge: match f.get(8).filter(|s| !s.is_empty()) {
                            Some(s) => parse_f32(s, path, ln, "partial charge")?,
                            None => 0.0,
                        },
                    });
                }
            }
            "BOND" => {
                for &(ln, l) in rows {
                    let (f, nf) = fields::<4>(l);
                    if nf < 4 {
                        return Err(IoError::at_line(
                            path,
                            ln,
                            "BOND line has fewer than 4 fields",
                        ));
                    }
                    bonds.push((ln, f[1], f[2], f[3]));
                }
            }
            "SUBSTRUCTURE" => {
                for &(ln, l) in rows {
                    let f: Vec<&str> = l.split_whitespace().collect();
                    if let (Some(id), Some(chain)) = (f.first(), f.get(5)) {
                        let id = parse_i64(id, path, ln, "substructure id")?;
                        if *chain != "****" {
                            chain_of.insert(id as i32, chain);
                        }
                    }
                }
            }
            _ => {}
        }
    }
    let mut b = HierarchyBuilder::new(atoms.len());
    rec.atom_types.reserve(atoms.len());
    rec.partial_charges.reserve(atoms.len());
    let mut index: HashMap<i64, u32> = HashMap::new();
    let sequential = atoms.iter().enumerate().all(|(i, a)| a.id == i as i64 + 1);
    for (i, a) in atoms.iter().enumerate() {
        if !sequential {
            index.insert(a.id, i as u32);
        }
        let element =
            element_from_sybyl(a.atom_type).unwrap_or_else(|| guess_element(a.name, None));
        b.push(AtomIn {
            name: a.name,
            element,
            position: a.pos,
            formal_charge: 0,
            serial: a.id,
            res_name: a.subst_name,
            res_seq: a.subst_id,
            icode: ' ',
            chain: chain_of.get(&a.subst_id).copied().unwrap_or("A"),
            segment: "",
        });
        rec.atom_types.push(a.atom_type.to_string());
        rec.partial_charges.push(a.charge);
    }
    let mut s = b.finish();
    if s.models.number.is_empty() {
        s.models.number.push(1);
        s.models.chains.push(0..0);
    }
    s.bonds.reserve(bonds.len());
    let n = atoms.len();
    for (ln, x, y, t) in bonds {
        let look = |v: &str| -> Result<u32> {
            let id = parse_i64(v, path, ln, "bond atom id")?;
            let ix = if sequential {
                (id >= 1 && id as usize <= n).then(|| id as u32 - 1)
            } else {
                index.get(&id).copied()
            };
            ix.ok_or_else(|| IoError::at_line(path, ln, format!("bond names unknown atom {id}")))
        };
        push_bond(&mut s.bonds, look(x)?, look(y)?, order_of(t));
    }
    s.bonds_from_file = true;
    s.title = title;
    rec.structure = s;
    Ok(rec)
}
