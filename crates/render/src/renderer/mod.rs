//! The renderer: uploads a scene once, restyles cheaply, draws tiles offscreen and picks.

use crate::background::BackgroundPass;
use crate::camera::{FrameUniforms, Rect};
use crate::context::RenderContext;
use crate::error::{RenderError, Result};
use crate::marking::{self, MarkingPass, MarkingSettings, Marks};
use crate::objects::draw_pass::{encode_draws, DrawTarget};
use crate::objects::{self, GpuObject, Layouts, Pipelines, KINDS};
use crate::post::{FrameInputs, Post, PostSettings};
use crate::target::{self, RgbaImage, Targets};
use crate::tiles;
use crate::transparency::{Transparency, TransparencySettings};
use ferromol_data::scene::{math, Backfaces, Camera, ObjectFlags, Scene, Style};

mod marks;
mod pick;

/// Default largest tile edge: bounds GPU memory for huge renders (16k and beyond).
pub const DEFAULT_TILE_SIZE: u32 = 4096;

/// Counters of bytes sent to the GPU, split into geometry and styling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UploadStats {
    /// Geometry buffer creations or writes.
    pub geometry_uploads: u64,
    /// Geometry bytes uploaded.
    pub geometry_bytes: u64,
    /// Styling writes (uniform block + colour texture).
    pub style_uploads: u64,
    /// Styling bytes uploaded.
    pub style_bytes: u64,
    /// Mark buffer writes (highlight and selection).
    pub mark_uploads: u64,
    /// Mark bytes uploaded.
    pub mark_bytes: u64,
}

/// Draws a [`Scene`] with wgpu into offscreen images.
pub struct Renderer {
    ctx: RenderContext,
    layouts: Layouts,
    pipelines: Vec<Pipelines>,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    objects: Vec<GpuObject>,
    flags: Vec<ObjectFlags>,
    /// Camera, lights, background and fog of the scene (its objects live on the GPU).
    settings: Scene,
    tile_size: Option<u32>,
    stats: UploadStats,
    targets: Option<Targets>,
    pick_targets: Option<Targets>,
    last_size: (u32, u32),
    post: Post,
    post_settings: PostSettings,
    transparency: Transparency,
    transparency_settings: TransparencySettings,
    background: BackgroundPass,
    /// `Style::emissive` of each object (emissive bloom draws those above 0 again).
    emissive: Vec<f32>,
    marks: Marks,
    marks_dirty: bool,
    marking: MarkingPass,
    marking_settings: MarkingSettings,
}

