//! The render thread: owns the GPU renderer, draws the newest scene with the newest camera
//! whenever either changes, answers picks and writes screenshots, so the UI thread never
//! waits on the GPU. On the UI's own device it draws into a texture egui samples (a GPU
//! copy, no readback); on a device of its own it reads frames back as images.

use crate::selection::GroupMarks;
use ferromol_data::scene::{math, Camera, Scene};
use ferromol_render::transparency::TransparencySettings;
use ferromol_render::{
    MarkingSettings, PickHit, PostSettings, RenderContext, Renderer, RgbaImage, UploadStats,
};
use std::path::PathBuf;
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::Instant;

/// Called whenever the render thread has something new for the UI.
pub type Waker = Arc<dyn Fn() + Send + Sync>;

/// A drawn frame of the 3D view.
#[derive(Clone)]
pub struct Frame {
    /// The pixels, RGBA8, top row first: frames read back (no shared device).
    pub image: Option<Arc<RgbaImage>>,
    /// The texture holding the frame on the UI's device (a [`ferromol_render::display_texture`]).
    pub texture: Option<wgpu::Texture>,
    /// Changes whenever `texture` is a different texture (the UI registers it again).
    pub texture_gen: u64,
    /// Wall milliseconds of drawing the frame (and reading it back, without a shared device).
    pub render_ms: f64,
    /// GPU milliseconds of the whole frame, where the device takes timestamps.
    pub gpu_ms: Option<f64>,
    /// Counts frames drawn since start.
    pub number: u64,
    /// How transparent objects were composited.
    pub transparency: TransparencySettings,
    /// Whether the post chain drew outlines (tests see post settings arrive).
    pub outlines: bool,
}

/// What a pick found: the hit and the world point under the cursor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Picked {
    /// Pixel asked for.
    pub pixel: (u32, u32),
    /// Object, instance, group and depth, or `None` over the background.
    pub hit: Option<PickHit>,
    /// The world position of the hit.
    pub world: Option<[f32; 3]>,
    /// Why the pick was asked for.
    pub purpose: PickPurpose,
}

/// Why a pick was asked for: the UI treats hover and clicks differently.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PickPurpose {
    /// Cursor moved: show what is under it.
    Hover,
    /// Click: select (extend when true).
    Select {
        /// Shift held: add to the selection.
        extend: bool,
    },
    /// Double click: move the camera to it.
    Focus,
}

/// A screenshot to write: size, file and the project to embed.
#[derive(Debug, Clone)]
pub struct ScreenshotJob {
    /// Output PNG.
    pub path: PathBuf,
    /// Image size.
    pub size: (u32, u32),
    /// Lua project embedded in the PNG.
    pub project: String,
}

#[derive(Default)]
struct Input {
    scene: Option<Arc<Scene>>,
    scene_gen: u64,
    marks: Arc<GroupMarks>,
    marks_gen: u64,
    marking: MarkingSettings,
    camera: Option<Camera>,
    size: (u32, u32),
    post: PostSettings,
    transparency: TransparencySettings,
    pick: Option<((u32, u32), PickPurpose)>,
    screenshots: Vec<ScreenshotJob>,
    dirty: bool,
    quit: bool,
}

/// What the render thread publishes.
#[derive(Default)]
pub struct Output {
    /// The newest frame.
    pub frame: Option<Frame>,
    /// Pick answers not yet taken by the UI.
    pub picks: Vec<Picked>,
    /// Messages for the log (screenshots written, errors).
    pub messages: Vec<(bool, String)>,
    /// The adapter drawing, once known.
    pub adapter: Option<String>,
    /// Why nothing can be drawn, if so.
    pub failure: Option<String>,
    /// What the renderer has uploaded so far (geometry, styling, marks).
    pub uploads: UploadStats,
}

struct Shared {
    input: Mutex<Input>,
    wake: Condvar,
    output: Mutex<Output>,
}

/// The UI's handle on the render thread.
pub struct RenderThread {
    shared: Arc<Shared>,
    handle: Option<JoinHandle<()>>,
}

impl RenderThread {
    /// Starts the thread on `shared` (the UI's device) or, without one, on a headless
    /// context it makes itself (on lavapipe this takes a while).
    pub fn start(waker: Waker, gpu: Option<RenderContext>) -> RenderThread {
        let shared = Arc::new(Shared {
            input: Mutex::new(Input {
                post: PostSettings::default(),
                ..Input::default()
            }),
            wake: Condvar::new(),
            output: Mutex::new(Output::default()),
        });
        let s = Arc::clone(&shared);
        let handle = std::thread::Builder::new()
            .name("ferromol-render".into())
            .spawn(move || run(s, waker, gpu))
            .expect("spawning the render thread");
        RenderThread {
            shared,
            handle: Some(handle),
        }
    }

