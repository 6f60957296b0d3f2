//! LAMMPS data file (`read_data` input) and text dump (`dump atom` / `dump custom`) readers.
//!
//! Data files: the header counts and box (`xlo xhi`, …, `xy xz yz`), `Masses`, `Atoms`
//! (styles atomic, charge, molecular/bond/angle, full, sphere, ellipsoid, peri, body, dipole,
//! dpd, line, tri, electron, hybrid; taken from the `Atoms # style` comment, else guessed from
//! the column count), `Velocities` and `Bonds`.
//! Atoms are sorted by id; molecule ids become residues (numbered by mol id, named `MOL`) in
//! one chain `A`; atom names and types are the type numbers; elements come from the type masses
//! (within 0.1 amu; a mass of exactly 1, the Lennard-Jones reduced unit, gives no element).
//!
//! Dumps: every `ITEM: TIMESTEP` block is a frame; positions are sorted by atom id and taken
//! from `x y z`, else scaled `xs ys zs`, else unwrapped `xu yu zu`, else `xsu ysu zsu`
//! (MDAnalysis's "auto" order), scaled ones converted with the (triclinic) box.

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{BondOrder, Element, Structure};

use crate::molcommon::{
    capped, element_from_mass, fields, parse_count, parse_f32, parse_f64, parse_i64, push_bond,
    text_of, AtomIn, HierarchyBuilder, Lines,
};
use crate::psf::Topology;
use crate::{IoError, Result};
use ferromol_data::cell_from_vectors;

/// A simulation box: lower corner and the three edge vectors (a along x, b in the xy plane).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LammpsBox {
    /// (xlo, ylo, zlo).
    pub origin: [f32; 3],
    /// Rows a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz).
    pub vectors: [[f32; 3]; 3],
}

impl LammpsBox {
    fn from_bounds(lo: [f64; 3], hi: [f64; 3], tilt: [f64; 3]) -> Self {
        let [xy, xz, yz] = tilt;
        LammpsBox {
            origin: lo.map(|v| v as f32),
            vectors: [
                [(hi[0] - lo[0]) as f32, 0.0, 0.0],
                [xy as f32, (hi[1] - lo[1]) as f32, 0.0],
                [xz as f32, yz as f32, (hi[2] - lo[2]) as f32],
            ],
        }
    }

    /// Cartesian position of fractional (scaled) coordinates.
    pub fn to_cartesian(&self, s: [f32; 3]) -> [f32; 3] {
        let v = &self.vectors;
        let mut p = self.origin;
        for (c, p) in p.iter_mut().enumerate() {
            *p += s[0] * v[0][c] + s[1] * v[1][c] + s[2] * v[2][c];
        }
        p
    }
}

/// A parsed LAMMPS data file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LammpsData {
    /// Atoms (sorted by id, positions in file units), charges, per-atom masses and type numbers;
    /// `structure.cell` holds the box lengths and angles.
    pub topology: Topology,
    /// The box.
    pub simbox: LammpsBox,
    /// Atom ids, in the (sorted) atom order.
    pub ids: Vec<i64>,
    /// Image flags (zero when the file has none).
    pub images: Vec<[i32; 3]>,
    /// Velocities, when the file has a `Velocities` section.
    pub velocities: Option<Vec<[f32; 3]>>,
    /// The atom style used (`full`, `atomic`…).
    pub atom_style: String,
}

#[derive(Clone, Copy)]
struct Style {
    mol: Option<usize>,
    typ: usize,
    q: Option<usize>,
    x: usize,
    ncols: usize,
}

fn style_of(name: &str) -> Option<Style> {
    let s = |mol, typ, q, x, ncols| Style {
        mol,
        typ,
        q,
        x,
        ncols,
    };
    Some(match name {
        "atomic" => s(None, 1, None, 2, 5),
        "charge" => s(None, 1, Some(2), 3, 6),
        "molecular" | "bond" | "angle" => s(Some(1), 2, None, 3, 6),
        "full" => s(Some(1), 2, Some(3), 4, 7),
        "sphere" | "ellipsoid" | "peri" | "body" => s(None, 1, None, 4, 7),
        "dipole" => s(None, 1, Some(2), 3, 9),
        "dpd" => s(None, 1, None, 3, 6),
        "line" | "tri" => s(Some(1), 2, None, 5, 8),
        "electron" => s(None, 1, Some(2), 5, 8),
        "hybrid" => s(None, 1, None, 2, 5),
        _ => return None,
    })
}