impl Renderer {
    /// Creates the pipelines on `ctx`.
    pub fn new(ctx: &RenderContext) -> Result<Renderer> {
        let device = &ctx.device;
        // On the web a scope's errors only arrive asynchronously; leaving it out there
        // sends them to the device's uncaptured-error handler instead of dropping them.
        #[cfg(not(target_arch = "wasm32"))]
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let layouts = Layouts::new(device);
        let conservative = device
            .features()
            .contains(wgpu::Features::SHADER_EARLY_DEPTH_TEST);
        let pipelines = KINDS
            .iter()
            .map(|&k| objects::create_pipelines(device, &layouts, k, conservative))
            .collect::<Result<Vec<_>>>()?;
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layouts.frame,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let post = Post::new(device, &ctx.queue)?;
        let transparency = Transparency::new(device, &layouts, conservative)?;
        let background = BackgroundPass::new(device, &ctx.queue)?;
        let marking = MarkingPass::new(device)?;
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(e) = pollster_block(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        Ok(Renderer {
            post,
            transparency,
            transparency_settings: TransparencySettings::default(),
            background,
            emissive: Vec::new(),
            marks: Marks::default(),
            marks_dirty: false,
            marking,
            marking_settings: MarkingSettings::default(),
            post_settings: PostSettings::default(),
            ctx: ctx.clone(),
            layouts,
            pipelines,
            frame_buffer,
            frame_bind_group,
            objects: Vec::new(),
            flags: Vec::new(),
            settings: Scene::default(),
            tile_size: None,
            stats: UploadStats::default(),
            targets: None,
            pick_targets: None,
            last_size: (0, 0),
        })
    }

    /// The GPU context.
    pub fn context(&self) -> &RenderContext {
        &self.ctx
    }

    /// Upload counters since creation.
    pub fn stats(&self) -> UploadStats {
        self.stats
    }

    /// Forces tiles of at most `tile × tile` pixels (`None`: the default, capped by the device).
    pub fn set_tile_size(&mut self, tile: Option<u32>) {
        self.tile_size = tile;
    }

    /// The tile edge used for renders.
    pub fn tile_size(&self) -> u32 {
        self.tile_size
            .unwrap_or(DEFAULT_TILE_SIZE)
            .clamp(1, self.ctx.max_texture_dimension())
    }

    /// Chooses the post-processing chain (default: [`PostSettings::default`], Mol*'s look).
    pub fn set_post(&mut self, post: PostSettings) {
        self.post_settings = post;
    }

    /// Times each post pass on the GPU with timestamp queries (for benchmarks); returns
    /// false when the device cannot.
    pub fn set_gpu_timing(&mut self, on: bool) -> bool {
        self.post.set_timing(&self.ctx.device, &self.ctx.queue, on)
    }

    /// GPU milliseconds of each of [`crate::post::TIMED_PASSES`] in the last frame (its last
    /// tile and sample); `None` unless [`Renderer::set_gpu_timing`] is on.
    pub fn post_gpu_times(&self) -> Option<Vec<f64>> {
        self.post.gpu_times(&self.ctx.device)
    }

    /// Chooses how transparent objects are composited (default: WBOIT, as in Mol*).
    pub fn set_transparency(&mut self, settings: TransparencySettings) {
        self.transparency_settings = settings;
    }

    /// The transparency settings in use.
    pub fn transparency(&self) -> &TransparencySettings {
        &self.transparency_settings
    }

    /// Times the transparent stage on the GPU with timestamp queries (for benchmarks);
    /// returns false when the device cannot.
    pub fn set_transparency_timing(&mut self, on: bool) -> bool {
        self.transparency
            .set_timing(&self.ctx.device, &self.ctx.queue, on)
    }

    /// GPU milliseconds of the transparent stage in the last frame (its last tile and
    /// sample); `None` unless [`Renderer::set_transparency_timing`] is on.
    pub fn transparency_gpu_ms(&self) -> Option<f64> {
        self.transparency.gpu_ms(&self.ctx.device)
    }

    /// The post-processing settings in use.
    pub fn post(&self) -> &PostSettings {
        &self.post_settings
    }

    /// Replaces the scene: uploads every object's geometry, styling and instances.
    pub fn set_scene(&mut self, scene: &Scene) -> Result<()> {
        for (i, o) in scene.objects.iter().enumerate() {
            o.primitive
                .validate()
                .map_err(|e| RenderError::InvalidScene(format!("object {i}: {e}")))?;
        }
        let (device, queue) = (&self.ctx.device, &self.ctx.queue);
        self.background.set(device, queue, scene)?;
        self.emissive = scene.objects.iter().map(|o| o.style.emissive).collect();
        self.objects = scene
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| GpuObject::new(device, queue, &self.layouts, i as u32, o))
            .collect();
        for o in &self.objects {
            self.stats.geometry_uploads +=
                o.vertex_buffers.len() as u64 + o.index_buffer.is_some() as u64;
            self.stats.geometry_bytes += o.geometry_bytes;
        }
        self.flags = scene.objects.iter().map(|o| o.flags).collect();
        self.reset_marks(scene);
        self.settings = Scene {
            objects: Vec::new(),
            ..scene.clone()
        };
        Ok(())
    }

