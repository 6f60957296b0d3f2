//! PDB writer: fixed columns, hybrid-36 serials and residue numbers past the decimal widths.

use std::fmt::Write as _;

use ferromol_data::{SecondaryStructure, Structure};

use super::hy36;

/// Writes `s` as PDB text (every model, CRYST1, TITLE, HELIX/SHEET and CONECT of the first model).
pub fn write(s: &Structure) -> String {
    let mut out = String::with_capacity(s.atom_count() * 81 + 1024);
    write_header(&mut out, s);
    let multi = s.model_count() > 1;
    // Serial written for each atom of the first model, for CONECT.
    let mut first_serials: Vec<i64> = Vec::new();
    for m in 0..s.model_count() {
        if multi {
            let _ = writeln!(out, "MODEL     {:>4}", s.models.number[m]);
        }
        let mut serial: i64 = 0;
        let chains = s.models.chains[m].clone();
        for c in chains.clone() {
            let c = c as usize;
            let chain_id = s.chains.author[c].chars().next().unwrap_or(' ');
            let seg = &s.chains.segment[c];
            let res = s.chains.residues[c].clone();
            for r in res.clone() {
                let r = r as usize;
                let rec = if s.residues.hetero[r] {
                    "HETATM"
                } else {
                    "ATOM  "
                };
                let rname = &s.residues.name[r];
                let rname4 = if rname.len() <= 3 {
                    format!("{rname:>3} ")
                } else {
                    format!("{:<4}", clip(rname, 4))
                };
                let seq =
                    hy36::encode(s.residues.seq_id[r] as i64, 4).unwrap_or_else(|| "****".into());
                let icode = s.residues.insertion_code[r];
                for a in s.residues.atoms[r].clone() {
                    let a = a as usize;
                    serial += 1;
                    if m == 0 {
                        first_serials.push(serial);
                    }
                    let el = s.atoms.element[a];
                    let sym = if el.0 == 0 { "" } else { el.symbol() };
                    let name = atom_name_field(&s.atoms.name[a], sym);
                    let p = s.atoms.position[a];
                    let q = s.atoms.formal_charge[a];
                    let charge = match q {
                        0 => String::new(),
                        q if q > 0 => format!("{q}+"),
                        q => format!("{}-", -(q as i32)),
                    };
                    let alt = match s.atoms.alt_loc[a] {
                        '\0' => ' ',
                        c => c,
                    };
                    let _ = writeln!(
                        out,
                        "{rec}{:>5} {name}{alt}{rname4}{chain_id}{seq}{icode}   {:8.3}{:8.3}{:8.3}{:6.2}{:6.2}      {:<4}{:>2}{:>2}",
                        hy36::encode(serial, 5).unwrap_or_else(|| "*****".into()),
                        p[0],
                        p[1],
                        p[2],
                        s.atoms.occupancy[a],
                        s.atoms.b_factor[a],
                        clip(seg, 4),
                        sym.to_ascii_uppercase(),
                        charge
                    );
                }
            }
            let next_same = c + 1 < chains.end as usize
                && s.chains.author[c + 1] == s.chains.author[c]
                && s.chains.segment[c + 1] == *seg;
            let polymer = !res.is_empty() && !s.residues.hetero[res.start as usize];
            if (next_same || polymer) && !res.is_empty() {
                let last = res.end as usize - 1;
                serial += 1;
                let _ = writeln!(
                    out,
                    "TER   {:>5}      {:>3} {chain_id}{}{}",
                    hy36::encode(serial, 5).unwrap_or_else(|| "*****".into()),
                    s.residues.name[last],
                    hy36::encode(s.residues.seq_id[last] as i64, 4)
                        .unwrap_or_else(|| "****".into()),
                    s.residues.insertion_code[last]
                );
            }
        }
        if multi {
            out.push_str("ENDMDL\n");
        }
    }
    write_conect(&mut out, s, &first_serials);
    out.push_str("END\n");
    out
}

