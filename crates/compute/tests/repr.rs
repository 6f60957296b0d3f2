//! Representation geometry and colour/size themes on real structures: property tests.

use ferromol_compute::repr::*;
use ferromol_data::scene::{ColorSource, Primitive};
use ferromol_data::{SecondaryStructure, Structure};
use std::path::Path;

fn load(name: &str) -> Structure {
    let path = format!(
        "{}/../../testdata/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let path = Path::new(&path);
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    ferromol_io::pdb::read(&bytes, path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn atoms_named(s: &Structure, name: &str) -> Vec<usize> {
    (0..s.atom_count())
        .filter(|&a| s.atoms.name[a].trim() == name)
        .collect()
}

#[test]
fn secondary_structure_theme_paints_dssp_helices_in_the_helix_colour() {
    let mut s = load("adk_open.pdb");
    // Forget the file's HELIX/SHEET records: the theme must fall back to DSSP.
    s.residues
        .secondary
        .iter_mut()
        .for_each(|c| *c = SecondaryStructure::Coil);
    let dssp = ferromol_compute::dssp::dssp(&s);
    let colors = atom_colors(&s, ColorTheme::SecondaryStructure);
    let helix = secondary_structure_color(SecondaryStructure::Helix);
    let strand = secondary_structure_color(SecondaryStructure::Strand);
    let (mut helices, mut strands) = (0, 0);
    for a in atoms_named(&s, "CA") {
        let ss = dssp[s.atoms.residue[a] as usize];
        if ss == SecondaryStructure::Helix {
            assert_eq!(colors[a], helix, "atom {a}");
            helices += 1;
        }
        if matches!(ss, SecondaryStructure::Strand | SecondaryStructure::Bridge) {
            assert_eq!(colors[a], strand, "atom {a}");
            strands += 1;
        } else {
            assert_ne!(colors[a], strand, "atom {a} is {ss:?}");
        }
    }
    assert!(helices > 50 && strands > 10, "{helices} {strands}");
}

#[test]
fn b_factor_theme_runs_blue_to_red_and_occupancy_follows_viridis() {
    let s = load("1hvr.pdb");
    let c = atom_colors(&s, ColorTheme::BFactor);
    let b = &s.atoms.b_factor;
    let lo = (0..b.len()).min_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap();
    let hi = (0..b.len()).max_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap();
    assert_eq!(c[lo], palette::blue_white_red(0.0));
    assert_eq!(c[hi], palette::blue_white_red(1.0));
    assert!(c[lo][2] > c[lo][0] && c[hi][0] > c[hi][2]);
    let o = atom_colors(&s, ColorTheme::Occupancy);
    for (a, col) in o.iter().enumerate() {
        assert_eq!(*col, palette::viridis(s.atoms.occupancy[a]));
    }
}

#[test]
fn hydrophobicity_sequence_and_molecule_type_themes() {
    let s = load("1hvr.pdb");
    let hyd = atom_colors(&s, ColorTheme::Hydrophobicity);
    let res = |a: usize| {
        s.residues.name[s.atoms.residue[a] as usize]
            .trim()
            .to_string()
    };
    let ile = (0..s.atom_count()).find(|&a| res(a) == "ILE").unwrap();
    let arg = (0..s.atom_count()).find(|&a| res(a) == "ARG").unwrap();
    // Kyte–Doolittle extremes: ILE (+4.5) the most orange, ARG (−4.5) the most purple.
    assert_eq!(hyd[ile], palette::purple_white_orange(1.0));
    assert_eq!(hyd[arg], palette::purple_white_orange(0.0));
    // Sequence position: viridis from the first residue of each chain to its last.
    let seq = atom_colors(&s, ColorTheme::SequenceId);
    for c in 0..s.chain_count() {
        let atoms = s.chain_atoms(c);
        let cas: Vec<usize> = (atoms.start as usize..atoms.end as usize)
            .filter(|&a| s.atoms.name[a].trim() == "CA")
            .collect();
        if cas.len() > 2 {
            assert_eq!(seq[cas[0]], palette::viridis(0.0));
            assert_eq!(seq[*cas.last().unwrap()], palette::viridis(1.0));
        }
    }
    // Molecule type: protein atoms and the XK2 ligand differ; every protein atom alike.
    let mt = atom_colors(&s, ColorTheme::MoleculeType);
    let lig = (0..s.atom_count()).find(|&a| res(a) == "XK2").unwrap();
    assert_ne!(mt[ile], mt[lig]);
    assert_eq!(mt[ile], mt[arg]);
    // Residue names: ILE and ARG differ, all ILE atoms alike.
    let rn = atom_colors(&s, ColorTheme::ResidueName);
    assert_ne!(rn[ile], rn[arg]);
    assert_eq!(Some(rn[ile]), residue_name_color("ILE"));
}

#[test]
fn nucleic_complex_themes_tell_dna_from_protein() {
    let s = load("pdb3mht.pdb");
    let res = |a: usize| {
        s.residues.name[s.atoms.residue[a] as usize]
            .trim()
            .to_string()
    };
    let dna = (0..s.atom_count())
        .find(|&a| res(a).starts_with('D'))
        .unwrap();
    let prot = (0..s.atom_count()).find(|&a| res(a) == "ALA").unwrap();
    for theme in [ColorTheme::MoleculeType, ColorTheme::SecondaryStructure] {
        let c = atom_colors(&s, theme);
        assert_ne!(c[dna], c[prot], "{theme:?}");
    }
    let chain = atom_colors(&s, ColorTheme::Chain);
    let model = atom_colors(&s, ColorTheme::ModelIndex);
    assert_ne!(chain[dna], chain[prot]);
    assert_eq!(model[dna], model[prot], "one model");
    let entity = atom_colors(&s, ColorTheme::Entity);
    assert_eq!(entity.len(), s.atom_count());
}

#[test]
fn size_themes() {
    let s = load("1hvr.pdb");
    let vdw = atom_sizes(&s, SizeTheme::Vdw);
    assert_eq!(vdw[0], s.atoms.element[0].vdw_radius());
    assert!(atom_sizes(&s, SizeTheme::Uniform(0.7))
        .iter()
        .all(|&r| r == 0.7));
    let bf = atom_sizes(&s, SizeTheme::BFactor);
    let b = &s.atoms.b_factor;
    for i in 0..s.atom_count() {
        for j in [0, s.atom_count() / 2] {
            if b[i] > b[j] {
                assert!(bf[i] > bf[j]);
            }
        }
    }
}

#[test]
fn geometries_group_by_atom_and_cover_the_structure() {
    let s = load("1hvr.pdb");
    let n = s.atom_count() as u32;
    let groups_ok = |objs: &[ferromol_data::scene::RenderObject]| {
        for o in objs {
            o.primitive.validate().unwrap();
            let max = match &o.primitive {
                Primitive::Spheres {
                    groups, centers, ..
                } => groups
                    .clone()
                    .unwrap_or_else(|| (0..centers.len() as u32).collect())
                    .into_iter()
                    .max(),
                Primitive::Cylinders { groups, .. } => {
                    groups.as_ref().unwrap().iter().flatten().copied().max()
                }
                Primitive::Lines { groups, .. }
                | Primitive::Points {
                    groups: groups @ Some(_),
                    ..
                } => groups.as_ref().unwrap().iter().copied().max(),
                Primitive::Points { positions, .. } => Some(positions.len() as u32 - 1),
                Primitive::Mesh { groups, .. } => groups.as_ref().unwrap().iter().copied().max(),
                Primitive::Text { groups, .. } => groups.as_ref().unwrap().iter().copied().max(),
            };
            assert!(max.is_none_or(|m| m < n));
        }
    };
    let lic = licorice_geometry(&s, 0.2);
    groups_ok(&lic);
    assert_eq!(lic[0].primitive.element_count(), s.atom_count());
    assert_eq!(lic[1].primitive.element_count(), s.bonds.len());
    let Primitive::Cylinders { radii, .. } = &lic[1].primitive else {
        panic!()
    };
    assert_eq!(radii, &vec![0.2]);
    // Lines: every bond in two halves; the lone atoms (waters, ions) as points.
    let lines = lines_geometry(&s, 2.0);
    groups_ok(&lines);
    assert_eq!(lines[0].primitive.element_count(), 2 * s.bonds.len());
    let Primitive::Lines {
        starts,
        ends,
        groups,
        ..
    } = &lines[0].primitive
    else {
        panic!()
    };
    let b = &s.bonds[0];
    assert_eq!(starts[0], s.atoms.position[b.a as usize]);
    assert_eq!(ends[0], ends[1]);
    assert_eq!(&groups.as_ref().unwrap()[..2], &[b.a, b.b]);
    let pts = points_geometry(&s, 3.0);
    groups_ok(&pts);
    assert_eq!(pts[0].primitive.element_count(), s.atom_count());
    // Backbone: one joint per CA, one stick per consecutive pair within a segment.
    let bb = backbone_geometry(&s, 0.3);
    groups_ok(&bb);
    let cas = atoms_named(&s, "CA").len();
    assert_eq!(bb[0].primitive.element_count(), cas);
    assert_eq!(bb[1].primitive.element_count(), cas - 2, "two chains");
    groups_ok(&cartoon_geometry_objects(&s, &Default::default()));
}

#[test]
fn nucleic_backbone_and_cartoon_use_nucleotides() {
    let s = load("pdb3mht.pdb");
    let bb = backbone_geometry(&s, 0.3);
    let Primitive::Spheres { groups, .. } = &bb[0].primitive else {
        panic!()
    };
    let nucleic = groups
        .as_ref()
        .unwrap()
        .iter()
        .filter(|&&a| {
            s.residues.name[s.atoms.residue[a as usize] as usize]
                .trim()
                .starts_with('D')
        })
        .count();
    assert!(nucleic > 20, "{nucleic} nucleotide joints");
    // Nucleotide joints sit on phosphates where the residue has one.
    let on_p = groups
        .as_ref()
        .unwrap()
        .iter()
        .filter(|&&a| s.atoms.name[a as usize].trim() == "P")
        .count();
    assert!(on_p + 2 >= nucleic && on_p > 0, "{on_p} of {nucleic} on P");
}

#[test]
fn painting_recolours_without_touching_geometry() {
    let s = load("1hvr.pdb");
    let geometry = lines_geometry(&s, 1.0);
    let mut painted = geometry.clone();
    paint(
        &mut painted,
        &atom_colors(&s, ColorTheme::Chain),
        &StyleOverrides::default(),
    );
    for (g, p) in geometry.iter().zip(&painted) {
        assert_eq!(g.primitive, p.primitive);
        assert!(matches!(&p.style.color, ColorSource::PerGroup(c) if c.len() == s.atom_count()));
    }
}

#[test]
fn entity_theme_follows_mmcif_entities() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1GBT.cif"
    ));
    let bytes = std::fs::read(path).unwrap();
    let s = ferromol_io::cif::read(&bytes, path).unwrap();
    let c = atom_colors(&s, ColorTheme::Entity);
    let mut seen: Vec<[f32; 4]> = Vec::new();
    for (a, col) in c.iter().enumerate() {
        let e = s.chains.entity[s.atom_chain(a) as usize].expect("mmCIF names entities");
        assert_eq!(*col, palette::category(e as usize));
        if !seen.contains(col) {
            seen.push(*col);
        }
    }
    assert!(
        seen.len() >= 2,
        "protein, ligands and water are different entities"
    );
}
