//! Prints the Shrake–Rupley SASA total (probe 1.4 Å, 100 points, freesasa's defaults) of each
//! PDB file given: `cargo run --example sasa -- FILE...`.

use std::path::Path;

fn main() {
    for a in std::env::args().skip(1) {
        let path = Path::new(&a);
        let s = std::fs::read(path)
            .map_err(|e| e.to_string())
            .and_then(|raw| {
                ferromol_io::compress::decompress(raw, path)
                    .and_then(|b| ferromol_io::pdb::read(&b, path))
                    .map_err(|e| e.to_string())
            });
        match s {
            Ok(s) => {
                let r = ferromol_compute::sasa::sasa(&s, 1.4, 100);
                let n = r.per_atom.iter().filter(|&&v| v > 0.0).count();
                println!("{a}: {:.2} Å² ({n} exposed atoms)", r.total);
            }
            Err(e) => eprintln!("{a}: {e}"),
        }
    }
}