    /// Brings the GPU objects up to `scene`, keeping what did not change: `reuse[i]` names
    /// the current GPU object that object `i` of `scene` continues with the same geometry
    /// and flags (its buffers stay; its styling is rewritten only where its index moved, since
    /// the index is its pick id), and `None` uploads object `i` anew. What `reuse` leaves out
    /// is freed. Incremental updates from a server (one representation rebuilt) use it.
    pub fn sync_scene(&mut self, scene: &Scene, reuse: &[Option<usize>]) -> Result<()> {
        if reuse.len() != scene.objects.len() {
            return Err(RenderError::InvalidScene(format!(
                "{} reuse entries for {} objects",
                reuse.len(),
                scene.objects.len()
            )));
        }
        // Checked before anything changes, so a bad map leaves the scene as it was.
        let mut taken = vec![false; self.objects.len()];
        for (i, o) in scene.objects.iter().enumerate() {
            match reuse[i] {
                None => o
                    .primitive
                    .validate()
                    .map_err(|e| RenderError::InvalidScene(format!("object {i}: {e}")))?,
                Some(j) if taken.get(j) == Some(&false) => taken[j] = true,
                Some(j) => {
                    return Err(RenderError::InvalidScene(format!(
                        "object {i} reuses GPU object {j}, which is missing or taken"
                    )))
                }
            }
        }
        let mut old: Vec<Option<GpuObject>> = std::mem::take(&mut self.objects)
            .into_iter()
            .map(Some)
            .collect();
        let (device, queue) = (&self.ctx.device, &self.ctx.queue);
        self.background.set(device, queue, scene)?;
        let mut objects = Vec::with_capacity(scene.objects.len());
        for (i, (o, r)) in scene.objects.iter().zip(reuse).enumerate() {
            let g = match r {
                Some(j) => {
                    let mut g = old[*j].take().expect("checked above");
                    if *j != i {
                        let bytes =
                            g.restyle(device, queue, &self.layouts, i as u32, &o.style, &o.flags);
                        self.stats.style_uploads += 1;
                        self.stats.style_bytes += bytes;
                    }
                    g
                }
                None => {
                    let g = GpuObject::new(device, queue, &self.layouts, i as u32, o);
                    self.stats.geometry_uploads +=
                        g.vertex_buffers.len() as u64 + g.index_buffer.is_some() as u64;
                    self.stats.geometry_bytes += g.geometry_bytes;
                    g
                }
            };
            objects.push(g);
        }
        self.objects = objects;
        self.emissive = scene.objects.iter().map(|o| o.style.emissive).collect();
        self.flags = scene.objects.iter().map(|o| o.flags).collect();
        // Marks follow object indices, which the new list may have moved: the caller marks
        // again (a browser client does so after every sync).
        self.reset_marks(scene);
        self.settings = Scene {
            objects: Vec::new(),
            ..scene.clone()
        };
        Ok(())
    }

    /// Sizes the mark buffers for `scene`'s objects, all unmarked.
    fn reset_marks(&mut self, scene: &Scene) {
        let counts: Vec<u32> = scene
            .objects
            .iter()
            .map(|o| marking::group_count(&o.primitive))
            .collect();
        let (device, queue) = (&self.ctx.device, &self.ctx.queue);
        self.marks = Marks::new(&counts);
        self.stats.mark_bytes += self.marking.upload_ranges(device, queue, &self.marks);
        self.stats.mark_uploads += 1;
        self.marks_dirty = true;
    }

    /// Replaces the camera only.
    pub fn set_camera(&mut self, camera: &Camera) {
        self.settings.camera = camera.clone();
    }

    /// The current camera.
    pub fn camera(&self) -> &Camera {
        &self.settings.camera
    }

    /// Restyles object `object_id`, writing only its styling data (never its geometry).
    pub fn update_style(&mut self, object_id: usize, style: &Style) -> Result<()> {
        let n = self.objects.len();
        let o = self.objects.get_mut(object_id).ok_or_else(|| {
            RenderError::InvalidScene(format!("no object {object_id} (scene has {n})"))
        })?;
        let bytes = o.restyle(
            &self.ctx.device,
            &self.ctx.queue,
            &self.layouts,
            object_id as u32,
            style,
            &self.flags[object_id],
        );
        self.stats.style_uploads += 1;
        self.stats.style_bytes += bytes;
        self.emissive[object_id] = style.emissive;
        Ok(())
    }

    fn ensure_targets(slot: &mut Option<Targets>, device: &wgpu::Device, w: u32, h: u32) {
        if slot.as_ref().is_none_or(|t| t.width < w || t.height < h) {
            *slot = Some(Targets::new(device, w, h));
        }
    }

    /// Renders the scene at `width × height`, in tiles when larger than the tile size.
    pub fn render(&mut self, width: u32, height: u32) -> Result<RgbaImage> {
        Ok(self.render_tiles(width, height, true)?.expect("read back"))
    }

