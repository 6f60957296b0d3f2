//! `Labels`: SDF text labels for atoms, residues or chains of a selection.

use super::scene_extent;
use super::{bounds_of, Ports};
use crate::calls::StructureCall;
use ferromol_compute::repr::{self, LabelLevel, LabelParams};
use ferromol_core::{
    key_of, Color, Context, Extent, FrameRequest, Module, ModuleBuilder, ModuleError, ModuleType,
    Param, Versioned,
};
use ferromol_data::scene::{RenderObject, TextSize};
use ferromol_data::select::Selection;
use ferromol_data::Structure;

/// The values of the `level` parameter.
pub const LABEL_LEVELS: &[&str] = &["atom", "residue", "chain"];

/// Text labels: element and name per atom, name and number per residue, id per chain.
pub struct Labels {
    ports: Ports<StructureCall>,
    level: Param<String>,
    selection: Param<String>,
    size: Param<f64>,
    units: Param<String>,
    color: Param<Color>,
    background: Param<bool>,
    background_color: Param<Color>,
}

impl Module for Labels {}

impl ModuleType for Labels {
    const NAME: &'static str = "Labels";
    const DESCRIPTION: &'static str =
        "text labels (signed-distance-field font) for atoms, residues or chains";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let ports = Ports::declare(
            b,
            "the structure to label",
            "the labels",
            Self::extent,
            Self::data,
        );
        Labels {
            ports,
            level: b.enumeration("level", "what each label names", LABEL_LEVELS, "residue"),
            selection: b.string(
                "selection",
                "atoms whose atoms/residues/chains get labels",
                "all",
            ),
            size: b.float("size", "text height (em) in Å or pixels", 1.5, 0.01, 1000.0),
            units: b.enumeration(
                "units",
                "units of `size`",
                &["angstrom", "pixels"],
                "angstrom",
            ),
            color: b.color("color", "text colour", Color([0.0, 0.0, 0.0, 1.0])),
            background: b.bool("background::show", "draw a box behind each label", true),
            background_color: b.color(
                "background::color",
                "the box colour",
                Color([0.95, 0.95, 0.95, 1.0]),
            ),
        }
    }
}

/// The label object of `s` for a selection text and options (what `Labels` draws; also for
/// frontends that build labels without a graph).
pub fn label_object(
    s: &Structure,
    selection: &str,
    p: &LabelParams,
) -> Result<RenderObject, String> {
    let keep = selection_mask(s, selection)?;
    Ok(repr::labels(s, keep.as_deref(), p))
}

impl Labels {
    scene_extent!();

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let s = self.ports.input(ctx, r.frame)?;
        let size = ctx.param(&self.size) as f32;
        let p = LabelParams {
            level: LabelLevel::parse(&ctx.param(&self.level)).unwrap_or(LabelLevel::Residue),
            size: if ctx.param(&self.units) == "pixels" {
                TextSize::Pixels(size)
            } else {
                TextSize::World(size)
            },
            color: ctx.param(&self.color).0,
            background: ctx
                .param(&self.background)
                .then(|| ctx.param(&self.background_color).0),
            ..LabelParams::default()
        };
        let selection = ctx.param(&self.selection);
        let key = key_of((s.version, ctx.params_generation()));
        let instancing = self.ports.instancing().cloned();
        let per_part = instancing.as_ref().is_some_and(|i| !i.parts.is_empty());
        self.ports.parts_applied = per_part;
        self.ports.output(ctx, key, s.version.frame, || {
            let Some(inst) = instancing.filter(|_| per_part) else {
                return label_object(&s.data, &selection, &p)
                    .map(|o| vec![o])
                    .map_err(|e| ctx.error(e));
            };
            // Per-generator assemblies: each part's chains are labelled once and drawn
            // with that part's operators only, as the other renderers draw them.
            let keep = selection_mask(&s.data, &selection).map_err(|e| ctx.error(e))?;
            let chain_of = |a: usize| {
                let c = s.data.residues.chain[s.data.atoms.residue[a] as usize] as usize;
                &s.data.chains.label[c]
            };
            let mut objects = Vec::with_capacity(inst.parts.len());
            let mut first = 0;
            for part in &inst.parts {
                let mask: Vec<bool> = (0..s.data.atom_count())
                    .map(|a| {
                        keep.as_ref().is_none_or(|k| k[a])
                            && part.chains.iter().any(|c| c == chain_of(a))
                    })
                    .collect();
                let mut obj = vec![repr::labels(&s.data, Some(&mask), &p)];
                let mut one = inst.clone();
                one.operators = inst.operators[first..first + part.operators.len()].to_vec();
                one.parts.clear();
                super::apply_instancing(&mut obj, &one, false, first);
                first += part.operators.len();
                objects.extend(obj);
            }
            Ok(objects)
        })
    }
}

/// The atoms a selection text keeps (`None`: all), or the parse error as a message.
fn selection_mask(s: &Structure, selection: &str) -> Result<Option<Vec<bool>>, String> {
    if selection.trim() == "all" {
        return Ok(None);
    }
    let sel = Selection::parse(selection).map_err(|e| {
        format!(
            "selection `{selection}`: {} at column {} (`{}`)",
            e.message,
            e.column(selection),
            e.token
        )
    })?;
    Ok(Some(sel.evaluate(s)))
}
