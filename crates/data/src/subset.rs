//! Extracting the atoms a selection picked into a structure of their own.

use crate::structure::{Bond, Structure};

impl Structure {
    /// The structure made of the atoms where `keep` is true, hierarchy, bonds, cell, entities and
    /// assemblies carried over. Residues, chains and models that lose all atoms disappear.
    pub fn subset(&self, keep: &[bool]) -> Structure {
        assert_eq!(keep.len(), self.atom_count(), "one flag per atom");
        let mut out = Structure {
            title: self.title.clone(),
            bonds_from_file: self.bonds_from_file,
            entities: self.entities.clone(),
            cell: self.cell.clone(),
            assemblies: self.assemblies.clone(),
            crystal_operators: self.crystal_operators.clone(),
            instancing: self.instancing.clone(),
            ..Structure::default()
        };
        let mut new_index = vec![u32::MAX; keep.len()];
        let (a, r, c, m) = (&self.atoms, &self.residues, &self.chains, &self.models);
        for mi in 0..self.model_count() {
            let model_start = out.chains.label.len() as u32;
            for ci in m.chains[mi].clone() {
                let ci = ci as usize;
                let chain_start = out.residues.name.len() as u32;
                for ri in c.residues[ci].clone() {
                    let ri = ri as usize;
                    let atom_start = out.atoms.position.len() as u32;
                    let residue_index = out.residues.name.len() as u32;
                    for ai in r.atoms[ri].clone() {
                        let ai = ai as usize;
                        if !keep[ai] {
                            continue;
                        }
                        new_index[ai] = out.atoms.position.len() as u32;
                        let o = &mut out.atoms;
                        o.position.push(a.position[ai]);
                        o.element.push(a.element[ai]);
                        o.name.push(a.name[ai].clone());
                        o.alt_loc.push(a.alt_loc[ai]);
                        o.occupancy.push(a.occupancy[ai]);
                        o.b_factor.push(a.b_factor[ai]);
                        o.formal_charge.push(a.formal_charge[ai]);
                        o.serial.push(a.serial[ai]);
                        o.residue.push(residue_index);
                    }
                    let atom_end = out.atoms.position.len() as u32;
                    if atom_end == atom_start {
                        continue;
                    }
                    let o = &mut out.residues;
                    o.name.push(r.name[ri].clone());
                    o.seq_id.push(r.seq_id[ri]);
                    o.insertion_code.push(r.insertion_code[ri]);
                    o.hetero.push(r.hetero[ri]);
                    o.secondary.push(r.secondary[ri]);
                    o.atoms.push(atom_start..atom_end);
                    o.chain.push(out.chains.label.len() as u32);
                }
                let chain_end = out.residues.name.len() as u32;
                if chain_end == chain_start {
                    continue;
                }
                let o = &mut out.chains;
                o.label.push(c.label[ci].clone());
                o.author.push(c.author[ci].clone());
                o.entity.push(c.entity[ci]);
                o.segment.push(c.segment[ci].clone());
                o.residues.push(chain_start..chain_end);
                o.model.push(out.models.number.len() as u32);
            }
            let model_end = out.chains.label.len() as u32;
            if model_end > model_start {
                out.models.number.push(m.number[mi]);
                out.models.chains.push(model_start..model_end);
            }
        }
        out.bonds = self
            .bonds
            .iter()
            .filter(|b| keep[b.a as usize] && keep[b.b as usize])
            .map(|b| Bond {
                a: new_index[b.a as usize],
                b: new_index[b.b as usize],
                order: b.order,
            })
            .collect();
        out
    }
}
