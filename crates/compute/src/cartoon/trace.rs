//! Backbone traces: the continuous polymer segments of a model and their trace atoms.

use super::spline::{normalize, sub, V3};
use ferromol_data::residue::{is_amino_acid, is_nucleotide};
use ferromol_data::Structure;

/// Longest CA–CA distance of consecutive bonded amino acids (Å); longer means a chain break.
pub const PROTEIN_BREAK: f32 = 4.2;
/// Longest C4'–C4' (or P–P) distance of consecutive bonded nucleotides (Å).
pub const NUCLEIC_BREAK: f32 = 9.0;

/// Polymer type of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// Amino acids, traced through CA.
    Protein,
    /// Nucleotides, traced through C4' (P when C4' is missing).
    Nucleic,
}

/// One residue of a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceResidue {
    /// Residue index.
    pub residue: u32,
    /// Atom index of the trace atom (CA, C4' or P): the group id of its geometry.
    pub atom: u32,
    /// Trace atom position.
    pub position: V3,
    /// Orientation vector (unit): C→O for amino acids, C4'→C1' for nucleotides.
    pub direction: Option<V3>,
    /// N→C (or P→O3') direction, to orient a residue that stands alone.
    pub axis: Option<V3>,
}

/// A continuous run of polymer residues of one chain, without breaks.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Polymer type.
    pub kind: SegmentKind,
    /// Residues in chain order.
    pub residues: Vec<TraceResidue>,
}

/// The first atom of residue `r` with one of `names` (first altloc wins).
pub(crate) fn find_atom(s: &Structure, r: usize, names: &[&str]) -> Option<u32> {
    let range = s.residues.atoms[r].clone();
    names.iter().find_map(|want| {
        (range.start..range.end).find(|&a| s.atoms.name[a as usize].trim() == *want)
    })
}

fn direction(s: &Structure, from: Option<u32>, to: Option<u32>) -> Option<V3> {
    let (a, b) = (from?, to?);
    normalize(sub(
        s.atoms.position[b as usize],
        s.atoms.position[a as usize],
    ))
}

/// The trace entry of residue `r`, if it is a polymer residue.
fn trace_residue(s: &Structure, r: usize) -> Option<(SegmentKind, TraceResidue)> {
    let name = s.residues.name[r].as_str();
    if let Some(ca) = find_atom(s, r, &["CA"]) {
        let n = find_atom(s, r, &["N"]);
        let c = find_atom(s, r, &["C"]);
        // A calcium ion is also called CA: require the peptide atoms unless the name says so.
        if is_amino_acid(name) || (n.is_some() && c.is_some()) {
            let o = find_atom(s, r, &["O", "OT1", "O1", "OC1"]);
            return Some((
                SegmentKind::Protein,
                TraceResidue {
                    residue: r as u32,
                    atom: ca,
                    position: s.atoms.position[ca as usize],
                    direction: direction(s, c, o),
                    axis: direction(s, n, c),
                },
            ));
        }
    }
    let c4 = find_atom(s, r, &["C4'", "C4*"]);
    let c1 = find_atom(s, r, &["C1'", "C1*"]);
    let p = find_atom(s, r, &["P"]);
    let trace = c4.or(p)?;
    if !(is_nucleotide(name) || c1.is_some() && c4.is_some()) {
        return None;
    }
    let o3 = find_atom(s, r, &["O3'", "O3*"]);
    Some((
        SegmentKind::Nucleic,
        TraceResidue {
            residue: r as u32,
            atom: trace,
            position: s.atoms.position[trace as usize],
            direction: direction(s, c4, c1),
            axis: direction(s, p.or(c4), o3),
        },
    ))
}

fn distance(a: V3, b: V3) -> f32 {
    super::spline::length(sub(a, b))
}

/// The polymer segments of model `model`: chains split at breaks (trace atoms too far apart),
/// at polymer-type changes and at non-polymer residues.
pub fn polymer_segments(s: &Structure, model: usize) -> Vec<Segment> {
    let mut out = Vec::new();
    let Some(chains) = s.models.chains.get(model) else {
        return out;
    };
    for c in chains.start..chains.end {
        let mut current: Option<Segment> = None;
        for r in s.chains.residues[c as usize].clone() {
            let Some((kind, t)) = trace_residue(s, r as usize) else {
                out.extend(current.take());
                continue;
            };
            if let Some(seg) = &mut current {
                let last = seg.residues.last().expect("segments are never empty");
                let limit = match kind {
                    SegmentKind::Protein => PROTEIN_BREAK,
                    SegmentKind::Nucleic => NUCLEIC_BREAK,
                };
                if seg.kind == kind && distance(last.position, t.position) <= limit {
                    seg.residues.push(t);
                    continue;
                }
                out.extend(current.take());
            }
            current = Some(Segment {
                kind,
                residues: vec![t],
            });
        }
        out.extend(current);
    }
    out
}
