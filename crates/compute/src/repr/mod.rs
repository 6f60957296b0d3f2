//! Representations: structures and particles turned into render objects (geometry plus style
//! data), engine-agnostic so the raster engine and the ray tracer draw the same thing.
//!
//! Geometry (`*_geometry`) and style ([`paint`]) are separate steps: every structure geometry
//! groups its elements by atom index, so one per-atom colour table from a [`ColorTheme`]
//! restyles any of them without touching positions.

mod backbone;
mod ball_and_stick;
mod cartoon;
pub mod color;
pub mod labels;
mod lines;
mod paint;
pub mod palette;
mod particles;
mod residue_scales;
mod size;
mod spacefill;
mod sticks;
mod surface;

pub use backbone::backbone_geometry;
pub use ball_and_stick::{ball_and_stick, BallAndStickParams};
pub use cartoon::{
    cartoon_geometry_objects, cartoon_object, mesh_geometry, secondary_structure_colors,
};
pub use color::{atom_colors, operator_colors, secondary_structure_color, ColorTheme, THEME_NAMES};
pub use labels::{labels, LabelLevel, LabelParams};
pub use lines::{lines_geometry, points_geometry};
pub use paint::{paint, StyleOverrides};
pub use particles::particle_spheres;
pub use residue_scales::{kyte_doolittle, residue_name_color};
pub use size::{atom_sizes, SizeTheme, SIZE_THEME_NAMES};
pub use spacefill::{spacefill, spacefill_geometry, SpacefillParams};
pub use sticks::{ball_and_stick_geometry, licorice_geometry};
pub use surface::{
    gaussian_surface_object, mesh_object, molecular_surface_mesh, surface_mesh,
    MolecularSurfaceRepr, SurfaceParams,
};