/// Writes `s` as PDB text into `w`.
pub fn write_to(s: &Structure, w: &mut impl std::io::Write) -> std::io::Result<()> {
    w.write_all(write(s).as_bytes())
}

/// Columns 13-16: one-letter elements start in column 14, as the PDB aligns names.
fn atom_name_field(name: &str, sym: &str) -> String {
    if name.len() >= 4 {
        clip(name, 4).to_string()
    } else if sym.len() == 2
        && name
            .to_ascii_uppercase()
            .starts_with(&sym.to_ascii_uppercase())
    {
        format!("{name:<4}")
    } else {
        format!(" {name:<3}")
    }
}

fn write_header(out: &mut String, s: &Structure) {
    if !s.title.is_empty() {
        let chars: Vec<char> = s.title.chars().collect();
        for (i, chunk) in chars.chunks(69).enumerate() {
            let t: String = chunk.iter().collect();
            if i == 0 {
                let _ = writeln!(out, "TITLE     {t}");
            } else {
                let _ = writeln!(out, "TITLE   {:>2} {t}", i + 1);
            }
        }
    }
    if let Some(c) = &s.cell {
        let _ = writeln!(
            out,
            "CRYST1{:9.3}{:9.3}{:9.3}{:7.2}{:7.2}{:7.2} {:<11}{:>4}",
            c.lengths[0],
            c.lengths[1],
            c.lengths[2],
            c.angles[0],
            c.angles[1],
            c.angles[2],
            c.space_group,
            1
        );
    }
    write_secondary(out, s);
}

fn write_secondary(out: &mut String, s: &Structure) {
    let residues = s.model_residues(0);
    let mut helix = 0;
    let mut strand = 0;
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
        let cid = s.chains.author[chain as usize]
            .chars()
            .next()
            .unwrap_or(' ');
        let seq = |i: usize| {
            hy36::encode(s.residues.seq_id[i] as i64, 4).unwrap_or_else(|| "****".into())
        };
        let class = match kind {
            SecondaryStructure::Helix => Some(1),
            SecondaryStructure::HelixPi => Some(3),
            SecondaryStructure::Helix310 => Some(5),
            _ => None,
        };
        let (rb, re) = (&s.residues.name[r], &s.residues.name[e]);
        let (ib, ie) = (s.residues.insertion_code[r], s.residues.insertion_code[e]);
        if let Some(class) = class {
            helix += 1;
            let _ = writeln!(
                out,
                "HELIX  {helix:>3} {helix:>3} {rb:>3} {cid} {}{ib} {re:>3} {cid} {}{ie}{class:>2}",
                seq(r),
                seq(e)
            );
        } else if kind == SecondaryStructure::Strand {
            strand += 1;
            let _ = writeln!(
                out,
                "SHEET  {strand:>3} {strand:>3} 1 {rb:>3} {cid}{}{ib} {re:>3} {cid}{}{ie} 0",
                seq(r),
                seq(e)
            );
        }
        r = e + 1;
    }
}

fn write_conect(out: &mut String, s: &Structure, serials: &[i64]) {
    if s.bonds.is_empty() || serials.is_empty() {
        return;
    }
    let n = serials.len();
    let mut partners: Vec<Vec<u32>> = vec![Vec::new(); n];
    for b in &s.bonds {
        let (a, c) = (b.a as usize, b.b as usize);
        if a < n && c < n {
            partners[a].push(c as u32);
            partners[c].push(a as u32);
        }
    }
    for (a, list) in partners.iter().enumerate() {
        for chunk in list.chunks(4) {
            let _ = write!(out, "CONECT{:>5}", enc(serials[a]));
            for &p in chunk {
                let _ = write!(out, "{:>5}", enc(serials[p as usize]));
            }
            out.push('\n');
        }
    }
}

fn enc(v: i64) -> String {
    hy36::encode(v, 5).unwrap_or_else(|| "*****".into())
}

/// The first `n` characters of `s` (never splitting a character).
fn clip(s: &str, n: usize) -> &str {
    match s.char_indices().nth(n) {
        Some((i, _)) => &s[..i],
        None => s,
    }
}
