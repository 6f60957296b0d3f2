//! Every composed WGSL variant parses and validates with naga (no GPU needed).

use ferromol_render::shader::{compose, VARIANTS};
use wgpu::naga;

#[test]
fn all_shader_variants_validate() {
    let mut failures = Vec::new();
    for v in VARIANTS {
        let src = compose(v.file, v.defines).unwrap_or_else(|e| panic!("{e}"));
        let module = match naga::front::wgsl::parse_str(&src) {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!(
                    "{} {:?}: parse: {}",
                    v.file,
                    v.defines,
                    e.emit_to_string(&src)
                ));
                continue;
            }
        };
        // Validate against the downlevel (WebGL2-like) capability set the shaders target.
        // The conservative-depth variants also need early depth tests.
        let caps = if v.defines.contains(&"CONSERVATIVE_DEPTH") {
            naga::valid::Capabilities::EARLY_DEPTH_TEST
        } else {
            naga::valid::Capabilities::empty()
        };
        let mut validator = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps);
        if let Err(e) = validator.validate(&module) {
            failures.push(format!(
                "{} {:?}: validate: {}",
                v.file,
                v.defines,
                e.emit_to_string(&src)
            ));
            continue;
        }
        for entry in ["vs_main", "fs_main", "fs_pick"] {
            assert!(
                module.entry_points.iter().any(|e| e.name == entry),
                "{}: no entry point {entry}",
                v.file
            );
        }
    }
    assert!(
        failures.is_empty(),
        "shader errors:\n{}",
        failures.join("\n\n")
    );
}
