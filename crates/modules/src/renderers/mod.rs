//! Renderer modules: structures and particles turned into render objects, chainable like
//! MegaMol's renderers (each may append the objects of the renderer behind it).

mod builds;
mod labels;
mod lines;
mod particles;
mod repr;
mod sticks;
mod structure;
mod style;
mod surface;

pub use builds::geometry_builds;
pub use labels::{label_object, Labels, LABEL_LEVELS};
pub use lines::{BackboneRenderer, LinesRenderer, PointsRenderer};
pub use particles::ParticleSphereRenderer;
pub use sticks::LicoriceRenderer;
pub use structure::{BallAndStickRenderer, CartoonRenderer, SpacefillRenderer};
pub use surface::{GaussianSurfaceRenderer, MolecularSurfaceRenderer};

use crate::calls::SceneCall;
use ferromol_compute::repr::{operator_colors, ColorTheme};
use ferromol_core::module::HandlerFn;
use ferromol_core::{
    key_of, Aabb, CallerSlot, Color, Context, DataCall, GetData, GetExtent, Memo, ModuleBuilder,
    ModuleError, ModuleType, Param, Versioned,
};
use ferromol_data::scene::{math, ColorSource, RenderObject};
use ferromol_data::symmetry::Instancing;
use ferromol_data::Structure;

/// The colour-theme parameter every structure renderer has.
const THEMES: &[&str] = ferromol_compute::repr::THEME_NAMES;

/// The theme a parameter value names.
fn theme(name: &str, uniform: Color) -> ColorTheme {
    ColorTheme::from_name(name, uniform.0).unwrap_or(ColorTheme::Auto)
}

/// The bounds of render objects, if any has extent.
pub(crate) fn bounds_of(objects: &[RenderObject]) -> Option<Aabb> {
    let mut b = ferromol_data::scene::Aabb::empty();
    for o in objects {
        b.union(&o.bounds());
    }
    (!b.is_empty()).then_some(Aabb {
        min: b.min,
        max: b.max,
    })
}

/// The slots every renderer has — its input, the optional renderer chained behind it, its
/// objects — and the cache of what it produced.
pub(crate) struct Ports<C> {
    input: CallerSlot<C>,
    chain: CallerSlot<SceneCall>,
    /// Frame count of the input, for `extent`.
    pub(crate) frames: u32,
    memo: Memo<Vec<RenderObject>>,
    /// The copies the last input structure asks for (an assembly, crystal symmetry).
    instancing: Option<Instancing>,
    /// Colour each copy by its operator: the renderer's colour theme is `operator`.
    pub(crate) theme_by_operator: bool,
    /// The renderer instanced the input's parts itself (per-generator assemblies).
    pub(crate) parts_applied: bool,
}

/// Draws `objects` once per operator of `inst` (after their own instances), coloured by
/// operator where the instancing or the renderer (`by_operator`) asks; `first` is the place
/// of `inst`'s first operator in the whole assembly, so its colours match there.
pub(crate) fn apply_instancing(
    objects: &mut [RenderObject],
    inst: &Instancing,
    by_operator: bool,
    first: usize,
) {
    let ops = inst.transforms();
    let colors = (inst.color_by_operator || by_operator).then(|| copy_colors(first, ops.len()));
    for o in objects {
        let own = o.instance_transforms();
        o.instances = ops
            .iter()
            .flat_map(|m| own.iter().map(move |k| math::mul(m, k)))
            .collect();
        // Objects already coloured per copy and group (`operator_colors_over`) keep theirs.
        let per_copy = matches!(o.style.color, ColorSource::PerInstanceGroup { .. });
        if let Some(colors) = colors.as_ref().filter(|_| !is_text(o) && !per_copy) {
            o.style.color = ColorSource::PerInstance(
                colors
                    .iter()
                    .flat_map(|c| std::iter::repeat_n(*c, own.len()))
                    .collect(),
            );
        }
    }
}

/// Labels keep their own colour: text in operator colours is hard to read.
fn is_text(o: &RenderObject) -> bool {
    matches!(o.primitive, ferromol_data::scene::Primitive::Text { .. })
}

/// The operator colours of the `ops` copies from the assembly's operator `first` on.
fn copy_colors(first: usize, ops: usize) -> Vec<[f32; 4]> {
    operator_colors(first + ops).split_off(first)
}