/// Section headers whose bodies carry one line per counted item.
fn is_section(word: &str) -> bool {
    word.as_bytes()
        .first()
        .is_some_and(|c| c.is_ascii_alphabetic())
}

/// One `Atoms` line: id, molecule, type, charge, position, image flags.
type AtomRow = (i64, i64, i64, f32, [f32; 3], [i32; 3]);

struct Header {
    natoms: usize,
    nbonds: usize,
    lo: [f64; 3],
    hi: [f64; 3],
    tilt: [f64; 3],
}

/// Reads a LAMMPS data file.
pub fn read_data(bytes: &[u8], path: &Path) -> Result<LammpsData> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    lines
        .next()
        .ok_or_else(|| IoError::whole(path, "empty file, expected a LAMMPS data header"))?;
    let mut h = Header {
        natoms: 0,
        nbonds: 0,
        lo: [0.0; 3],
        hi: [0.0; 3],
        tilt: [0.0; 3],
    };
    let mut seen_atoms = false;
    let mut section: Option<(&str, &str, u64)> = None;
    #[allow(clippy::while_let_on_iterator)]
    while let Some(l) = lines.next() {
        let ln = lines.line;
        let body = l.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            continue;
        }
        if is_section(body) {
            section = Some((body, l.split_once('#').map_or("", |x| x.1.trim()), ln));
            break;
        }
        let (f, n) = fields::<6>(body);
        let kw = &f[1..n];
        match kw {
            ["atoms"] => {
                h.natoms = parse_count(f[0], path, ln, "atom count")?;
                seen_atoms = true;
            }
            ["bonds"] => h.nbonds = parse_count(f[0], path, ln, "bond count")?,
            [_, "xlo", "xhi"] | [_, "ylo", "yhi"] | [_, "zlo", "zhi"] => {
                let k = match f[2] {
                    "xlo" => 0,
                    "ylo" => 1,
                    _ => 2,
                };
                h.lo[k] = parse_f64(f[0], path, ln, "box bound")?;
                h.hi[k] = parse_f64(f[1], path, ln, "box bound")?;
            }
            [_, _, "xy", "xz", "yz"] => {
                for (t, s) in h.tilt.iter_mut().zip(&f[..3]) {
                    *t = parse_f64(s, path, ln, "box tilt")?;
                }
            }
            _ => {}
        }
    }
    if !seen_atoms {
        return Err(IoError::whole(
            path,
            "no `N atoms` header line (not a LAMMPS data file)",
        ));
    }
    let simbox = LammpsBox::from_bounds(h.lo, h.hi, h.tilt);
    let cap = capped(h.natoms, lines.rest().len(), 10);
    let mut masses_by_type: HashMap<i64, f32> = HashMap::new();
    // (id, mol, type, q, pos, image)
    let mut atoms: Vec<AtomRow> = Vec::new();
    let mut vels: Vec<(i64, [f32; 3])> = Vec::new();
    let mut bonds: Vec<(u64, i64, i64)> = Vec::new();
    let mut style_name = String::new();
    while let Some((name, comment, header_ln)) = section.take() {
        // Body: lines up to the next section header.
        let mut rows: Vec<(u64, &str)> = Vec::new();
        #[allow(clippy::while_let_on_iterator)]
        while let Some(l) = lines.next() {
            let ln = lines.line;
            let body = l.split('#').next().unwrap_or("").trim();
            if body.is_empty() {
                continue;
            }
            if is_section(body) {
                section = Some((body, l.split_once('#').map_or("", |x| x.1.trim()), ln));
                break;
            }
            rows.push((ln, body));
        }
        match name {
            "Masses" => {
                for &(ln, r) in &rows {
                    let (f, n) = fields::<2>(r);
                    if n < 2 {
                        return Err(IoError::at_line(
                            path,
                            ln,
                            "Masses line needs type and mass",
                        ));
                    }
                    masses_by_type.insert(
                        parse_i64(f[0], path, ln, "atom type")?,
                        parse_f32(f[1], path, ln, "mass")?,
                    );
                }
            }
            "Atoms" => {
                if rows.len() != h.natoms {
                    return Err(IoError::at_line(
                        path,
                        header_ln,
                        format!(
                            "Atoms has {} lines, the header says {}",
                            rows.len(),
                            h.natoms
                        ),
                    ));
                }
                let first_cols = rows
                    .first()
                    .map_or(0, |r| r.1.split_ascii_whitespace().count());
                let style = match style_of(comment.split_whitespace().next().unwrap_or("")) {
                    Some(s) => {
                        style_name = comment.split_whitespace().next().unwrap_or("").to_string();
                        s
                    }
                    None => {
                        // By column count: 7 or 10 = full, 5 or 8 = atomic; 6 or 9 is charge when
                        // the third column is not an integer (a charge), else molecular.
                        let third_is_int = rows
                            .first()
                            .and_then(|r| r.1.split_ascii_whitespace().nth(2))
                            .is_some_and(|t| t.parse::<i64>().is_ok());
                        let guess = match first_cols {
                            5 | 8 => "atomic",
                            6 | 9 if !third_is_int => "charge",
                            6 | 9 => "molecular",
                            _ => "full",
                        };
                        style_name = guess.to_string();
                        style_of(guess).unwrap_or(Style {
                            mol: Some(1),
                            typ: 2,
                            q: Some(3),
                            x: 4,
                            ncols: 7,
                        })
                    }
                };
                atoms.reserve(cap);
                for &(ln, r) in &rows {
                    let (f, n) = fields::<12>(r);
                    if n < style.ncols {
                        return Err(IoError::at_line(
                            path,
                            ln,
                            format!(
                                "{style_name} atom line needs {} columns, has {n}",
                                style.ncols
                            ),
                        ));
                    }
                    let id = parse_i64(f[0], path, ln, "atom id")?;
                    let mol = match style.mol {
                        Some(k) => parse_i64(f[k], path, ln, "molecule id")?,
                        None => 0,
                    };
                    let typ = parse_i64(f[style.typ], path, ln, "atom type")?;
                    let q = match style.q {
                        Some(k) => parse_f32(f[k], path, ln, "charge")?,
                        None => 0.0,
                    };
                    let mut p = [0f32; 3];
                    for c in 0..3 {
                        p[c] = parse_f32(f[style.x + c], path, ln, "coordinate")?;
                    }
                    let mut img = [0i32; 3];
                    if n >= style.ncols + 3 {
                        for c in 0..3 {
                            img[c] = parse_i64(f[style.ncols + c], path, ln, "image flag")?
                                .clamp(i32::MIN as i64, i32::MAX as i64)
                                as i32;
                        }
                    }
                    atoms.push((id, mol, typ, q, p, img));
                }
            }
            "Velocities" => {
                for &(ln, r) in &rows {
                    let (f, n) = fields::<4>(r);
                    if n < 4 {
                        return Err(IoError::at_line(
                            path,
                            ln,
                            "Velocities line needs 4 columns",
                        ));
                    }
                    let id = parse_i64(f[0], path, ln, "atom id")?;
                    let mut v = [0f32; 3];
                    for c in 0..3 {
                        v[c] = parse_f32(f[1 + c], path, ln, "velocity")?;
                    }
                    vels.push((id, v));
                }
            }
            "Bonds" => {
                if rows.len() != h.nbonds {
                    return Err(IoError::at_line(
                        path,
                        header_ln,
                        format!(
                            "Bonds has {} lines, the header says {}",
                            rows.len(),
                            h.nbonds
                        ),
                    ));
                }
                for &(ln, r) in &rows {
                    let (f, n) = fields::<4>(r);
                    if n < 4 {
                        return Err(IoError::at_line(path, ln, "Bonds line needs 4 columns"));
                    }
                    bonds.push((
                        ln,
                        parse_i64(f[2], path, ln, "bond atom")?,
                        parse_i64(f[3], path, ln, "bond atom")?,
                    ));
                }
            }
            _ => {}
        }
    }
    if atoms.len() != h.natoms {
        return Err(IoError::whole(
            path,
            format!("{} atoms read, the header says {}", atoms.len(), h.natoms),
        ));
    }
    atoms.sort_by_key(|a| a.0);
    if let Some(w) = atoms.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(IoError::whole(
            path,
            format!("atom id {} appears twice", w[0].0),
        ));
    }
    let index = |id: i64| atoms.binary_search_by_key(&id, |a| a.0).ok();
    let mut b = HierarchyBuilder::new(atoms.len());
    let mut top = Topology::default();
    let mut out = LammpsData {
        simbox,
        atom_style: style_name,
        ..Default::default()
    };
    let mut name_buf = String::new();
    for &(id, mol, typ, q, p, img) in &atoms {
        name_buf.clear();
        name_buf.push_str(&typ.to_string());
        let mass = masses_by_type.get(&typ).copied().unwrap_or(0.0);
        let element = if mass == 1.0 {
            Element::UNKNOWN
        } else {
            element_from_mass(mass, 0.1).unwrap_or(Element::UNKNOWN)
        };
        b.push(AtomIn {
            name: &name_buf,
            element,
            position: p,
            formal_charge: 0,
            serial: id,
            res_name: "MOL",
            res_seq: mol.clamp(i32::MIN as i64, i32::MAX as i64) as i32,
            icode: ' ',
            chain: "A",
            segment: "",
        });
        top.charges.push(q);
        top.masses.push(mass);
        top.atom_types.push(name_buf.clone());
        out.ids.push(id);
        out.images.push(img);
    }
    let mut s = b.finish();
    if s.models.number.is_empty() {
        s.models.number.push(1);
        s.models.chains.push(0..0);
    }
    s.bonds.reserve(bonds.len());
    for (ln, x, y) in bonds {
        let look = |id: i64| {
            index(id)
                .ok_or_else(|| IoError::at_line(path, ln, format!("bond names unknown atom {id}")))
        };
        push_bond(
            &mut s.bonds,
            look(x)? as u32,
            look(y)? as u32,
            BondOrder::Unknown,
        );
    }
    s.bonds_from_file = true;
    s.cell = Some(cell_from_vectors(&simbox.vectors));
    if !vels.is_empty() {
        let mut v = vec![[0f32; 3]; atoms.len()];
        for (id, vel) in vels {
            let i = index(id)
                .ok_or_else(|| IoError::whole(path, format!("velocity for unknown atom {id}")))?;
            v[i] = vel;
        }
        out.velocities = Some(v);
    }
    top.structure = s;
    out.topology = top;
    Ok(out)
}

