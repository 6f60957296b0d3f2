//! Which format a file holds, from its content first and its name second, and reading any
//! supported file into the data model.

use crate::{compress, IoError, Result};
use ferromol_data::Structure;
use std::path::Path;

/// File formats ferromol recognises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Protein Data Bank text format.
    Pdb,
    /// mmCIF / PDBx text.
    MmCif,
    /// BinaryCIF (MessagePack).
    BinaryCif,
    /// GROMACS coordinates.
    Gro,
    /// XYZ and extended XYZ.
    Xyz,
    /// MDL SDF / MOL.
    Sdf,
    /// Tripos MOL2.
    Mol2,
    /// CHARMM/NAMD/X-PLOR topology.
    Psf,
    /// AMBER topology.
    Prmtop,
    /// LAMMPS data file.
    LammpsData,
    /// LAMMPS dump trajectory.
    LammpsDump,
    /// GROMACS compressed trajectory.
    Xtc,
    /// GROMACS full-precision trajectory.
    Trr,
    /// CHARMM/NAMD/LAMMPS DCD trajectory.
    Dcd,
    /// AMBER NetCDF trajectory or restart.
    AmberNetcdf,
    /// MegaMol particle list data.
    Mmpld,
    /// CCP4 / MRC density map.
    Ccp4,
    /// OpenDX grid.
    Dx,
    /// Gaussian cube.
    Cube,
}

impl Format {
    /// Short lowercase name for messages and `ferromol info`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Pdb => "pdb",
            Format::MmCif => "mmcif",
            Format::BinaryCif => "bcif",
            Format::Gro => "gro",
            Format::Xyz => "xyz",
            Format::Sdf => "sdf",
            Format::Mol2 => "mol2",
            Format::Psf => "psf",
            Format::Prmtop => "prmtop",
            Format::LammpsData => "lammps-data",
            Format::LammpsDump => "lammps-dump",
            Format::Xtc => "xtc",
            Format::Trr => "trr",
            Format::Dcd => "dcd",
            Format::AmberNetcdf => "amber-netcdf",
            Format::Mmpld => "mmpld",
            Format::Ccp4 => "ccp4",
            Format::Dx => "dx",
            Format::Cube => "cube",
        }
    }
}

/// The format implied by a file name (compression suffixes ignored).
pub fn format_from_name(path: &Path) -> Option<Format> {
    let name = path.file_name()?.to_str()?.to_ascii_lowercase();
    let name = name
        .strip_suffix(".gz")
        .or_else(|| name.strip_suffix(".bz2"))
        .unwrap_or(&name);
    let ext = name.rsplit_once('.').map(|(_, e)| e).unwrap_or(name);
    Some(match ext {
        "pdb" | "ent" | "pdbqt" => Format::Pdb,
        "cif" | "mmcif" | "mcif" => Format::MmCif,
        "bcif" => Format::BinaryCif,
        "gro" => Format::Gro,
        "xyz" | "extxyz" => Format::Xyz,
        "sdf" | "mol" | "sd" => Format::Sdf,
        "mol2" => Format::Mol2,
        "psf" => Format::Psf,
        "prmtop" | "parm7" | "top" => Format::Prmtop,
        "data" | "lmp" => Format::LammpsData,
        "lammpstrj" | "dump" => Format::LammpsDump,
        "xtc" => Format::Xtc,
        "trr" => Format::Trr,
        "dcd" => Format::Dcd,
        "nc" | "ncdf" | "netcdf" | "ncrst" => Format::AmberNetcdf,
        "mmpld" => Format::Mmpld,
        "ccp4" | "mrc" | "map" => Format::Ccp4,
        "dx" => Format::Dx,
        "cube" | "cub" => Format::Cube,
        _ => return None,
    })
}

fn first_lines(bytes: &[u8], n: usize) -> Vec<&[u8]> {
    bytes
        .split(|b| *b == b'\n')
        .take(n)
        .map(|l| l.strip_suffix(b"\r").unwrap_or(l))
        .collect()
}