    fn edit(&self, f: impl FnOnce(&mut Input)) {
        let mut i = self.shared.input.lock().unwrap_or_else(|p| p.into_inner());
        f(&mut i);
        self.shared.wake.notify_all();
    }

    /// A handle the graph thread uses to hand over new scenes.
    pub fn scene_sink(&self) -> SceneSink {
        SceneSink {
            shared: Arc::clone(&self.shared),
        }
    }

    /// Sets the camera (redraws when it differs).
    pub fn set_camera(&self, camera: &Camera) {
        self.edit(|i| {
            if i.camera.as_ref() != Some(camera) {
                i.camera = Some(camera.clone());
                i.dirty = true;
            }
        });
    }

    /// Sets the image size in physical pixels (redraws when it differs).
    pub fn set_size(&self, size: (u32, u32)) {
        let size = (size.0.max(1), size.1.max(1));
        self.edit(|i| {
            if i.size != size {
                i.size = size;
                i.dirty = true;
            }
        });
    }

    /// Replaces the hover and selection marks (redraws when they differ); only the
    /// renderer's mark buffer changes, never the scene's geometry or styling.
    pub fn set_marks(&self, marks: GroupMarks) {
        self.edit(|i| {
            if *i.marks != marks {
                i.marks = Arc::new(marks);
                i.marks_gen += 1;
                i.dirty = true;
            }
        });
    }

    /// What the renderer has uploaded since it started (for tests and the stats panel).
    pub fn uploads(&self) -> UploadStats {
        self.shared
            .output
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .uploads
    }

    /// Asks what is at a pixel of the current size; a newer ask replaces an unanswered one.
    pub fn pick(&self, pixel: (u32, u32), purpose: PickPurpose) {
        self.edit(|i| {
            // A click must not be lost to a hover that follows it.
            if !matches!(i.pick, Some((_, p)) if p != PickPurpose::Hover)
                || purpose != PickPurpose::Hover
            {
                i.pick = Some((pixel, purpose));
            }
        });
    }

    /// Queues a screenshot.
    pub fn screenshot(&self, job: ScreenshotJob) {
        self.edit(|i| i.screenshots.push(job));
    }

    /// Takes what the thread published since the last call (the frame stays).
    pub fn take_output(&self) -> (Option<Frame>, Vec<Picked>, Vec<(bool, String)>) {
        let mut o = self.shared.output.lock().unwrap_or_else(|p| p.into_inner());
        (
            o.frame.clone(),
            std::mem::take(&mut o.picks),
            std::mem::take(&mut o.messages),
        )
    }

    /// The adapter name and any failure to start.
    pub fn status(&self) -> (Option<String>, Option<String>) {
        let o = self.shared.output.lock().unwrap_or_else(|p| p.into_inner());
        (o.adapter.clone(), o.failure.clone())
    }

    /// Whether work is waiting (a frame to draw, a pick or a screenshot).
    pub fn busy(&self) -> bool {
        let i = self.shared.input.lock().unwrap_or_else(|p| p.into_inner());
        i.dirty || i.pick.is_some() || !i.screenshots.is_empty()
    }
}

