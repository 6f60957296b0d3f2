//! The viewer's state, apart from any window system: graph and render threads, camera,
//! selection, undo stack, log. The winit shell and the egui_kittest tests drive the same
//! [`ViewerApp::ui`].

use crate::camera::CameraController;
use crate::console::ConsoleServer;
use crate::engine::graph_thread::{GraphRequest, GraphThread, Opener};
use crate::engine::render_thread::{Frame, PickPurpose, RenderThread, ScreenshotJob};
use crate::engine::Waker;
use crate::log::{FrameStats, Log};
use crate::recent::RecentFiles;
use crate::selection::{self, AtomInfo, Selection};
use crate::snapshot::{GraphSnapshot, PickSource};
use crate::ui::UiState;
use crate::undo::{ParamEdit, UndoStack};
use ferromol_core::{Command, CommandOutput, GraphError, ParamValue};
use ferromol_data::scene::Camera;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::sync::Arc;

/// How the viewer starts.
#[derive(Clone)]
pub struct ViewerOptions {
    /// A file or project to open first.
    pub open: Option<PathBuf>,
    /// Turns opened files into graphs (the CLI passes its default preset and Lua runner).
    pub opener: Opener,
    /// Where F2 writes screenshots.
    pub screenshot_dir: PathBuf,
    /// The recent-files list (`None`: kept in memory only).
    pub recent_file: Option<PathBuf>,
    /// Lift the Lua sandbox for console code (`--allow-unsafe-lua`).
    pub allow_unsafe_lua: bool,
    /// Serve the remote console (`ferromol console`) here.
    pub console: Option<ferromol_web::ServeConfig>,
}

impl ViewerOptions {
    /// Opens nothing, screenshots into the working directory, recent files in memory, the Lua
    /// sandbox on, no console.
    pub fn new(opener: Opener) -> ViewerOptions {
        ViewerOptions {
            open: None,
            opener,
            screenshot_dir: PathBuf::from("."),
            recent_file: None,
            allow_unsafe_lua: false,
            console: None,
        }
    }
}

/// A command sent to the graph whose outcome is still to come.
struct Pending {
    what: String,
    reply: mpsc::Receiver<Result<CommandOutput, GraphError>>,
}

/// Trajectory playback.
#[derive(Debug, Clone)]
pub struct Playback {
    /// Advancing frames.
    pub playing: bool,
    /// Frames per second asked for.
    pub fps: f32,
    /// Start again after the last frame.
    pub looping: bool,
    /// When the last frame was asked for (UI time, s).
    pub last_step: f64,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            playing: false,
            fps: 10.0,
            looping: true,
            last_step: 0.0,
        }
    }
}

/// The whole interactive viewer, driven once per UI frame by [`ViewerApp::ui`].
pub struct ViewerApp {
    // First, so it drops first: it holds a sender the graph thread waits on.
    console: Option<ConsoleServer>,
    pub(crate) graph: GraphThread,
    pub(crate) render: RenderThread,
    /// The interactive camera.
    pub camera: CameraController,
    /// The newest graph snapshot (with the UI's own edits applied ahead of the graph thread).
    pub snapshot: Arc<GraphSnapshot>,
    /// Selected atoms.
    pub selection: Selection,
    /// Parameter history.
    pub undo: UndoStack,
    /// Messages shown in the log panel.
    pub log: Log,
    /// Frame times.
    pub stats: FrameStats,
    /// Trajectory playback state.
    pub playback: Playback,
    /// Recently opened files.
    pub recent: RecentFiles,
    pub(crate) ui_state: UiState,
    pub(crate) frame: Option<Frame>,
    pub(crate) texture: crate::ui::viewport::ViewTexture,
    /// The UI's egui-wgpu device, shared with the render thread.
    pub(crate) gpu: Option<egui_wgpu::RenderState>,
    pub(crate) hover: Option<AtomInfo>,
    pub(crate) pick_source: Option<PickSource>,
    pub(crate) frame_count: u32,
    pub(crate) busy: Option<String>,
    pub(crate) problem: Option<String>,
    pub(crate) source: Option<PathBuf>,
    pending: Vec<Pending>,
    opened_seen: u64,
    /// The graph thread's selection generation last adopted.
    selection_seen: u64,
    screenshot_dir: PathBuf,
    screenshots_taken: u32,
    screenshot_wait: Option<(PathBuf, (u32, u32), mpsc::Receiver<String>)>,
    pub(crate) view_size: (u32, u32),
    pub(crate) view_rect: egui::Rect,
    pub(crate) now: f64,
    pub(crate) project_path: Option<PathBuf>,
}

