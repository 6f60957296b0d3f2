//! Test-only minimal PDB ATOM/HETATM reader, so tests need not wait for `ferromol-io`.
#![allow(dead_code)]

use ferromol_data::{Element, Structure};

/// Path of a file under the repository's `testdata/structures/`.
pub fn testdata(name: &str) -> String {
    format!(
        "{}/../../testdata/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Reads a test structure, failing loudly when it is missing.
pub fn load(name: &str) -> Structure {
    let path = testdata(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    parse(&text)
}

fn col(line: &str, a: usize, b: usize) -> &str {
    let end = b.min(line.len());
    if a > end {
        ""
    } else {
        &line[a - 1..end]
    }
}

/// Parses ATOM/HETATM/MODEL records by fixed columns into a `Structure`.
pub fn parse(text: &str) -> Structure {
    let mut s = Structure::default();
    let mut model_number = 1;
    let mut model_open = false;
    // (chain id, segid) of the current chain; (resName, resSeq, iCode, chain) of the current residue.
    let mut cur_chain: Option<(String, String)> = None;
    let mut cur_res: Option<(String, String, String)> = None;
    for line in text.lines() {
        let rec = col(line, 1, 6);
        if rec.starts_with("MODEL") {
            model_number = col(line, 11, 14).trim().parse().unwrap_or(model_number + 1);
            model_open = false;
            cur_chain = None;
            cur_res = None;
            continue;
        }
        if rec.starts_with("TER") {
            cur_chain = None;
            cur_res = None;
            continue;
        }
        let hetero = rec == "HETATM";
        if rec != "ATOM  " && !hetero {
            continue;
        }
        if !model_open {
            let c = s.chains.label.len() as u32;
            s.models.number.push(model_number);
            s.models.chains.push(c..c);
            model_open = true;
        }
        let name = col(line, 13, 16).trim().to_string();
        let alt = col(line, 17, 17).chars().next().unwrap_or(' ');
        let resname = col(line, 18, 20).trim().to_string();
        let chain = col(line, 22, 22).trim().to_string();
        let seq = col(line, 23, 26).trim().to_string();
        let icode = col(line, 27, 27).to_string();
        let seg = col(line, 73, 76).trim().to_string();
        let x: f32 = col(line, 31, 38).trim().parse().unwrap();
        let y: f32 = col(line, 39, 46).trim().parse().unwrap();
        let z: f32 = col(line, 47, 54).trim().parse().unwrap();
        let occ: f32 = col(line, 55, 60).trim().parse().unwrap_or(1.0);
        let beta: f32 = col(line, 61, 66).trim().parse().unwrap_or(0.0);
        let el_text = col(line, 77, 78).trim();
        let element = if el_text.is_empty() {
            name.chars()
                .find(|c| c.is_ascii_alphabetic())
                .and_then(|c| Element::from_symbol(&c.to_string()))
                .unwrap_or_default()
        } else {
            Element::from_symbol(el_text).unwrap_or_default()
        };
        let chain_key = (chain.clone(), seg.clone());
        if cur_chain.as_ref() != Some(&chain_key) {
            let m = s.models.number.len() as u32 - 1;
            let r = s.residues.name.len() as u32;
            s.chains.label.push(chain.clone());
            s.chains.author.push(chain.clone());
            s.chains.entity.push(None);
            s.chains.residues.push(r..r);
            s.chains.model.push(m);
            s.chains.segment.push(seg.clone());
            s.models.chains.last_mut().unwrap().end += 1;
            cur_chain = Some(chain_key);
            cur_res = None;
        }
        let res_key = (resname.clone(), seq.clone(), icode.clone());
        if cur_res.as_ref() != Some(&res_key) {
            let a = s.atoms.name.len() as u32;
            let c = s.chains.label.len() as u32 - 1;
            s.residues.name.push(resname.clone());
            s.residues.seq_id.push(seq.parse().unwrap_or(0));
            s.residues
                .insertion_code
                .push(icode.chars().next().unwrap_or(' '));
            s.residues.hetero.push(hetero);
            s.residues.secondary.push(Default::default());
            s.residues.atoms.push(a..a);
            s.residues.chain.push(c);
            s.chains.residues.last_mut().unwrap().end += 1;
            cur_res = Some(res_key);
        }
        let r = s.residues.name.len() as u32 - 1;
        s.residues.atoms.last_mut().unwrap().end += 1;
        s.atoms.position.push([x, y, z]);
        s.atoms.element.push(element);
        s.atoms.name.push(name);
        s.atoms.alt_loc.push(alt);
        s.atoms.occupancy.push(occ);
        s.atoms.b_factor.push(beta);
        s.atoms.formal_charge.push(0);
        s.atoms
            .serial
            .push(col(line, 7, 11).trim().parse().unwrap_or(0));
        s.atoms.residue.push(r);
    }
    s
}
