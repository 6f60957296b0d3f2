//! Solvent-accessible surface (SAS): the boundary of the union of atoms enlarged by the probe.
//!
//! The field is `maxᵢ (Rᵢ - dᵢ)` with `Rᵢ = vdW + probe` and `dᵢ` the distance to atom `i`:
//! positive inside the union, zero exactly on it, so the isosurface at 0 is the SAS and the
//! per-point id is the atom whose sphere reaches farthest there. Each atom writes only within
//! `Rᵢ + 2 · resolution`; farther points keep `-2 · resolution`, which is enough for marching
//! cubes since only points within one cell of the surface decide where it lies.

use super::density::NO_ATOM;
use super::ses::MolecularSurfaceParams;
use super::slabs::{fill, Grid, Slab, SlabOp};
use ferromol_data::Volume;

/// SAS field of atoms `positions` with van der Waals radii `vdw` (isosurface at 0, inside
/// above) and per grid point the atom reaching farthest (or [`NO_ATOM`]). The grid is the atom
/// bounds padded by `max(vdW + probe) + 3 · resolution`.
///
/// Panics when `positions` and `vdw` differ in length.
pub fn sas_field(
    positions: &[[f32; 3]],
    vdw: &[f32],
    p: &MolecularSurfaceParams,
) -> (Volume, Vec<u32>) {
    assert_eq!(positions.len(), vdw.len(), "one radius per position");
    let Some((lo, hi)) = ferromol_data::structure::bounds_of(positions) else {
        return (Volume::default(), Vec::new());
    };
    let probe = p.probe_radius.max(0.0);
    let radii: Vec<f32> = vdw.iter().map(|r| r.clamp(1e-3, 1e3) + probe).collect();
    let rmax = radii.iter().copied().fold(0.0f32, f32::max);
    let grid = Grid::around(lo, hi, p.resolution, |res| rmax + 3.0 * res);
    let margin = 2.0 * grid.res;
    let mut data = vec![-margin; grid.len()];
    let mut ids = vec![NO_ATOM; grid.len()];
    let atoms: Vec<u32> = (0..positions.len() as u32).collect();
    let op = SasOp {
        grid: &grid,
        positions,
        radii: &radii,
        margin,
    };
    let stats = fill(
        &grid,
        &atoms,
        |&a| {
            let (z0, z1) = grid.span(2, positions[a as usize][2], radii[a as usize] + margin);
            (z0, z1, 0)
        },
        &mut data,
        &mut ids,
        &op,
    );
    (grid.into_volume(data, stats), ids)
}

/// One atom's `R - d` written where it is the largest so far.
struct SasOp<'a> {
    grid: &'a Grid,
    positions: &'a [[f32; 3]],
    radii: &'a [f32],
    margin: f32,
}

impl SlabOp<u32> for SasOp<'_> {
    #[inline(always)]
    fn apply(&self, &a: &u32, slab: &mut Slab) {
        let grid = self.grid;
        let [nx, ny, _] = grid.dims;
        let c = self.positions[a as usize];
        let r = self.radii[a as usize];
        let reach = r + self.margin;
        let (zb, ze) = grid.span(2, c[2], reach);
        let (yb, ye) = grid.span(1, c[1], reach);
        for z in zb.max(slab.z0)..ze.min(slab.z1) {
            let dz = grid.coord(2, z) - c[2];
            for y in yb..ye {
                let dy = grid.coord(1, y) - c[1];
                let dyz2 = dy * dy + dz * dz;
                if dyz2 >= reach * reach {
                    continue;
                }
                let (xb, xe) = grid.span(0, c[0], (reach * reach - dyz2).sqrt());
                let row = ((z - slab.z0) * ny + y) * nx;
                let (d, id) = (
                    &mut slab.data[row + xb..row + xe],
                    &mut slab.ids[row + xb..],
                );
                for (k, (v, i)) in d.iter_mut().zip(id).enumerate() {
                    let dx = grid.coord(0, xb + k) - c[0];
                    let s = r - (dx * dx + dyz2).sqrt();
                    if s > *v {
                        *v = s;
                        *i = a;
                    }
                }
            }
        }
    }
}
