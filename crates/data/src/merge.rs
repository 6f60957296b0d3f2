//! Joining structures as the models of one (multi-record SDF/MOL2 files, ensembles).

use crate::structure::{Bond, Structure};

/// Appends `other`'s models after `base`'s, renumbering models from `base`'s last number + 1.
pub fn append_models(base: &mut Structure, other: &Structure) {
    let (atom0, res0, chain0, model0) = (
        base.atom_count() as u32,
        base.residue_count() as u32,
        base.chain_count() as u32,
        base.model_count() as u32,
    );
    let next_number = base.models.number.iter().copied().max().unwrap_or(0) + 1;
    let a = &mut base.atoms;
    let o = &other.atoms;
    a.position.extend_from_slice(&o.position);
    a.element.extend_from_slice(&o.element);
    a.name.extend(o.name.iter().cloned());
    a.alt_loc.extend_from_slice(&o.alt_loc);
    a.occupancy.extend_from_slice(&o.occupancy);
    a.b_factor.extend_from_slice(&o.b_factor);
    a.formal_charge.extend_from_slice(&o.formal_charge);
    a.serial.extend_from_slice(&o.serial);
    a.residue.extend(o.residue.iter().map(|r| r + res0));
    let r = &mut base.residues;
    let or = &other.residues;
    r.name.extend(or.name.iter().cloned());
    r.seq_id.extend_from_slice(&or.seq_id);
    r.insertion_code.extend_from_slice(&or.insertion_code);
    r.hetero.extend_from_slice(&or.hetero);
    r.secondary.extend_from_slice(&or.secondary);
    r.atoms
        .extend(or.atoms.iter().map(|x| x.start + atom0..x.end + atom0));
    r.chain.extend(or.chain.iter().map(|c| c + chain0));
    let c = &mut base.chains;
    let oc = &other.chains;
    c.label.extend(oc.label.iter().cloned());
    c.author.extend(oc.author.iter().cloned());
    c.entity.extend_from_slice(&oc.entity);
    c.segment.extend(oc.segment.iter().cloned());
    c.residues
        .extend(oc.residues.iter().map(|x| x.start + res0..x.end + res0));
    c.model.extend(oc.model.iter().map(|m| m + model0));
    let m = &mut base.models;
    for (i, range) in other.models.chains.iter().enumerate() {
        m.number.push(next_number + i as i32);
        m.chains.push(range.start + chain0..range.end + chain0);
    }
    base.bonds.extend(other.bonds.iter().map(|b| Bond {
        a: b.a + atom0,
        b: b.b + atom0,
        order: b.order,
    }));
    base.bonds_from_file |= other.bonds_from_file;
}

/// One structure holding each input as a model, in order.
pub fn concat_models(parts: impl IntoIterator<Item = Structure>) -> Structure {
    let mut iter = parts.into_iter();
    let Some(mut base) = iter.next() else {
        return Structure::default();
    };
    for s in iter {
        append_models(&mut base, &s);
    }
    base
}
