//! The wasm-bindgen surface: a [`Client`] the page creates on its canvas and feeds with the
//! WebSocket's binary frames; it answers with encoded messages for the page to send.

use crate::orbit::Orbit;
use crate::state::{ClientState, Update};
use ferromol_data::scene::Primitive;
use ferromol_protocol::{decode, encode, EncodeOptions, Message, SelectMode, DEFAULT_MAX_MESSAGE};
use ferromol_render::picking::PendingPick;
use ferromol_render::{PostSettings, Presenter, RenderContext, Renderer};
use std::sync::Arc;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// Which pointer gesture is in progress.
#[derive(Clone, Copy)]
enum Drag {
    Rotate,
    Pan,
}

/// The browser client: renderer on the canvas, scene copy, camera controls.
#[wasm_bindgen]
pub struct Client {
    renderer: Renderer,
    presenter: Presenter,
    state: ClientState,
    backend: String,
    adapter: String,
    post_note: String,
    dirty: bool,
    camera_moved: bool,
    drag: Option<(Drag, f32, f32)>,
    frames: u32,
    /// The pick in flight (the GPU answers asynchronously in a browser).
    pending_pick: Option<PendingPick>,
    /// Object id, instance and group of the last pick; `None` after a miss.
    last_hit: Option<(u32, u32, u32)>,
    /// Whether a pick ended since the page last asked.
    pick_done: bool,
    /// How the pick in flight changes the shared selection once it lands.
    click_mode: SelectMode,
    /// The Select message of the last finished click, until the page takes it.
    select_out: Option<Vec<u8>>,
}

fn js_err(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

/// The post chain a backend can run. WebGL2 has no float colour targets without an
/// extension (temporal accumulation) and runs on software rasterisers in the test, so it
/// takes ambient occlusion with the cheaper FXAA and one sample; the post shaders read depth
/// through float bindings there (`ferromol_render::post::post_defines`).
fn post_for(backend: wgpu::Backend) -> (PostSettings, String) {
    if backend == wgpu::Backend::Gl {
        let post = PostSettings {
            antialias: ferromol_render::Antialias::Fxaa,
            ..PostSettings::default()
        };
        (
            post,
            "WebGL2: ambient occlusion and FXAA on; temporal samples off".into(),
        )
    } else {
        (
            PostSettings::default(),
            "WebGPU: the default post chain (ambient occlusion, SMAA)".into(),
        )
    }
}

/// Finds a WebGPU adapter, or `None` where the browser offers none. No surface is created
/// first: a canvas that once gave out a WebGPU context cannot fall back to WebGL2.
async fn webgpu_adapter() -> Option<(wgpu::Instance, wgpu::Adapter)> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::BROWSER_WEBGPU,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
        })
        .await
        .ok()?;
    Some((instance, adapter))
}

/// A surface on `canvas`. wgpu's WebGL2 path wants a display handle even on the web; the
/// web's is an empty marker.
fn canvas_surface(
    instance: &wgpu::Instance,
    canvas: &HtmlCanvasElement,
) -> Result<wgpu::Surface<'static>, wgpu::CreateSurfaceError> {
    let value: &JsValue = canvas;
    let obj = std::ptr::NonNull::from(value).cast();
    let window = raw_window_handle::WebCanvasWindowHandle::new(obj).into();
    let display = raw_window_handle::WebDisplayHandle::new().into();
    // SAFETY: the handle points at `canvas`, alive for this call; wgpu keeps its own
    // reference to the canvas object, as `SurfaceTarget::Canvas` does.
    unsafe {
        instance.create_surface_unsafe(wgpu::SurfaceTargetUnsafe::RawHandle {
            raw_display_handle: Some(display),
            raw_window_handle: window,
        })
    }
}

