//! Marks on the renderer: which groups are highlighted or selected, and the pass that
//! draws them over the colour target.

use super::Renderer;
use crate::camera::Rect;
use crate::error::{RenderError, Result};
use crate::marking::MarkingSettings;

impl Renderer {
    /// Chooses how marked groups look (default: Mol*'s pink highlight, green selection).
    pub fn set_marking(&mut self, settings: MarkingSettings) {
        self.marking_settings = settings;
    }

    /// The marking settings in use.
    pub fn marking(&self) -> &MarkingSettings {
        &self.marking_settings
    }

    /// How many groups each object's marks cover (largest group id + 1).
    pub fn group_counts(&self) -> Vec<u32> {
        self.marks.ranges.iter().map(|r| r.1).collect()
    }

    /// Replaces the marks of object `object_id`: `marks[g]` holds the
    /// [`crate::marking::MARK_HIGHLIGHT`] / [`crate::marking::MARK_SELECT`] bits of group `g`. Only the
    /// mark buffer is written (at the next frame), never geometry or styling.
    pub fn set_marks(&mut self, object_id: usize, marks: &[u8]) -> Result<()> {
        if !self.marks.set(object_id, marks) {
            return Err(RenderError::InvalidScene(format!(
                "no object {object_id} to mark (scene has {})",
                self.objects.len()
            )));
        }
        self.marks_dirty = true;
        Ok(())
    }

    /// Removes every mark.
    pub fn clear_marks(&mut self) {
        self.marks.clear();
        self.marks_dirty = true;
    }

    /// Encodes the marking pass over the colour target when anything visible is marked.
    pub(super) fn encode_marking(&mut self, enc: &mut wgpu::CommandEncoder, rect: Rect) {
        if self.marks_dirty {
            let (device, queue) = (&self.ctx.device, &self.ctx.queue);
            self.stats.mark_bytes += self.marking.upload_marks(device, queue, &self.marks);
            self.stats.mark_uploads += 1;
            self.marks_dirty = false;
        }
        if !self.marking_settings.enabled || !self.marks.any() {
            return;
        }
        let targets = self.targets.as_ref().expect("targets allocated");
        let draws = self
            .objects
            .iter()
            .zip(&self.marks.marked)
            .filter(|(o, &m)| m && o.visible)
            .map(|(o, _)| (&self.pipelines[o.kind as usize].pick, o));
        self.marking.encode(
            &self.ctx.device,
            &self.ctx.queue,
            enc,
            &self.marking_settings,
            &self.frame_bind_group,
            draws,
            &targets.color_view,
            &targets.depth_view,
            (rect.width, rect.height),
        );
    }
}
