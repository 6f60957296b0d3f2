//! `VolumeLoader`: density maps and grids (CCP4/MRC, OpenDX, Gaussian cube).

use crate::calls::VolumeCall;
use crate::file_param::{required_path, stamp};
use ferromol_core::{
    key_of, Aabb, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError,
    ModuleType, Param, PathExistence, PathKind, Versioned,
};
use ferromol_data::Volume;

/// Reads a volumetric file.
pub struct VolumeLoader {
    filename: Param<String>,
    memo: Memo<Volume>,
}

impl Module for VolumeLoader {}

impl ModuleType for VolumeLoader {
    const NAME: &'static str = "VolumeLoader";
    const DESCRIPTION: &'static str =
        "reads a density map or grid (CCP4/MRC, OpenDX, Gaussian cube)";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<VolumeCall>("output", "the volume", Self::extent, Self::data);
        VolumeLoader {
            filename: b.file_path(
                "filename",
                "the map file",
                PathKind::File,
                PathExistence::MustExist,
                &[],
            ),
            memo: Memo::default(),
        }
    }
}

/// The Cartesian bounds of a grid's eight corners.
fn bounds(v: &Volume) -> Option<Aabb> {
    let [nx, ny, nz] = v.dims.map(|d| d.saturating_sub(1) as f32);
    let corners = [
        [0.0, 0.0, 0.0],
        [nx, 0.0, 0.0],
        [0.0, ny, 0.0],
        [0.0, 0.0, nz],
        [nx, ny, 0.0],
        [nx, 0.0, nz],
        [0.0, ny, nz],
        [nx, ny, nz],
    ];
    let pts: Vec<[f32; 3]> = corners
        .iter()
        .map(|c| v.voxel_to_cartesian(c[0], c[1], c[2]))
        .collect();
    ferromol_data::bounds_of(&pts).map(|(min, max)| Aabb { min, max })
}

impl VolumeLoader {
    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        let v = self.data(ctx, r)?;
        Ok(Extent {
            frame_count: 1,
            bounds: bounds(&v.data),
        })
    }

    fn data(&mut self, ctx: &Context, _r: FrameRequest) -> Result<Versioned<Volume>, ModuleError> {
        let path = required_path(ctx, &self.filename, "filename")?;
        let key = key_of((ctx.changed_at(&self.filename), stamp(&path)));
        self.memo.get_or_try(key, 0, || {
            ferromol_io::open::read_volume(&path).map_err(|e| ctx.error(e))
        })
    }
}
