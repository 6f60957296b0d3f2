//! WGSL composition: a tiny preprocessor with `#import file.wgsl` (each file once) and
//! `#ifdef NAME` / `#ifndef NAME` / `#else` / `#endif` over a set of defines.

use crate::error::{RenderError, Result};

/// The shader sources, by file name.
pub const SOURCES: &[(&str, &str)] = &[
    ("common.wgsl", include_str!("shaders/common.wgsl")),
    ("lighting.wgsl", include_str!("shaders/lighting.wgsl")),
    ("spheres.wgsl", include_str!("shaders/spheres.wgsl")),
    ("cylinders.wgsl", include_str!("shaders/cylinders.wgsl")),
    ("mesh.wgsl", include_str!("shaders/mesh.wgsl")),
    ("flat.wgsl", include_str!("shaders/flat.wgsl")),
    ("points.wgsl", include_str!("shaders/points.wgsl")),
    ("lines.wgsl", include_str!("shaders/lines.wgsl")),
    ("text.wgsl", include_str!("shaders/text.wgsl")),
    ("post_common.wgsl", include_str!("shaders/post_common.wgsl")),
    ("post_ssao.wgsl", include_str!("shaders/post_ssao.wgsl")),
    (
        "post_composite.wgsl",
        include_str!("shaders/post_composite.wgsl"),
    ),
    ("post_dof.wgsl", include_str!("shaders/post_dof.wgsl")),
    ("post_bloom.wgsl", include_str!("shaders/post_bloom.wgsl")),
    ("post_smaa.wgsl", include_str!("shaders/post_smaa.wgsl")),
    ("post_fxaa.wgsl", include_str!("shaders/post_fxaa.wgsl")),
    ("marking.wgsl", include_str!("shaders/marking.wgsl")),
    ("background.wgsl", include_str!("shaders/background.wgsl")),
    ("post_accum.wgsl", include_str!("shaders/post_accum.wgsl")),
    ("oit_out.wgsl", include_str!("shaders/oit_out.wgsl")),
    (
        "oit_composite.wgsl",
        include_str!("shaders/oit_composite.wgsl"),
    ),
];

/// One shader the renderer builds: a root file plus defines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShaderVariant {
    /// Root file name.
    pub file: &'static str,
    /// Defines switched on.
    pub defines: &'static [&'static str],
}

/// Every variant the renderer compiles (the validation test checks each).
pub const VARIANTS: &[ShaderVariant] = &[
    ShaderVariant {
        file: "spheres.wgsl",
        defines: &["FRAG_DEPTH"],
    },
    ShaderVariant {
        file: "spheres.wgsl",
        defines: &["FRAG_DEPTH", "GROUP_BUFFER"],
    },
    ShaderVariant {
        file: "cylinders.wgsl",
        defines: &["FRAG_DEPTH"],
    },
    ShaderVariant {
        file: "mesh.wgsl",
        defines: &[],
    },
    ShaderVariant {
        file: "points.wgsl",
        defines: &[],
    },
    ShaderVariant {
        file: "lines.wgsl",
        defines: &[],
    },
    // Sphere variants promising frag_depth >= the quad's depth, for early depth rejection
    // where the device has `SHADER_EARLY_DEPTH_TEST` (native Vulkan/GLES).
    ShaderVariant {
        file: "spheres.wgsl",
        defines: &["FRAG_DEPTH", "CONSERVATIVE_DEPTH"],
    },
    ShaderVariant {
        file: "spheres.wgsl",
        defines: &["FRAG_DEPTH", "GROUP_BUFFER", "CONSERVATIVE_DEPTH"],
    },
    ShaderVariant {
        file: "text.wgsl",
        defines: &[],
    },
];

/// Index in [`VARIANTS`] of the text shader.
pub const TEXT_VARIANT: usize = 8;

/// Index in [`VARIANTS`] of the conservative-depth variant of `VARIANTS[i]`, if any.
pub fn conservative_variant(i: usize) -> Option<usize> {
    match i {
        0 => Some(6),
        1 => Some(7),
        _ => None,
    }
}

fn source(name: &str) -> Result<&'static str> {
    SOURCES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
        .ok_or_else(|| RenderError::Shader {
            name: name.to_string(),
            message: "no such shader file".into(),
        })
}

/// Composes `root` with its imports resolved and conditionals applied.
pub fn compose(root: &str, defines: &[&str]) -> Result<String> {
    let mut out = String::new();
    let mut seen = Vec::new();
    expand(root, defines, &mut seen, &mut out, 0)?;
    Ok(out)
}

fn expand(
    name: &str,
    defines: &[&str],
    seen: &mut Vec<String>,
    out: &mut String,
    depth: usize,
) -> Result<()> {
    if seen.iter().any(|s| s == name) {
        return Ok(());
    }
    if depth > 16 {
        return Err(RenderError::Shader {
            name: name.into(),
            message: "imports nested too deep".into(),
        });
    }
    seen.push(name.to_string());
    let err = |line: usize, msg: &str| RenderError::Shader {
        name: format!("{name}:{line}"),
        message: msg.into(),
    };
    // Stack of (this branch active, parent active).
    let mut stack: Vec<(bool, bool)> = Vec::new();
    let active = |stack: &Vec<(bool, bool)>| stack.last().is_none_or(|&(a, p)| a && p);
    for (i, line) in source(name)?.lines().enumerate() {
        let t = line.trim();
        if let Some(rest) = t
            .strip_prefix("#ifdef ")
            .or_else(|| t.strip_prefix("#ifndef "))
        {
            let want = t.starts_with("#ifdef");
            let on = defines.contains(&rest.trim()) == want;
            let parent = active(&stack);
            stack.push((on, parent));
        } else if t == "#else" {
            let top = stack
                .last_mut()
                .ok_or_else(|| err(i + 1, "#else without #ifdef"))?;
            top.0 = !top.0;
        } else if t == "#endif" {
            stack
                .pop()
                .ok_or_else(|| err(i + 1, "#endif without #ifdef"))?;
        } else if let Some(rest) = t.strip_prefix("#import ") {
            if active(&stack) {
                expand(rest.trim(), defines, seen, out, depth + 1)?;
            }
        } else if t.starts_with('#') {
            return Err(err(i + 1, "unknown directive"));
        } else if active(&stack) {
            out.push_str(line);
            out.push('\n');
        }
    }
    if !stack.is_empty() {
        return Err(err(0, "unterminated #ifdef"));
    }
    Ok(())
}

/// Composes a variant and creates its shader module.
pub fn create_module(device: &wgpu::Device, variant: &ShaderVariant) -> Result<wgpu::ShaderModule> {
    create_module_with(device, variant, &[])
}

/// Composes a variant with `extra` defines added and creates its shader module.
pub fn create_module_with(
    device: &wgpu::Device,
    variant: &ShaderVariant,
    extra: &[&str],
) -> Result<wgpu::ShaderModule> {
    let mut defines = variant.defines.to_vec();
    defines.extend_from_slice(extra);
    let src = compose(variant.file, &defines)?;
    Ok(device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(variant.file),
        source: wgpu::ShaderSource::Wgsl(src.into()),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ifdef_and_import() {
        let a = compose("spheres.wgsl", &[]).unwrap();
        let b = compose("spheres.wgsl", &["GROUP_BUFFER"]).unwrap();
        assert!(a.contains("struct Frame") && !a.contains("group_in"));
        assert!(b.contains("group_in"));
        assert_eq!(a.matches("struct Frame").count(), 1);
    }
}
