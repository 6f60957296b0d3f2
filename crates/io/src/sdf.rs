//! MDL molfile / SD file reader (CTfile V2000 and V3000), one [`SdfRecord`] per `$$$$` record.
//!
//! Each record becomes a [`Structure`] with one model, one chain `A` and one residue `UNL`
//! (as RDKit names unknown ligands); bonds come from the file with their orders (aromatic = 4),
//! formal charges from `M  CHG` (which, per the spec, supersedes the atom block's charge field)
//! or from the atom block, and `> <name>` data items go to [`SdfRecord::properties`].
//! [`write`] writes records back (V2000, V3000 when large or asked for).

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{BondOrder, Element, Structure};

use crate::molcommon::{
    capped, parse_count, parse_f32, parse_i64, push_bond, text_of, AtomIn, HierarchyBuilder, Lines,
};
use crate::{IoError, Result};

/// One molecule of an SD file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SdfRecord {
    /// The molecule; `title` is header line 1.
    pub structure: Structure,
    /// Header line 2 (program, date, dimensionality).
    pub program: String,
    /// Header line 3 (free comment).
    pub comment: String,
    /// Whether the record was V3000.
    pub v3000: bool,
    /// Data items `> <name>` with their (possibly multi-line) values, in file order.
    pub properties: Vec<(String, String)>,
}

