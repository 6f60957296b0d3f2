//! mmCIF/PDBx data block → [`Structure`], shared by the text and BinaryCIF readers.

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{
    Bond, BondOrder, Entity, NewAtom, SecondaryRange, SecondaryStructure, Structure,
    StructureBuilder, UnitCell,
};

use super::assembly::{assemblies, crystal_operators, missing};
use super::doc::{Block, Column};
use super::num::element_from_symbol;
use crate::Result;

/// Reads a text mmCIF file (its first data block) into a [`Structure`].
pub fn read_mmcif(bytes: &[u8], path: &Path) -> Result<Structure> {
    let doc = super::lexer::parse(bytes, path)?;
    let block = doc
        .blocks
        .iter()
        .find(|b| b.category("atom_site").is_some())
        .ok_or_else(|| missing(path, "atom_site"))?;
    block_to_structure(block, path)
}

/// Column `name` of a category, when present.
fn col<'c>(cat: &'c super::doc::Category, name: &str) -> Option<&'c Column<'c>> {
    cat.column(name)
}

/// Whether rows `i` and `j` of an optional column hold the same value.
#[inline]
fn same(c: Option<&Column>, i: usize, j: usize) -> bool {
    match c {
        None => true,
        Some(c) => match &c.data {
            super::doc::ColumnData::Int(v) => v[i] == v[j] && c.is_null(i) == c.is_null(j),
            super::doc::ColumnData::Float(v) => v[i] == v[j],
            _ => c.bytes(i) == c.bytes(j),
        },
    }
}

/// Converts an mmCIF data block (text or binary) into a [`Structure`].
pub fn block_to_structure(block: &Block, path: &Path) -> Result<Structure> {
    let site = block
        .category("atom_site")
        .ok_or_else(|| missing(path, "atom_site"))?;
    let n = site.rows();
    let need =
        |name: &str| col(site, name).ok_or_else(|| missing(path, &format!("atom_site.{name}")));
    let (x, y, z) = (need("cartn_x")?, need("cartn_y")?, need("cartn_z")?);
    let group = col(site, "group_pdb");
    let id = col(site, "id");
    let symbol = col(site, "type_symbol");
    let atom_name = col(site, "label_atom_id").or(col(site, "auth_atom_id"));
    let alt = col(site, "label_alt_id");
    let comp = col(site, "label_comp_id").or(col(site, "auth_comp_id"));
    let label_asym = col(site, "label_asym_id").or(col(site, "auth_asym_id"));
    let auth_asym = col(site, "auth_asym_id").or(label_asym);
    let entity_id = col(site, "label_entity_id");
    let label_seq = col(site, "label_seq_id");
    let auth_seq = col(site, "auth_seq_id").or(label_seq);
    let icode = col(site, "pdbx_pdb_ins_code");
    let occ = col(site, "occupancy");
    let bfac = col(site, "b_iso_or_equiv");
    let charge = col(site, "pdbx_formal_charge");
    let model = col(site, "pdbx_pdb_model_num");

    let entities = read_entities(block);
    let entity_index: HashMap<&str, u32> = entities
        .iter()
        .enumerate()
        .map(|(i, e)| (e.id.as_str(), i as u32))
        .collect();

    let mut b = StructureBuilder::with_capacity(n);
    let mut prev: Option<usize> = None;
    let mut prev_model: Option<i64> = None;
    for i in 0..n {
        let m = model.and_then(|c| c.int(i)).unwrap_or(1);
        let new_model = prev_model != Some(m);
        if new_model {
            b.begin_model(m as i32);
            prev_model = Some(m);
        }
        let new_chain =
            new_model || prev.is_none_or(|p| !same(label_asym, i, p) || !same(auth_asym, i, p));
        if new_chain {
            let ent = entity_id.and_then(|c| entity_index.get(&*c.str(i)).copied());
            let la = label_asym.map(|c| c.str(i)).unwrap_or_default();
            let aa = auth_asym.map(|c| c.str(i)).unwrap_or_default();
            b.begin_chain(&la, &aa, "", ent);
        }
        let new_res = new_chain
            || prev.is_none_or(|p| {
                !same(auth_seq, i, p)
                    || !same(label_seq, i, p)
                    || !same(icode, i, p)
                    || !same(comp, i, p)
            });
        if new_res {
            let hetero = group.is_some_and(|g| g.bytes(i).eq_ignore_ascii_case(b"HETATM"));
            let seq = auth_seq.and_then(|c| c.int(i)).unwrap_or(0);
            let name = comp.map(|c| c.str(i)).unwrap_or_default();
            let ic = icode.map_or(' ', |c| c.char(i));
            b.begin_residue(&name, seq as i32, ic, hetero);
        }
        prev = Some(i);
        let coord = |c: &Column, what: &str| {
            c.float(i)
                .map(|v| v as f32)
                .ok_or_else(|| c.error(path, i, format!("invalid or missing atom_site.{what}")))
        };
        let position = [
            coord(x, "Cartn_x")?,
            coord(y, "Cartn_y")?,
            coord(z, "Cartn_z")?,
        ];
        let name = atom_name.map(|c| c.str(i)).unwrap_or_default();
        let hetero = group.is_some_and(|g| g.bytes(i).eq_ignore_ascii_case(b"HETATM"));
        let element = symbol
            .and_then(|c| match &c.data {
                super::doc::ColumnData::Int(_) | super::doc::ColumnData::Float(_) => None,
                _ => element_from_symbol(c.bytes(i)),
            })
            .unwrap_or_else(|| {
                let rn = comp.map(|c| c.str(i)).unwrap_or_default();
                crate::pdb::guess_element(name.as_bytes(), &rn, hetero)
            });
        b.add_atom(NewAtom {
            name: &name,
            element,
            position,
            alt_loc: alt.map_or(' ', |c| c.char(i)),
            occupancy: occ.and_then(|c| c.float(i)).unwrap_or(1.0) as f32,
            b_factor: bfac.and_then(|c| c.float(i)).unwrap_or(0.0) as f32,
            formal_charge: charge
                .and_then(|c| c.int(i))
                .unwrap_or(0)
                .clamp(i8::MIN as i64, i8::MAX as i64) as i8,
            serial: id.and_then(|c| c.int(i)).unwrap_or(i as i64 + 1),
        });
    }
    let mut s = b.finish();
    s.entities = entities;
    s.title = title(block);
    s.cell = cell(block);
    s.apply_secondary(&secondary(block));
    bonds(block, &mut s);
    s.assemblies = assemblies(block, path)?;
    s.crystal_operators = crystal_operators(block, path)?;
    Ok(s)
}

