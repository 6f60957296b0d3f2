//! Prints the DSSP string of each PDB file given (gzip allowed): `cargo run --example dssp -- F...`.
//!
//! `--alpha` gives α helices priority over π helices (mkdssp 2.x); `--pydssp` follows pydssp.

use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let opts = ferromol_compute::dssp::DsspOptions {
        pi_priority: !args.iter().any(|a| a == "--alpha"),
        flavour: if args.iter().any(|a| a == "--pydssp") {
            ferromol_compute::dssp::Flavour::Pydssp
        } else {
            ferromol_compute::dssp::Flavour::Mkdssp
        },
    };
    for a in args.iter().filter(|a| !a.starts_with("--")) {
        let path = Path::new(a);
        let raw = match std::fs::read(path) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{a}: {e}");
                continue;
            }
        };
        let s = ferromol_io::compress::decompress(raw, path)
            .and_then(|b| ferromol_io::pdb::read(&b, path));
        match s {
            Ok(s) => println!(
                "{} {}",
                ferromol_compute::dssp::dssp_codes_with(&s, opts),
                a
            ),
            Err(e) => eprintln!("{e}"),
        }
    }
}
