//! Style and size parameters of the structure representations.

use ferromol_compute::repr::{SizeTheme, StyleOverrides, SIZE_THEME_NAMES};
use ferromol_core::{key_of, Context, ModuleBuilder, ModuleType, Param};
use ferromol_data::scene::{Backfaces, Xray};

/// Per-representation overrides (`style::*`): opacity, emissive, material, shading switches.
pub(crate) struct StyleParams {
    alpha: Param<f64>,
    emissive: Param<f64>,
    metalness: Param<f64>,
    roughness: Param<f64>,
    flat_shaded: Param<bool>,
    ignore_light: Param<bool>,
    xray: Param<String>,
    backfaces: Param<String>,
}

impl StyleParams {
    /// Declares the `style::` parameters.
    pub(crate) fn declare<M: ModuleType>(b: &mut ModuleBuilder<M>) -> Self {
        let d = StyleOverrides::default();
        StyleParams {
            alpha: b.float("style::alpha", "opacity", 1.0, 0.0, 1.0),
            emissive: b.float(
                "style::emissive",
                "emissive strength (1 shows the colour unlit)",
                0.0,
                0.0,
                1.0,
            ),
            metalness: b.float(
                "style::metalness",
                "material metalness",
                d.metalness as f64,
                0.0,
                1.0,
            ),
            roughness: b.float(
                "style::roughness",
                "material roughness",
                d.roughness as f64,
                0.0,
                1.0,
            ),
            flat_shaded: b.bool(
                "style::flat_shaded",
                "shade meshes flat per triangle",
                false,
            ),
            ignore_light: b.bool(
                "style::ignore_light",
                "show colours as they are, without lighting",
                false,
            ),
            xray: b.enumeration(
                "style::xray",
                "x-ray shading: opacity fades towards faces seen head-on (inverted: towards \
                 the silhouette)",
                &Xray::NAMES,
                "off",
            ),
            backfaces: b.enumeration(
                "style::backfaces",
                "back faces when transparent: hidden (as in Mol*), transparent or opaque",
                &Backfaces::NAMES,
                "off",
            ),
        }
    }

    /// The overrides as set.
    pub(crate) fn get(&self, ctx: &Context) -> StyleOverrides {
        StyleOverrides {
            color: None,
            alpha: ctx.param(&self.alpha) as f32,
            emissive: ctx.param(&self.emissive) as f32,
            metalness: ctx.param(&self.metalness) as f32,
            roughness: ctx.param(&self.roughness) as f32,
            flat_shaded: ctx.param(&self.flat_shaded),
            ignore_light: ctx.param(&self.ignore_light),
            xray: Xray::from_name(&ctx.param(&self.xray)).unwrap_or_default(),
            backfaces: Backfaces::from_name(&ctx.param(&self.backfaces)).unwrap_or_default(),
        }
    }

    /// A key that changes whenever one of the overrides does.
    pub(crate) fn key(&self, ctx: &Context) -> u64 {
        key_of((
            ctx.changed_at(&self.alpha),
            ctx.changed_at(&self.emissive),
            ctx.changed_at(&self.metalness),
            ctx.changed_at(&self.roughness),
            ctx.changed_at(&self.flat_shaded),
            ctx.changed_at(&self.ignore_light),
            ctx.changed_at(&self.xray),
            ctx.changed_at(&self.backfaces),
        ))
    }
}

/// The size theme (`size::theme`, `size::uniform`) of sphere-based representations.
pub(crate) struct SizeParams {
    theme: Param<String>,
    uniform: Param<f64>,
}

impl SizeParams {
    /// Declares `size::theme` and `size::uniform`.
    pub(crate) fn declare<M: ModuleType>(b: &mut ModuleBuilder<M>) -> Self {
        SizeParams {
            theme: b.enumeration(
                "size::theme",
                "atom size: van der Waals radius, one size, or by B-factor",
                SIZE_THEME_NAMES,
                "vdw",
            ),
            uniform: b.float(
                "size::uniform",
                "the radius of the uniform size theme, in Å",
                1.0,
                0.01,
                10.0,
            ),
        }
    }

    /// The chosen size theme.
    pub(crate) fn get(&self, ctx: &Context) -> SizeTheme {
        let r = ctx.param(&self.uniform) as f32;
        SizeTheme::from_name(&ctx.param(&self.theme), r).unwrap_or(SizeTheme::Vdw)
    }

    /// A key that changes with the size theme.
    pub(crate) fn key(&self, ctx: &Context) -> u64 {
        key_of((ctx.changed_at(&self.theme), ctx.changed_at(&self.uniform)))
    }
}
