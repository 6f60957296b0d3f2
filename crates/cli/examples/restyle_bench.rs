//! Restyling versus rebuilding: how long a view pull takes after a colour-theme change (cached
//! geometry repainted), after a style override and after a selection change (geometry
//! rebuilt), per representation, on a large structure. Prints best-of-N wall times.
//!
//! `cargo run --release -p ferromol-cli --example restyle_bench -- [FILE] [RUNS]`
//! (default `../shared/data/structures/mmcif_6zu5.cif`, 3 runs).

#[path = "../tests/support/repr_scenes.rs"]
mod repr_scenes;

use ferromol_core::Graph;
use ferromol_script::{ScriptHost, ScriptOptions};
use repr_scenes::{project, structure, Repr};
use std::sync::Arc;
use std::time::Instant;

fn best(runs: usize, mut f: impl FnMut(usize)) -> f64 {
    (0..runs)
        .map(|i| {
            let t = Instant::now();
            f(i);
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let file = args
        .next()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| structure("mmcif_6zu5.cif"));
    let runs: usize = args.next().and_then(|r| r.parse().ok()).unwrap_or(3);
    println!(
        "restyle vs rebuild on {} (best of {runs}, ms per view pull)",
        file.display()
    );
    println!(
        "{:<22} {:>10} {:>10} {:>10} {:>10}",
        "representation", "first", "theme", "style", "selection"
    );
    for module in [
        "SpacefillRenderer",
        "BallAndStickRenderer",
        "LinesRenderer",
        "CartoonRenderer",
        "BackboneRenderer",
    ] {
        let host = ScriptHost::new(
            Graph::new(Arc::new(ferromol_modules::registry())),
            ScriptOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        let pull = |h: &ScriptHost| {
            h.run_code("return mmPull('::view::view').hash", "pull")
                .map_err(|e| e.message)
        };
        host.run_code(&project(&file, &[Repr::new(module, "not water")], 256), "p")
            .map_err(|e| e.message)?;
        // The loader's parse is not the representation's: load once before timing.
        host.run_code("mmPull('::loader::output')", "load")
            .map_err(|e| e.message)?;
        let first = best(1, |_| {
            pull(&host).unwrap();
        });
        let themes = ["chain", "element", "b-factor", "molecule-type"];
        let theme = best(runs, |i| {
            host.run_code(
                &format!("mmSetParamValue('::r0::color::theme', '{}')", themes[i % 4]),
                "t",
            )
            .unwrap();
            pull(&host).unwrap();
        });
        let style = best(runs, |i| {
            host.run_code(
                &format!(
                    "mmSetParamValue('::r0::style::alpha', {})",
                    0.5 + 0.1 * i as f64
                ),
                "t",
            )
            .unwrap();
            pull(&host).unwrap();
        });
        let sels = ["not water and not hydrogen", "not water"];
        let selection = best(runs, |i| {
            host.run_code(
                &format!("mmSetParamValue('::r0::selection', '{}')", sels[i % 2]),
                "t",
            )
            .unwrap();
            pull(&host).unwrap();
        });
        println!("{module:<22} {first:>10.1} {theme:>10.1} {style:>10.1} {selection:>10.1}");
    }
    Ok(())
}
