//! Cartoon geometry on real structures: mesh consistency, coverage of every residue, profile
//! sizes by secondary structure, arrowheads, base blocks and chain breaks.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use ferromol_compute::cartoon::{
    cartoon_geometry, polymer_segments, CartoonInfo, CartoonParams, Segment, SegmentKind,
};
use ferromol_compute::repr::{cartoon_object, ColorTheme};
use ferromol_data::residue::is_nucleotide;
use ferromol_data::{Mesh, SecondaryStructure, Structure};

fn load(name: &str) -> Structure {
    let path = format!(
        "{}/../../testdata/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let path = Path::new(&path);
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s = ferromol_io::pdb::read(&bytes, path).unwrap_or_else(|e| panic!("{name}: {e}"));
    ferromol_compute::dssp::assign_secondary(&mut s, false);
    s
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn len(a: [f32; 3]) -> f32 {
    dot(a, a).sqrt()
}
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Residue index of each vertex, through its group (trace atom).
fn vertex_residues(s: &Structure, m: &Mesh) -> Vec<u32> {
    let g = m.groups.as_ref().expect("groups");
    g.iter().map(|&a| s.atoms.residue[a as usize]).collect()
}

/// Consistency every cartoon must have.
fn check_mesh(name: &str, s: &Structure, m: &Mesh) {
    assert!(m.is_consistent(), "{name}: inconsistent mesh");
    assert!(!m.triangles.is_empty(), "{name}: empty mesh");
    let normals = m.normals.as_ref().expect("normals");
    for (i, p) in m.positions.iter().enumerate() {
        assert!(p.iter().all(|c| c.is_finite()), "{name}: vertex {i} {p:?}");
        let l = len(normals[i]);
        assert!((l - 1.0).abs() < 1e-3, "{name}: normal {i} has length {l}");
    }
    for &g in m.groups.as_ref().unwrap() {
        assert!(
            (g as usize) < s.atom_count(),
            "{name}: group {g} is no atom"
        );
    }
    // Winding agrees with the vertex normals (outward faces) on nearly all triangles.
    let (mut agree, mut total) = (0usize, 0usize);
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        let f = cross(sub(b, a), sub(c, a));
        if len(f) < 1e-6 {
            continue;
        }
        let n = t.iter().fold([0.0; 3], |acc, &i| {
            let v = normals[i as usize];
            [acc[0] + v[0], acc[1] + v[1], acc[2] + v[2]]
        });
        total += 1;
        agree += (dot(f, n) > 0.0) as usize;
    }
    assert!(
        agree as f64 >= 0.99 * total as f64,
        "{name}: {agree} of {total} triangles face along their normals"
    );
}

/// Every triangle stays inside one piece, and pieces really are continuous.
fn check_pieces(name: &str, s: &Structure, m: &Mesh, segs: &[Segment]) {
    let mut piece_of = HashMap::new();
    for (k, seg) in segs.iter().enumerate() {
        for t in &seg.residues {
            piece_of.insert(t.residue, k);
        }
        for w in seg.residues.windows(2) {
            let d = len(sub(w[0].position, w[1].position));
            let limit = if seg.kind == SegmentKind::Protein {
                4.2
            } else {
                9.0
            };
            assert!(d <= limit, "{name}: gap of {d} Å inside a piece");
            assert_eq!(
                s.residues.chain[w[0].residue as usize],
                s.residues.chain[w[1].residue as usize]
            );
        }
    }
    let res = vertex_residues(s, m);
    for t in &m.triangles {
        let p: Vec<usize> = t.iter().map(|&i| piece_of[&res[i as usize]]).collect();
        assert!(
            p[0] == p[1] && p[1] == p[2],
            "{name}: triangle {t:?} spans pieces {p:?}"
        );
    }
}

/// Residue indices that end a run of strand residues within a segment.
fn strand_ends(s: &Structure, segs: &[Segment]) -> Vec<u32> {
    let strand = |r: u32| s.residues.secondary[r as usize] == SecondaryStructure::Strand;
    let mut out = Vec::new();
    for seg in segs.iter().filter(|g| g.kind == SegmentKind::Protein) {
        for (i, t) in seg.residues.iter().enumerate() {
            let next_strand = seg.residues.get(i + 1).is_some_and(|n| strand(n.residue));
            if strand(t.residue) && !next_strand {
                out.push(t.residue);
            }
        }
    }
    out
}

/// Per residue: the largest extents of its ribbon vertices along the width and thickness
/// directions of the nearest axis sample of the same residue.
fn extents(s: &Structure, m: &Mesh, info: &CartoonInfo) -> HashMap<u32, (f32, f32)> {
    let mut by_res: HashMap<u32, Vec<usize>> = HashMap::new();
    for (k, a) in info.axis.iter().enumerate() {
        by_res.entry(a.residue).or_default().push(k);
    }
    let res = vertex_residues(s, m);
    let mut out: HashMap<u32, (f32, f32)> = HashMap::new();
    for (v, p) in m.positions.iter().enumerate() {
        let Some(samples) = by_res.get(&res[v]) else {
            continue;
        };
        let a = samples
            .iter()
            .map(|&k| &info.axis[k])
            .min_by(|x, y| {
                len(sub(*p, x.frame.position)).total_cmp(&len(sub(*p, y.frame.position)))
            })
            .unwrap();
        let d = sub(*p, a.frame.position);
        let e = out.entry(res[v]).or_default();
        e.0 = e.0.max(dot(d, a.frame.width_dir).abs());
        e.1 = e.1.max(dot(d, a.frame.normal).abs());
    }
    out
}

fn run(name: &str) -> (Structure, Mesh, CartoonInfo, Vec<Segment>) {
    let s = load(name);
    let p = CartoonParams::default();
    let (m, info) = cartoon_geometry(&s, &p);
    let segs = polymer_segments(&s, 0);
    check_mesh(name, &s, &m);
    check_pieces(name, &s, &m, &segs);
    assert_eq!(info.pieces, segs.len());
    // Every amino acid and nucleotide of the chains with a trace atom appears.
    let groups: HashSet<u32> = m.groups.as_ref().unwrap().iter().copied().collect();
    for seg in &segs {
        for t in &seg.residues {
            assert!(
                groups.contains(&t.atom),
                "{name}: residue {} has no geometry",
                t.residue
            );
        }
    }
    (s, m, info, segs)
}

#[test]
fn hiv_protease_strands_have_arrows() {
    let (s, m, info, segs) = run("1hvr.pdb");
    // 1HVR: two chains of 99 amino acids, all traced, in (at least) two pieces.
    let traced: usize = segs.iter().map(|g| g.residues.len()).sum();
    assert_eq!(traced, 198, "1hvr traced residues");
    assert!(segs.len() >= 2);
    let ends = strand_ends(&s, &segs);
    assert!(ends.len() >= 16, "1hvr has {} strands", ends.len());
    assert_eq!(
        info.arrowheads, ends,
        "one arrowhead per strand, at its last residue"
    );
    let p = CartoonParams::default();
    let ext = extents(&s, &m, &info);
    let head = 0.5 * p.sheet_width * p.arrow_factor;
    for r in &ends {
        let (w, t) = ext[r];
        assert!(
            w > 0.98 * head && w < head + 1e-3,
            "arrowhead {r}: half width {w}"
        );
        // The tip tapers to the next element (a tube here), never thicker than that.
        let limit = (0.5 * p.sheet_thickness).max(p.tube_radius);
        assert!(t < limit + 1e-3, "arrowhead {r}: half thickness {t}");
    }
    // Strand residues inside a strand stay at the sheet width.
    let strand = |r: u32| s.residues.secondary[r as usize] == SecondaryStructure::Strand;
    let mut inner = 0;
    for seg in &segs {
        for w in seg.residues.windows(3) {
            if w.iter().all(|t| strand(t.residue)) {
                let (wd, th) = ext[&w[1].residue];
                assert!(
                    (wd - 0.5 * p.sheet_width).abs() < 1e-3,
                    "strand half width {wd}"
                );
                assert!(wd > 3.0 * th);
                inner += 1;
            }
        }
    }
    assert!(inner > 20);
}

#[test]
fn adk_helices_are_flat_ribbons_and_coil_is_a_tube() {
    let (s, m, info, segs) = run("adk_open.pdb");
    assert_eq!(segs.len(), 1, "adk is one continuous chain");
    assert_eq!(segs[0].residues.len(), 214);
    let p = CartoonParams::default();
    let ss = |r: u32| s.residues.secondary[r as usize];
    let is_helix = |r: u32| ss(r) == SecondaryStructure::Helix;
    let tube = |r: u32| {
        matches!(
            ss(r),
            SecondaryStructure::Coil
                | SecondaryStructure::Turn
                | SecondaryStructure::Bend
                | SecondaryStructure::Bridge
        )
    };
    let ext = extents(&s, &m, &info);
    let (mut helices, mut coils) = (0, 0);
    for w in segs[0].residues.windows(3) {
        let r = w[1].residue;
        if w.iter().all(|t| is_helix(t.residue)) {
            let (wd, th) = ext[&r];
            assert!((wd - 0.5 * p.helix_width).abs() < 1e-3, "helix {r}: {wd}");
            assert!(
                (th - 0.5 * p.helix_thickness).abs() < 1e-3,
                "helix {r}: {th}"
            );
            assert!(wd > 2.0 * th);
            helices += 1;
        }
        if w.iter().all(|t| tube(t.residue)) {
            coils += 1;
        }
    }
    assert!(
        helices > 60 && coils > 10,
        "{helices} helix, {coils} coil residues"
    );
    // The tube around coil stays within its radius of the spline; coil passes through CA.
    let res = vertex_residues(&s, &m);
    let mut samples: HashMap<u32, Vec<[f32; 3]>> = HashMap::new();
    for a in &info.axis {
        samples.entry(a.residue).or_default().push(a.frame.position);
    }
    let mut checked = 0;
    for w in segs[0].residues.windows(3) {
        if !w.iter().all(|t| tube(t.residue)) {
            continue;
        }
        let r = w[1].residue;
        let axis = &samples[&r];
        let ca = w[1].position;
        let through = axis
            .iter()
            .map(|q| len(sub(*q, ca)))
            .fold(f32::MAX, f32::min);
        assert!(through < 1e-3, "coil {r}: spline misses CA by {through}");
        for (v, p0) in m.positions.iter().enumerate().filter(|(v, _)| res[*v] == r) {
            let d = axis
                .iter()
                .map(|q| len(sub(*p0, *q)))
                .fold(f32::MAX, f32::min);
            assert!(
                d <= p.tube_radius + 1e-3,
                "coil {r} vertex {v}: {d} Å from the axis"
            );
            checked += 1;
        }
    }
    assert!(checked > 1000);
    // Along the whole chain the spline stays near the trace atoms (strands are smoothed).
    for t in &segs[0].residues {
        let d = samples[&t.residue]
            .iter()
            .map(|q| len(sub(*q, t.position)))
            .fold(f32::MAX, f32::min);
        assert!(d < 1.5, "residue {}: spline {d} Å from CA", t.residue);
    }
    // Arrowheads for adk's strands too.
    assert_eq!(info.arrowheads, strand_ends(&s, &segs));
    assert!(!info.arrowheads.is_empty());
}

#[test]
fn dna_has_one_base_block_per_nucleotide() {
    let (s, m, info, segs) = run("pdb3mht.pdb");
    let nucleotides: Vec<u32> = (0..s.residue_count() as u32)
        .filter(|&r| is_nucleotide(&s.residues.name[r as usize]))
        .collect();
    assert_eq!(nucleotides.len(), 25, "3mht nucleotides");
    assert_eq!(info.base_blocks, nucleotides);
    let nucleic: Vec<&Segment> = segs
        .iter()
        .filter(|g| g.kind == SegmentKind::Nucleic)
        .collect();
    assert_eq!(nucleic.len(), 2, "two DNA strands");
    assert_eq!(nucleic.iter().map(|g| g.residues.len()).sum::<usize>(), 25);
    for g in &nucleic {
        for t in &g.residues {
            assert_eq!(s.atoms.name[t.atom as usize].trim(), "C4'");
        }
    }
    // The blocks reach from the backbone out to the base: some vertex of each nucleotide lies
    // near its N1/N3 atom.
    for &r in &nucleotides {
        let range = s.residues.atoms[r as usize].clone();
        let far_name = if range.clone().any(|a| s.atoms.name[a as usize] == "N9") {
            "N1"
        } else {
            "N3"
        };
        let far = range
            .clone()
            .find(|&a| s.atoms.name[a as usize] == far_name)
            .unwrap();
        let c4 = range
            .clone()
            .find(|&a| s.atoms.name[a as usize] == "C4'")
            .unwrap();
        let q = s.atoms.position[far as usize];
        let near = m
            .positions
            .iter()
            .zip(m.groups.as_ref().unwrap())
            .filter(|(_, &g)| g == c4)
            .map(|(p, _)| len(sub(*p, q)))
            .fold(f32::MAX, f32::min);
        assert!(
            near < 1.0,
            "nucleotide {r}: block ends {near} Å from {far_name}"
        );
    }
}

#[test]
fn chain_break_splits_the_ribbon() {
    let mut s = load("adk_open.pdb");
    // Pull residues 100.. away: the CA 99–100 distance becomes a break.
    let cut = s.residues.atoms[100].start as usize;
    for p in &mut s.atoms.position[cut..] {
        p[0] += 30.0;
    }
    let (m, info) = cartoon_geometry(&s, &CartoonParams::default());
    let segs = polymer_segments(&s, 0);
    assert_eq!(segs.len(), 2);
    assert_eq!(info.pieces, 2);
    assert_eq!(segs[0].residues.last().unwrap().residue, 99);
    check_mesh("adk cut", &s, &m);
    check_pieces("adk cut", &s, &m, &segs);
    // Nothing of the mesh fills the 30 Å gap.
    let ca99 = segs[0].residues.last().unwrap().position;
    let ca100 = segs[1].residues[0].position;
    let mid = [
        0.5 * (ca99[0] + ca100[0]),
        0.5 * (ca99[1] + ca100[1]),
        0.5 * (ca99[2] + ca100[2]),
    ];
    let closest = m
        .positions
        .iter()
        .map(|p| len(sub(*p, mid)))
        .fold(f32::MAX, f32::min);
    assert!(
        closest > 5.0,
        "geometry {closest} Å from the middle of the gap"
    );
}

#[test]
fn segments_per_residue_sets_the_sampling() {
    let s = load("adk_open.pdb");
    let count = |k| {
        let p = CartoonParams {
            segments_per_residue: k,
            ..Default::default()
        };
        cartoon_geometry(&s, &p).1.axis.len()
    };
    // Two half residues at the ends; each residue repeats its first sample.
    assert_eq!(count(8), 212 * 9 + 2 * 5);
    assert_eq!(count(4), 212 * 5 + 2 * 3);
}

#[test]
fn render_object_and_obj_dump() {
    let s = load("1hvr.pdb");
    let o = cartoon_object(&s, &CartoonParams::default(), ColorTheme::Chain);
    o.primitive.validate().expect("valid primitive");
    match &o.style.color {
        ferromol_data::scene::ColorSource::PerGroup(c) => assert_eq!(c.len(), s.atom_count()),
        other => panic!("colours {other:?}"),
    }
    let (m, _) = cartoon_geometry(&s, &CartoonParams::default());
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("1hvr_cartoon.obj");
    std::fs::write(&out, ferromol_io::mesh_out::write_obj(&m)).expect("write OBJ");
}

#[test]
fn trace_only_chains_and_lone_residues_stay_finite() {
    let mut s = load("adk_open.pdb");
    // No carbonyls (a CA trace): frames are carried along the curve instead.
    for name in &mut s.atoms.name {
        if matches!(name.trim(), "C" | "O" | "N") {
            *name = "X".to_string();
        }
    }
    // Residue 50 alone, far from its neighbours: a piece of one residue.
    for a in s.residues.atoms[50].clone() {
        s.atoms.position[a as usize][1] += 40.0;
    }
    let (m, info) = cartoon_geometry(&s, &CartoonParams::default());
    let segs = polymer_segments(&s, 0);
    assert_eq!(segs.len(), 3);
    assert_eq!(segs[1].residues.len(), 1);
    assert_eq!(info.pieces, 3);
    check_mesh("adk trace only", &s, &m);
    check_pieces("adk trace only", &s, &m, &segs);
    let groups: HashSet<u32> = m.groups.as_ref().unwrap().iter().copied().collect();
    assert!(
        groups.contains(&segs[1].residues[0].atom),
        "lone residue drawn"
    );
    // Frames stay orthonormal without carbonyls.
    for a in &info.axis {
        let f = a.frame;
        assert!(dot(f.tangent, f.width_dir).abs() < 1e-3);
        assert!((len(f.normal) - 1.0).abs() < 1e-3);
    }
}

#[test]
fn empty_and_ligand_only_structures_give_empty_meshes() {
    let (m, info) = cartoon_geometry(&Structure::default(), &CartoonParams::default());
    assert!(m.positions.is_empty() && m.triangles.is_empty() && info.pieces == 0);
    let mut s = load("1hvr.pdb");
    // Only the HETATM ligand and waters left as residues that count: rename the polymer away.
    for r in 0..s.residue_count() {
        if !s.residues.hetero[r] {
            s.residues.name[r] = "LIG".to_string();
            for a in s.residues.atoms[r].clone() {
                s.atoms.name[a as usize] = format!("Q{a}");
            }
        }
    }
    let (m, info) = cartoon_geometry(&s, &CartoonParams::default());
    assert!(m.is_consistent());
    // The CSO residues (modified amino acids, HETATM) are still polymer residues.
    let traced: usize = polymer_segments(&s, 0)
        .iter()
        .map(|g| g.residues.len())
        .sum();
    assert_eq!(
        info.axis
            .iter()
            .map(|a| a.residue)
            .collect::<HashSet<_>>()
            .len(),
        traced
    );
}

#[test]
fn secondary_structure_colours_follow_the_residues() {
    let s = load("adk_open.pdb");
    let c = ferromol_compute::repr::secondary_structure_colors(&s);
    assert_eq!(c.len(), s.atom_count());
    let helix = (0..s.atom_count())
        .find(|&a| s.residues.secondary[s.atoms.residue[a] as usize] == SecondaryStructure::Helix)
        .unwrap();
    let coil = (0..s.atom_count())
        .find(|&a| s.residues.secondary[s.atoms.residue[a] as usize] == SecondaryStructure::Coil)
        .unwrap();
    assert_ne!(c[helix], c[coil]);
}