impl SdfRecord {
    /// Value of the first data item with this name.
    pub fn property(&self, name: &str) -> Option<&str> {
        self.properties
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A fixed-width column of a line, empty when the line is shorter.
fn col(line: &str, a: usize, b: usize) -> &str {
    let n = line.len();
    line.get(a.min(n)..b.min(n)).unwrap_or("")
}

fn element_of(sym: &str) -> Element {
    Element::from_symbol(sym).unwrap_or(Element::UNKNOWN)
}

fn order_of(code: i64) -> BondOrder {
    match code {
        1 => BondOrder::Single,
        2 => BondOrder::Double,
        3 => BondOrder::Triple,
        4 => BondOrder::Aromatic,
        _ => BondOrder::Unknown,
    }
}

/// The atom block's charge code (0 none, 1 = +3 … 7 = −3, 4 doublet radical).
fn charge_code(code: i64) -> i8 {
    match code {
        1 => 3,
        2 => 2,
        3 => 1,
        5 => -1,
        6 => -2,
        7 => -3,
        _ => 0,
    }
}

struct Mol {
    b: HierarchyBuilder,
    bonds: Vec<ferromol_data::Bond>,
}

impl Mol {
    fn atom(&mut self, sym: &str, pos: [f32; 3], charge: i8) {
        let serial = self.b.s.atoms.position.len() as i64 + 1;
        self.b.push(AtomIn {
            name: sym,
            element: element_of(sym),
            position: pos,
            formal_charge: charge,
            serial,
            res_name: "UNL",
            res_seq: 1,
            icode: ' ',
            chain: "A",
            segment: "",
        });
    }
}

fn bond_index(v: i64, n: usize, path: &Path, line: u64) -> Result<u32> {
    if v < 1 || v as usize > n {
        return Err(IoError::at_line(
            path,
            line,
            format!("bond names atom {v}, the molecule has {n} atoms"),
        ));
    }
    Ok(v as u32 - 1)
}

fn v2000(lines: &mut Lines<'_>, counts: &str, path: &Path, mol: &mut Mol) -> Result<()> {
    let cl = lines.line;
    let na = parse_count(col(counts, 0, 3), path, cl, "atom count")?;
    let nb = parse_count(col(counts, 3, 6), path, cl, "bond count")?;
    let cap = capped(na, lines.rest().len(), 32);
    mol.b = HierarchyBuilder::new(cap);
    for i in 0..na {
        let l = lines.next().ok_or_else(|| {
            IoError::at_line(
                path,
                cl + 1 + i as u64,
                format!("file ends after {i} of {na} atoms"),
            )
        })?;
        let ln = lines.line;
        let x = parse_f32(col(l, 0, 10), path, ln, "x coordinate")?;
        let y = parse_f32(col(l, 10, 20), path, ln, "y coordinate")?;
        let z = parse_f32(col(l, 20, 30), path, ln, "z coordinate")?;
        let sym = col(l, 31, 34).trim();
        let chg = col(l, 36, 39).trim();
        let chg = if chg.is_empty() {
            0
        } else {
            parse_i64(chg, path, ln, "charge code")?
        };
        mol.atom(sym, [x, y, z], charge_code(chg));
    }
    mol.bonds.reserve(capped(nb, lines.rest().len(), 12));
    for i in 0..nb {
        let l = lines.next().ok_or_else(|| {
            IoError::at_line(
                path,
                lines.line + 1,
                format!("file ends after {i} of {nb} bonds"),
            )
        })?;
        let ln = lines.line;
        let a = bond_index(
            parse_i64(col(l, 0, 3), path, ln, "bond atom")?,
            na,
            path,
            ln,
        )?;
        let b = bond_index(
            parse_i64(col(l, 3, 6), path, ln, "bond atom")?,
            na,
            path,
            ln,
        )?;
        let t = parse_i64(col(l, 6, 9), path, ln, "bond type")?;
        push_bond(&mut mol.bonds, a, b, order_of(t));
    }
    // Properties block.
    let mut charges_reset = false;
    loop {
        let l = lines
            .next()
            .ok_or_else(|| IoError::at_line(path, lines.line + 1, "file ends before M  END"))?;
        let ln = lines.line;
        if l.starts_with("M  END") {
            return Ok(());
        }
        if l.starts_with("$$$$") {
            return Err(IoError::at_line(path, ln, "record ends before M  END"));
        }
        if l.starts_with("M  CHG") || l.starts_with("M  RAD") {
            if !charges_reset {
                mol.b.s.atoms.formal_charge.iter_mut().for_each(|c| *c = 0);
                charges_reset = true;
            }
            if l.starts_with("M  RAD") {
                continue;
            }
            let f: Vec<&str> = l[6..].split_whitespace().collect();
            let n = f
                .first()
                .map_or(Ok(0), |s| parse_count(s, path, ln, "M  CHG count"))?;
            // Compared by division: a huge count must not overflow `1 + 2 * n`.
            if n > f.len().saturating_sub(1) / 2 {
                return Err(IoError::at_line(
                    path,
                    ln,
                    "M  CHG has fewer pairs than it says",
                ));
            }
            for k in 0..n {
                let a = bond_index(parse_i64(f[1 + 2 * k], path, ln, "atom")?, na, path, ln)?;
                let v = parse_i64(f[2 + 2 * k], path, ln, "charge")?;
                mol.b.s.atoms.formal_charge[a as usize] = v.clamp(-127, 127) as i8;
            }
        } else if l.starts_with("A  ") || l.starts_with("G  ") {
            // Atom alias and group abbreviation: their text is on the next line.
            lines.next();
        }
    }
}

/// Reads V3000 logical lines (joining `-` continuations) after `M  V30 `.
fn v30_line<'a>(lines: &mut Lines<'a>, path: &Path) -> Result<(String, u64)> {
    let mut out = String::new();
    loop {
        let l = lines
            .next()
            .ok_or_else(|| IoError::at_line(path, lines.line + 1, "file ends inside V3000 CTAB"))?;
        let ln = lines.line;
        let Some(body) = l.strip_prefix("M  V30 ") else {
            if l.starts_with("M  END") {
                return Err(IoError::at_line(path, ln, "M  END inside V3000 CTAB"));
            }
            return Err(IoError::at_line(path, ln, "expected an `M  V30` line"));
        };
        let body = body.trim_end();
        if let Some(head) = body.strip_suffix('-') {
            out.push_str(head);
        } else {
            out.push_str(body);
            return Ok((out, ln));
        }
    }
}

/// Splits a V3000 line into fields, keeping quoted strings and bracketed lists whole.
fn v30_fields(s: &str) -> Vec<&str> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        while i < b.len() && b[i] == b' ' {
            i += 1;
        }
        let st = i;
        let mut depth = 0;
        let mut quoted = false;
        while i < b.len() && (quoted || depth > 0 || b[i] != b' ') {
            match b[i] {
                b'"' => quoted = !quoted,
                b'(' | b'[' if !quoted => depth += 1,
                b')' | b']' if !quoted && depth > 0 => depth -= 1,
                _ => {}
            }
            i += 1;
        }
        if i > st {
            out.push(&s[st..i]);
        }
    }
    out
}

