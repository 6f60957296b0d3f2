//! `ParticleLoader`: MegaMol particle list data (MMPLD), frame by frame.

use crate::calls::ParticleCall;
use crate::file_param::{required_path, stamp};
use ferromol_core::{
    key_of, Aabb, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError,
    ModuleType, Param, PathExistence, PathKind, Versioned,
};
use ferromol_data::ParticleFrame;
use ferromol_io::mmpld::MmpldReader;
use ferromol_io::open::{open_particles, ReadSeek};

/// Streams MMPLD frames.
pub struct ParticleLoader {
    filename: Param<String>,
    reader: Option<(u64, MmpldReader<Box<dyn ReadSeek>>)>,
    memo: Memo<ParticleFrame>,
}

impl Module for ParticleLoader {}

impl ModuleType for ParticleLoader {
    const NAME: &'static str = "ParticleLoader";
    const DESCRIPTION: &'static str =
        "reads MegaMol particle list data (MMPLD 1.0–1.3) frame by frame";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.data_callee::<ParticleCall>(
            "output",
            "the particle lists of a frame",
            Self::extent,
            Self::data,
        );
        ParticleLoader {
            filename: b.file_path(
                "filename",
                "the MMPLD file",
                PathKind::File,
                PathExistence::MustExist,
                &["mmpld"],
            ),
            reader: None,
            memo: Memo::default(),
        }
    }
}

impl ParticleLoader {
    fn open(&mut self, ctx: &Context) -> Result<u64, ModuleError> {
        let path = required_path(ctx, &self.filename, "filename")?;
        let key = key_of((ctx.changed_at(&self.filename), stamp(&path)));
        if self.reader.as_ref().map(|(k, _)| *k) != Some(key) {
            self.reader = Some((key, open_particles(&path).map_err(|e| ctx.error(e))?));
        }
        Ok(key)
    }

    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        self.open(ctx)?;
        let reader = &self.reader.as_ref().expect("opened above").1;
        let h = reader.header();
        let _ = r;
        Ok(Extent {
            frame_count: reader.frame_count() as u32,
            bounds: Some(Aabb {
                min: h.bbox.0,
                max: h.bbox.1,
            }),
        })
    }

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<ParticleFrame>, ModuleError> {
        let key = self.open(ctx)?;
        let reader = &mut self.reader.as_mut().expect("opened above").1;
        let count = reader.frame_count() as u32;
        if count == 0 {
            return Err(ctx.error("the file has no frames"));
        }
        let frame = r.frame.min(count - 1);
        self.memo.get_or_try(key_of((key, frame)), frame, || {
            reader.read_frame(frame as usize).map_err(|e| ctx.error(e))
        })
    }
}