fn read_entities(block: &Block) -> Vec<Entity> {
    let Some(cat) = block.category("entity") else {
        return Vec::new();
    };
    let Some(id) = cat.column("id") else {
        return Vec::new();
    };
    let get = |f: &str, r: usize| {
        cat.column(f)
            .map(|c| c.str(r).into_owned())
            .unwrap_or_default()
    };
    (0..cat.rows())
        .map(|r| Entity {
            id: id.str(r).into_owned(),
            kind: get("type", r),
            description: get("pdbx_description", r),
        })
        .collect()
}

fn single(block: &Block, cat: &str, field: &str) -> Option<String> {
    let c = block.category(cat)?.column(field)?;
    (!c.is_null(0)).then(|| c.str(0).into_owned())
}

fn title(block: &Block) -> String {
    single(block, "struct", "title")
        .or_else(|| single(block, "entry", "id"))
        .unwrap_or_else(|| block.name.clone())
}

fn cell(block: &Block) -> Option<UnitCell> {
    let c = block.category("cell")?;
    let f = |name: &str| {
        c.column(name)
            .and_then(|col| col.float(0))
            .map(|v| v as f32)
    };
    Some(UnitCell {
        lengths: [f("length_a")?, f("length_b")?, f("length_c")?],
        angles: [
            f("angle_alpha").unwrap_or(90.0),
            f("angle_beta").unwrap_or(90.0),
            f("angle_gamma").unwrap_or(90.0),
        ],
        space_group: single(block, "symmetry", "space_group_name_h-m")
            .or_else(|| single(block, "space_group", "name_h-m_alt"))
            .unwrap_or_default(),
    })
}

