//! What every structure representation module shares: its own atom selection, geometry cached
//! apart from style, per-atom colours from the whole structure, and the style overrides.
//!
//! Three caches make restyling cheap: the selected atoms (structure version + selection), the
//! geometry (selected atoms + the module's geometry parameters) and the colours (structure
//! version + theme + overpaint). A theme or override change only repaints a copy of the cached geometry;
//! a selection change rebuilds this representation alone.

use super::builds::count_build;
use super::style::StyleParams;
use super::{Ports, ThemeParams};
use crate::calls::StructureCall;
use ferromol_compute::repr::paint;
use ferromol_core::{
    key_of, Color, Context, Memo, ModuleBuilder, ModuleError, ModuleType, Param, Versioned,
};
use ferromol_data::scene::RenderObject;
use ferromol_data::select::Selection;
use ferromol_data::symmetry::InstancePart;
use ferromol_data::Structure;
use std::sync::Arc;

/// The atoms a representation shows.
pub(crate) struct Selected {
    /// The selected atoms as a structure of their own.
    pub(crate) structure: Arc<Structure>,
    /// For each selected atom its index in the input; `None` when everything is selected.
    pub(crate) atoms: Option<Vec<u32>>,
}

/// The geometry of the selected atoms of one instancing part (all of them without parts).
pub(crate) struct Part {
    objects: Vec<RenderObject>,
    /// For each atom of the part its index among the selected atoms; `None`: all of them.
    atoms: Option<Vec<u32>>,
    /// The part's operators: its range in the instancing's operator list (`None`: the
    /// instancing, if any, applies as a whole).
    operators: Option<std::ops::Range<usize>>,
}

/// The shared part of a structure representation module.
pub(crate) struct StructureRepr {
    /// Input, chain and output slots.
    pub(crate) ports: Ports<StructureCall>,
    selection: Param<String>,
    theme: ThemeParams,
    overpaint: Param<String>,
    overpaint_color: Param<Color>,
    style: StyleParams,
    selected: Memo<Selected>,
    geometry: Memo<Vec<Part>>,
    /// Per-atom colours, and which atoms the overpaint selection took (empty when none).
    colors: Memo<(Vec<[f32; 4]>, Vec<bool>)>,
}

impl StructureRepr {
    /// Declares the slots and the `selection`, `color::*` and `style::*` parameters.
    pub(crate) fn declare<M: ModuleType>(
        b: &mut ModuleBuilder<M>,
        output: &'static str,
        default_theme: &str,
        default_selection: &str,
        extent: ferromol_core::module::HandlerFn<M, ferromol_core::GetExtent<crate::SceneCall>>,
        data: ferromol_core::module::HandlerFn<M, ferromol_core::GetData<crate::SceneCall>>,
    ) -> Self {
        let ports = Ports::declare(b, "the structure to draw", output, extent, data);
        StructureRepr {
            ports,
            selection: b.string(
                "selection",
                "the atoms to show, e.g. `protein`, `hetero and not water`",
                default_selection,
            ),
            theme: ThemeParams::declare(b, default_theme),
            overpaint: b.string(
                "overpaint::selection",
                "atoms painted in `overpaint::color` over the theme (empty: none)",
                "",
            ),
            overpaint_color: b.color(
                "overpaint::color",
                "the colour of the overpainted atoms",
                Color([0.9, 0.1, 0.1, 1.0]),
            ),
            style: StyleParams::declare(b),
            selected: Memo::default(),
            geometry: Memo::default(),
            colors: Memo::default(),
        }
    }