/// Creates the client on `canvas`: WebGPU first unless `allow_webgpu` is false, else WebGL2.
#[wasm_bindgen]
pub async fn create_client(
    canvas: HtmlCanvasElement,
    allow_webgpu: bool,
) -> Result<Client, JsValue> {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&JsValue::from_str(&format!("ferromol panic: {info}")));
    }));
    let (w, h) = (canvas.width().max(1), canvas.height().max(1));
    let found = if allow_webgpu {
        webgpu_adapter().await
    } else {
        None
    };
    let (instance, adapter, surface) = match found {
        Some((instance, adapter)) => {
            let surface = canvas_surface(&instance, &canvas).map_err(js_err)?;
            (instance, adapter, surface)
        }
        None => {
            let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
                backends: wgpu::Backends::GL,
                ..wgpu::InstanceDescriptor::new_without_display_handle()
            });
            let surface = canvas_surface(&instance, &canvas)
                .map_err(|e| js_err(format!("no WebGPU adapter and no WebGL2 context: {e}")))?;
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: Some(&surface),
                })
                .await
                .map_err(|e| js_err(format!("no WebGL2 adapter: {e}")))?;
            (instance, adapter, surface)
        }
    };
    let info = adapter.get_info();
    let ctx = RenderContext::from_adapter(instance, adapter.clone())
        .await
        .map_err(js_err)?;
    // wgpu treats uncaught GPU errors as fatal; in a page they belong in the console.
    ctx.device.on_uncaptured_error(Arc::new(|e| {
        web_sys::console::error_1(&JsValue::from_str(&format!("GPU error: {e}")));
    }));
    let mut renderer = Renderer::new(&ctx).map_err(js_err)?;
    let (post, post_note) = post_for(info.backend);
    renderer.set_post(post);
    let presenter = Presenter::new(surface, &adapter, &ctx.device, w, h).map_err(js_err)?;
    let backend = match info.backend {
        wgpu::Backend::BrowserWebGpu => "webgpu",
        wgpu::Backend::Gl => "webgl2",
        _ => "other",
    };
    Ok(Client {
        renderer,
        presenter,
        state: ClientState::default(),
        backend: backend.into(),
        adapter: info.name,
        post_note,
        dirty: true,
        camera_moved: false,
        drag: None,
        frames: 0,
        pending_pick: None,
        last_hit: None,
        pick_done: false,
        click_mode: SelectMode::Replace,
        select_out: None,
    })
}

#[wasm_bindgen]
impl Client {
    /// "webgpu" or "webgl2".
    pub fn backend(&self) -> String {
        self.backend.clone()
    }

    /// The adapter's name as the browser reports it.
    pub fn adapter(&self) -> String {
        self.adapter.clone()
    }

    /// Which post effects run on this backend.
    pub fn post_effects(&self) -> String {
        self.post_note.clone()
    }

    /// Switches ambient occlusion on (the backend's default settings) or off, and redraws.
    pub fn set_ssao(&mut self, on: bool) {
        let mut post = self.renderer.post().clone();
        post.ssao = on.then(ferromol_render::SsaoSettings::default);
        self.renderer.set_post(post);
        self.dirty = true;
    }

    /// Decodes and applies one binary frame from the server; returns what it was ("scene",
    /// "style", "camera", "params", "notice", …) so the page can react.
    pub fn handle(&mut self, bytes: &[u8]) -> Result<String, JsValue> {
        let msg = decode(bytes, DEFAULT_MAX_MESSAGE).map_err(js_err)?;
        let update = self.state.handle(&msg).map_err(js_err)?;
        match &update {
            Update::Objects(reuse) => {
                // Only objects the message changed are uploaded; the rest keep their buffers.
                self.renderer
                    .sync_scene(self.state.scene(), reuse)
                    .map_err(js_err)?;
                self.apply_marks()?;
                self.dirty = true;
            }
            Update::Marks => self.apply_marks()?,
            Update::Style(i) => {
                let o = &self.state.scene().objects[*i];
                self.renderer.update_style(*i, &o.style).map_err(js_err)?;
                self.dirty = true;
            }
            Update::Camera => {
                // The user's own drag wins over echoes of it.
                if self.drag.is_none() {
                    self.renderer.set_camera(&self.state.scene().camera);
                    self.dirty = true;
                }
            }
            Update::Environment => {
                let keep: Vec<Option<usize>> =
                    (0..self.state.scene().objects.len()).map(Some).collect();
                self.renderer
                    .sync_scene(self.state.scene(), &keep)
                    .map_err(js_err)?;
                self.apply_marks()?;
                self.dirty = true;
            }
            Update::Params | Update::Notice | Update::Nothing | Update::Picked => {}
        }
        Ok(match update {
            Update::Objects(_) => "scene",
            Update::Style(_) => "style",
            Update::Camera => "camera",
            Update::Environment => "environment",
            Update::Params => "params",
            Update::Notice => "notice",
            Update::Picked => "picked",
            Update::Marks => "marks",
            Update::Nothing => "hello",
        }
        .into())
    }

