//! `ferromol render`'s representation options: `--preset`, repeated `--repr KIND[:SEL]`,
//! `--color THEME` and `--size THEME`, turned into renderer modules of the graph.

use crate::graph_edit::{connect, create, set};
use anyhow::{anyhow, bail, Context as _};
use ferromol_core::Graph;

/// Representation options of `ferromol render` (structures only).
#[derive(clap::Args, Debug, Default)]
pub struct ReprArgs {
    /// What to draw: a preset like Mol*'s on load. `default`: cartoon for polymers,
    /// ball-and-stick for ligands and ions, water hidden; `cartoon`: polymer cartoon only;
    /// `surface`: polymer Gaussian surface and ligands; `spacefill`, `ball-and-stick`: every
    /// atom but water.
    #[arg(long, value_name = "NAME", value_parser = PRESETS, conflicts_with = "repr")]
    pub preset: Option<String>,
    /// A representation, with an optional atom selection (repeatable, each with its own):
    /// `--repr cartoon:protein --repr ball-and-stick:"hetero and not water"`. Kinds:
    /// spacefill, ball-and-stick, licorice, lines, points, backbone, cartoon,
    /// gaussian-surface, molecular-surface (ses), sas.
    #[arg(long, value_name = "KIND[:SEL]")]
    pub repr: Vec<String>,
    /// Colour theme of every representation: auto, element, chain, entity, residue-name,
    /// secondary-structure, b-factor, occupancy, hydrophobicity, sequence-id, molecule-type,
    /// model-index, operator (each assembly or symmetry copy in its own colour), uniform.
    #[arg(long, value_name = "THEME", value_parser = clap::builder::PossibleValuesParser::new(ferromol_compute::repr::THEME_NAMES))]
    pub color: Option<String>,
    /// Size theme of sphere representations (spacefill, ball-and-stick): vdw, uniform,
    /// b-factor.
    #[arg(long, value_name = "THEME", value_parser = clap::builder::PossibleValuesParser::new(ferromol_compute::repr::SIZE_THEME_NAMES))]
    pub size: Option<String>,
}

/// The preset names.
pub const PRESETS: [&str; 5] = [
    "default",
    "cartoon",
    "surface",
    "spacefill",
    "ball-and-stick",
];

/// Polymer atoms.
const POLYMER: &str = "protein or nucleic";
/// Ligands and ions: what is neither polymer nor water.
const LIGANDS: &str = "not (protein or nucleic) and not water";

/// One representation: its kind and selection.
#[derive(Debug, Clone, PartialEq)]
pub struct ReprSpec {
    /// Kind, as `--repr` names it.
    pub kind: String,
    /// Atom selection (`all` when none was given).
    pub selection: String,
}

/// The module type drawing a kind, and the value of its `kind` parameter where it has one.
fn module_type(kind: &str) -> Option<(&'static str, Option<&'static str>)> {
    Some(match kind {
        "spacefill" => ("SpacefillRenderer", None),
        "ball-and-stick" => ("BallAndStickRenderer", None),
        "licorice" => ("LicoriceRenderer", None),
        "lines" => ("LinesRenderer", None),
        "points" => ("PointsRenderer", None),
        "backbone" => ("BackboneRenderer", None),
        "cartoon" => ("CartoonRenderer", None),
        "gaussian-surface" => ("GaussianSurfaceRenderer", None),
        // Drawn by the `MolecularSurface` module, whose `kind` chooses SES or SAS.
        "molecular-surface" | "ses" => ("MolecularSurface", Some("ses")),
        "sas" => ("MolecularSurface", Some("sas")),
        _ => return None,
    })
}

/// Every kind `--repr` accepts.
pub const KINDS: &[&str] = &[
    "spacefill",
    "ball-and-stick",
    "licorice",
    "lines",
    "points",
    "backbone",
    "cartoon",
    "gaussian-surface",
    "molecular-surface",
    "ses",
    "sas",
];

impl ReprSpec {
    /// Parses `KIND[:SEL]`.
    pub fn parse(text: &str) -> anyhow::Result<ReprSpec> {
        let (kind, selection) = match text.split_once(':') {
            Some((k, s)) => (k.trim(), s.trim()),
            None => (text.trim(), "all"),
        };
        if module_type(kind).is_none() {
            bail!(
                "--repr {text}: unknown representation `{kind}` (one of {})",
                KINDS.join(", ")
            );
        }
        if selection.is_empty() {
            bail!("--repr {text}: the selection after `:` is empty");
        }
        Ok(ReprSpec {
            kind: kind.to_string(),
            selection: selection.to_string(),
        })
    }
}

fn spec(kind: &str, selection: &str) -> ReprSpec {
    ReprSpec {
        kind: kind.into(),
        selection: selection.into(),
    }
}

/// The representations of a preset.
pub fn preset(name: &str) -> anyhow::Result<Vec<ReprSpec>> {
    Ok(match name {
        "default" => vec![spec("cartoon", POLYMER), spec("ball-and-stick", LIGANDS)],
        "cartoon" => vec![spec("cartoon", POLYMER)],
        "surface" => vec![
            spec("gaussian-surface", POLYMER),
            spec("ball-and-stick", LIGANDS),
        ],
        "spacefill" => vec![spec("spacefill", "not water")],
        "ball-and-stick" => vec![spec("ball-and-stick", "not water")],
        other => bail!(
            "--preset {other}: unknown preset (one of {})",
            PRESETS.join(", ")
        ),
    })
}

