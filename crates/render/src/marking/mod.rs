//! Marking (Mol*'s highlight and selection): a per-object buffer of per-group marks — none,
//! hover highlight, selected — kept apart from geometry and styling, so changing the
//! selection or the hovered atom writes only these bytes. A marking pass after the colour
//! pass tints the visible marked groups and outlines them (see `shaders/marking.wgsl`).

mod pass;

pub use pass::MarkingPass;

use ferromol_data::scene::Primitive;

/// Mark bit: the group is under the cursor (hover highlight).
pub const MARK_HIGHLIGHT: u8 = 1;
/// Mark bit: the group is selected.
pub const MARK_SELECT: u8 = 2;

/// How marked groups look (Mol*'s `highlightColor`, `selectColor`, marking `edgeScale`,
/// `ghostEdgeStrength`).
#[derive(Clone, Debug, PartialEq)]
pub struct MarkingSettings {
    /// Draw marks at all.
    pub enabled: bool,
    /// Colour of hovered groups and their outline (linear RGB).
    pub highlight_color: [f32; 3],
    /// Colour of selected groups and their outline (linear RGB).
    pub select_color: [f32; 3],
    /// How strongly visible marked fragments take the mark colour (0 outline only, 1 flat).
    pub tint: f32,
    /// Outline width in pixels (0: no outline).
    pub edge_scale: u32,
    /// Opacity of the outline around visible marked parts.
    pub edge_strength: f32,
    /// Opacity of the outline of marked parts hidden behind other geometry.
    pub ghost_strength: f32,
}

impl Default for MarkingSettings {
    /// Mol*'s defaults: pink highlight, green selection, a third of a tint, 1-pixel edges,
    /// hidden edges at 0.3.
    fn default() -> Self {
        MarkingSettings {
            enabled: true,
            highlight_color: [1.0, 0.4, 0.6],
            select_color: [0.2, 1.0, 0.1],
            tint: 0.3,
            edge_scale: 1,
            edge_strength: 1.0,
            ghost_strength: 0.3,
        }
    }
}

/// The number of groups an object's marks cover: the largest group id + 1, or one group per
/// element when the primitive has no group ids.
pub fn group_count(p: &Primitive) -> u32 {
    let top = |g: Option<u32>| g.map_or(0, |m| m + 1);
    match p {
        Primitive::Spheres { groups, .. }
        | Primitive::Mesh { groups, .. }
        | Primitive::Points { groups, .. }
        | Primitive::Lines { groups, .. }
        | Primitive::Text { groups, .. } => match groups {
            Some(g) => top(g.iter().copied().max()),
            None => p.element_count() as u32,
        },
        // Each half of a cylinder carries the group of its end.
        Primitive::Cylinders { groups, .. } => match groups {
            Some(g) => top(g.iter().flatten().copied().max()),
            None => p.element_count() as u32,
        },
    }
}

/// The CPU side of the marks of a scene: one byte per group of each object, back to back.
#[derive(Clone, Debug, Default)]
pub struct Marks {
    /// `(offset, count)` of each object's groups in `bytes`.
    pub ranges: Vec<(u32, u32)>,
    /// Mark bits of every group.
    pub bytes: Vec<u8>,
    /// Whether each object has any mark (only those are drawn by the marking pass).
    pub marked: Vec<bool>,
}

impl Marks {
    /// No marks on objects of `counts` groups each.
    pub fn new(counts: &[u32]) -> Marks {
        let mut ranges = Vec::with_capacity(counts.len());
        let mut total = 0u32;
        for &c in counts {
            ranges.push((total, c));
            total += c;
        }
        Marks {
            ranges,
            bytes: vec![0; total as usize],
            marked: vec![false; counts.len()],
        }
    }

    /// Replaces the marks of `object` (`marks[g]` for group `g`; missing groups unmarked,
    /// extra entries ignored); returns false when there is no such object.
    pub fn set(&mut self, object: usize, marks: &[u8]) -> bool {
        let Some(&(off, n)) = self.ranges.get(object) else {
            return false;
        };
        let dst = &mut self.bytes[off as usize..(off + n) as usize];
        let k = marks.len().min(dst.len());
        dst[..k].copy_from_slice(&marks[..k]);
        dst[k..].fill(0);
        self.marked[object] = dst.iter().any(|&m| m != 0);
        true
    }

    /// Clears every mark.
    pub fn clear(&mut self) {
        self.bytes.fill(0);
        self.marked.fill(false);
    }

    /// Whether any group of any object is marked.
    pub fn any(&self) -> bool {
        self.marked.iter().any(|&m| m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_cover_each_objects_groups() {
        let p = Primitive::Spheres {
            centers: vec![[0.0; 3]; 4],
            radii: vec![1.0],
            groups: Some(vec![0, 7, 7, 2]),
        };
        assert_eq!(group_count(&p), 8);
        let mut m = Marks::new(&[8, 3]);
        assert!(!m.any());
        assert!(m.set(1, &[0, MARK_SELECT, 0, 9, 9]));
        assert_eq!(&m.bytes[8..], &[0, MARK_SELECT, 0]);
        assert!(m.any() && !m.marked[0] && m.marked[1]);
        assert!(!m.set(2, &[1]));
        m.set(1, &[]);
        assert!(!m.any());
    }
}
