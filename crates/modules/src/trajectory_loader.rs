//! `TrajectoryLoader`: a topology plus a trajectory, served as one structure per frame.

use crate::calls::{aabb_of, StructureCall};
use crate::file_param::{required_path, stamp};
use crate::structure_loader::{load_structure, BondMode};
use ferromol_core::{
    key_of, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError, ModuleType,
    Param, PathExistence, PathKind, Versioned,
};
use ferromol_data::{Structure, UnitCell};
use ferromol_io::open::{open_trajectory, DynTrajectory};
use std::sync::Arc;

/// Streams trajectory frames (XTC, TRR, DCD, GRO, XYZ, LAMMPS dump, multi-model PDB) onto a
/// topology (PDB, GRO, PSF, prmtop, …).
pub struct TrajectoryLoader {
    topology: Param<String>,
    trajectory: Param<String>,
    /// The topology, keyed by its file parameter and stamp.
    topo: Option<(u64, Arc<Structure>)>,
    /// The open trajectory, keyed by its file parameter and stamp.
    traj: Option<(u64, DynTrajectory)>,
    memo: Memo<Structure>,
}

impl Module for TrajectoryLoader {}

impl ModuleType for TrajectoryLoader {
    const NAME: &'static str = "TrajectoryLoader";
    const DESCRIPTION: &'static str = "a topology file plus a trajectory, one structure per frame";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<StructureCall>(
            "output",
            "the structure at the requested frame",
            Self::extent,
            Self::data,
        );
        TrajectoryLoader {
            topology: b.file_path(
                "topology",
                "atoms, residues and bonds (PDB, GRO, PSF, prmtop, mmCIF, …)",
                PathKind::File,
                PathExistence::MustExist,
                &[],
            ),
            trajectory: b.file_path(
                "trajectory",
                "coordinates per frame (XTC, TRR, DCD, GRO, XYZ, LAMMPS dump, …)",
                PathKind::File,
                PathExistence::MustExist,
                &[],
            ),
            topo: None,
            traj: None,
            memo: Memo::default(),
        }
    }
}

impl TrajectoryLoader {
    fn open(&mut self, ctx: &Context) -> Result<(u64, u64), ModuleError> {
        let tp = required_path(ctx, &self.topology, "topology")?;
        let tk = key_of((ctx.changed_at(&self.topology), stamp(&tp)));
        if self.topo.as_ref().map(|(k, _)| *k) != Some(tk) {
            let (s, _) = load_structure(&tp, BondMode::Auto).map_err(|e| ctx.error(e))?;
            self.topo = Some((tk, Arc::new(s)));
        }
        let jp = required_path(ctx, &self.trajectory, "trajectory")?;
        let jk = key_of((ctx.changed_at(&self.trajectory), stamp(&jp)));
        if self.traj.as_ref().map(|(k, _)| *k) != Some(jk) {
            let (_, t) = open_trajectory(&jp).map_err(|e| ctx.error(e))?;
            self.traj = Some((jk, t));
        }
        let atoms = self.topo.as_ref().map_or(0, |(_, s)| s.atom_count());
        let per_frame = self.traj.as_ref().map_or(0, |(_, t)| t.atom_count());
        if atoms != per_frame {
            return Err(ctx.error(format!(
                "the topology has {atoms} atoms but the trajectory {per_frame} per frame"
            )));
        }
        Ok((tk, jk))
    }

    fn frame_count(&self) -> u32 {
        self.traj
            .as_ref()
            .map_or(0, |(_, t)| t.frame_count() as u32)
    }

    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        let s = self.data(ctx, r)?;
        Ok(Extent {
            frame_count: self.frame_count(),
            bounds: aabb_of(&s.data),
        })
    }

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Structure>, ModuleError> {
        let keys = self.open(ctx)?;
        let count = self.frame_count();
        if count == 0 {
            return Err(ctx.error("the trajectory has no frames"));
        }
        // Past the end, the last frame is served; the version says which one.
        let frame = r.frame.min(count - 1);
        let topo = Arc::clone(&self.topo.as_ref().expect("opened above").1);
        let traj = &mut self.traj.as_mut().expect("opened above").1;
        self.memo.get_or_try(key_of((keys, frame)), frame, || {
            let f = traj.read_frame(frame as usize).map_err(|e| ctx.error(e))?;
            let mut s = (*topo).clone();
            s.atoms.position = f.positions;
            if let Some(b) = f.sim_box {
                let (lengths, angles) = b.lengths_angles();
                let space_group = s
                    .cell
                    .as_ref()
                    .map(|c| c.space_group.clone())
                    .unwrap_or_default();
                s.cell = Some(UnitCell {
                    lengths,
                    angles,
                    space_group,
                });
            }
            Ok(s)
        })
    }
}