impl ViewerApp {
    /// Starts the graph and render threads; `waker` is called from them when something new
    /// is there to show (the shell asks for a repaint).
    pub fn new(options: ViewerOptions, waker: Waker) -> ViewerApp {
        Self::with_gpu(options, waker, None)
    }

    /// Like [`ViewerApp::new`], drawing the 3D view on `gpu` — the egui-wgpu device the UI
    /// is painted with — into a texture egui samples, so no frame goes through the CPU.
    pub fn with_gpu(
        options: ViewerOptions,
        waker: Waker,
        gpu: Option<egui_wgpu::RenderState>,
    ) -> ViewerApp {
        let shared = gpu.as_ref().map(|g| {
            ferromol_render::RenderContext::from_device(
                g.adapter.clone(),
                g.device.clone(),
                g.queue.clone(),
            )
        });
        let render = RenderThread::start(Arc::clone(&waker), shared);
        let graph = GraphThread::start(
            options.opener,
            render.scene_sink(),
            waker,
            options.allow_unsafe_lua,
        );
        let mut log = Log::default();
        let console = options.console.and_then(|cfg| {
            let bind = cfg.bind;
            let sender = graph.sender()?;
            match ConsoleServer::start(cfg, sender, graph.queue().clone()) {
                Ok(c) => {
                    tracing::info!(url = %c.url(), "remote console");
                    log.push(0.0, false, format!("remote console on {}", c.url()));
                    Some(c)
                }
                Err(e) => {
                    tracing::error!("remote console on {bind}: {e}");
                    log.push(0.0, true, format!("no remote console on {bind}: {e}"));
                    None
                }
            }
        });

        let mut app = ViewerApp {
            console,
            graph,
            render,
            camera: CameraController::default(),
            snapshot: Arc::new(GraphSnapshot::default()),
            selection: Selection::default(),
            undo: UndoStack::default(),
            log,
            stats: FrameStats::default(),
            playback: Playback::default(),
            recent: RecentFiles::load(options.recent_file),
            ui_state: UiState::default(),
            frame: None,
            texture: Default::default(),
            gpu,
            hover: None,
            pick_source: None,
            frame_count: 1,
            busy: None,
            problem: None,
            source: None,
            pending: Vec::new(),
            opened_seen: 0,
            selection_seen: 0,
            screenshot_dir: options.screenshot_dir,
            screenshots_taken: 0,
            screenshot_wait: None,
            view_size: (1, 1),
            view_rect: egui::Rect::NOTHING,
            now: 0.0,
            project_path: None,
        };
        if let Some(p) = options.open {
            app.open(&p);
        }
        app
    }

