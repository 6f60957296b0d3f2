//! The raster engine's settings from a view module's parameters (`post::*`,
//! `transparency::*`), shared by every frontend that draws views (CLI, viewer).

use crate::transparency::{TransparencyMode, TransparencySettings};
use crate::{
    Antialias, BloomSettings, BloomSource, DofSettings, FocusShape, OutlineSettings, PostSettings,
    ShadowSettings, SsaoSettings,
};

/// The chain a view asks for; `param` reads a view parameter by its relative name.
pub fn post_settings(
    param: &dyn Fn(&str) -> Result<String, String>,
    samples: u32,
) -> Result<PostSettings, String> {
    let on = |p: &str| param(p).map(|v| v == "true");
    let num = |p: &str| -> Result<f32, String> {
        param(p)?.parse().map_err(|_| format!("bad value of `{p}`"))
    };
    let aa = param("post::antialias")?;
    let antialias =
        Antialias::parse(&aa).ok_or_else(|| format!("post::antialias: unknown filter `{aa}`"))?;
    let ssao = if !on("post::ssao")? {
        None
    } else if on("post::ssao::multi_scale")? {
        Some(SsaoSettings::multi_scale())
    } else {
        Some(SsaoSettings::default())
    };
    let shadows = if on("post::shadows")? {
        Some(ShadowSettings {
            steps: num("post::shadows::steps")? as u32,
            distance: num("post::shadows::distance")?,
            tolerance: num("post::shadows::tolerance")?,
            intensity: num("post::shadows::intensity")?,
            ..ShadowSettings::default()
        })
    } else {
        None
    };
    let bloom = if on("post::bloom")? {
        Some(BloomSettings {
            strength: num("post::bloom::strength")?,
            radius: num("post::bloom::radius")?,
            threshold: num("post::bloom::threshold")?,
            source: if param("post::bloom::source")? == "luminance" {
                BloomSource::Luminance
            } else {
                BloomSource::Emissive
            },
        })
    } else {
        None
    };
    let dof = if on("post::dof")? {
        let d = num("post::dof::distance")?;
        Some(DofSettings {
            focus: (d > 0.0).then_some(d),
            in_focus: num("post::dof::in_focus")?,
            spread: num("post::dof::spread")?,
            blur_px: num("post::dof::blur")?,
            shape: if param("post::dof::focus")? == "sphere" {
                FocusShape::Sphere
            } else {
                FocusShape::Plane
            },
        })
    } else {
        None
    };
    Ok(PostSettings {
        ssao,
        outline: on("post::outline")?.then(OutlineSettings::default),
        shadows,
        dof,
        bloom,
        antialias,
        samples,
    })
}

/// The transparency compositing a view asks for; `param` reads a view parameter by its
/// relative name.
pub fn transparency_settings(
    param: impl Fn(&str) -> Result<String, String>,
) -> Result<TransparencySettings, String> {
    let mode = param("transparency::mode")?;
    let iterations = param("transparency::dpoit_iterations")?;
    Ok(TransparencySettings {
        mode: TransparencyMode::from_name(&mode)
            .ok_or_else(|| format!("unknown transparency mode `{mode}`"))?,
        dpoit_iterations: iterations
            .parse()
            .map_err(|_| format!("bad `transparency::dpoit_iterations` value `{iterations}`"))?,
    })
}