impl Drop for RenderThread {
    fn drop(&mut self) {
        self.edit(|i| i.quit = true);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// Hands scenes and render settings to the render thread (held by the graph thread).
#[derive(Clone)]
pub struct SceneSink {
    shared: Arc<Shared>,
}

impl SceneSink {
    /// Replaces the scene and the post-processing chain.
    pub fn set_scene(&self, scene: Arc<Scene>, post: PostSettings) {
        let mut i = self.shared.input.lock().unwrap_or_else(|p| p.into_inner());
        i.scene = Some(scene);
        i.scene_gen += 1;
        i.post = post;
        i.dirty = true;
        self.shared.wake.notify_all();
    }

    /// Replaces the post-processing chain (the view's `post::*`) and keeps the scene's GPU
    /// objects.
    pub fn set_post(&self, post: PostSettings) {
        let mut i = self.shared.input.lock().unwrap_or_else(|p| p.into_inner());
        if i.post != post {
            i.post = post;
            i.dirty = true;
            self.shared.wake.notify_all();
        }
    }

    /// Replaces how transparent objects are composited (the view's `transparency::*`).
    pub fn set_transparency(&self, settings: TransparencySettings) {
        let mut i = self.shared.input.lock().unwrap_or_else(|p| p.into_inner());
        i.transparency = settings;
        i.dirty = true;
        self.shared.wake.notify_all();
    }

    /// Replaces how marked groups are drawn (the view's `marking::*` parameters).
    pub fn set_marking(&self, marking: MarkingSettings) {
        let mut i = self.shared.input.lock().unwrap_or_else(|p| p.into_inner());
        if i.marking != marking {
            i.marking = marking;
            i.dirty = true;
            self.shared.wake.notify_all();
        }
    }
}

/// The world point under pixel `(x, y)` at window depth `depth`.
pub fn unproject(camera: &Camera, size: (u32, u32), pixel: (u32, u32), depth: f32) -> [f32; 3] {
    let (w, h) = (size.0.max(1) as f32, size.1.max(1) as f32);
    let ndc = [
        (pixel.0 as f32 + 0.5) / w * 2.0 - 1.0,
        1.0 - (pixel.1 as f32 + 0.5) / h * 2.0,
        depth,
        1.0,
    ];
    let vp = math::mul(&camera.projection_matrix(w / h), &camera.view_matrix());
    let inv = math::invert(&vp).unwrap_or(math::IDENTITY);
    let p = math::transform_vec4(&inv, ndc);
    [p[0] / p[3], p[1] / p[3], p[2] / p[3]]
}

/// Draws one frame: into the display texture (made anew when the size changes) on the UI's
/// device, else read back as an image; waits for the GPU so the frame time is its cost.
fn draw(
    renderer: &mut Renderer,
    size: (u32, u32),
    on_ui_device: bool,
    display: &mut Option<(u64, wgpu::Texture)>,
) -> ferromol_render::Result<(Option<RgbaImage>, Option<wgpu::Texture>)> {
    if !on_ui_device {
        return Ok((Some(renderer.render(size.0, size.1)?), None));
    }
    let device = &renderer.context().device;
    if display
        .as_ref()
        .is_none_or(|d| (d.1.width(), d.1.height()) != size)
    {
        let gen = display.as_ref().map_or(1, |d| d.0 + 1);
        *display = Some((
            gen,
            ferromol_render::display_texture(device, size.0, size.1),
        ));
    }
    let tex = display.as_ref().expect("made above").1.clone();
    renderer.render_to(&tex)?;
    renderer
        .context()
        .device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .map_err(|e| ferromol_render::RenderError::Gpu(e.to_string()))?;
    Ok((None, Some(tex)))
}

/// Marks the groups of every object (their group ids are atom indices of the pick
/// structure); objects without marks are cleared.
fn apply_marks(renderer: &mut Renderer, marks: &GroupMarks) {
    if marks.is_empty() {
        renderer.clear_marks();
        return;
    }
    for (i, n) in renderer.group_counts().into_iter().enumerate() {
        if let Err(e) = renderer.set_marks(i, &marks.object_marks(n)) {
            tracing::warn!("marking object {i}: {e}");
        }
    }
}

fn publish(shared: &Shared, waker: &Waker, f: impl FnOnce(&mut Output)) {
    f(&mut shared.output.lock().unwrap_or_else(|p| p.into_inner()));
    waker();
}

fn run(shared: Arc<Shared>, waker: Waker, gpu: Option<RenderContext>) {
    let on_ui_device = gpu.is_some();
    let made = match gpu {
        Some(ctx) => Renderer::new(&ctx),
        None => RenderContext::new_headless().and_then(|ctx| Renderer::new(&ctx)),
    };
    let mut renderer = match made {
        Ok(r) => r,
        Err(e) => {
            tracing::error!("viewer: no GPU renderer: {e}");
            publish(&shared, &waker, |o| {
                o.failure = Some(format!("no GPU renderer: {e}"))
            });
            return;
        }
    };
    // Whole-frame GPU time where the device takes timestamps (shown as n/a otherwise).
    let timer = ferromol_render::FrameTimer::new(renderer.context());
    let adapter = renderer.context().adapter_name().to_string();
    publish(&shared, &waker, |o| o.adapter = Some(adapter));
    let (mut scene_gen, mut marks_gen) = (u64::MAX, u64::MAX);
    let mut frames = 0u64;
    let mut drawn: Option<(Camera, (u32, u32))> = None;
    let mut display: Option<(u64, wgpu::Texture)> = None;
    loop {
        let (scene, marks, marking, camera, size, post, pick, shots, redraw, sg, mg) = {
            let mut i = shared.input.lock().unwrap_or_else(|p| p.into_inner());
            while !i.quit && !i.dirty && i.pick.is_none() && i.screenshots.is_empty() {
                i = shared.wake.wait(i).unwrap_or_else(|p| p.into_inner());
            }
            if i.quit {
                return;
            }
            let redraw = std::mem::replace(&mut i.dirty, false);
            (
                i.scene.clone(),
                Arc::clone(&i.marks),
                i.marking.clone(),
                i.camera.clone(),
                i.size,
                i.post.clone(),
                i.pick.take(),
                std::mem::take(&mut i.screenshots),
                redraw,
                i.scene_gen,
                i.marks_gen,
            )
        };
        let Some(scene) = scene else {
            // Nothing to draw yet; picks over nothing find nothing.
            if let Some((pixel, purpose)) = pick {
                publish(&shared, &waker, |o| {
                    o.picks.push(Picked {
                        pixel,
                        hit: None,
                        world: None,
                        purpose,
                    })
                });
            }
            continue;
        };
        if sg != scene_gen {
            if let Err(e) = renderer.set_scene(&scene) {
                publish(&shared, &waker, |o| {
                    o.messages
                        .push((true, format!("cannot draw the scene: {e}")))
                });
                scene_gen = sg;
                continue;
            }
            scene_gen = sg;
            // A new scene starts unmarked: the marks go in again below.
            marks_gen = u64::MAX;
        }
        if mg != marks_gen {
            apply_marks(&mut renderer, &marks);
            marks_gen = mg;
        }
        renderer.set_marking(marking);
        let camera = camera.unwrap_or_else(|| scene.camera.clone());
        renderer.set_camera(&camera);
        let outlines = post.outline.is_some();
        renderer.set_post(post);
        let transparency = shared
            .input
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .transparency;
        renderer.set_transparency(transparency);
        // No size yet: the UI has not laid the view out.
        let sized = size.0 > 0 && size.1 > 0;
        if sized && (redraw || drawn.as_ref() != Some(&(camera.clone(), size))) {
            let started = Instant::now();
            if let Some(t) = &timer {
                t.begin(renderer.context());
            }
            match draw(&mut renderer, size, on_ui_device, &mut display) {
                Ok((image, texture)) => {
                    frames += 1;
                    let gpu_ms = timer.as_ref().and_then(|t| t.end(renderer.context()));
                    let frame = Frame {
                        image: image.map(Arc::new),
                        texture,
                        texture_gen: display.as_ref().map_or(0, |d| d.0),
                        render_ms: started.elapsed().as_secs_f64() * 1e3,
                        gpu_ms,
                        number: frames,
                        transparency,
                        outlines,
                    };
                    drawn = Some((camera.clone(), size));
                    let uploads = renderer.stats();
                    publish(&shared, &waker, |o| {
                        o.frame = Some(frame);
                        o.uploads = uploads;
                    });
                }
                Err(e) => publish(&shared, &waker, |o| {
                    o.messages.push((true, format!("render failed: {e}")))
                }),
            }
        }
        if let Some((pixel, purpose)) = pick.filter(|_| sized) {
            let hit = renderer
                .pick_at(pixel.0, pixel.1, size.0, size.1)
                .unwrap_or_else(|e| {
                    tracing::warn!("pick failed: {e}");
                    None
                });
            let world = hit.map(|h| unproject(&camera, size, pixel, h.depth));
            publish(&shared, &waker, |o| {
                o.picks.push(Picked {
                    pixel,
                    hit,
                    world,
                    purpose,
                })
            });
        }
        for job in shots {
            let msg = renderer
                .render(job.size.0, job.size.1)
                .map_err(|e| e.to_string())
                .and_then(|img| {
                    ferromol_render::write_png(&job.path, &img, Some(&job.project))
                        .map_err(|e| e.to_string())
                });
            publish(&shared, &waker, |o| {
                o.messages.push(match msg {
                    Ok(()) => (false, format!("screenshot written: {}", job.path.display())),
                    Err(e) => (true, format!("screenshot {}: {e}", job.path.display())),
                })
            });
        }
    }
}