    /// Opens a structure, a Lua project or a ferromol PNG (on the graph thread).
    pub fn open(&mut self, path: &Path) {
        self.recent.add(path);
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("lua"))
        {
            self.project_path = Some(path.to_path_buf());
        }
        self.selection = Selection::default();
        self.render.set_marks(Default::default());
        self.graph.send(GraphRequest::Open(path.to_path_buf()));
    }

    /// Sends a graph command through the queue (the same path Lua's `mm*` calls take).
    pub fn command(&mut self, command: Command) {
        let what = format!("{command:?}");
        let reply = self.graph.queue().push_with_reply(command);
        self.pending.push(Pending { what, reply });
        self.graph.send(GraphRequest::Apply);
    }

    /// Sets a parameter from the panel: records it for undo (folding drags into one step),
    /// shows it at once and sends it to the graph.
    pub fn set_param(&mut self, path: &str, value: ParamValue, merge: bool) {
        let Some(before) = self.snapshot.param(path).map(|p| p.value.clone()) else {
            return;
        };
        if before == value && !matches!(value, ParamValue::Button(_)) {
            return;
        }
        if !matches!(value, ParamValue::Button(_)) {
            self.undo.record(
                ParamEdit {
                    path: path.to_string(),
                    before,
                    after: value.clone(),
                },
                merge,
            );
        }
        self.set_param_untracked(path, value);
    }

    /// Sets a parameter without an undo step (playback, undo itself): shown at once, sent to
    /// the graph.
    pub fn set_param_untracked(&mut self, path: &str, value: ParamValue) {
        let snap = Arc::make_mut(&mut self.snapshot);
        if let Some(p) = snap
            .modules
            .iter_mut()
            .flat_map(|m| m.params.iter_mut())
            .find(|p| p.path.eq_ignore_ascii_case(path))
        {
            p.is_default = p.spec.default == value;
            p.value = value.clone();
        }
        self.command(Command::SetParam {
            path: path.to_string(),
            value: value.to_string_form(),
        });
    }

    /// Undoes the newest parameter change.
    pub fn undo(&mut self) {
        if let Some(e) = self.undo.undo() {
            self.set_param_untracked(&e.path, e.before);
        }
    }

    /// Applies the newest undone parameter change again.
    pub fn redo(&mut self) {
        if let Some(e) = self.undo.redo() {
            self.set_param_untracked(&e.path, e.after);
        }
    }

    /// Writes the graph and the live camera as a Lua project.
    pub fn save_project(&mut self, path: &Path) {
        self.project_path = Some(path.to_path_buf());
        let extra = self.camera_lua();
        self.graph.send(GraphRequest::Save {
            path: path.to_path_buf(),
            extra,
        });
    }

    /// Lua lines that put the view's camera where the user left it.
    fn camera_lua(&self) -> String {
        let Some(view) = self.snapshot.first_view() else {
            return String::new();
        };
        if !self.camera.has_camera() {
            return String::new();
        }
        let c = self.camera.camera();
        let v = |a: [f32; 3]| format!("{};{};{}", a[0], a[1], a[2]);
        let set = |p: &str, val: String| {
            format!(
                "mmSetParamValue({}, {})\n",
                ferromol_core::project::lua_string(&format!("::{view}::camera::{p}")),
                ferromol_core::project::lua_string(&val)
            )
        };
        format!(
            "\n-- the camera as the viewer showed it\n{}{}{}{}",
            set("auto_fit", "false".into()),
            set("position", v(c.position)),
            set("target", v(c.target)),
            set("up", v(c.up))
        )
    }

    /// Takes a screenshot of the 3D view at its on-screen size, embedding the project (F2).
    pub fn screenshot(&mut self) -> PathBuf {
        self.screenshots_taken += 1;
        let path = self.screenshot_dir.join(format!(
            "ferromol-screenshot-{}.png",
            self.screenshots_taken
        ));
        let (tx, rx) = mpsc::channel();
        self.graph.send(GraphRequest::ProjectText {
            extra: self.camera_lua(),
            reply: tx,
        });
        self.screenshot_wait = Some((path.clone(), self.view_size, rx));
        path
    }

    /// Whether background work is under way (loading, a scene, a frame, a screenshot).
    pub fn working(&self) -> bool {
        self.busy.is_some()
            || self.render.busy()
            || self.screenshot_wait.is_some()
            || !self.pending.is_empty()
    }

    /// Takes what the threads published: snapshot, scene camera, frames, picks, messages.
    pub(crate) fn sync(&mut self) {
        let now = self.now;
        let mut messages = Vec::new();
        let mut new_home = None;
        let mut adopted = None;
        self.graph.with_state(|s| {
            if s.selection_generation != self.selection_seen {
                self.selection_seen = s.selection_generation;
                adopted = s.selection.as_ref().map(|(_, atoms)| Arc::clone(atoms));
            }
            if s.snapshot.generation != self.snapshot.generation {
                self.snapshot = Arc::clone(&s.snapshot);
            }
            if s.opened != self.opened_seen {
                if let Some(c) = &s.scene_camera {
                    self.opened_seen = s.opened;
                    new_home = Some((c.clone(), s.scene_bounds));
                }
            } else if let Some(c) = &s.scene_camera {
                self.camera.set_lens(c);
                self.camera.set_bounds(s.scene_bounds);
            }
            self.pick_source.clone_from(&s.pick_source);
            self.frame_count = s.frame_count;
            self.busy.clone_from(&s.busy);
            self.problem.clone_from(&s.problem);
            self.source.clone_from(&s.source);
            messages.append(&mut s.messages);
        });
        if let Some(atoms) = adopted {
            if self.selection.atoms != *atoms {
                self.selection.atoms = (*atoms).clone();
                self.update_overlay();
            }
        }
        if let Some((c, b)) = new_home {
            self.camera.set_home(c, b);
            self.undo = UndoStack::default();
        }
        for (err, text) in messages {
            self.log.push(now, err, text);
        }
        self.pending.retain(|p| match p.reply.try_recv() {
            Ok(Ok(_)) => false,
            Ok(Err(e)) => {
                self.log.push(now, true, format!("{e}"));
                false
            }
            Err(mpsc::TryRecvError::Empty) => true,
            Err(mpsc::TryRecvError::Disconnected) => {
                self.log.push(now, true, format!("lost: {}", p.what));
                false
            }
        });
        if let Some((path, size, rx)) = &self.screenshot_wait {
            match rx.try_recv() {
                Ok(project) => {
                    self.render.screenshot(ScreenshotJob {
                        path: path.clone(),
                        size: *size,
                        project,
                    });
                    self.screenshot_wait = None;
                }
                Err(mpsc::TryRecvError::Empty) => {}
                Err(mpsc::TryRecvError::Disconnected) => self.screenshot_wait = None,
            }
        }
        let (frame, picks, messages) = self.render.take_output();
        for (err, text) in messages {
            self.log.push(now, err, text);
        }
        if let Some(f) = frame {
            self.stats.render_ms = f.render_ms;
            self.stats.gpu_ms = f.gpu_ms;
            self.frame = Some(f);
        }
        for p in picks {
            self.on_pick(p);
        }
        if self.camera.has_camera() {
            self.render.set_camera(&self.camera.camera());
        }
    }

    fn on_pick(&mut self, p: crate::engine::render_thread::Picked) {
        let atom = match (&self.pick_source, p.world) {
            (Some(src), Some(w)) => selection::nearest_atom(&src.structure, w)
                .and_then(|i| selection::atom_info(&src.structure, i)),
            _ => None,
        };
        match p.purpose {
            PickPurpose::Hover => {
                if self.hover != atom {
                    self.hover = atom;
                    self.update_overlay();
                }
            }
            PickPurpose::Select { extend } => {
                match &atom {
                    Some(a) => {
                        if let Some(src) = self.pick_source.clone() {
                            self.selection
                                .select_residue(&src.structure, a.residue, extend);
                            self.log
                                .push(self.now, false, format!("selected {}", a.label()));
                        }
                    }
                    None if !extend => self.selection = Selection::default(),
                    None => {}
                }
                self.publish_selection();
                self.update_overlay();
            }
            PickPurpose::Focus => {
                if let (Some(a), Some(src)) = (&atom, &self.pick_source) {
                    let range = src.structure.residues.atoms[a.residue as usize].clone();
                    let sel = Selection {
                        atoms: range.collect(),
                    };
                    if let Some((c, r)) = sel.bounds(&src.structure) {
                        self.camera.focus(c, r, self.now);
                    }
                }
            }
        }
    }

    /// Writes the selection into the view's `marking::selection` parameter (graph state: Lua,
    /// the console and saved projects see it).
    pub(crate) fn publish_selection(&mut self) {
        let Some(view) = self
            .snapshot
            .modules
            .iter()
            .find(|m| m.info.is_view)
            .map(|m| m.name.clone())
        else {
            return;
        };
        let text = ferromol_data::select::index_expression(self.selection.atoms.iter().copied());
        let path = format!("::{view}::marking::selection");
        if self
            .snapshot
            .param(&path)
            .is_some_and(|p| p.value != ParamValue::Text(text.clone()))
        {
            self.set_param_untracked(&path, ParamValue::Text(text));
        }
    }

    /// Redraws the selection highlight.
    pub(crate) fn update_overlay(&mut self) {
        let marks = self
            .pick_source
            .as_ref()
            .map(|s| self.selection.marks(&s.structure, self.hover.as_ref()))
            .unwrap_or_default();
        self.render.set_marks(marks);
    }

    /// Asks the render thread what is under a pixel of the 3D view.
    pub(crate) fn pick(&self, pixel: (u32, u32), purpose: PickPurpose) {
        self.render.pick(pixel, purpose);
    }

    /// The camera to draw with now.
    pub fn current_camera(&self) -> Camera {
        self.camera.camera()
    }

    /// The adapter drawing the 3D view, once known, or why there is none.
    pub fn render_status(&self) -> (Option<String>, Option<String>) {
        self.render.status()
    }

    /// A parameter's value as the graph itself holds it, after every command sent so far
    /// (waits for the graph thread: for tests and tools, not for the UI).
    pub fn graph_param(&self, path: &str) -> Result<String, String> {
        let (tx, rx) = mpsc::channel();
        self.graph.send(GraphRequest::GetParam {
            path: path.to_string(),
            reply: tx,
        });
        rx.recv()
            .map_err(|_| "the graph thread has stopped".to_string())?
    }

    /// Where the 3D view was drawn in the last frame (UI points).
    pub fn view_rect(&self) -> egui::Rect {
        self.view_rect
    }

    /// The structure picks and the sequence panel refer to, at the shown frame.
    pub fn pick_structure(&self) -> Option<Arc<ferromol_data::Structure>> {
        self.pick_source.as_ref().map(|p| Arc::clone(&p.structure))
    }

    /// Frames of the view's data (1 for a static structure).
    pub fn frame_count(&self) -> u32 {
        self.frame_count
    }

    /// What the cursor is over in the 3D view.
    pub fn hovered(&self) -> Option<&AtomInfo> {
        self.hover.as_ref()
    }

    /// The newest drawn frame of the 3D view.
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// Where the remote console listens, if it does.
    pub fn console_addr(&self) -> Option<std::net::SocketAddr> {
        self.console.as_ref().map(ConsoleServer::addr)
    }

    /// The file the graph came from.
    pub fn source(&self) -> Option<&Path> {
        self.source.as_deref()
    }
}
