//! Cartoon representation: the ribbon/tube/arrow mesh coloured per residue trace atom.

use super::color::{atom_colors, ColorTheme};
use super::surface::mesh_object;
use crate::cartoon::{cartoon_mesh, CartoonParams};
use ferromol_data::scene::{Primitive, RenderObject};
use ferromol_data::{Mesh, Structure};

/// The cartoon of the first model as a mesh object; group ids are trace atoms (CA, C4'), so
/// the per-atom colours of `theme` apply and picking reports the residue.
pub fn cartoon_object(s: &Structure, p: &CartoonParams, theme: ColorTheme) -> RenderObject {
    mesh_object(s, cartoon_mesh(s, p), theme)
}

/// A mesh whose vertex groups are atom indices as an unstyled render object.
pub fn mesh_geometry(mesh: Mesh) -> RenderObject {
    let indices = mesh.triangles.iter().flatten().copied().collect();
    RenderObject::new(Primitive::Mesh {
        positions: mesh.positions,
        normals: mesh.normals,
        indices,
        groups: mesh.groups,
    })
}

/// Cartoon geometry of the first model (unstyled; group ids are trace atoms).
pub fn cartoon_geometry_objects(s: &Structure, p: &CartoonParams) -> Vec<RenderObject> {
    vec![mesh_geometry(cartoon_mesh(s, p))]
}

/// One colour per atom by its residue's secondary structure (Mol*'s palette; nucleotides in
/// Mol*'s DNA/RNA colours), for [`ferromol_data::scene::ColorSource::PerGroup`].
pub fn secondary_structure_colors(s: &Structure) -> Vec<[f32; 4]> {
    atom_colors(s, ColorTheme::SecondaryStructure)
}
