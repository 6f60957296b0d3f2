//! The backdrop pass: gradients, images and skyboxes ([`Background`]) drawn first in the
//! colour pass, behind every object (no depth written), with `background.wgsl`.

use crate::camera::Rect;
use crate::error::{RenderError, Result};
use crate::shader::{self, ShaderVariant};
use crate::target::{COLOR_FORMAT, DEPTH_FORMAT};
use ferromol_data::scene::{math, Background, BackgroundImage, Mat4, Scene, Skybox};

/// The `Bg` uniform block of `background.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct BgUniforms {
    inv_view_proj: Mat4,
    a: [f32; 4],
    b: [f32; 4],
    frame: [f32; 4],
    kind: [f32; 4],
    tile: [f32; 4],
}

/// Pipeline, uniforms and image layers of the backdrop.
pub struct BackgroundPass {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// The backdrop uploaded (`None`: nothing to draw, the clear colour shows).
    current: Option<Background>,
    base: BgUniforms,
}

fn layers(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    images: &[&BackgroundImage],
) -> wgpu::TextureView {
    let (w, h) = images
        .first()
        .map_or((1, 1), |i| (i.width.max(1), i.height.max(1)));
    let n = images.len().max(1) as u32;
    let t = crate::texture::texture_layers(
        device,
        "background",
        (w, h, n),
        wgpu::TextureFormat::Rgba8Unorm,
        crate::texture::DATA_USAGE,
    );
    for (i, img) in images.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &t,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: 0,
                    z: i as u32,
                },
                aspect: wgpu::TextureAspect::All,
            },
            &img.pixels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
    }
    t.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    })
}

fn check(img: &BackgroundImage, what: &str) -> Result<()> {
    if img.width == 0
        || img.height == 0
        || img.pixels.len() != (img.width * img.height * 4) as usize
    {
        return Err(RenderError::InvalidScene(format!(
            "{what}: {}×{} image with {} bytes",
            img.width,
            img.height,
            img.pixels.len()
        )));
    }
    Ok(())
}

impl BackgroundPass {
    /// Creates the pipeline on `device`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<BackgroundPass> {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("background"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("background"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let m = shader::create_module(
            device,
            &ShaderVariant {
                file: "background.wgsl",
                defines: &[],
            },
        )?;
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("background"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &m,
                entry_point: Some("vs_main"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &m,
                entry_point: Some("fs_background"),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: Default::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("background"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("background"),
            size: std::mem::size_of::<BgUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let empty = layers(device, queue, &[]);
        let bind_group = Self::bind(device, &layout, &uniforms, &empty, &sampler);
        Ok(BackgroundPass {
            pipeline,
            layout,
            sampler,
            uniforms,
            bind_group,
            current: None,
            base: bytemuck::Zeroable::zeroed(),
        })
    }

    fn bind(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        view: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("background"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
            ],
        })
    }

    /// Takes the scene's backdrop, uploading its images when it changed.
    pub fn set(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) -> Result<()> {
        if scene.backdrop == self.current {
            return Ok(());
        }
        let mut u: BgUniforms = bytemuck::Zeroable::zeroed();
        let mut images: Vec<&BackgroundImage> = Vec::new();
        match &scene.backdrop {
            None => {}
            Some(Background::Gradient {
                from,
                to,
                direction,
            }) => {
                u.kind[0] = 1.0;
                u.kind[1] = (*direction == ferromol_data::scene::GradientDirection::Horizontal)
                    as u32 as f32;
                (u.a, u.b) = (*from, *to);
            }
            Some(Background::Radial { center, edge }) => {
                u.kind[0] = 2.0;
                (u.a, u.b) = (*center, *edge);
            }
            Some(Background::Image(img)) => {
                check(img, "background image")?;
                u.kind[0] = 3.0;
                u.kind[2] = img.width as f32 / img.height as f32;
                images.push(img);
            }
            Some(Background::Skybox(Skybox::Cube(faces))) => {
                for f in faces.iter() {
                    check(f, "skybox face")?;
                    if (f.width, f.height) != (faces[0].width, faces[0].height) {
                        return Err(RenderError::InvalidScene(format!(
                            "skybox faces differ in size: {}×{} and {}×{}",
                            faces[0].width, faces[0].height, f.width, f.height
                        )));
                    }
                }
                u.kind[0] = 4.0;
                images.extend(faces.iter());
            }
            Some(Background::Skybox(Skybox::Equirect(img))) => {
                check(img, "skybox image")?;
                u.kind[0] = 5.0;
                images.push(img);
            }
        }
        let view = layers(device, queue, &images);
        self.bind_group = Self::bind(device, &self.layout, &self.uniforms, &view, &self.sampler);
        self.base = u;
        self.current = scene.backdrop.clone();
        Ok(())
    }

    /// Writes the uniforms of `tile` of a `full_w × full_h` frame drawn with `view` and the
    /// tile's `proj`; false when there is no backdrop to draw.
    pub fn prepare(
        &self,
        queue: &wgpu::Queue,
        view: &Mat4,
        proj: &Mat4,
        (full_w, full_h): (u32, u32),
        tile: Rect,
    ) -> bool {
        if self.current.is_none() {
            return false;
        }
        let mut u = self.base;
        u.inv_view_proj = math::invert(&math::mul(proj, view)).unwrap_or(math::IDENTITY);
        u.frame = [tile.x as f32, tile.y as f32, full_w as f32, full_h as f32];
        u.kind[3] = tile.width as f32;
        u.tile[0] = tile.height as f32;
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        true
    }

    /// Draws the backdrop into the current colour pass.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
