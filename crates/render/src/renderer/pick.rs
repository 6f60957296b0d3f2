//! Picking on the renderer: a 1×1 id tile at the asked pixel, read back now or later.

use super::Renderer;
use crate::camera::Rect;
use crate::error::{RenderError, Result};
use crate::picking::{self, PickHit};
use crate::target;

impl Renderer {
    /// What is visible at pixel `(x, y)` of the last rendered size.
    pub fn pick(&mut self, x: u32, y: u32) -> Result<Option<PickHit>> {
        let (w, h) = self.last_size;
        if w == 0 {
            return Err(RenderError::InvalidScene(
                "pick before any render: size unknown".into(),
            ));
        }
        self.pick_at(x, y, w, h)
    }

    /// What is visible at pixel `(x, y)` of a `width × height` image (renders a 1×1 id tile).
    pub fn pick_at(&mut self, x: u32, y: u32, width: u32, height: u32) -> Result<Option<PickHit>> {
        if x >= width || y >= height {
            return Ok(None);
        }
        self.draw_pick_tile(x, y, width, height)?;
        let t = self.pick_targets.as_ref().expect("allocated above");
        let tex = &t.pick.as_ref().expect("pick target made by draw_tile").0;
        let bytes = target::read_texture(&self.ctx.device, &self.ctx.queue, tex, 1, 1, 16)?;
        let texel: [u32; 4] = std::array::from_fn(|i| {
            u32::from_le_bytes(bytes[i * 4..i * 4 + 4].try_into().expect("4 bytes"))
        });
        Ok(picking::decode(texel))
    }

    /// Starts a pick without waiting for the GPU (browsers cannot block on it): renders the
    /// 1×1 id tile and maps its copy; [`picking::PendingPick::poll`] delivers the hit.
    /// `None` for a pixel outside the image.
    pub fn pick_async(
        &mut self,
        x: u32,
        y: u32,
        width: u32,
        height: u32,
    ) -> Result<Option<picking::PendingPick>> {
        if x >= width || y >= height {
            return Ok(None);
        }
        self.draw_pick_tile(x, y, width, height)?;
        let t = self.pick_targets.as_ref().expect("allocated above");
        let tex = &t.pick.as_ref().expect("pick target made by draw_tile").0;
        Ok(Some(picking::PendingPick::start(
            &self.ctx.device,
            &self.ctx.queue,
            tex,
        )))
    }

    /// Renders and submits the 1×1 id tile at `(x, y)` of a `width × height` image.
    fn draw_pick_tile(&mut self, x: u32, y: u32, width: u32, height: u32) -> Result<()> {
        Self::ensure_targets(&mut self.pick_targets, &self.ctx.device, 1, 1);
        let (enc, _) = self.draw_tile(
            width,
            height,
            Rect {
                x,
                y,
                width: 1,
                height: 1,
            },
            true,
            [0.0, 0.0],
        )?;
        self.ctx.queue.submit([enc.finish()]);
        Ok(())
    }
}