    /// The representation's objects for a frame: geometry from `build` (run only when the
    /// input, the selection or `geometry_key` changed), painted with the theme and overrides.
    pub(crate) fn data(
        &mut self,
        ctx: &Context,
        frame: u32,
        geometry_key: u64,
        build: impl Fn(&Structure) -> Vec<RenderObject>,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = self.ports.input(ctx, frame)?;
        let text = ctx.param(&self.selection);
        let sel_key = key_of((s.version, ctx.changed_at(&self.selection)));
        let selected = self
            .selected
            .get_or_try(sel_key, s.version.frame, || select(ctx, &s.data, &text))?;
        let inst_parts: Vec<InstancePart> = self
            .ports
            .instancing()
            .map(|i| i.parts.clone())
            .unwrap_or_default();
        let geometry = self.geometry.get_or_try::<ModuleError>(
            key_of((selected.version, geometry_key)),
            s.version.frame,
            || {
                count_build(ctx.module_name());
                let sel = &selected.data.structure;
                if inst_parts.is_empty() {
                    return Ok(vec![Part {
                        objects: build(sel),
                        atoms: None,
                        operators: None,
                    }]);
                }
                // One geometry per generator group, drawn with that group's operators.
                let mut first_op = 0;
                let mut parts = Vec::with_capacity(inst_parts.len());
                for p in &inst_parts {
                    let keep: Vec<bool> = (0..sel.atom_count())
                        .map(|a| {
                            let c = sel.residues.chain[sel.atoms.residue[a] as usize] as usize;
                            p.chains.iter().any(|x| *x == sel.chains.label[c])
                        })
                        .collect();
                    let sub = subset(sel, &keep);
                    parts.push(Part {
                        objects: build(&sub.structure),
                        atoms: sub.atoms,
                        operators: Some(first_op..first_op + p.operators.len()),
                    });
                    first_op += p.operators.len();
                }
                Ok(parts)
            },
        )?;
        self.ports.parts_applied = true;
        let theme = self.theme.get(ctx);
        let overpaint = ctx.param(&self.overpaint);
        let overpaint_color = ctx.param(&self.overpaint_color).0;
        let color_key = key_of((
            s.version,
            self.theme.key(ctx),
            ctx.changed_at(&self.overpaint),
            ctx.changed_at(&self.overpaint_color),
        ));
        let colors = self
            .colors
            .get_or_try::<ModuleError>(color_key, s.version.frame, || {
                let mut c = ferromol_compute::repr::atom_colors(&s.data, theme);
                let mut painted = Vec::new();
                if !overpaint.trim().is_empty() {
                    painted = parse(ctx, "overpaint::selection", &overpaint)?.evaluate(&s.data);
                    for (c, _) in c.iter_mut().zip(&painted).filter(|(_, k)| **k) {
                        *c = overpaint_color;
                    }
                    if !painted.contains(&true) {
                        painted.clear();
                    }
                }
                Ok((c, painted))
            })?;
        let overrides = self.style.get(ctx);
        let by_operator = theme == ferromol_compute::repr::ColorTheme::Operator;
        self.ports.theme_by_operator = by_operator;
        let instancing = self.ports.instancing().cloned();
        let own_key = key_of((geometry.version, colors.version, self.style.key(ctx)));
        self.ports.output(ctx, own_key, s.version.frame, || {
            // Colours come from the whole structure, so every representation of it agrees.
            let (all, all_painted) = &*colors.data;
            let mapped;
            let (table, painted): (&[[f32; 4]], &[bool]) = match &selected.data.atoms {
                None => (all, all_painted),
                Some(idx) => {
                    mapped = (pick(all, idx), pick(all_painted, idx));
                    (&mapped.0, &mapped.1)
                }
            };
            // Copies coloured by operator keep the overpaint: per instance and group.
            let by_copy = instancing
                .as_ref()
                .filter(|i| (by_operator || i.color_by_operator) && !painted.is_empty());
            let mut objects = Vec::new();
            for part in geometry.data.iter() {
                let mut objs = part.objects.clone();
                let part_painted = match &part.atoms {
                    None => {
                        paint(&mut objs, table, &overrides);
                        std::borrow::Cow::Borrowed(painted)
                    }
                    Some(idx) => {
                        paint(&mut objs, &pick(table, idx), &overrides);
                        std::borrow::Cow::Owned(pick(painted, idx))
                    }
                };
                match (&part.operators, &instancing) {
                    (Some(range), Some(inst)) => {
                        let mut one = inst.clone();
                        one.operators = inst.operators[range.clone()].to_vec();
                        one.parts.clear();
                        if by_copy.is_some() {
                            let n = one.transforms().len();
                            super::operator_colors_over(&mut objs, n, range.start, &part_painted);
                        }
                        super::apply_instancing(&mut objs, &one, by_operator, range.start);
                    }
                    // `Ports::output` instances these; their colours per copy are made here.
                    (None, _) => {
                        if let Some(inst) = by_copy {
                            let n = inst.transforms().len();
                            super::operator_colors_over(&mut objs, n, 0, &part_painted);
                        }
                    }
                    (Some(_), None) => {}
                }
                objects.extend(objs);
            }
            Ok(objects)
        })
    }
}

/// `v`'s entries at `idx` (nothing from an empty `v`, an unused mask).
fn pick<T: Copy>(v: &[T], idx: &[u32]) -> Vec<T> {
    if v.is_empty() {
        return Vec::new();
    }
    idx.iter().map(|&a| v[a as usize]).collect()
}

/// The selection `text` of parameter `param`, or an error naming the column.
fn parse(ctx: &Context, param: &str, text: &str) -> Result<Selection, ModuleError> {
    Selection::parse(text).map_err(|e| {
        let what = if param == "selection" {
            String::new()
        } else {
            format!("{param}: ")
        };
        ctx.error(format!(
            "{what}selection `{text}`: {} at column {} (`{}`)",
            e.message,
            e.column(text),
            e.token
        ))
    })
}

/// The atoms of `s` that `text` selects.
fn select(ctx: &Context, s: &Arc<Structure>, text: &str) -> Result<Selected, ModuleError> {
    if matches!(text.trim(), "" | "all") {
        return Ok(Selected {
            structure: s.clone(),
            atoms: None,
        });
    }
    let keep = parse(ctx, "selection", text)?.evaluate(s);
    Ok(subset(s, &keep))
}

/// The atoms of `s` that `keep` marks, with their indices in `s`.
fn subset(s: &Arc<Structure>, keep: &[bool]) -> Selected {
    if keep.iter().all(|&k| k) {
        return Selected {
            structure: s.clone(),
            atoms: None,
        };
    }
    let sub = s.subset(keep);
    // The same walk as `subset` (models → chains → residues → atoms), so index i of the
    // subset is atoms[i] of the input.
    let mut atoms = Vec::with_capacity(sub.atom_count());
    for m in 0..s.model_count() {
        for c in s.models.chains[m].clone() {
            for r in s.chains.residues[c as usize].clone() {
                atoms.extend(
                    s.residues.atoms[r as usize]
                        .clone()
                        .filter(|&a| keep[a as usize]),
                );
            }
        }
    }
    debug_assert_eq!(atoms.len(), sub.atom_count());
    Selected {
        structure: Arc::new(sub),
        atoms: Some(atoms),
    }
}

/// The `extent` handler of modules built on [`StructureRepr`] (in a field `repr`).
macro_rules! repr_extent {
    () => {
        fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
            let v = self.data(ctx, r)?;
            Ok(Extent {
                frame_count: self.repr.ports.frames.max(1),
                bounds: super::bounds_of(&v.data),
            })
        }
    };
}

pub(crate) use repr_extent;
