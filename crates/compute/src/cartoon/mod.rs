//! Cartoon geometry: a smooth ribbon through each polymer's backbone trace, shaped by secondary
//! structure (tubes for coil, flat ribbons for helices, arrows for strands), plus base blocks
//! for nucleotides, as one triangle mesh whose vertex groups are the trace atoms.
//!
//! Like Mol*, each residue owns the stretch of curve from halfway after its predecessor's trace
//! atom to halfway before its successor's, so colours and picking change at residue midpoints;
//! neighbouring residues share the cross-section where they meet.

mod nucleic;
mod profile;
mod spline;
mod trace;

use ferromol_data::{Mesh, SecondaryStructure, Structure};
use rayon::prelude::*;
use std::borrow::Cow;

pub use spline::Frame;
pub(crate) use trace::find_atom;
pub use trace::{polymer_segments, Segment, SegmentKind, TraceResidue};

/// Cartoon options (lengths in Å).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartoonParams {
    /// Curve samples per residue (along the backbone).
    pub segments_per_residue: usize,
    /// Vertices around each cross-section.
    pub radial_segments: usize,
    /// Radius of the coil/turn tube and of the nucleic-acid backbone.
    pub tube_radius: f32,
    /// Full width of helix ribbons.
    pub helix_width: f32,
    /// Full thickness of helix ribbons.
    pub helix_thickness: f32,
    /// Full width of strand ribbons.
    pub sheet_width: f32,
    /// Full thickness of strand ribbons.
    pub sheet_thickness: f32,
    /// Arrowhead width as a multiple of `sheet_width`.
    pub arrow_factor: f32,
    /// Draw a block for each nucleotide's base.
    pub nucleic_bases: bool,
    /// Run DSSP when the structure carries no secondary structure at all.
    pub compute_secondary: bool,
}

impl Default for CartoonParams {
    fn default() -> Self {
        CartoonParams {
            segments_per_residue: 8,
            radial_segments: 16,
            tube_radius: 0.25,
            helix_width: 2.0,
            helix_thickness: 0.4,
            sheet_width: 2.0,
            sheet_thickness: 0.4,
            arrow_factor: 1.5,
            nucleic_bases: true,
            compute_secondary: true,
        }
    }
}

/// One sample of a piece's axis, for checking and annotating the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisSample {
    /// Ribbon frame at the sample.
    pub frame: Frame,
    /// Half of the cross-section's extent along `frame.width_dir`.
    pub half_width: f32,
    /// Half of the cross-section's extent along `frame.normal`.
    pub half_thickness: f32,
    /// Residue index the sample belongs to.
    pub residue: u32,
    /// Index of the piece (continuous polymer segment) in [`CartoonInfo`].
    pub piece: u32,
}

/// What the cartoon is made of, beside the mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CartoonInfo {
    /// Number of continuous pieces (polymer segments between chain ends and breaks).
    pub pieces: usize,
    /// Residue index of each strand's arrowhead (its last residue), in order.
    pub arrowheads: Vec<u32>,
    /// Residue index of each nucleotide with a base block, in order.
    pub base_blocks: Vec<u32>,
    /// Axis samples of all pieces, in order.
    pub axis: Vec<AxisSample>,
}

/// The cartoon of the first model as one mesh (normals and per-vertex groups = trace atoms).
pub fn cartoon_mesh(s: &Structure, p: &CartoonParams) -> Mesh {
    build(s, p, false).0
}

/// Profile class of a secondary-structure state.
pub(crate) fn profile_class(ss: SecondaryStructure) -> profile::Class {
    use SecondaryStructure::*;
    match ss {
        Helix | Helix310 | HelixPi => profile::Class::Helix,
        Strand => profile::Class::Sheet,
        Coil | Bridge | Turn | Bend => profile::Class::Tube,
    }
}

/// The cartoon mesh together with a description of its pieces, arrows and base blocks.
pub fn cartoon_geometry(s: &Structure, p: &CartoonParams) -> (Mesh, CartoonInfo) {
    build(s, p, true)
}