/// Helices, turns and strands from `struct_conf` and `struct_sheet_range`, by label asym id.
fn secondary(block: &Block) -> Vec<SecondaryRange> {
    let mut out = Vec::new();
    let mut add = |cat: &super::doc::Category,
                   kind_of: &dyn Fn(usize) -> Option<SecondaryStructure>| {
        let c = |f: &str| cat.column(f);
        let (Some(ba), Some(bs), Some(ea), Some(es)) = (
            c("beg_label_asym_id"),
            c("beg_auth_seq_id"),
            c("end_label_asym_id"),
            c("end_auth_seq_id"),
        ) else {
            return;
        };
        let (bi, ei) = (c("pdbx_beg_pdb_ins_code"), c("pdbx_end_pdb_ins_code"));
        for r in 0..cat.rows() {
            let Some(kind) = kind_of(r) else { continue };
            let (Some(b), Some(e)) = (bs.int(r), es.int(r)) else {
                continue;
            };
            if ba.bytes(r) != ea.bytes(r) {
                continue;
            }
            out.push(SecondaryRange {
                chain: ba.str(r).into_owned(),
                by_label: true,
                begin: (b as i32, bi.map_or(' ', |c| c.char(r))),
                end: (e as i32, ei.map_or(' ', |c| c.char(r))),
                kind,
            });
        }
    };
    if let Some(conf) = block.category("struct_conf") {
        let ty = conf.column("conf_type_id");
        let class = conf.column("pdbx_pdb_helix_class");
        add(conf, &|r| {
            let t = ty
                .map(|c| c.str(r).to_ascii_uppercase())
                .unwrap_or_default();
            if t.starts_with("HELX") {
                let k = class.and_then(|c| c.int(r));
                Some(if t.contains("3T") || k == Some(5) {
                    SecondaryStructure::Helix310
                } else if t.contains("PI") || k == Some(3) {
                    SecondaryStructure::HelixPi
                } else {
                    SecondaryStructure::Helix
                })
            } else if t.starts_with("TURN") {
                Some(SecondaryStructure::Turn)
            } else if t.starts_with("STRN") {
                Some(SecondaryStructure::Strand)
            } else if t.starts_with("BEND") {
                Some(SecondaryStructure::Bend)
            } else {
                None
            }
        });
    }
    if let Some(sheet) = block.category("struct_sheet_range") {
        add(sheet, &|_| Some(SecondaryStructure::Strand));
    }
    out
}

/// Columns naming one partner of a `struct_conn` row: asym, seq, ins code, atom, alt, symmetry.
type Partner<'c> = (
    Option<&'c Column<'c>>,
    Option<&'c Column<'c>>,
    Option<&'c Column<'c>>,
    Option<&'c Column<'c>>,
    Option<&'c Column<'c>>,
    Option<&'c Column<'c>>,
);

/// Covalent, disulfide and metal-coordination bonds from `struct_conn`, in every model.
fn bonds(block: &Block, s: &mut Structure) {
    let Some(conn) = block.category("struct_conn") else {
        return;
    };
    let c = |f: &str| conn.column(f);
    let Some(ty) = c("conn_type_id") else { return };
    // Residues by (model, label asym id, author seq id, insertion code).
    let mut residues: HashMap<(u32, &str, i32, char), u32> = HashMap::new();
    for r in (0..s.residue_count()).rev() {
        let ch = s.residues.chain[r] as usize;
        let key = (
            s.chains.model[ch],
            s.chains.label[ch].as_str(),
            s.residues.seq_id[r],
            s.residues.insertion_code[r],
        );
        residues.insert(key, r as u32);
    }
    let partner = |k: u8| {
        let f = |name: &str| c(&name.replace('#', &k.to_string()));
        (
            f("ptnr#_label_asym_id"),
            f("ptnr#_auth_seq_id").or(f("ptnr#_label_seq_id")),
            f("pdbx_ptnr#_pdb_ins_code"),
            f("ptnr#_label_atom_id"),
            f("pdbx_ptnr#_label_alt_id"),
            f("ptnr#_symmetry"),
        )
    };
    let p1 = partner(1);
    let p2 = partner(2);
    let order = c("pdbx_value_order");
    let mut found = Vec::new();
    for r in 0..conn.rows() {
        let t = ty.str(r).to_ascii_lowercase();
        if !(t.starts_with("covale") || t == "disulf" || t == "metalc") {
            continue;
        }
        let order = match order.map(|c| c.str(r).to_ascii_lowercase()).as_deref() {
            Some("sing") => BondOrder::Single,
            Some("doub") => BondOrder::Double,
            Some("trip") => BondOrder::Triple,
            Some("arom") => BondOrder::Aromatic,
            _ => BondOrder::Unknown,
        };
        for m in 0..s.model_count() as u32 {
            let find = |p: &Partner| {
                let (asym, seq, ins, atom, alt, sym) = p;
                if let Some(sym) = sym {
                    let v = sym.str(r);
                    if !v.is_empty() && v != "1_555" {
                        return None;
                    }
                }
                let key = (
                    m,
                    &*asym.as_ref()?.str(r),
                    seq.as_ref()?.int(r)? as i32,
                    ins.map_or(' ', |c| c.char(r)),
                );
                let res = *residues.get(&(key.0, key.1, key.2, key.3))?;
                let name = atom.as_ref()?.str(r);
                let want_alt = alt.map_or(' ', |c| c.char(r));
                s.residues.atoms[res as usize].clone().find(|&a| {
                    let a = a as usize;
                    s.atoms.name[a] == *name && (want_alt == ' ' || s.atoms.alt_loc[a] == want_alt)
                })
            };
            if let (Some(a), Some(b)) = (find(&p1), find(&p2)) {
                found.push(Bond { a, b, order });
            }
        }
    }
    if !found.is_empty() {
        s.bonds.extend(found);
        s.normalize_bonds();
        s.bonds_from_file = true;
    }
}
