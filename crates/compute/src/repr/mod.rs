//! Representations: structures and particles turned into render objects (geometry plus style
//! data), engine-agnostic so the raster engine and the ray tracer draw the same thing.

mod ball_and_stick;
mod cartoon;
pub mod color;
mod particles;
mod spacefill;
mod surface;

pub use ball_and_stick::{ball_and_stick, BallAndStickParams};
pub use cartoon::{cartoon_object, secondary_structure_colors};
pub use color::ColorTheme;
pub use particles::particle_spheres;
pub use spacefill::{spacefill, SpacefillParams};
pub use surface::{
    gaussian_surface_object, mesh_object, molecular_surface_mesh, surface_mesh,
    MolecularSurfaceRepr, SurfaceParams,
};