fn v3000(lines: &mut Lines<'_>, path: &Path, mol: &mut Mol) -> Result<()> {
    let mut index: HashMap<i64, u32> = HashMap::new();
    let mut section = "";
    loop {
        let (l, ln) = v30_line(lines, path)?;
        let f = v30_fields(&l);
        match f.as_slice() {
            ["BEGIN", "CTAB", ..] => {}
            ["END", "CTAB", ..] => break,
            ["COUNTS", na, ..] => {
                let na = parse_count(na, path, ln, "atom count")?;
                mol.b = HierarchyBuilder::new(capped(na, lines.rest().len(), 24));
            }
            ["BEGIN", s, ..] => {
                section = match *s {
                    "ATOM" => "ATOM",
                    "BOND" => "BOND",
                    _ => "other",
                }
            }
            ["END", ..] => section = "",
            [idx, sym, x, y, z, _map, rest @ ..] if section == "ATOM" => {
                let idx = parse_i64(idx, path, ln, "atom index")?;
                let pos = [
                    parse_f32(x, path, ln, "x coordinate")?,
                    parse_f32(y, path, ln, "y coordinate")?,
                    parse_f32(z, path, ln, "z coordinate")?,
                ];
                let mut chg = 0i8;
                for kv in rest {
                    if let Some(v) = kv.strip_prefix("CHG=") {
                        chg = parse_i64(v, path, ln, "CHG")?.clamp(-127, 127) as i8;
                    }
                }
                let n = mol.b.s.atoms.position.len() as u32;
                if index.insert(idx, n).is_some() {
                    return Err(IoError::at_line(
                        path,
                        ln,
                        format!("atom index {idx} twice"),
                    ));
                }
                mol.atom(sym.trim_matches('"'), pos, chg);
            }
            [_, t, a, b, ..] if section == "BOND" => {
                let t = parse_i64(t, path, ln, "bond type")?;
                let get = |s: &str| -> Result<u32> {
                    let v = parse_i64(s, path, ln, "bond atom")?;
                    index.get(&v).copied().ok_or_else(|| {
                        IoError::at_line(path, ln, format!("bond names unknown atom {v}"))
                    })
                };
                let (a, b) = (get(a)?, get(b)?);
                push_bond(&mut mol.bonds, a, b, order_of(t));
            }
            _ if section == "ATOM" || section == "BOND" => {
                return Err(IoError::at_line(path, ln, format!("short {section} line")));
            }
            _ => {}
        }
    }
    // Skip anything else (collections, SGROUPs outside CTAB) up to M  END.
    loop {
        let l = lines
            .next()
            .ok_or_else(|| IoError::at_line(path, lines.line + 1, "file ends before M  END"))?;
        if l.starts_with("M  END") {
            return Ok(());
        }
        if l.starts_with("$$$$") {
            return Err(IoError::at_line(
                path,
                lines.line,
                "record ends before M  END",
            ));
        }
    }
}

/// Reads the data items after `M  END` up to `$$$$` (or the end of the file).
fn data_items(lines: &mut Lines<'_>, props: &mut Vec<(String, String)>) {
    while let Some(l) = lines.next() {
        if l.starts_with("$$$$") {
            return;
        }
        if !l.starts_with('>') {
            continue;
        }
        let name = match (l.find('<'), l.rfind('>')) {
            (Some(a), Some(b)) if b > a => l[a + 1..b].to_string(),
            _ => l[1..].trim().to_string(),
        };
        let mut value = String::new();
        let mut end = false;
        for v in lines.by_ref() {
            if v.trim().is_empty() {
                break;
            }
            if v.starts_with("$$$$") {
                end = true;
                break;
            }
            if !value.is_empty() {
                value.push('\n');
            }
            value.push_str(v);
        }
        props.push((name, value));
        if end {
            return;
        }
    }
}

/// Reads every record of an SD file (or a single molfile).
pub fn read(bytes: &[u8], path: &Path) -> Result<Vec<SdfRecord>> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let mut out = Vec::new();
    while let Some(title) = lines.next() {
        // Trailing whitespace after the last `$$$$` is not a record.
        if title.trim().is_empty() && lines.rest().trim().is_empty() {
            break;
        }
        let start = lines.line;
        let program = lines
            .next()
            .ok_or_else(|| IoError::at_line(path, start + 1, "file ends inside the header"))?;
        let comment = lines
            .next()
            .ok_or_else(|| IoError::at_line(path, start + 2, "file ends inside the header"))?;
        let counts = lines
            .next()
            .ok_or_else(|| IoError::at_line(path, start + 3, "file ends before the counts line"))?;
        let mut mol = Mol {
            b: HierarchyBuilder::new(0),
            bonds: Vec::new(),
        };
        let v3 = col(counts, 33, 39).trim() == "V3000" || counts.trim_end().ends_with("V3000");
        if v3 {
            v3000(&mut lines, path, &mut mol)?;
        } else {
            v2000(&mut lines, counts, path, &mut mol)?;
        }
        let mut rec = SdfRecord {
            program: program.to_string(),
            comment: comment.to_string(),
            v3000: v3,
            ..Default::default()
        };
        data_items(&mut lines, &mut rec.properties);
        let mut s = mol.b.finish();
        if s.models.number.is_empty() {
            // An atomless record still gets its model so the hierarchy is complete.
            s.models.number.push(1);
            s.models.chains.push(0..0);
        }
        s.title = title.trim().to_string();
        s.bonds = mol.bonds;
        s.bonds_from_file = true;
        rec.structure = s;
        out.push(rec);
    }
    if out.is_empty() {
        return Err(IoError::whole(path, "no molecule found (empty file)"));
    }
    Ok(out)
}