/// One dump frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DumpFrame {
    /// The `ITEM: TIMESTEP` value.
    pub timestep: i64,
    /// The box (for triclinic dumps rebuilt from the bounding box and tilts).
    pub simbox: LammpsBox,
    /// Positions in file units, sorted by atom id.
    pub positions: Vec<[f32; 3]>,
}

/// A parsed text dump.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LammpsDump {
    /// Atoms of the first frame (names = type numbers or the `element` column), sorted by id.
    pub structure: Structure,
    /// Atom ids of the first frame, sorted.
    pub ids: Vec<i64>,
    /// All frames, frame 0 included.
    pub frames: Vec<DumpFrame>,
    /// Which coordinate columns were used (`x`, `xs`, `xu` or `xsu`).
    pub coordinates: String,
}

fn expect_item<'a>(lines: &mut Lines<'a>, item: &str, path: &Path) -> Result<&'a str> {
    let l = lines.next().ok_or_else(|| {
        IoError::at_line(
            path,
            lines.line + 1,
            format!("file ends before ITEM: {item}"),
        )
    })?;
    let rest = l.trim_start().strip_prefix("ITEM:").map(str::trim_start);
    match rest {
        Some(r) if r.starts_with(item) => Ok(&r[item.len()..]),
        _ => Err(IoError::at_line(
            path,
            lines.line,
            format!("expected ITEM: {item}"),
        )),
    }
}

