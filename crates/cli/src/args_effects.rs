//! Image-effect flags of `ferromol render`: post-processing of the GPU engine and the
//! backdrop (both engines); each sets a `View3D` parameter, so projects embed them.

/// Effect flags (flattened into `RenderArgs`).
#[derive(clap::Args, Debug, Default)]
pub struct EffectsArgs {
    /// SMAA antialiasing (the default).
    #[arg(long, conflicts_with_all = ["fxaa", "no_antialias"])]
    smaa: bool,
    /// FXAA antialiasing instead of SMAA.
    #[arg(long, conflicts_with = "no_antialias")]
    fxaa: bool,
    /// Turn antialiasing off.
    #[arg(long)]
    no_antialias: bool,
    /// Multi-scale ambient occlusion (radii 2, 5, 8, 11 Å; the strongest kept).
    #[arg(long)]
    ssao_multi_scale: bool,
    /// Screen-space shadows from the light (GPU engine).
    #[arg(long)]
    shadows_ss: bool,
    /// Shadow march steps per pixel.
    #[arg(long, value_name = "N")]
    shadow_steps: Option<u32>,
    /// How far (Å) towards the light shadow casters are looked for.
    #[arg(long, value_name = "Å")]
    shadow_distance: Option<f64>,
    /// Thickest gap (Å) in front of the ray that still casts a shadow.
    #[arg(long, value_name = "Å")]
    shadow_tolerance: Option<f64>,
    /// Bloom: a glow around emissive objects (default) or pixels above a luminance threshold.
    #[arg(long, value_name = "SOURCE", num_args = 0..=1, default_missing_value = "emissive",
          value_parser = ["emissive", "luminance"])]
    bloom: Option<String>,
    /// Bloom strength (0–3).
    #[arg(long, value_name = "S")]
    bloom_strength: Option<f64>,
    /// Bloom radius (0 tight – 1 wide).
    #[arg(long, value_name = "R")]
    bloom_radius: Option<f64>,
    /// Bloom luminance threshold (0–1).
    #[arg(long, value_name = "T")]
    bloom_threshold: Option<f64>,
    /// Depth of field, focused on a plane (default) or a sphere around the eye.
    #[arg(long, value_name = "FOCUS", num_args = 0..=1, default_missing_value = "plane",
          value_parser = ["plane", "sphere"])]
    dof: Option<String>,
    /// Focus distance from the eye (Å; default: the camera target).
    #[arg(long, value_name = "Å")]
    dof_distance: Option<f64>,
    /// Depth range (Å) around the focus that stays sharp.
    #[arg(long, value_name = "Å")]
    dof_in_focus: Option<f64>,
    /// Largest blur radius in pixels.
    #[arg(long, value_name = "PX")]
    dof_blur: Option<f64>,
    /// A gradient backdrop from `--background` to `--background2`.
    #[arg(long, value_name = "KIND", value_parser = ["vertical", "horizontal", "radial"])]
    background_gradient: Option<String>,
    /// Second gradient colour (bottom, right or edge).
    #[arg(long, value_name = "COLOR")]
    background2: Option<String>,
    /// A PNG behind the scene, scaled to cover the frame.
    #[arg(long, value_name = "PNG", conflicts_with_all = ["background_gradient", "skybox"])]
    background_image: Option<String>,
    /// A skybox: an equirectangular PNG, a directory with px/nx/py/ny/pz/nz.png, or six
    /// comma-separated face PNGs (+x,-x,+y,-y,+z,-z).
    #[arg(long, value_name = "SPEC", conflicts_with = "background_gradient")]
    skybox: Option<String>,
}

impl EffectsArgs {
    /// The `(parameter, value)` pairs (relative to the view) the flags ask for.
    pub fn params(&self) -> Vec<(&'static str, String)> {
        let mut out: Vec<(&'static str, String)> = Vec::new();
        let mut put = |k: &'static str, v: String| out.push((k, v));
        if self.smaa {
            put("post::antialias", "smaa".into());
        }
        if self.fxaa {
            put("post::antialias", "fxaa".into());
        }
        if self.no_antialias {
            put("post::antialias", "off".into());
        }
        if self.ssao_multi_scale {
            put("post::ssao::multi_scale", "true".into());
        }
        if self.shadows_ss {
            put("post::shadows", "true".into());
        }
        let num = |v: Option<f64>| v.map(|x| x.to_string());
        for (k, v) in [
            (
                "post::shadows::steps",
                self.shadow_steps.map(|n| n.to_string()),
            ),
            ("post::shadows::distance", num(self.shadow_distance)),
            ("post::shadows::tolerance", num(self.shadow_tolerance)),
            ("post::bloom::strength", num(self.bloom_strength)),
            ("post::bloom::radius", num(self.bloom_radius)),
            ("post::bloom::threshold", num(self.bloom_threshold)),
            ("post::dof::distance", num(self.dof_distance)),
            ("post::dof::in_focus", num(self.dof_in_focus)),
            ("post::dof::blur", num(self.dof_blur)),
            ("background::color2", self.background2.clone()),
        ] {
            if let Some(v) = v {
                put(k, v);
            }
        }
        if let Some(src) = &self.bloom {
            put("post::bloom", "true".into());
            put("post::bloom::source", src.clone());
        }
        if let Some(focus) = &self.dof {
            put("post::dof", "true".into());
            put("post::dof::focus", focus.clone());
        }
        if let Some(g) = &self.background_gradient {
            put("background::kind", g.clone());
        }
        if let Some(p) = &self.background_image {
            put("background::kind", "image".into());
            put("background::image", p.clone());
        }
        if let Some(s) = &self.skybox {
            put("background::kind", "skybox".into());
            put("background::skybox", s.clone());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(clap::Parser)]
    struct T {
        #[command(flatten)]
        e: EffectsArgs,
    }

    #[test]
    fn flags_become_view_parameters() {
        let t = T::parse_from(["t", "--fxaa", "--bloom", "--dof", "sphere", "--shadows-ss"]);
        let p = t.e.params();
        assert!(p.contains(&("post::antialias", "fxaa".into())));
        assert!(p.contains(&("post::bloom::source", "emissive".into())));
        assert!(p.contains(&("post::dof::focus", "sphere".into())));
        assert!(p.contains(&("post::shadows", "true".into())));
        let t = T::parse_from([
            "t",
            "--background-gradient",
            "radial",
            "--background2",
            "#000",
        ]);
        let p = t.e.params();
        assert!(p.contains(&("background::kind", "radial".into())));
        assert!(p.contains(&("background::color2", "#000".into())));
        assert!(T::try_parse_from(["t", "--fxaa", "--no-antialias"]).is_err());
        assert!(T::try_parse_from(["t", "--bloom", "glow"]).is_err());
        assert!(T::parse_from(["t"]).e.params().is_empty());
    }
}
