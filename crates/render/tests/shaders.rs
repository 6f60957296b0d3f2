//! Every composed WGSL variant parses and validates with naga (no GPU needed).

use ferromol_render::post::{DEPTH_AS_FLOAT, SHADERS as POST_SHADERS};
use ferromol_render::shader::{compose, VARIANTS};
use ferromol_render::transparency::OUTPUT_DEFINES;
use wgpu::naga;

/// Parses and validates `file` with `defines`, checking it has `entries`.
fn check(file: &str, defines: &[&str], entries: &[&str], failures: &mut Vec<String>) {
    let src = compose(file, defines).unwrap_or_else(|e| panic!("{e}"));
    let module = match naga::front::wgsl::parse_str(&src) {
        Ok(m) => m,
        Err(e) => {
            failures.push(format!(
                "{file} {defines:?}: parse: {}",
                e.emit_to_string(&src)
            ));
            return;
        }
    };
    // Validate against the downlevel (WebGL2-like) capability set the shaders target.
    // The conservative-depth variants also need early depth tests.
    let caps = if defines.contains(&"CONSERVATIVE_DEPTH") {
        naga::valid::Capabilities::EARLY_DEPTH_TEST
    } else {
        naga::valid::Capabilities::empty()
    };
    let mut validator = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps);
    if let Err(e) = validator.validate(&module) {
        failures.push(format!(
            "{file} {defines:?}: validate: {}",
            e.emit_to_string(&src)
        ));
        return;
    }
    for entry in entries {
        assert!(
            module.entry_points.iter().any(|e| e.name == *entry),
            "{file}: no entry point {entry}"
        );
    }
}

#[test]
fn all_shader_variants_validate() {
    let mut failures = Vec::new();
    for v in VARIANTS {
        check(
            v.file,
            v.defines,
            &["vs_main", "fs_main", "fs_pick"],
            &mut failures,
        );
        // The transparent passes' outputs of the same shader.
        for out in OUTPUT_DEFINES {
            let mut defines = v.defines.to_vec();
            defines.push(out);
            check(v.file, &defines, &["vs_main", "fs_main"], &mut failures);
        }
    }
    assert!(
        failures.is_empty(),
        "shader errors:\n{}",
        failures.join("\n\n")
    );
}

#[test]
fn all_post_processing_shaders_validate() {
    let mut failures = Vec::new();
    for (file, entries) in POST_SHADERS {
        let mut all = vec!["vs_main"];
        all.extend_from_slice(entries);
        check(file, &[], &all, &mut failures);
        // The WebGL2 variant: depth read from unfilterable float bindings.
        check(file, &[DEPTH_AS_FLOAT], &all, &mut failures);
    }
    assert_eq!(POST_SHADERS.len(), 8, "every post shader file is listed");
    check(
        "oit_composite.wgsl",
        &[],
        &["vs_main", "fs_wboit", "fs_blend_back", "fs_dpoit"],
        &mut failures,
    );
    assert!(
        failures.is_empty(),
        "shader errors:\n{}",
        failures.join("\n\n")
    );
}
