//! Plain 2-D textures (one mip level, one sample), the kind every target, data texture and
//! pass of the renderer allocates.

/// A texture with its default view.
pub type Tex = (wgpu::Texture, wgpu::TextureView);

/// Usage of a pass's own intermediate targets: drawn into, sampled, and copied out by tests.
pub(crate) const TARGET_USAGE: wgpu::TextureUsages = wgpu::TextureUsages::RENDER_ATTACHMENT
    .union(wgpu::TextureUsages::TEXTURE_BINDING)
    .union(wgpu::TextureUsages::COPY_SRC);

/// Usage of data textures the CPU fills and shaders sample.
pub(crate) const DATA_USAGE: wgpu::TextureUsages =
    wgpu::TextureUsages::TEXTURE_BINDING.union(wgpu::TextureUsages::COPY_DST);

/// A `w × h` 2-D texture with `layers` array layers.
pub(crate) fn texture_layers(
    device: &wgpu::Device,
    label: &str,
    (w, h, layers): (u32, u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// A `w × h` 2-D texture.
pub(crate) fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    (w, h): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    texture_layers(device, label, (w, h, 1), format, usage)
}

/// [`texture_2d`] with its default view.
pub(crate) fn texture_with_view(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> Tex {
    let t = texture_2d(device, label, size, format, usage);
    let v = t.create_view(&Default::default());
    (t, v)
}