fn next_line<'a>(lines: &mut Lines<'a>, path: &Path, what: &str) -> Result<&'a str> {
    lines
        .next()
        .ok_or_else(|| IoError::at_line(path, lines.line + 1, format!("file ends before {what}")))
}

/// Reads every frame of a LAMMPS text dump; all frames must have the first frame's atom count.
pub fn read_dump(bytes: &[u8], path: &Path) -> Result<LammpsDump> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let mut out = LammpsDump::default();
    loop {
        // Skip blank lines between frames.
        let rest = lines.rest();
        if rest.trim().is_empty() {
            break;
        }
        // `dump_modify units/time yes` put ITEM: UNITS and ITEM: TIME before the timestep.
        loop {
            let mut peek = lines.clone();
            let item = peek.next().unwrap_or("").trim_start();
            let item = item.strip_prefix("ITEM:").map(str::trim);
            if matches!(item, Some("UNITS") | Some("TIME")) {
                lines.next();
                lines.next();
            } else {
                break;
            }
        }
        expect_item(&mut lines, "TIMESTEP", path)?;
        let l = next_line(&mut lines, path, "the timestep")?;
        let timestep = parse_i64(
            l.split_whitespace().next().unwrap_or(""),
            path,
            lines.line,
            "timestep",
        )?;
        expect_item(&mut lines, "NUMBER OF ATOMS", path)?;
        let l = next_line(&mut lines, path, "the atom count")?;
        let n = parse_count(l, path, lines.line, "atom count")?;
        if let Some(f) = out.frames.first() {
            if f.positions.len() != n {
                return Err(IoError::at_line(
                    path,
                    lines.line,
                    format!("frame has {n} atoms, the first frame {}", f.positions.len()),
                ));
            }
        }
        let flags = expect_item(&mut lines, "BOX BOUNDS", path)?;
        let triclinic = flags.split_whitespace().take(3).eq(["xy", "xz", "yz"]);
        let mut lo = [0f64; 3];
        let mut hi = [0f64; 3];
        let mut tilt = [0f64; 3];
        for k in 0..3 {
            let l = next_line(&mut lines, path, "the box bounds")?;
            let ln = lines.line;
            let (f, nf) = fields::<3>(l);
            if nf < if triclinic { 3 } else { 2 } {
                return Err(IoError::at_line(path, ln, "box bounds line is short"));
            }
            lo[k] = parse_f64(f[0], path, ln, "box bound")?;
            hi[k] = parse_f64(f[1], path, ln, "box bound")?;
            if triclinic {
                tilt[k] = parse_f64(f[2], path, ln, "box tilt")?;
            }
        }
        if triclinic {
            // Dumps give the bounding box; undo the tilt offsets to get the box itself.
            let [xy, xz, yz] = tilt;
            lo[0] -= 0f64.min(xy).min(xz).min(xy + xz);
            hi[0] -= 0f64.max(xy).max(xz).max(xy + xz);
            lo[1] -= 0f64.min(yz);
            hi[1] -= 0f64.max(yz);
        }
        let simbox = LammpsBox::from_bounds(lo, hi, tilt);
        let cols_s = expect_item(&mut lines, "ATOMS", path)?;
        let header_ln = lines.line;
        let cols: Vec<&str> = cols_s.split_whitespace().collect();
        let find = |c: &str| cols.iter().position(|x| *x == c);
        let id_col = find("id");
        let (kind, xyz) = [
            ("x", ["x", "y", "z"]),
            ("xs", ["xs", "ys", "zs"]),
            ("xu", ["xu", "yu", "zu"]),
            ("xsu", ["xsu", "ysu", "zsu"]),
        ]
        .iter()
        .find_map(|(k, names)| {
            let ix = [find(names[0])?, find(names[1])?, find(names[2])?];
            Some((*k, ix))
        })
        .ok_or_else(|| {
            IoError::at_line(
                path,
                header_ln,
                "ATOMS has no x/xs/xu/xsu coordinate columns",
            )
        })?;
        let scaled = kind == "xs" || kind == "xsu";
        let first = out.frames.is_empty();
        let type_col = find("type");
        let mol_col = find("mol");
        let elem_col = find("element");
        let ncols = cols.len();
        let cap = capped(n, lines.rest().len(), 2 * ncols.max(1));
        let mut rows: Vec<(i64, [f32; 3], i64, i64)> = Vec::with_capacity(cap);
        let mut elements: Vec<(i64, String)> = Vec::new();
        for i in 0..n {
            let l = lines.next().ok_or_else(|| {
                IoError::at_line(
                    path,
                    lines.line + 1,
                    format!("file ends after {i} of {n} atoms"),
                )
            })?;
            let ln = lines.line;
            let f: Vec<&str> = l.split_ascii_whitespace().collect();
            if f.len() < ncols {
                return Err(IoError::at_line(
                    path,
                    ln,
                    format!("atom line has {} of {ncols} columns", f.len()),
                ));
            }
            let id = match id_col {
                Some(k) => parse_i64(f[k], path, ln, "atom id")?,
                None => i as i64 + 1,
            };
            let mut p = [0f32; 3];
            for c in 0..3 {
                p[c] = parse_f32(f[xyz[c]], path, ln, "coordinate")?;
            }
            if scaled {
                p = simbox.to_cartesian(p);
            }
            let (typ, mol) = if first {
                (
                    type_col.map_or(Ok(0), |k| parse_i64(f[k], path, ln, "atom type"))?,
                    mol_col.map_or(Ok(0), |k| parse_i64(f[k], path, ln, "molecule id"))?,
                )
            } else {
                (0, 0)
            };
            if first {
                if let Some(k) = elem_col {
                    elements.push((id, f[k].to_string()));
                }
            }
            rows.push((id, p, typ, mol));
        }
        rows.sort_by_key(|r| r.0);
        if first {
            elements.sort_by_key(|e| e.0);
            out.ids = rows.iter().map(|r| r.0).collect();
            let types: Vec<i64> = rows.iter().map(|r| r.2).collect();
            let mols: Vec<i64> = rows.iter().map(|r| r.3).collect();
            let positions: Vec<[f32; 3]> = rows.iter().map(|r| r.1).collect();
            let el: Vec<String> = elements.into_iter().map(|e| e.1).collect();
            let mut s = dump_structure(
                &out.ids,
                &types,
                mol_col.map(|_| mols.as_slice()),
                elem_col.map(|_| el.as_slice()),
                &positions,
            );
            s.cell = Some(cell_from_vectors(&simbox.vectors));
            out.structure = s;
            out.coordinates = kind.to_string();
        }
        out.frames.push(DumpFrame {
            timestep,
            simbox,
            positions: rows.into_iter().map(|r| r.1).collect(),
        });
    }
    if out.frames.is_empty() {
        return Err(IoError::whole(
            path,
            "no ITEM: TIMESTEP frame found (empty file)",
        ));
    }
    Ok(out)
}

/// Builds the hierarchy of a dump's first frame with the data-file conventions.
fn dump_structure(
    ids: &[i64],
    types: &[i64],
    mols: Option<&[i64]>,
    elements: Option<&[String]>,
    positions: &[[f32; 3]],
) -> Structure {
    let mut b = HierarchyBuilder::new(ids.len());
    for i in 0..ids.len() {
        let name = elements.map_or_else(|| types[i].to_string(), |e| e[i].clone());
        let element = elements
            .and_then(|e| Element::from_symbol(&e[i]))
            .unwrap_or(Element::UNKNOWN);
        b.push(AtomIn {
            name: &name,
            element,
            position: positions[i],
            formal_charge: 0,
            serial: ids[i],
            res_name: "MOL",
            res_seq: mols.map_or(0, |m| m[i].clamp(i32::MIN as i64, i32::MAX as i64) as i32),
            icode: ' ',
            chain: "A",
            segment: "",
        });
    }
    let mut s = b.finish();
    if s.models.number.is_empty() {
        s.models.number.push(1);
        s.models.chains.push(0..0);
    }
    s
}