/// The secondary structure the cartoon (and the secondary-structure colour theme) uses: the
/// file's own assignment, or DSSP's when the file carries none (all coil) and `compute` is set.
pub fn effective_secondary(s: &Structure, compute: bool) -> Cow<'_, [SecondaryStructure]> {
    if s.residues.secondary.len() == s.residue_count()
        && (!compute
            || s.residues
                .secondary
                .iter()
                .any(|&c| c != SecondaryStructure::Coil))
    {
        Cow::Borrowed(&s.residues.secondary)
    } else if compute {
        Cow::Owned(crate::dssp::dssp(s))
    } else {
        Cow::Borrowed(&[])
    }
}

/// The cartoon, with axis samples in the info only when `want_axis` is set.
fn build(s: &Structure, p: &CartoonParams, want_axis: bool) -> (Mesh, CartoonInfo) {
    let secondary = effective_secondary(s, p.compute_secondary);
    let secondary: &[SecondaryStructure] = &secondary;
    let segments = polymer_segments(s, 0);
    let mut parts: Vec<profile::Part> = segments
        .par_iter()
        .map(|seg| {
            let mut part = match seg.kind {
                SegmentKind::Protein => profile::build_piece(seg, secondary, p, want_axis),
                SegmentKind::Nucleic => profile::build_piece(seg, &[], p, want_axis),
            };
            if seg.kind == SegmentKind::Nucleic && p.nucleic_bases {
                nucleic::add_base_blocks(s, seg, p, &mut part);
            }
            part
        })
        .collect();
    let nv: usize = parts.iter().map(|q| q.positions.len()).sum();
    let nt: usize = parts.iter().map(|q| q.triangles.len()).sum();
    let mut positions = vec![[0.0f32; 3]; nv];
    let mut normals = vec![[0.0f32; 3]; nv];
    let mut groups = vec![0u32; nv];
    let mut triangles = vec![[0u32; 3]; nt];
    let mut info = CartoonInfo {
        pieces: parts.len(),
        ..Default::default()
    };
    for (piece, part) in parts.iter_mut().enumerate() {
        info.arrowheads.extend_from_slice(&part.arrowheads);
        info.base_blocks.extend_from_slice(&part.base_blocks);
        info.axis.extend(part.axis.drain(..).map(|mut a| {
            a.piece = piece as u32;
            a
        }));
    }
    // Copy the pieces into place in parallel: for large structures the copy (and the first
    // touch of the output pages) costs as much as building the geometry.
    let mut slots = Vec::with_capacity(parts.len());
    {
        let (mut pos, mut nor, mut grp, mut tri) = (
            positions.as_mut_slice(),
            normals.as_mut_slice(),
            groups.as_mut_slice(),
            triangles.as_mut_slice(),
        );
        let mut base = 0u32;
        for part in &parts {
            let (v, k) = (part.positions.len(), part.triangles.len());
            let (a, rest) = pos.split_at_mut(v);
            pos = rest;
            let (b, rest) = nor.split_at_mut(v);
            nor = rest;
            let (c, rest) = grp.split_at_mut(v);
            grp = rest;
            let (d, rest) = tri.split_at_mut(k);
            tri = rest;
            slots.push((base, a, b, c, d));
            base += v as u32;
        }
    }
    parts.into_par_iter().zip(slots.into_par_iter()).for_each(
        |(part, (base, pos, nor, grp, tri))| {
            pos.copy_from_slice(&part.positions);
            nor.copy_from_slice(&part.normals);
            grp.copy_from_slice(&part.groups);
            for (out, t) in tri.iter_mut().zip(&part.triangles) {
                *out = t.map(|i| i + base);
            }
        },
    );
    let mesh = Mesh {
        positions,
        normals: Some(normals),
        triangles,
        groups: Some(groups),
        colors: None,
    };
    (mesh, info)
}
