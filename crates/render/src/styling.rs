//! Styling kept apart from geometry: a small per-object uniform block and a colour data
//! texture (RGBA8, WebGL2-safe `textureLoad`) indexed by group or instance.

use ferromol_data::scene::{ColorSource, ObjectFlags, Style, Xray};

/// Width of the colour data texture; rows grow with the colour count.
pub const COLOR_TEXTURE_WIDTH: u32 = 2048;

/// Shader flag: flat shading.
pub const FLAG_FLAT: u32 = 1;
/// Shader flag: no lighting.
pub const FLAG_UNLIT: u32 = 2;
/// Shader flag: flat cylinder caps.
pub const FLAG_CAP_FLAT: u32 = 4;
/// Shader flag: round cylinder caps.
pub const FLAG_CAP_ROUND: u32 = 8;
/// Shader flag: meshes drop back faces (counter-clockwise triangles face front).
pub const FLAG_SINGLE_SIDED: u32 = 16;
/// Shader flag: x-ray shading (faces towards the viewer fade).
pub const FLAG_XRAY: u32 = 32;
/// Shader flag: inverted x-ray shading (silhouettes fade).
pub const FLAG_XRAY_INVERTED: u32 = 64;

/// The `Object` uniform block of `common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ObjectUniforms {
    /// Ambient, diffuse and specular multipliers, unused.
    pub material: [f32; 4],
    /// Metalness, roughness, unused, unused.
    pub pbr: [f32; 4],
    /// Alpha, emissive, size factor, pixel size.
    pub params: [f32; 4],
    /// Colour used in uniform mode.
    pub uniform_color: [f32; 4],
    /// Object id, colour mode, texture width, flags.
    pub ids: [u32; 4],
    /// Colour count.
    pub counts: [u32; 4],
}

/// The colours a style puts in the data texture (at least one, so lookups stay in range).
pub fn style_colors(style: &Style) -> (u32, Vec<[f32; 4]>) {
    match &style.color {
        ColorSource::Uniform(c) => (0, vec![*c]),
        ColorSource::PerGroup(v) if !v.is_empty() => (1, v.clone()),
        ColorSource::PerInstance(v) if !v.is_empty() => (2, v.clone()),
        ColorSource::PerInstanceGroup { colors, .. } if !colors.is_empty() => (3, colors.clone()),
        _ => (0, vec![[1.0; 4]]),
    }
}

/// Colours per instance of a per-instance-group style (1 otherwise).
fn groups_per_instance(style: &Style) -> u32 {
    match &style.color {
        ColorSource::PerInstanceGroup { groups, .. } => (*groups).max(1),
        _ => 1,
    }
}

/// The uniform block for `style` on object `object_id` with primitive-specific `extra_flags`.
pub fn object_uniforms(
    object_id: u32,
    style: &Style,
    flags: &ObjectFlags,
    extra_flags: u32,
    pixel_size: f32,
) -> ObjectUniforms {
    let (mode, colors) = style_colors(style);
    let m = &style.material;
    let mut f = extra_flags;
    if flags.flat_shaded {
        f |= FLAG_FLAT;
    }
    if flags.unlit {
        f |= FLAG_UNLIT;
    }
    if !flags.double_sided {
        f |= FLAG_SINGLE_SIDED;
    }
    match flags.xray {
        Xray::Off => {}
        Xray::On => f |= FLAG_XRAY,
        Xray::Inverted => f |= FLAG_XRAY_INVERTED,
    }
    ObjectUniforms {
        material: [m.ambient, m.diffuse, m.specular, 0.0],
        pbr: [m.metalness, m.roughness, 0.0, 0.0],
        params: [
            style.alpha.clamp(0.0, 1.0),
            style.emissive.clamp(0.0, 1.0),
            style.size_factor,
            pixel_size,
        ],
        uniform_color: colors[0],
        ids: [
            object_id,
            mode,
            COLOR_TEXTURE_WIDTH.min(colors.len() as u32),
            f,
        ],
        counts: [colors.len() as u32, groups_per_instance(style), 0, 0],
    }
}

/// Size of the colour texture holding `n` colours.
pub fn color_texture_size(n: usize) -> (u32, u32) {
    let n = n.max(1) as u32;
    let w = n.min(COLOR_TEXTURE_WIDTH);
    (w, n.div_ceil(w))
}

/// The colours as texture bytes, padded to whole rows.
pub fn color_bytes(colors: &[[f32; 4]]) -> Vec<u8> {
    let (w, h) = color_texture_size(colors.len());
    let mut out = vec![0u8; (w * h * 4) as usize];
    for (i, c) in colors.iter().enumerate() {
        for k in 0..4 {
            out[i * 4 + k] = (c[k].clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        }
    }
    out
}

/// Creates the colour data texture for `colors`.
pub fn create_color_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    colors: &[[f32; 4]],
) -> wgpu::Texture {
    let (w, h) = color_texture_size(colors.len());
    let tex = crate::texture::texture_2d(
        device,
        "style colors",
        (w, h),
        wgpu::TextureFormat::Rgba8Unorm,
        crate::texture::DATA_USAGE,
    );
    write_color_texture(queue, &tex, colors);
    tex
}

/// Overwrites the colour texture (same size) with `colors`.
pub fn write_color_texture(queue: &wgpu::Queue, tex: &wgpu::Texture, colors: &[[f32; 4]]) {
    let (w, h) = color_texture_size(colors.len());
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: tex,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &color_bytes(colors),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * 4),
            rows_per_image: Some(h),
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
}