fn bond_code(o: BondOrder) -> u8 {
    match o {
        BondOrder::Single => 1,
        BondOrder::Double => 2,
        BondOrder::Triple => 3,
        BondOrder::Aromatic => 4,
        // "Any" query bond: the order is not known.
        BondOrder::Unknown => 8,
    }
}

fn symbol_of(e: Element) -> &'static str {
    if e == Element::UNKNOWN {
        "*"
    } else {
        e.symbol()
    }
}

/// Writes records as an SD file: V2000, or V3000 for molecules over 999 atoms or bonds.
pub fn write(records: &[SdfRecord]) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    for r in records {
        let s = &r.structure;
        let na = s.atom_count();
        let nb = s.bonds.len();
        let one_line = |t: &str| t.replace(['\n', '\r'], " ");
        let _ = writeln!(out, "{}", one_line(&s.title));
        let program = if r.program.is_empty() {
            "  ferromol          3D"
        } else {
            &r.program
        };
        let _ = writeln!(out, "{}", one_line(program));
        let _ = writeln!(out, "{}", one_line(&r.comment));
        let charge = |i: usize| s.atoms.formal_charge.get(i).copied().unwrap_or(0);
        let element = |i: usize| s.atoms.element.get(i).copied().unwrap_or_default();
        if na <= 999 && nb <= 999 && !r.v3000 {
            let _ = writeln!(out, "{na:>3}{nb:>3}  0  0  0  0  0  0  0  0999 V2000");
            for (i, p) in s.atoms.position.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "{:>10.4}{:>10.4}{:>10.4} {:<3} 0  0  0  0  0  0  0  0  0  0  0  0",
                    p[0],
                    p[1],
                    p[2],
                    symbol_of(element(i))
                );
            }
            for b in &s.bonds {
                let _ = writeln!(
                    out,
                    "{:>3}{:>3}{:>3}  0  0  0  0",
                    b.a + 1,
                    b.b + 1,
                    bond_code(b.order)
                );
            }
            let charged: Vec<(usize, i8)> = (0..na)
                .map(|i| (i, charge(i)))
                .filter(|c| c.1 != 0)
                .collect();
            for chunk in charged.chunks(8) {
                let _ = write!(out, "M  CHG{:>3}", chunk.len());
                for (i, c) in chunk {
                    let _ = write!(out, " {:>3} {:>3}", i + 1, c);
                }
                out.push('\n');
            }
        } else {
            let _ = writeln!(out, "  0  0  0     0  0            999 V3000");
            let _ = writeln!(out, "M  V30 BEGIN CTAB");
            let _ = writeln!(out, "M  V30 COUNTS {na} {nb} 0 0 0");
            let _ = writeln!(out, "M  V30 BEGIN ATOM");
            for (i, p) in s.atoms.position.iter().enumerate() {
                let _ = write!(
                    out,
                    "M  V30 {} {} {} {} {} 0",
                    i + 1,
                    symbol_of(element(i)),
                    p[0],
                    p[1],
                    p[2]
                );
                if charge(i) != 0 {
                    let _ = write!(out, " CHG={}", charge(i));
                }
                out.push('\n');
            }
            let _ = writeln!(out, "M  V30 END ATOM");
            let _ = writeln!(out, "M  V30 BEGIN BOND");
            for (k, b) in s.bonds.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "M  V30 {} {} {} {}",
                    k + 1,
                    bond_code(b.order),
                    b.a + 1,
                    b.b + 1
                );
            }
            let _ = writeln!(out, "M  V30 END BOND");
            let _ = writeln!(out, "M  V30 END CTAB");
        }
        let _ = writeln!(out, "M  END");
        for (k, v) in &r.properties {
            let _ = writeln!(out, "> <{k}>");
            for line in v.lines().filter(|l| !l.trim().is_empty()) {
                let _ = writeln!(out, "{line}");
            }
            out.push('\n');
        }
        let _ = writeln!(out, "$$$$");
    }
    out
}
