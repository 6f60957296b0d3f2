//! The raster engine's settings from a view module's parameters (`post::*`,
//! `transparency::*`, `marking::*`), shared by every frontend that draws views (CLI, viewer).

use crate::marking::MarkingSettings;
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

/// The look of hovered and selected groups a view asks for; `param` reads a view parameter
/// by its relative name (colours as `#rrggbb[aa]`, the form colour parameters print).
pub fn marking_settings(
    param: &dyn Fn(&str) -> Result<String, String>,
) -> Result<MarkingSettings, String> {
    let num = |p: &str| -> Result<f32, String> {
        param(p)?.parse().map_err(|_| format!("bad value of `{p}`"))
    };
    let color = |p: &str| -> Result<[f32; 3], String> {
        let v = param(p)?;
        parse_hex_rgb(&v).ok_or_else(|| format!("`{p}`: not a #rrggbb colour: `{v}`"))
    };
    Ok(MarkingSettings {
        enabled: param("marking::enabled")? == "true",
        highlight_color: color("marking::highlight_color")?,
        select_color: color("marking::select_color")?,
        tint: num("marking::tint")?,
        edge_scale: num("marking::edge_scale")? as u32,
        edge_strength: num("marking::edge_strength")?,
        ghost_strength: num("marking::ghost")?,
    })
}

/// `#rrggbb` or `#rrggbbaa` as linear RGB in 0..=1 (alpha ignored).
fn parse_hex_rgb(text: &str) -> Option<[f32; 3]> {
    let hex = text.trim().strip_prefix('#')?;
    if !(hex.len() == 6 || hex.len() == 8) || !hex.is_ascii() {
        return None;
    }
    let c = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    Some([
        c(0)? as f32 / 255.0,
        c(2)? as f32 / 255.0,
        c(4)? as f32 / 255.0,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marking_params_are_read() {
        let param = |p: &str| -> Result<String, String> {
            Ok(match p {
                "marking::enabled" => "true",
                "marking::highlight_color" => "#ff0000ff",
                "marking::select_color" => "#00ff00",
                "marking::edge_scale" => "3",
                _ => "0.5",
            }
            .to_string())
        };
        let m = marking_settings(&param).unwrap();
        assert_eq!(m.highlight_color, [1.0, 0.0, 0.0]);
        assert_eq!(m.select_color, [0.0, 1.0, 0.0]);
        assert_eq!((m.edge_scale, m.tint, m.ghost_strength), (3, 0.5, 0.5));
        let bad = |p: &str| -> Result<String, String> {
            Ok(match p {
                "marking::select_color" => "green",
                "marking::highlight_color" => "#ffffff",
                _ => "1",
            }
            .to_string())
        };
        let e = marking_settings(&bad).unwrap_err();
        assert!(e.contains("marking::select_color"), "{e}");
    }
}
