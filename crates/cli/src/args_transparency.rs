//! Transparency flags of `ferromol render`; the view's parameters become the GPU renderer's
//! settings in `ferromol_render::view_params`.

/// Transparency options (each sets a `transparency::*` parameter of the view).
#[derive(clap::Args, Debug, Default)]
pub struct TransparencyArgs {
    /// How the GPU composites transparent objects: weighted blended OIT (Mol*'s default),
    /// dual depth peeling, or depth-sorted blending with back faces first.
    #[arg(long, value_name = "MODE", value_parser = ["wboit", "dpoit", "blended"])]
    transparency: Option<String>,
    /// Iterations of dual depth peeling (each peels two layers; Mol*'s default 2).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=64))]
    dpoit_iterations: Option<u32>,
    /// Back faces of transparent objects: hidden (Mol*'s default), transparent, or opaque.
    #[arg(long, value_name = "MODE", value_parser = ["off", "on", "opaque"])]
    backfaces: Option<String>,
    /// X-ray shading of every object: faces seen head-on fade, silhouettes stay (`inverted`:
    /// the other way round).
    #[arg(long, value_name = "MODE", num_args = 0..=1, default_missing_value = "on",
          value_parser = ["off", "on", "inverted"])]
    xray: Option<String>,
}

impl TransparencyArgs {
    /// The `(parameter, value)` pairs these flags set on a view.
    pub fn params(&self) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        if let Some(m) = &self.transparency {
            out.push(("transparency::mode", m.clone()));
        }
        if let Some(n) = self.dpoit_iterations {
            out.push(("transparency::dpoit_iterations", n.to_string()));
        }
        if let Some(b) = &self.backfaces {
            out.push(("transparency::backfaces", b.clone()));
        }
        if let Some(x) = &self.xray {
            out.push(("transparency::xray", x.clone()));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        t: TransparencyArgs,
    }

    #[test]
    fn flags_become_view_parameters() {
        let c = Cli::try_parse_from([
            "x",
            "--transparency",
            "dpoit",
            "--dpoit-iterations",
            "5",
            "--backfaces",
            "opaque",
            "--xray",
        ])
        .unwrap();
        assert_eq!(
            c.t.params(),
            vec![
                ("transparency::mode", "dpoit".to_string()),
                ("transparency::dpoit_iterations", "5".to_string()),
                ("transparency::backfaces", "opaque".to_string()),
                ("transparency::xray", "on".to_string()),
            ]
        );
        assert!(Cli::try_parse_from(["x", "--dpoit-iterations", "0"]).is_err());
        assert!(Cli::try_parse_from(["x", "--transparency", "sorted"]).is_err());
        let s = ferromol_render::view_params::transparency_settings(|p| {
            Ok(match p {
                "transparency::mode" => "blended",
                _ => "3",
            }
            .to_string())
        })
        .unwrap();
        assert_eq!(s.mode, ferromol_render::TransparencyMode::Blended);
        assert_eq!(s.dpoit_iterations, 3);
    }
}
