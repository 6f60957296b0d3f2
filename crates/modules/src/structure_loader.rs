//! `StructureLoader`: reads any supported structure file, computing bonds when the file has none.

use crate::calls::{aabb_of, StructureCall};
use crate::file_param::{required_path, stamp};
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError, ModuleType,
    Param, PathExistence, PathKind, Versioned,
};
use ferromol_data::Structure;
use ferromol_io::detect::structure_from_bytes;
use ferromol_io::Format;
use std::path::Path;

/// Loads a structure file (PDB, mmCIF, …; gzip/bzip2 transparently).
pub struct StructureLoader {
    filename: Param<String>,
    bonds: Param<String>,
    secondary: Param<String>,
    memo: Memo<Structure>,
}

const BOND_MODES: &[&str] = &["auto", "file", "computed", "none"];

/// Formats whose bond records are only the exceptions (CONECT, struct_conn): the implicit
/// polymer and template bonds must be computed and the records added to them.
fn records_are_partial(format: Format) -> bool {
    matches!(
        format,
        Format::Pdb | Format::MmCif | Format::BinaryCif | Format::Gro | Format::Xyz
    )
}

impl Module for StructureLoader {}

impl ModuleType for StructureLoader {
    const NAME: &'static str = "StructureLoader";
    const DESCRIPTION: &'static str =
        "reads a structure file (PDB, mmCIF, BinaryCIF, …; gzip and bzip2 too)";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<StructureCall>("output", "the structure", Self::extent, Self::data);
        StructureLoader {
            filename: b.file_path(
                "filename",
                "the structure file to read",
                PathKind::File,
                PathExistence::MustExist,
                &[],
            ),
            bonds: b.enumeration(
                "bonds",
                "where bonds come from: auto (a topology file's bonds, else computed ones plus the file's \
                 CONECT/struct_conn records), the file alone, computed alone, or none",
                BOND_MODES,
                "auto",
            ),
            secondary: b.enumeration(
                "secondary",
                "secondary structure: the file's HELIX/SHEET or struct_conf records, else DSSP (auto); \
                 always DSSP; or only the file's",
                &["auto", "dssp", "file"],
                "auto",
            ),
            memo: Memo::default(),
        }
    }
}

impl StructureLoader {
    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        let s = self.data(ctx, r)?;
        Ok(Extent {
            frame_count: 1,
            bounds: aabb_of(&s.data),
        })
    }

    fn data(
        &mut self,
        ctx: &Context,
        _r: FrameRequest,
    ) -> Result<Versioned<Structure>, ModuleError> {
        let path = required_path(ctx, &self.filename, "filename")?;
        let key = key_of((
            ctx.changed_at(&self.filename),
            ctx.changed_at(&self.bonds),
            ctx.changed_at(&self.secondary),
            stamp(&path),
        ));
        let mode = BondMode::parse(&ctx.param(&self.bonds));
        let secondary = ctx.param(&self.secondary);
        self.memo.get_or_try(key, 0, || {
            let started = std::time::Instant::now();
            let (mut s, _) = load_structure(&path, mode).map_err(|e| ctx.error(e))?;
            match secondary.as_str() {
                "file" => {}
                "dssp" => ferromol_compute::assign_secondary(&mut s, true),
                _ => ferromol_compute::assign_secondary(&mut s, false),
            }
            tracing::info!(
                file = %path.display(),
                atoms = s.atom_count(),
                bonds = s.bonds.len(),
                ms = started.elapsed().as_millis() as u64,
                "loaded structure"
            );
            Ok(s)
        })
    }
}

/// Where a loaded structure's bonds come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BondMode {
    /// A topology format's bonds; otherwise computed ones plus the file's explicit records.
    Auto,
    /// Only what the file records.
    File,
    /// Only computed bonds.
    Computed,
    /// No bonds.
    None,
}

impl BondMode {
    /// From the parameter's option name (unknown names mean `Auto`).
    pub fn parse(name: &str) -> BondMode {
        match name {
            "file" => BondMode::File,
            "computed" => BondMode::Computed,
            "none" => BondMode::None,
            _ => BondMode::Auto,
        }
    }
}

/// Reads a structure file of any supported format and settles its bonds.
pub fn load_structure(path: &Path, mode: BondMode) -> ferromol_io::Result<(Structure, Format)> {
    let bytes = ferromol_io::read_bytes(path)?;
    let format = ferromol_io::detect(&bytes, path)?;
    let mut s = structure_from_bytes(&bytes, format, path)?;
    let complete_topology = s.bonds_from_file && !records_are_partial(format);
    match mode {
        BondMode::File => {}
        BondMode::None => s.bonds.clear(),
        BondMode::Computed => s.bonds = ferromol_compute::compute_bonds(&s),
        BondMode::Auto if complete_topology => {}
        BondMode::Auto => {
            let records = std::mem::take(&mut s.bonds);
            s.bonds = ferromol_compute::compute_bonds(&s);
            s.bonds.extend(records);
            s.normalize_bonds();
        }
    }
    Ok((s, format))
}