    /// Starts a GPU pick at device pixel `(x, y)` of the canvas; [`Client::poll_pick`]
    /// delivers it. Replaces a pick still in flight. Once it lands, the click changes the
    /// shared selection: a plain click selects the picked residue, `extend` (shift) adds
    /// it, `toggle` (ctrl) flips it, a click on the background clears the selection
    /// ([`Client::take_select_message`]).
    pub fn pick(&mut self, x: f32, y: f32, extend: bool, toggle: bool) -> Result<(), JsValue> {
        if x < 0.0 || y < 0.0 {
            return Ok(());
        }
        self.click_mode = match (extend, toggle) {
            (_, true) => SelectMode::Toggle,
            (true, false) => SelectMode::Extend,
            _ => SelectMode::Replace,
        };
        let (w, h) = self.presenter.size();
        self.pending_pick = self
            .renderer
            .pick_async(x as u32, y as u32, w, h)
            .map_err(js_err)?;
        if self.pending_pick.is_none() {
            self.last_hit = None;
            self.pick_done = true;
            self.select_out = Some(self.select_message());
        }
        Ok(())
    }

    /// The Select message of the last finished click, once (`None` until a click lands).
    pub fn take_select_message(&mut self) -> Option<Vec<u8>> {
        self.select_out.take()
    }

    /// How many groups the session's selection covers (all objects together).
    pub fn selected_count(&self) -> u32 {
        self.state.selected.iter().map(|r| r.end - r.start).sum()
    }

    /// Once the pick started by [`Client::pick`] has come back from the GPU: the encoded Pick
    /// message for the page to send (empty after a miss, which the server need not know);
    /// `None` while it is in flight or when none is.
    pub fn poll_pick(&mut self) -> Result<Option<Vec<u8>>, JsValue> {
        let Some(p) = &self.pending_pick else {
            return Ok(None);
        };
        let Some(hit) = p.poll(&self.renderer.context().device) else {
            return Ok(None);
        };
        self.pending_pick = None;
        self.pick_done = true;
        let hit = hit.map_err(js_err)?;
        self.last_hit = hit.and_then(|h| {
            let id = *self.state.copy.ids.get(h.object as usize)?;
            Some((id, h.instance, h.group))
        });
        self.select_out = Some(self.select_message());
        Ok(Some(match self.last_hit {
            Some((object, instance, group)) => encode(
                &Message::Pick {
                    object,
                    instance,
                    group,
                },
                EncodeOptions::default(),
            ),
            None => Vec::new(),
        }))
    }

    /// The last pick as `object id, instance, group` (empty after a miss or before any).
    pub fn last_pick(&self) -> Vec<u32> {
        self.last_hit
            .map(|(o, i, g)| vec![o, i, g])
            .unwrap_or_default()
    }

    /// The server's answer to the last pick, as an object (`object`, `group`, and where the
    /// server knows them `atom`, `atom_name`, `element`, `residue`, `residue_name`, `seq_id`,
    /// `chain`, `chain_name`, `position`, `label`); `null` before any answer.
    pub fn picked_info(&self) -> Result<JsValue, JsValue> {
        let Some((object, group, info)) = &self.state.picked else {
            return Ok(JsValue::NULL);
        };
        let o = js_sys::Object::new();
        let set = |k: &str, v: JsValue| js_sys::Reflect::set(&o, &JsValue::from_str(k), &v);
        set("object", (*object).into())?;
        set("group", (*group).into())?;
        if let Some(i) = info {
            set("atom", i.atom.into())?;
            set("atom_name", i.atom_name.as_str().into())?;
            set("element", i.element.as_str().into())?;
            set("residue", i.residue.into())?;
            set("residue_name", i.residue_name.as_str().into())?;
            set("seq_id", i.seq_id.into())?;
            set("chain", i.chain.into())?;
            set("chain_name", i.chain_name.as_str().into())?;
            let p = js_sys::Array::new();
            i.position.iter().for_each(|&c| {
                p.push(&JsValue::from_f64(c as f64));
            });
            set("position", p.into())?;
            set("label", i.label().into())?;
        }
        Ok(o.into())
    }

    /// The last Params JSON the server sent (empty before it did).
    pub fn params(&self) -> String {
        self.state.params.clone().unwrap_or_default()
    }

    /// The last reply or error text from the server.
    pub fn notice(&self) -> String {
        match &self.state.notice {
            Some((true, t)) => t.clone(),
            Some((false, t)) => format!("error: {t}"),
            None => String::new(),
        }
    }

    /// Trajectory frame of the scene shown.
    pub fn frame(&self) -> u32 {
        self.state.frame
    }

    /// Number of objects in the scene.
    pub fn object_count(&self) -> u32 {
        self.state.scene().objects.len() as u32
    }

    /// Number of spheres (atoms of a spacefill) in the scene.
    pub fn sphere_count(&self) -> u32 {
        self.state
            .scene()
            .objects
            .iter()
            .map(|o| match &o.primitive {
                Primitive::Spheres { centers, .. } => centers.len() as u32,
                _ => 0,
            })
            .sum()
    }