impl ReprArgs {
    /// Whether any representation option was given.
    pub fn any(&self) -> bool {
        self.preset.is_some()
            || !self.repr.is_empty()
            || self.color.is_some()
            || self.size.is_some()
    }

    /// The representations asked for: the `--repr`s, else the preset (`default` when none).
    pub fn specs(&self) -> anyhow::Result<Vec<ReprSpec>> {
        if self.repr.is_empty() {
            return preset(self.preset.as_deref().unwrap_or("default"));
        }
        // `--repr default` (and other preset names that are no kind) keep working as presets.
        if let [one] = self.repr.as_slice() {
            if module_type(one).is_none() && PRESETS.contains(&one.as_str()) {
                return preset(one);
            }
        }
        self.repr.iter().map(|r| ReprSpec::parse(r)).collect()
    }
}

/// Adds one renderer per representation, fed from `loader` and chained behind each other;
/// the first is called `repr` (the one a view connects to), the next `repr2`, `repr3`… A
/// renderer without its own `selection` parameter gets an `AtomSelection` in front.
pub fn add_representations(
    g: &mut Graph,
    loader: &str,
    specs: &[ReprSpec],
    args: &ReprArgs,
) -> anyhow::Result<()> {
    let mut previous: Option<String> = None;
    for (i, r) in specs.iter().enumerate() {
        let name = if i == 0 {
            "repr".to_string()
        } else {
            format!("repr{}", i + 1)
        };
        let (ty, kind) = module_type(&r.kind).ok_or_else(|| anyhow!("unknown `{}`", r.kind))?;
        create(g, ty, &name).with_context(|| format!("--repr {}", r.kind))?;
        if let Some(k) = kind {
            set(g, &format!("::{name}::kind"), k).with_context(|| format!("--repr {}", r.kind))?;
        }
        let source = if g.param(&format!("::{name}::selection")).is_ok() {
            set(g, &format!("::{name}::selection"), &r.selection)?;
            format!("::{loader}::output")
        } else if r.selection == "all" {
            format!("::{loader}::output")
        } else {
            let sel = format!("{name}_selection");
            create(g, "AtomSelection", &sel)?;
            connect(
                g,
                "StructureCall",
                &format!("::{sel}::input"),
                &format!("::{loader}::output"),
            )?;
            set(g, &format!("::{sel}::selection"), &r.selection)?;
            format!("::{sel}::output")
        };
        connect(g, "StructureCall", &format!("::{name}::input"), &source)?;
        if let Some(theme) = &args.color {
            set(g, &format!("::{name}::color::theme"), theme)
                .with_context(|| format!("--color {theme} for --repr {}", r.kind))?;
        }
        if let Some(size) = &args.size {
            // Only sphere representations have a size theme; the rest ignore `--size`.
            if g.param(&format!("::{name}::size::theme")).is_ok() {
                set(g, &format!("::{name}::size::theme"), size)?;
            }
        }
        if let Some(prev) = previous {
            connect(
                g,
                "SceneCall",
                &format!("::{prev}::chain"),
                &format!("::{name}::objects"),
            )?;
        }
        previous = Some(name);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_edit::apply;
    use ferromol_core::Command;

    #[test]
    fn specs_parse_kinds_and_selections() {
        let r = ReprSpec::parse("ball-and-stick:hetero and not water").unwrap();
        assert_eq!(r, spec("ball-and-stick", "hetero and not water"));
        assert_eq!(ReprSpec::parse("cartoon").unwrap(), spec("cartoon", "all"));
        let e = ReprSpec::parse("ribbons:protein").unwrap_err().to_string();
        assert!(
            e.contains("unknown representation `ribbons`") && e.contains("licorice"),
            "{e}"
        );
        assert!(ReprSpec::parse("lines:").is_err());
        for p in PRESETS {
            assert!(!preset(p).unwrap().is_empty());
        }
        let args = ReprArgs {
            repr: vec!["default".into()],
            ..Default::default()
        };
        assert_eq!(args.specs().unwrap(), preset("default").unwrap());
    }

    #[test]
    fn every_kind_but_the_molecular_surface_has_a_module() {
        let reg = ferromol_modules::registry();
        let mut g = Graph::new(std::sync::Arc::new(reg));
        create(&mut g, "StructureLoader", "loader").unwrap();
        for k in KINDS {
            let specs = vec![spec(k, "protein")];
            let r = add_representations(&mut g, "loader", &specs, &ReprArgs::default());
            let (ty, _) = module_type(k).unwrap();
            match r {
                // Until the MolecularSurface module is merged, the name fails clearly.
                Err(e) if ty == "MolecularSurface" => {
                    let e = format!("{e:#}");
                    assert!(e.contains("unknown module type `MolecularSurface`"), "{e}");
                }
                other => other.unwrap_or_else(|e| panic!("{k}: {e:#}")),
            }
            let names: Vec<String> = g.module_ids().map(|id| g.name(id).to_string()).collect();
            for n in names.iter().filter(|n| n.starts_with("repr")) {
                apply(&mut g, Command::DeleteModule { name: n.clone() }).unwrap();
            }
        }
    }
}
