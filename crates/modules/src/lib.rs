//! ferromol's module library: loaders, processors and (later) renderers and views, each a
//! [`ferromol_core::Module`], plus the call types that join them.

mod assembly;
pub mod calls;
mod file_param;
mod particle_loader;
mod renderers;
mod selection;
mod structure_loader;
mod trajectory_loader;
mod view;
mod view_effects;
mod view_marking;
mod volume_loader;

pub use assembly::Assembly;
pub use calls::{ParticleCall, SceneCall, StructureCall, ViewCall, VolumeCall};
pub use particle_loader::ParticleLoader;
pub use renderers::{
    geometry_builds, label_object, BackboneRenderer, BallAndStickRenderer, CartoonRenderer,
    GaussianSurfaceRenderer, Labels, LicoriceRenderer, LinesRenderer, MolecularSurfaceRenderer,
    ParticleSphereRenderer, PointsRenderer, SpacefillRenderer, LABEL_LEVELS,
};
pub use selection::AtomSelection;
pub use structure_loader::{load_structure, BondMode, StructureLoader};
pub use trajectory_loader::TrajectoryLoader;
pub use view::{View3D, ENGINES};
pub use view_effects::{load_png, load_skybox, ANTIALIAS, BACKGROUNDS, SKYBOX_FACES};
pub use volume_loader::VolumeLoader;

use ferromol_core::Registry;

/// Every call and module type of the product, registered.
pub fn registry() -> Registry {
    let mut r = Registry::new();
    r.register_data_call::<StructureCall>();
    r.register_data_call::<VolumeCall>();
    r.register_data_call::<ParticleCall>();
    r.register_data_call::<SceneCall>();
    r.register_data_call::<ViewCall>();
    r.register_module::<StructureLoader>();
    r.register_module::<TrajectoryLoader>();
    r.register_module::<VolumeLoader>();
    r.register_module::<ParticleLoader>();
    r.register_module::<AtomSelection>();
    r.register_module::<Assembly>();
    r.register_module::<SpacefillRenderer>();
    r.register_module::<BallAndStickRenderer>();
    r.register_module::<ParticleSphereRenderer>();
    r.register_module::<GaussianSurfaceRenderer>();
    r.register_module::<MolecularSurfaceRenderer>();
    r.register_module::<CartoonRenderer>();
    r.register_module::<LicoriceRenderer>();
    r.register_module::<LinesRenderer>();
    r.register_module::<PointsRenderer>();
    r.register_module::<BackboneRenderer>();
    r.register_module::<Labels>();
    r.register_module::<View3D>();
    r
}
