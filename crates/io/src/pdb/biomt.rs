//! `REMARK 350` biological assemblies (BIOMOLECULE / APPLY THE FOLLOWING TO CHAINS / BIOMT
//! rows) read into the same [`Assembly`] model as mmCIF's `pdbx_struct_assembly_gen`: each
//! `APPLY` block is one generator, its BIOMT operators applied to its chains.

use std::path::Path;

use ferromol_data::{Assembly, AssemblyGenerator, Operator};

use crate::cif::num::parse_f32;
use crate::{IoError, Result};

/// An operator whose three BIOMT rows are still being read.
struct Pending {
    serial: String,
    rows: Vec<[f32; 4]>,
    first_line: u64,
}

/// Collects the assemblies of `REMARK 350` lines.
#[derive(Default)]
pub(super) struct Remark350 {
    assemblies: Vec<Assembly>,
    pending: Option<Pending>,
    /// The line of the current generator's `APPLY` record.
    apply_line: u64,
}

impl Remark350 {
    /// Reads one `REMARK 350` line (`no` is its 1-based line number).
    pub(super) fn line(&mut self, path: &Path, line: &[u8], no: u64) -> Result<()> {
        let err = |msg: String| IoError::at_line(path, no, format!("REMARK 350: {msg}"));
        let body = std::str::from_utf8(line.get(10..).unwrap_or(&[]))
            .map_err(|_| err("not ASCII text".into()))?
            .trim();
        if let Some(id) = body.strip_prefix("BIOMOLECULE:") {
            self.close_generator(path)?;
            let id = id.trim();
            if id.is_empty() {
                return Err(err("BIOMOLECULE without an id".into()));
            }
            self.assemblies.push(Assembly {
                id: id.to_string(),
                ..Assembly::default()
            });
        } else if let Some(unit) = body
            .strip_prefix("AUTHOR DETERMINED BIOLOGICAL UNIT:")
            .or_else(|| body.strip_prefix("SOFTWARE DETERMINED QUATERNARY STRUCTURE:"))
        {
            if let Some(a) = self.assemblies.last_mut() {
                if a.details.is_empty() {
                    a.details = unit.trim().to_string();
                }
            }
        } else if let Some(list) = body.strip_prefix("APPLY THE FOLLOWING TO CHAINS:") {
            self.close_generator(path)?;
            let a = self.assemblies.last_mut().ok_or_else(|| {
                err("APPLY THE FOLLOWING TO CHAINS before any BIOMOLECULE".into())
            })?;
            a.generators.push(AssemblyGenerator {
                chains: chain_list(list),
                operators: Vec::new(),
            });
            self.apply_line = no;
        } else if let Some(list) = body.strip_prefix("AND CHAINS:") {
            let g = self
                .assemblies
                .last_mut()
                .and_then(|a| a.generators.last_mut())
                .ok_or_else(|| err("AND CHAINS without APPLY THE FOLLOWING TO CHAINS".into()))?;
            g.chains.extend(chain_list(list));
        } else if body.starts_with("BIOMT") {
            self.biomt(body, path, no)?;
        }
        Ok(())
    }

    /// One `BIOMTn serial m1 m2 m3 t` row.
    fn biomt(&mut self, body: &str, path: &Path, no: u64) -> Result<()> {
        let err = |msg: String| IoError::at_line(path, no, format!("REMARK 350: {msg}"));
        let mut words = body.split_whitespace();
        let name = words.next().unwrap_or("");
        let row = match name {
            "BIOMT1" => 0,
            "BIOMT2" => 1,
            "BIOMT3" => 2,
            _ => return Err(err(format!("`{name}` is not BIOMT1, BIOMT2 or BIOMT3"))),
        };
        let serial = words
            .next()
            .filter(|s| s.bytes().all(|b| b.is_ascii_digit()))
            .ok_or_else(|| err(format!("{name}: missing or invalid operator number")))?
            .to_string();
        let mut values = [0f32; 4];
        for (k, v) in values.iter_mut().enumerate() {
            let w = words
                .next()
                .ok_or_else(|| err(format!("{name} {serial}: 4 numbers expected, found {k}")))?;
            *v = parse_f32(w.as_bytes())
                .filter(|x| x.is_finite())
                .ok_or_else(|| err(format!("{name} {serial}: invalid number `{w}`")))?;
        }
        if self
            .assemblies
            .last()
            .is_none_or(|a| a.generators.is_empty())
        {
            return Err(err(format!("{name} before APPLY THE FOLLOWING TO CHAINS")));
        }
        if row == 0 {
            self.close_operator(path)?;
            self.pending = Some(Pending {
                serial,
                rows: vec![values],
                first_line: no,
            });
            return Ok(());
        }
        let p = self
            .pending
            .as_mut()
            .filter(|p| p.rows.len() == row && p.serial == serial)
            .ok_or_else(|| {
                err(format!(
                    "{name} {serial} out of order: BIOMT1, BIOMT2, BIOMT3 of one operator expected"
                ))
            })?;
        p.rows.push(values);
        if row == 2 {
            let p = self.pending.take().expect("pending operator");
            let m: Operator = [p.rows[0], p.rows[1], p.rows[2]];
            let g = self
                .assemblies
                .last_mut()
                .and_then(|a| a.generators.last_mut())
                .expect("generator checked above");
            g.operators.push((p.serial, m));
        }
        Ok(())
    }

    /// Fails on an operator missing rows.
    fn close_operator(&mut self, path: &Path) -> Result<()> {
        match self.pending.take() {
            Some(p) => Err(IoError::at_line(
                path,
                p.first_line,
                format!(
                    "REMARK 350: BIOMT operator {} has {} of its 3 rows",
                    p.serial,
                    p.rows.len()
                ),
            )),
            None => Ok(()),
        }
    }

    /// Fails on an unfinished operator or an `APPLY` block without operators (naming its
    /// line).
    fn close_generator(&mut self, path: &Path) -> Result<()> {
        self.close_operator(path)?;
        let Some(a) = self.assemblies.last() else {
            return Ok(());
        };
        match a.generators.last() {
            Some(g) if g.operators.is_empty() => Err(IoError::at_line(
                path,
                self.apply_line,
                format!(
                    "REMARK 350: biomolecule {} applies no BIOMT operators to chains {}",
                    a.id,
                    g.chains.join(", ")
                ),
            )),
            _ => Ok(()),
        }
    }

    /// The assemblies read.
    pub(super) fn finish(mut self, path: &Path) -> Result<Vec<Assembly>> {
        self.close_generator(path)?;
        Ok(self.assemblies)
    }
}

/// `A, B, C,` as chain ids.
fn chain_list(list: &str) -> Vec<String> {
    list.split(',')
        .map(str::trim)
        .filter(|c| !c.is_empty())
        .map(str::to_string)
        .collect()
}