    /// Frames presented so far.
    pub fn frames_drawn(&self) -> u32 {
        self.frames
    }

    /// Whether something changed since the last frame.
    pub fn needs_redraw(&self) -> bool {
        self.dirty
    }

    /// Marks the view as needing a redraw (e.g. before a screenshot).
    pub fn invalidate(&mut self) {
        self.dirty = true;
    }

    /// Resizes the drawing surface (device pixels).
    pub fn resize(&mut self, width: u32, height: u32) {
        self.presenter
            .resize(&self.renderer.context().device, width, height);
        self.dirty = true;
    }

    /// Draws and presents a frame if anything changed (or `force`); returns whether it drew.
    pub fn render(&mut self, force: bool) -> Result<bool, JsValue> {
        if !(self.dirty || force) || self.state.scene().objects.is_empty() && self.frames > 0 {
            return Ok(false);
        }
        self.presenter.present(&mut self.renderer).map_err(js_err)?;
        self.dirty = false;
        self.frames += 1;
        Ok(true)
    }

    /// A pointer went down at `(x, y)` (CSS pixels); button 0 rotates, others pan.
    pub fn pointer_down(&mut self, x: f32, y: f32, button: i32, shift: bool) {
        let mode = if button == 0 && !shift {
            Drag::Rotate
        } else {
            Drag::Pan
        };
        self.drag = Some((mode, x, y));
    }

    /// The pointer moved to `(x, y)`.
    pub fn pointer_move(&mut self, x: f32, y: f32) {
        let Some((mode, x0, y0)) = self.drag else {
            return;
        };
        let orbit = self.orbit();
        let mut cam = self.renderer.camera().clone();
        match mode {
            Drag::Rotate => orbit.rotate(&mut cam, x - x0, y - y0),
            Drag::Pan => orbit.pan(&mut cam, x - x0, y - y0),
        }
        self.set_user_camera(cam);
        self.drag = Some((mode, x, y));
    }

    /// The pointer was released.
    pub fn pointer_up(&mut self) {
        self.drag = None;
    }

    /// The wheel turned by `delta_y` pixels (positive: away).
    pub fn wheel(&mut self, delta_y: f32) {
        let mut cam = self.renderer.camera().clone();
        self.orbit().zoom(&mut cam, delta_y);
        self.set_user_camera(cam);
    }

    /// The encoded Camera message after the user moved it (once per move), for the page to
    /// send so other clients and the server follow; `None` when it did not move.
    pub fn take_camera_message(&mut self) -> Option<Vec<u8>> {
        if !std::mem::take(&mut self.camera_moved) {
            return None;
        }
        Some(encode(
            &Message::Camera(self.renderer.camera().clone()),
            EncodeOptions::default(),
        ))
    }

    /// The encoded SetParam message for `path` (`::module::param`) and its string value.
    pub fn set_param_message(&self, path: String, value: String) -> Vec<u8> {
        encode(&Message::SetParam { path, value }, EncodeOptions::default())
    }

    /// The encoded Pick message for an element the page identified.
    pub fn pick_message(&self, object: u32, instance: u32, group: u32) -> Vec<u8> {
        encode(
            &Message::Pick {
                object,
                instance,
                group,
            },
            EncodeOptions::default(),
        )
    }
}

impl Client {
    /// The Select message for the last pick and click mode (a miss clears).
    fn select_message(&self) -> Vec<u8> {
        let ((object, instance, group), mode) = match self.last_hit {
            Some(hit) => (hit, self.click_mode),
            None => ((0, 0, 0), SelectMode::Clear),
        };
        encode(
            &Message::Select {
                object,
                instance,
                group,
                mode,
            },
            EncodeOptions::default(),
        )
    }

    /// Writes the session's selection into every object's mark buffer.
    fn apply_marks(&mut self) -> Result<(), JsValue> {
        if self.state.selected.is_empty() {
            self.renderer.clear_marks();
        } else {
            for (i, count) in self.renderer.group_counts().into_iter().enumerate() {
                let marks = self.state.object_marks(count, ferromol_render::MARK_SELECT);
                self.renderer.set_marks(i, &marks).map_err(js_err)?;
            }
        }
        self.dirty = true;
        Ok(())
    }

    fn orbit(&self) -> Orbit {
        Orbit {
            viewport_height: self.presenter.size().1 as f32,
        }
    }

    fn set_user_camera(&mut self, cam: ferromol_data::scene::Camera) {
        self.state.copy.scene.camera = cam.clone();
        self.renderer.set_camera(&cam);
        self.camera_moved = true;
        self.dirty = true;
    }
}