    /// Draws a full frame (all tiles) without reading it back and waits for the GPU:
    /// what a benchmark or an on-screen frame costs.
    pub fn draw_frame(&mut self, width: u32, height: u32) -> Result<()> {
        self.render_tiles(width, height, false)?;
        self.ctx
            .device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        Ok(())
    }

    /// Draws a `width × height` frame in one tile and returns the texture holding it at its
    /// origin (the texture may be larger), for presenting on screen without a readback.
    pub fn render_texture(&mut self, width: u32, height: u32) -> Result<wgpu::Texture> {
        let max = self.tile_size();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::InvalidScene(format!(
                "on-screen frame {width}×{height} (one tile of at most {max})"
            )));
        }
        self.last_size = (width, height);
        Self::ensure_targets(&mut self.targets, &self.ctx.device, width, height);
        let full = Rect {
            x: 0,
            y: 0,
            width,
            height,
        };
        self.draw_post_tile(width, height, full)
    }

    /// Draws every tile (each grown by the effects' guard band, then cropped) with all
    /// temporal samples and post passes; reads the image back when `readback`.
    fn render_tiles(
        &mut self,
        width: u32,
        height: u32,
        readback: bool,
    ) -> Result<Option<RgbaImage>> {
        if width == 0 || height == 0 {
            return Err(RenderError::InvalidScene(format!(
                "image size {width}×{height}"
            )));
        }
        self.last_size = (width, height);
        let tile = self.tile_size();
        let mut plan = tiles::plan(width, height, tile);
        let (mut guard, mut align) = (0, 1);
        if plan.len() > 1 && self.post_settings.any() {
            guard = self.post_settings.guard_px();
            align = self.post_settings.tile_alignment();
            // Keep guarded tiles within the tile size (device limit) where it leaves room.
            if tile > 2 * guard + align + 32 {
                plan = tiles::plan(width, height, tile - 2 * guard - align);
            }
        }
        let inner = plan
            .iter()
            .fold((0, 0), |a, r| (a.0.max(r.width), a.1.max(r.height)));
        let (tw, th) = (
            width.min(inner.0 + 2 * guard + align),
            height.min(inner.1 + 2 * guard + align),
        );
        Self::ensure_targets(&mut self.targets, &self.ctx.device, tw, th);
        let single = plan.len() == 1;
        let mut image = if !readback {
            None
        } else if single {
            Some(RgbaImage {
                width,
                height,
                pixels: Vec::new(),
            })
        } else {
            Some(RgbaImage::new(width, height))
        };
        for rect in plan {
            // Guarded origins on the effects' alignment grid (bloom's half-size levels).
            let down = |v: u32| v.saturating_sub(guard) / align * align;
            let (x0, y0) = (down(rect.x), down(rect.y));
            let ext = Rect {
                x: x0,
                y: y0,
                width: (rect.x + rect.width + guard).min(width) - x0,
                height: (rect.y + rect.height + guard).min(height) - y0,
            };
            let scope = self
                .ctx
                .device
                .push_error_scope(wgpu::ErrorFilter::Validation);
            let result = self.draw_post_tile(width, height, ext)?;
            if let Some(img) = image.as_mut() {
                let px = target::read_texture_at(
                    &self.ctx.device,
                    &self.ctx.queue,
                    &result,
                    [rect.x - x0, rect.y - y0],
                    rect.width,
                    rect.height,
                    4,
                )?;
                if single {
                    img.pixels = px;
                } else {
                    tiles::blit(&mut img.pixels, width, rect, &px);
                }
            }
            if let Some(e) = pollster_block(scope.pop()) {
                return Err(RenderError::Gpu(e.to_string()));
            }
        }
        Ok(image)
    }

    /// Draws `rect` of the full image with every temporal sample and post pass; returns the
    /// RGBA8 texture holding the result at the origin.
    fn draw_post_tile(&mut self, full_w: u32, full_h: u32, rect: Rect) -> Result<wgpu::Texture> {
        let settings = self.post_settings.clone();
        let samples = settings.samples.max(1);
        let mut out = None;
        for s in 0..samples {
            let (mut enc, proj) =
                self.draw_tile(full_w, full_h, rect, false, settings.jitter(s))?;
            self.encode_marking(&mut enc, rect);
            let emissive = self.encode_emissive(&mut enc, &settings, rect);
            let targets = self.targets.as_ref().expect("targets allocated");
            let cam = &self.settings.camera;
            let light = self
                .settings
                .lights
                .directional
                .first()
                .map_or([0.0, 0.0, 1.0], |l| {
                    math::normalize(math::scale(l.direction, -1.0))
                });
            let frame = FrameInputs {
                color: &targets.color_view,
                depth: &targets.depth_view,
                emissive,
                light,
                focus_distance: math::length(math::sub(cam.target, cam.position)),
                proj,
                width: rect.width,
                height: rect.height,
                origin: [rect.x, rect.y],
                sample: s,
                fog: self.settings.fog.as_ref().map(|f| [f.start, f.end]),
                layer: self.transparency.layer(),
            };
            out = self
                .post
                .encode(
                    &self.ctx.device,
                    &self.ctx.queue,
                    &mut enc,
                    &settings,
                    &frame,
                )
                .cloned();
            if s + 1 == samples && samples > 1 {
                out = Some(
                    self.post
                        .resolve(
                            &self.ctx.device,
                            &mut enc,
                            &targets.depth_view,
                            rect.width,
                            rect.height,
                        )
                        .clone(),
                );
            }
            self.ctx.queue.submit([enc.finish()]);
        }
        Ok(out.unwrap_or_else(|| self.targets.as_ref().expect("allocated").color.clone()))
    }

    /// Draws the visible emissive objects into the post chain's emissive target when emissive
    /// bloom runs; returns whether it did.
    fn encode_emissive(
        &mut self,
        enc: &mut wgpu::CommandEncoder,
        settings: &PostSettings,
        rect: Rect,
    ) -> bool {
        let on = settings
            .bloom
            .as_ref()
            .is_some_and(|b| b.source == crate::post::BloomSource::Emissive);
        if !on {
            return false;
        }
        // Objects grouped by emissive strength: each group is drawn, then added scaled by
        // its strength (full strength is drawn straight into the sum).
        let mut groups: Vec<(f32, Vec<usize>)> = Vec::new();
        for (i, (o, &e)) in self.objects.iter().zip(&self.emissive).enumerate() {
            if !o.visible || e <= 0.0 {
                continue;
            }
            let e = e.min(1.0);
            match groups.iter_mut().find(|g| g.0 == e) {
                Some(g) => g.1.push(i),
                None => groups.push((e, vec![i])),
            }
        }
        let device = self.ctx.device.clone();
        let size = (rect.width, rect.height);
        let depth = &self.targets.as_ref().expect("targets allocated").depth_view;
        let (sum, scratch) = self.post.emissive_views(&device, rect.width, rect.height);
        let (sum, scratch) = (sum.clone(), scratch.clone());
        let draws = |idx: &[usize]| {
            idx.iter()
                .map(|&i| {
                    let o = &self.objects[i];
                    (&self.pipelines[o.kind as usize].opaque, o)
                })
                .collect::<Vec<_>>()
        };
        let full: Vec<usize> = groups
            .iter()
            .filter(|g| g.0 >= 1.0)
            .flat_map(|g| g.1.iter().copied())
            .collect();
        let frame = &self.frame_bind_group;
        // Emissive objects are drawn again with their own pipelines against the colour
        // pass's depth (less-or-equal), so exactly their visible fragments land; full
        // strength goes straight into the sum, weaker ones per strength, added scaled.
        let sum_target = DrawTarget::over_depth("emissive", &sum, depth, size);
        encode_draws(enc, &sum_target, frame, draws(&full).into_iter());
        for (e, idx) in groups.iter().filter(|g| g.0 < 1.0) {
            let target = DrawTarget::over_depth("emissive", &scratch, depth, size);
            encode_draws(enc, &target, frame, draws(idx).into_iter());
            self.post.add_emissive(&device, enc, depth, size, *e);
        }
        true
    }

    /// Uploads the scene and renders it (convenience for one-off images).
    pub fn render_scene(&mut self, scene: &Scene, width: u32, height: u32) -> Result<RgbaImage> {
        self.set_scene(scene)?;
        self.render(width, height)
    }

    /// Encodes one tile of the colour (or id) pass into the cached targets: opaque objects,
    /// then the transparent ones in the chosen mode; returns the encoder (to be submitted by
    /// the caller) and the projection used.
    fn draw_tile(
        &mut self,
        full_w: u32,
        full_h: u32,
        rect: Rect,
        pick: bool,
        jitter: [f32; 2],
    ) -> Result<(wgpu::CommandEncoder, ferromol_data::scene::Mat4)> {
        let device = self.ctx.device.clone();
        let uniforms = FrameUniforms::jittered(&self.settings, full_w, full_h, rect, jitter);
        self.ctx
            .queue
            .write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&uniforms));
        let view = self.settings.camera.view_matrix();
        let backdrop = !pick
            && self.background.prepare(
                &self.ctx.queue,
                &view,
                &uniforms.proj,
                (full_w, full_h),
                rect,
            );
        let mut enc = device.create_command_encoder(&Default::default());
        let visible: Vec<usize> = (0..self.objects.len())
            .filter(|&i| {
                let o = &self.objects[i];
                o.visible && (!pick || o.pickable)
            })
            .collect();
        let (opaque, mut transparent): (Vec<usize>, Vec<usize>) = visible
            .iter()
            .partition(|&&i| pick || !self.objects[i].transparent);
        // Transparent objects back to front (most negative view z first): blending needs
        // it, and the order-independent modes do not mind.
        let depth = |i: usize| math::transform_point(&view, self.objects[i].center)[2];
        transparent.sort_by(|&a, &b| depth(a).total_cmp(&depth(b)));
        // Back faces drawn opaque (backfaces "opaque") join the opaque pass.
        let mut opaque_backs = Vec::new();
        for &i in &transparent {
            let o = &self.objects[i];
            if o.backfaces == Backfaces::Opaque {
                opaque_backs.push((i, self.transparency.opaque_back_pipeline(&device, o.kind)?));
            }
        }
        {
            let targets = if pick {
                self.pick_targets.as_mut()
            } else {
                self.targets.as_mut()
            }
            .expect("targets allocated");
            let bg = self.settings.background;
            let (color_view, clear) = if pick {
                (targets.pick_view(&device).clone(), wgpu::Color::TRANSPARENT)
            } else {
                let c = wgpu::Color {
                    r: bg[0] as f64,
                    g: bg[1] as f64,
                    b: bg[2] as f64,
                    a: bg[3] as f64,
                };
                (targets.color_view.clone(), c)
            };
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(if pick { "pick" } else { "color" }),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_viewport(0.0, 0.0, rect.width as f32, rect.height as f32, 0.0, 1.0);
            pass.set_scissor_rect(0, 0, rect.width, rect.height);
            if backdrop {
                self.background.draw(&mut pass);
            }
            pass.set_bind_group(0, &self.frame_bind_group, &[]);
            for i in opaque {
                let o = &self.objects[i];
                let p = &self.pipelines[o.kind as usize];
                pass.set_pipeline(if pick { &p.pick } else { &p.opaque });
                o.draw(&mut pass);
            }
            for (i, pipeline) in &opaque_backs {
                pass.set_pipeline(pipeline);
                self.objects[*i].draw(&mut pass);
            }
        }
        if !pick {
            let targets = self.targets.as_ref().expect("targets allocated");
            let draws: Vec<&objects::GpuObject> =
                transparent.iter().map(|&i| &self.objects[i]).collect();
            let layer = self.post_settings.ssao.is_some() || self.post_settings.outline.is_some();
            self.transparency.encode(
                &device,
                &mut enc,
                &self.frame_bind_group,
                &self.transparency_settings,
                &draws,
                &targets.color_view,
                (&targets.depth, &targets.depth_view),
                [rect.width, rect.height],
                layer,
            )?;
        }
        Ok((enc, uniforms.proj))
    }
}

/// Waits for a wgpu future natively; on the web error scopes are left unchecked here.
#[cfg(not(target_arch = "wasm32"))]
fn pollster_block<F: std::future::Future>(f: F) -> F::Output {
    pollster::block_on(f)
}

#[cfg(target_arch = "wasm32")]
fn pollster_block<F: std::future::Future<Output = Option<wgpu::Error>>>(
    _f: F,
) -> Option<wgpu::Error> {
    None
}