/// Colours `objects` (per-group colours, groups indexing `painted`) by operator for the `ops`
/// copies `apply_instancing` will make, keeping the colour of every group `painted` marks in
/// all copies: the operator theme under overpaint. `first` is as for `apply_instancing`.
pub(crate) fn operator_colors_over(
    objects: &mut [RenderObject],
    ops: usize,
    first: usize,
    painted: &[bool],
) {
    let by_op = copy_colors(first, ops);
    for o in objects {
        let ColorSource::PerGroup(table) = &o.style.color else {
            continue;
        };
        // With nothing of its own painted, per-instance colours say the same, smaller.
        if is_text(o) || !painted.iter().take(table.len()).any(|p| *p) {
            continue;
        }
        let own = o.instance_transforms().len();
        let mut colors = Vec::with_capacity(ops * own * table.len());
        for c in &by_op {
            for _ in 0..own {
                let copy = table.iter().enumerate();
                colors.extend(copy.map(|(g, t)| {
                    if painted.get(g) == Some(&true) {
                        *t
                    } else {
                        *c
                    }
                }));
            }
        }
        o.style.color = ColorSource::PerInstanceGroup {
            groups: table.len() as u32,
            colors,
        };
    }
}

impl<C: DataCall> Ports<C> {
    /// Declares `input` (call type `C`), `chain` and the `objects` output with its handlers.
    pub(crate) fn declare<M: ModuleType>(
        b: &mut ModuleBuilder<M>,
        input: &'static str,
        output: &'static str,
        extent: HandlerFn<M, GetExtent<SceneCall>>,
        data: HandlerFn<M, GetData<SceneCall>>,
    ) -> Self {
        let input = b.caller::<C>("input", input);
        let chain =
            b.optional_caller::<SceneCall>("chain", "objects of another renderer, drawn too");
        b.data_callee::<SceneCall>("objects", output, extent, data);
        Ports {
            input,
            chain,
            frames: 1,
            memo: Memo::default(),
            instancing: None,
            theme_by_operator: false,
            parts_applied: false,
        }
    }

    /// The copies the last input structure asks for.
    pub(crate) fn instancing(&self) -> Option<&Instancing> {
        self.instancing.as_ref()
    }

    /// The input's payload for a frame (its frame count is remembered for `extent`).
    pub(crate) fn input(
        &mut self,
        ctx: &Context,
        frame: u32,
    ) -> Result<Versioned<C::Data>, ModuleError> {
        let v = ctx.data(&self.input, frame)?;
        self.frames = ctx.extent(&self.input, frame)?.frame_count;
        self.instancing = (v.data.as_ref() as &dyn std::any::Any)
            .downcast_ref::<Structure>()
            .and_then(|s| s.instancing.clone());
        Ok(v)
    }

    /// This renderer's objects (made by `own` when `own_key` changed) followed by the chained
    /// renderer's, versioned by both.
    pub(crate) fn output(
        &mut self,
        ctx: &Context,
        own_key: u64,
        frame: u32,
        own: impl FnOnce() -> Result<Vec<RenderObject>, ModuleError>,
    ) -> Result<Versioned<Vec<RenderObject>>, ModuleError> {
        let chained = if ctx.is_connected(&self.chain) {
            Some(ctx.data(&self.chain, frame)?)
        } else {
            None
        };
        let key = key_of((own_key, chained.as_ref().map(|c| c.version)));
        let instancing = self.instancing.clone();
        let by_operator = self.theme_by_operator;
        let parts_applied = self.parts_applied;
        self.memo.get_or_try(key, frame, || {
            let mut objects = own()?;
            // An empty selection gives empty objects; engines need not see them.
            objects.retain(|o| o.primitive.element_count() > 0);
            if let Some(inst) = instancing
                .as_ref()
                .filter(|i| !parts_applied || i.parts.is_empty())
            {
                apply_instancing(&mut objects, inst, by_operator, 0);
            }
            if let Some(c) = chained {
                objects.extend(c.data.iter().cloned());
            }
            Ok(objects)
        })
    }
}

/// The colour-theme parameters every structure renderer has.
pub(crate) struct ThemeParams {
    theme: Param<String>,
    color: Param<Color>,
}

impl ThemeParams {
    /// Declares `color::theme` (defaulting to `default`) and `color::uniform`.
    pub(crate) fn declare<M: ModuleType>(b: &mut ModuleBuilder<M>, default: &str) -> Self {
        ThemeParams {
            theme: b.enumeration("color::theme", "colour theme", THEMES, default),
            color: b.color(
                "color::uniform",
                "the colour of the uniform theme",
                Color([0.7, 0.7, 0.7, 1.0]),
            ),
        }
    }

    /// The chosen theme.
    pub(crate) fn get(&self, ctx: &Context) -> ColorTheme {
        theme(&ctx.param(&self.theme), ctx.param(&self.color))
    }

    /// A key that changes whenever the theme does.
    pub(crate) fn key(&self, ctx: &Context) -> u64 {
        key_of((ctx.changed_at(&self.theme), ctx.changed_at(&self.color)))
    }
}

/// The `extent` handler every renderer shares: its frame count and its objects' bounds.
macro_rules! scene_extent {
    () => {
        fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
            let v = self.data(ctx, r)?;
            Ok(Extent {
                frame_count: self.ports.frames.max(1),
                bounds: bounds_of(&v.data),
            })
        }
    };
}

pub(crate) use scene_extent;
