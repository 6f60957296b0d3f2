//! `AtomSelection`: keeps the atoms a selection (`protein and name CA`, …) picks.

use crate::calls::{aabb_of, StructureCall};
use ferromol_core::{
    key_of, CallerSlot, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder, ModuleError,
    ModuleType, Param, Versioned,
};
use ferromol_data::select::Selection;
use ferromol_data::Structure;

/// Filters a structure by an atom selection.
pub struct AtomSelection {
    input: CallerSlot<StructureCall>,
    selection: Param<String>,
    memo: Memo<Structure>,
}

impl Module for AtomSelection {}

impl ModuleType for AtomSelection {
    const NAME: &'static str = "AtomSelection";
    const DESCRIPTION: &'static str =
        "keeps the atoms an atom selection picks (VMD/MDAnalysis syntax)";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<StructureCall>("input", "the structure to filter");
        b.data_callee::<StructureCall>("output", "the selected atoms", Self::extent, Self::data);
        AtomSelection {
            input,
            selection: b.string(
                "selection",
                "atom selection, e.g. `protein and name CA`, `within 5 of resname LIG`",
                "all",
            ),
            memo: Memo::default(),
        }
    }
}

impl AtomSelection {
    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        let up = ctx.extent(&self.input, r.frame)?;
        let s = self.data(ctx, r)?;
        Ok(Extent {
            frame_count: up.frame_count,
            bounds: aabb_of(&s.data),
        })
    }

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Structure>, ModuleError> {
        let up = ctx.data(&self.input, r.frame)?;
        let text = ctx.param(&self.selection);
        let key = key_of((up.version, ctx.changed_at(&self.selection)));
        self.memo.get_or_try(key, up.version.frame, || {
            let sel = Selection::parse(&text).map_err(|e| {
                ctx.error(format!(
                    "selection `{text}`: {} at column {} (`{}`)",
                    e.message,
                    e.column(&text),
                    e.token
                ))
            })?;
            Ok(up.data.subset(&sel.evaluate(&up.data)))
        })
    }
}
