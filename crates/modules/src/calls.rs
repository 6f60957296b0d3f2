//! The call types of the module library.

use ferromol_core::{call::DATA_INTENTS, CallType, DataCall};
use ferromol_data::Structure;
use serde_json::json;

/// A molecular structure (models, chains, residues, atoms, bonds) per frame.
pub struct StructureCall;

impl CallType for StructureCall {
    const NAME: &'static str = "StructureCall";
    const DESCRIPTION: &'static str =
        "a molecular structure: atoms, residues, chains, models, bonds";
    const INTENTS: &'static [&'static str] = DATA_INTENTS;
}

impl DataCall for StructureCall {
    type Data = Structure;

    fn summarize(s: &Structure) -> serde_json::Value {
        let bounds = s.bounds().map(|(lo, hi)| json!({ "min": lo, "max": hi }));
        json!({
            "title": s.title,
            "atoms": s.atom_count(),
            "residues": s.residue_count(),
            "chains": s.chain_count(),
            "models": s.model_count(),
            "bonds": s.bonds.len(),
            "bounds": bounds,
        })
    }
}

/// The bounds of a structure as an extent's box.
pub(crate) fn aabb_of(s: &Structure) -> Option<ferromol_core::Aabb> {
    s.bounds()
        .map(|(min, max)| ferromol_core::Aabb { min, max })
}

/// A scalar volume on a grid (density maps, potentials).
pub struct VolumeCall;

impl CallType for VolumeCall {
    const NAME: &'static str = "VolumeCall";
    const DESCRIPTION: &'static str = "a scalar field on a grid with origin and voxel axes";
    const INTENTS: &'static [&'static str] = DATA_INTENTS;
}

impl DataCall for VolumeCall {
    type Data = ferromol_data::Volume;

    fn summarize(v: &ferromol_data::Volume) -> serde_json::Value {
        json!({
            "dims": v.dims,
            "origin": v.origin,
            "axes": v.axes,
            "min": v.stats.min,
            "max": v.stats.max,
            "mean": v.stats.mean,
            "rms": v.stats.rms,
        })
    }
}

/// Particle lists of one frame (MegaMol's multi-list model).
pub struct ParticleCall;

impl CallType for ParticleCall {
    const NAME: &'static str = "ParticleCall";
    const DESCRIPTION: &'static str = "particle lists per frame: positions, radii, colours, ids";
    const INTENTS: &'static [&'static str] = DATA_INTENTS;
}

impl DataCall for ParticleCall {
    type Data = ferromol_data::ParticleFrame;

    fn summarize(f: &ferromol_data::ParticleFrame) -> serde_json::Value {
        json!({
            "lists": f.lists.len(),
            "particles": f.particle_count(),
            "bbox": { "min": f.bbox.0, "max": f.bbox.1 },
            "time": f.time,
        })
    }
}

/// Render objects a representation or renderer produced (renderers chain, MegaMol-style).
pub struct SceneCall;

impl CallType for SceneCall {
    const NAME: &'static str = "SceneCall";
    const DESCRIPTION: &'static str =
        "render objects (spheres, cylinders, meshes, …) with their styles";
    const INTENTS: &'static [&'static str] = DATA_INTENTS;
}

impl DataCall for SceneCall {
    type Data = Vec<ferromol_data::scene::RenderObject>;

    fn summarize(objects: &Self::Data) -> serde_json::Value {
        let elements: usize = objects.iter().map(|o| o.primitive.element_count()).sum();
        json!({ "objects": objects.len(), "elements": elements })
    }
}

/// A whole scene as a view sees it: objects, camera, lights, background — what frontends draw.
pub struct ViewCall;

impl CallType for ViewCall {
    const NAME: &'static str = "ViewCall";
    const DESCRIPTION: &'static str = "the complete scene of a view, ready for a rendering engine";
    const INTENTS: &'static [&'static str] = DATA_INTENTS;
}

impl DataCall for ViewCall {
    type Data = ferromol_data::scene::Scene;

    fn summarize(s: &Self::Data) -> serde_json::Value {
        let b = s.bounds();
        json!({
            "objects": s.objects.len(),
            "camera": { "position": s.camera.position, "target": s.camera.target, "up": s.camera.up,
                        "fov": s.camera.fov_y_deg },
            "bounds": { "min": b.min, "max": b.max },
        })
    }
}
