//! `Assembly`: a biological assembly or crystal symmetry of a structure, drawn by the
//! renderers behind it as one geometry with many instance transforms.

use crate::calls::{aabb_of, StructureCall};
use ferromol_core::{
    key_of, Aabb, CallerSlot, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder,
    ModuleError, ModuleType, Param, Versioned,
};
use ferromol_data::symmetry::{build_assembly, AssemblySpec};
use ferromol_data::Structure;

/// Picks the chains and operators of an assembly (`1`, `2`…), the unit cell, a supercell
/// or the crystal copies within a radius (`symmetry:5`).
pub struct Assembly {
    input: CallerSlot<StructureCall>,
    id: Param<String>,
    color: Param<String>,
    memo: Memo<Structure>,
}

impl Module for Assembly {}

impl ModuleType for Assembly {
    const NAME: &'static str = "Assembly";
    const DESCRIPTION: &'static str =
        "a biological assembly or crystal symmetry, drawn as instances of one geometry";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        let input = b.caller::<StructureCall>("input", "the structure (mmCIF assemblies, cell)");
        b.data_callee::<StructureCall>(
            "output",
            "the assembly's chains, with its operators as instancing",
            Self::extent,
            Self::data,
        );
        Assembly {
            input,
            id: b.string(
                "id",
                "assembly id (`1`…), `asym`, `unitcell`, `supercell` or `symmetry:RADIUS`",
                "1",
            ),
            color: b.enumeration(
                "color",
                "`operator` colours each copy by its operator; `theme` keeps the renderer's",
                &["theme", "operator"],
                "theme",
            ),
            memo: Memo::default(),
        }
    }
}

/// The bounds of `s` over all its instances (per generator part where it has parts).
fn instanced_bounds(s: &Structure) -> Option<Aabb> {
    let b = aabb_of(s)?;
    let Some(inst) = &s.instancing else {
        return Some(b);
    };
    let mut out = ferromol_data::scene::Aabb::empty();
    if inst.parts.is_empty() {
        let local = ferromol_data::scene::Aabb {
            min: b.min,
            max: b.max,
        };
        for op in &inst.operators {
            out.union(&local.transformed(&op.matrix));
        }
    }
    for part in &inst.parts {
        let mut local = ferromol_data::scene::Aabb::empty();
        for (a, p) in s.atoms.position.iter().enumerate() {
            let c = s.residues.chain[s.atoms.residue[a] as usize] as usize;
            if part.chains.iter().any(|x| *x == s.chains.label[c]) {
                local.union(&ferromol_data::scene::Aabb { min: *p, max: *p });
            }
        }
        if local.is_empty() {
            continue;
        }
        for op in &part.operators {
            out.union(&local.transformed(&op.matrix));
        }
    }
    (!out.is_empty()).then_some(Aabb {
        min: out.min,
        max: out.max,
    })
}

impl Assembly {
    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        let up = ctx.extent(&self.input, r.frame)?;
        let s = self.data(ctx, r)?;
        Ok(Extent {
            frame_count: up.frame_count,
            bounds: instanced_bounds(&s.data),
        })
    }

    fn data(
        &mut self,
        ctx: &Context,
        r: FrameRequest,
    ) -> Result<Versioned<Structure>, ModuleError> {
        let up = ctx.data(&self.input, r.frame)?;
        let id = ctx.param(&self.id);
        let by_operator = ctx.param(&self.color) == "operator";
        let key = key_of((up.version, ctx.params_generation()));
        self.memo.get_or_try(key, up.version.frame, || {
            let spec = AssemblySpec::parse(&id).map_err(|e| ctx.error(e))?;
            let mut s = build_assembly(&up.data, &spec)
                .map_err(|e| ctx.error(format!("assembly `{id}`: {e}")))?;
            let atoms = s.atom_count();
            if let Some(inst) = &mut s.instancing {
                inst.color_by_operator = by_operator;
                tracing::debug!(
                    "{}: {} copies of {atoms} atoms",
                    inst.source,
                    inst.operators.len()
                );
            }
            Ok(s)
        })
    }
}