/// The format of (decompressed) content, where its first bytes tell.
pub fn format_from_content(bytes: &[u8]) -> Option<Format> {
    let be_i32 = |o: usize| {
        bytes
            .get(o..o + 4)
            .map(|b| i32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    };
    let le_i32 = |o: usize| {
        bytes
            .get(o..o + 4)
            .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    if bytes.len() >= 4 && &bytes[..3] == b"CDF" && matches!(bytes[3], 1 | 2 | 5) {
        return Some(Format::AmberNetcdf);
    }
    if bytes.starts_with(b"MMPLD\0") {
        return Some(Format::Mmpld);
    }
    if be_i32(0) == Some(1995) {
        return Some(Format::Xtc);
    }
    if be_i32(0) == Some(1993) || le_i32(0) == Some(1993) {
        return Some(Format::Trr);
    }
    if (le_i32(0) == Some(84) || be_i32(0) == Some(84)) && bytes.get(4..8) == Some(b"CORD") {
        return Some(Format::Dcd);
    }
    if bytes.get(208..211) == Some(b"MAP") {
        return Some(Format::Ccp4);
    }
    // A MessagePack map whose keys include BinaryCIF's.
    if matches!(bytes.first(), Some(0x80..=0x8f | 0xde | 0xdf)) {
        let head = &bytes[..bytes.len().min(256)];
        if memchr::memmem::find(head, b"dataBlocks").is_some()
            || memchr::memmem::find(head, b"encoder").is_some()
        {
            return Some(Format::BinaryCif);
        }
    }
    let text = std::str::from_utf8(&bytes[..bytes.len().min(4096)])
        .ok()
        .or_else(|| {
            // A 4 KiB cut may split a UTF-8 sequence; judge the valid prefix.
            let cut = &bytes[..bytes.len().min(4096)];
            std::str::from_utf8(&cut[..std::str::from_utf8(cut).err()?.valid_up_to()]).ok()
        })?;
    if text.contains("@<TRIPOS>") {
        return Some(Format::Mol2);
    }
    let trimmed = text.trim_start();
    if trimmed.starts_with("data_") || trimmed.starts_with("#\ndata_") {
        return Some(Format::MmCif);
    }
    if trimmed.starts_with("PSF") {
        return Some(Format::Psf);
    }
    if trimmed.starts_with("%VERSION") || text.contains("%FLAG POINTERS") {
        return Some(Format::Prmtop);
    }
    if trimmed.starts_with("ITEM: TIMESTEP") {
        return Some(Format::LammpsDump);
    }
    if text.contains("class gridpositions") {
        return Some(Format::Dx);
    }
    let lines = first_lines(bytes, 5);
    if lines
        .get(3)
        .is_some_and(|l| l.windows(5).any(|w| w == b"V2000" || w == b"V3000"))
    {
        return Some(Format::Sdf);
    }
    const PDB_RECORDS: &[&[u8]] = &[
        b"HEADER", b"ATOM  ", b"HETATM", b"REMARK", b"CRYST1", b"MODEL ", b"TITLE ", b"COMPND",
        b"EXPDTA", b"SEQRES", b"AUTHOR", b"SOURCE", b"KEYWDS",
    ];
    if lines
        .iter()
        .take(3)
        .any(|l| PDB_RECORDS.iter().any(|r| l.starts_with(r)))
    {
        return Some(Format::Pdb);
    }
    let is_count = |l: &&[u8]| {
        let t = std::str::from_utf8(l).unwrap_or("").trim();
        !t.is_empty() && t.parse::<u64>().is_ok()
    };
    // GRO: a title line, then the atom count; XYZ: the count first.
    if lines.first().is_some_and(is_count) {
        return Some(Format::Xyz);
    }
    if lines.get(1).is_some_and(is_count) && lines.get(2).is_some_and(|l| l.len() >= 44) {
        return Some(Format::Gro);
    }
    None
}

/// Reads a file from disk, decompressing gzip and bzip2 transparently.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let bytes = std::fs::read(path).map_err(|e| IoError::os(path, e))?;
    compress::decompress(bytes, path)
}

/// The format of a file's content, falling back to its name when the content does not tell
/// (or tells a format the name contradicts only weakly, e.g. `.ent` with PDB content).
pub fn detect(bytes: &[u8], path: &Path) -> Result<Format> {
    match (format_from_content(bytes), format_from_name(path)) {
        (Some(c), _) => Ok(c),
        (None, Some(n)) => Ok(n),
        (None, None) => Err(IoError::whole(
            path,
            "unrecognised file format (neither its content nor its name tells; supported: pdb, cif, bcif, gro, xyz, sdf, mol2, psf, prmtop, lammps, xtc, trr, dcd, amber netcdf, mmpld, ccp4/mrc, dx, cube)",
        )),
    }
}

/// Reads any supported structure file (decompressing as needed) into a [`Structure`].
pub fn read_structure(path: &Path) -> Result<Structure> {
    let bytes = read_bytes(path)?;
    let format = detect(&bytes, path)?;
    structure_from_bytes(&bytes, format, path)
}

/// Parses decompressed bytes of a known format into a [`Structure`]. Multi-record files
/// (SDF, MOL2) give one model per record.
pub fn structure_from_bytes(bytes: &[u8], format: Format, path: &Path) -> Result<Structure> {
    use ferromol_data::merge::concat_models;
    Ok(match format {
        Format::Pdb => crate::pdb::read(bytes, path)?,
        Format::MmCif => crate::cif::read_mmcif(bytes, path)?,
        Format::BinaryCif => crate::cif::read_bcif(bytes, path)?,
        Format::Gro => crate::gro::read(bytes, path)?.structure,
        Format::Xyz => crate::xyz::read(bytes, path)?.structure,
        Format::Sdf => concat_models(
            crate::sdf::read(bytes, path)?
                .into_iter()
                .map(|r| r.structure),
        ),
        Format::Mol2 => concat_models(
            crate::mol2::read(bytes, path)?
                .into_iter()
                .map(|r| r.structure),
        ),
        Format::Psf => crate::psf::read(bytes, path)?.structure,
        Format::Prmtop => crate::prmtop::read(bytes, path)?.structure,
        Format::LammpsData => crate::lammps::read_data(bytes, path)?.topology.structure,
        Format::LammpsDump => crate::lammps::read_dump(bytes, path)?.structure,
        Format::Cube => crate::cube::read(bytes, path)?.structure,
        other => {
            return Err(IoError::whole(
                path,
                format!(
                    "a {} file holds no structure (it is a trajectory, a map or particle data)",
                    other.name()
                ),
            ))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_magic() {
        assert_eq!(
            format_from_name(Path::new("x/1ABC.cif.gz")),
            Some(Format::MmCif)
        );
        assert_eq!(format_from_name(Path::new("traj.XTC")), Some(Format::Xtc));
        assert_eq!(
            format_from_content(&1995i32.to_be_bytes()),
            Some(Format::Xtc)
        );
        assert_eq!(format_from_content(b"MMPLD\0\x67\x00"), Some(Format::Mmpld));
        assert_eq!(
            format_from_content(b"data_1ABC\n_entry.id 1ABC\n"),
            Some(Format::MmCif)
        );
        assert_eq!(
            format_from_content(b"HEADER    HYDROLASE\nATOM      1  N   ALA A   1\n"),
            Some(Format::Pdb)
        );
        assert_eq!(
            format_from_content(b"3\nwater\nO 0 0 0\n"),
            Some(Format::Xyz)
        );
        assert_eq!(format_from_content(b"\x00\x01binary"), None);
        // A PDB file named .cif is still read as PDB: content wins.
        assert_eq!(
            detect(b"ATOM      1  N   ALA A   1\n", Path::new("x.cif")).unwrap(),
            Format::Pdb
        );
        assert!(detect(b"hello", Path::new("x.unknown"))
            .unwrap_err()
            .to_string()
            .contains("x.unknown"));
    }
}
