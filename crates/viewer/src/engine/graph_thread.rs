//! The graph thread: owns the module graph, applies queued commands between pulls, pulls the
//! view's scene and the pick structure, and publishes snapshots — loading and surface
//! computation happen here, never on the UI thread.

use super::render_thread::SceneSink;
use crate::snapshot::{GraphSnapshot, PickSource};
use ferromol_core::{CommandQueue, FrameRequest, GetData, GetExtent, Graph};
use ferromol_modules::{StructureCall, ViewCall};
use ferromol_render::transparency::TransparencySettings;
use ferromol_render::PostSettings;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

/// Makes a graph from a file the user opened: a structure with the default preset, a Lua
/// project, or a PNG with an embedded project. Runs on the graph thread.
pub type Opener = Arc<dyn Fn(&Path) -> Result<Graph, String> + Send + Sync>;

/// What the UI asks of the graph thread.
#[derive(Debug)]
pub enum GraphRequest {
    /// Replace the graph by what the opener makes of this file.
    Open(PathBuf),
    /// Commands are waiting in the queue.
    Apply,
    /// Write the graph as a Lua project, with `extra` lines appended (the live camera).
    Save {
        /// Output file.
        path: PathBuf,
        /// Lua appended after the graph.
        extra: String,
    },
    /// Read a parameter from the graph itself (tests, tools).
    GetParam {
        /// Full parameter path.
        path: String,
        /// Where the value (or the error) goes.
        reply: mpsc::Sender<Result<String, String>>,
    },
    /// Render a screenshot: the project text is needed first (answered in `Shared::project`).
    ProjectText {
        /// Lua appended after the graph.
        extra: String,
        /// Where the text goes.
        reply: mpsc::Sender<String>,
    },
    /// Run Lua (the remote console) on the graph, between pulls, in the viewer's sandbox.
    Lua {
        /// Source.
        code: String,
        /// Where what it returned (or its error) goes.
        reply: mpsc::Sender<Result<String, String>>,
    },
}

/// What the graph thread publishes for the UI.
#[derive(Default)]
pub struct GraphState {
    /// The newest snapshot.
    pub snapshot: Arc<GraphSnapshot>,
    /// The camera of the newest scene (the view's own: auto-fit or its parameters).
    pub scene_camera: Option<ferromol_data::scene::Camera>,
    /// Bounds of the newest scene.
    pub scene_bounds: Option<ferromol_data::scene::Aabb>,
    /// Incremented when a file was opened (the camera resets to the scene's).
    pub opened: u64,
    /// The file the graph came from.
    pub source: Option<PathBuf>,
    /// The structure picks refer to.
    pub pick_source: Option<PickSource>,
    /// Frames of the view's data.
    pub frame_count: u32,
    /// What the thread is doing now (shown as progress).
    pub busy: Option<String>,
    /// Why the view cannot be shown, if so.
    pub problem: Option<String>,
    /// Messages for the log (error flag, text).
    pub messages: Vec<(bool, String)>,
    /// The view's `marking::selection` evaluated on the pick structure: text and atoms.
    pub selection: Option<(String, Arc<BTreeSet<u32>>)>,
    /// Incremented whenever `selection` is re-evaluated.
    pub selection_generation: u64,
}

/// The UI's handle on the graph thread.
pub struct GraphThread {
    tx: Option<mpsc::Sender<GraphRequest>>,
    state: Arc<Mutex<GraphState>>,
    queue: CommandQueue,
    handle: Option<JoinHandle<()>>,
}

impl GraphThread {
    /// Starts the thread with no graph; console Lua runs sandboxed unless `allow_unsafe_lua`.
    pub fn start(
        opener: Opener,
        sink: SceneSink,
        waker: super::Waker,
        allow_unsafe_lua: bool,
    ) -> GraphThread {
        let (tx, rx) = mpsc::channel();
        let state = Arc::new(Mutex::new(GraphState::default()));
        let queue = CommandQueue::new();
        let (shared, q) = (Arc::clone(&state), queue.clone());
        // Built on the thread: the Lua host it makes later must stay there.
        let handle = std::thread::Builder::new()
            .name("ferromol-graph".into())
            .spawn(move || {
                Worker {
                    opener,
                    sink,
                    waker,
                    state: shared,
                    queue: q,
                    graph: None,
                    generation: 0,
                    scene_hash: None,
                    post: None,
                    transparency: None,
                    selection_source: None,
                    notified: 0,
                    lua: None,
                    allow_unsafe_lua,
                }
                .run(rx)
            })
            .expect("spawning the graph thread");
        GraphThread {
            tx: Some(tx),
            state,
            queue,
            handle: Some(handle),
        }
    }

    /// Sends a request (ignored once the thread has gone).
    pub fn send(&self, request: GraphRequest) {
        if let Some(tx) = &self.tx {
            let _ = tx.send(request);
        }
    }

    /// The queue graph commands go through (the same `Command`s Lua issues).
    pub fn queue(&self) -> &CommandQueue {
        &self.queue
    }

    /// Another sender of requests (the console endpoint's); the thread stops only once every
    /// sender is gone.
    pub fn sender(&self) -> Option<mpsc::Sender<GraphRequest>> {
        self.tx.clone()
    }

    /// Runs `f` on the published state.
    pub fn with_state<R>(&self, f: impl FnOnce(&mut GraphState) -> R) -> R {
        f(&mut self.state.lock().unwrap_or_else(|p| p.into_inner()))
    }
}

impl Drop for GraphThread {
    fn drop(&mut self) {
        self.tx = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

struct Worker {
    opener: Opener,
    sink: SceneSink,
    waker: super::Waker,
    state: Arc<Mutex<GraphState>>,
    queue: CommandQueue,
    graph: Option<Graph>,
    generation: u64,
    scene_hash: Option<u64>,
    post: Option<PostSettings>,
    transparency: Option<TransparencySettings>,
    /// Text, frame and structure the published selection was evaluated for.
    selection_source: Option<(String, u32, usize)>,
    notified: u64,
    /// The console's Lua host, made on first use; the graph lives in it only while code runs.
    lua: Option<ScriptHost>,
    allow_unsafe_lua: bool,
}

/// The transparency compositing a view's parameters ask for (as `ferromol render` reads
/// them); a bad value logs and falls back to the defaults.
pub fn transparency_settings(graph: &Graph, view: &str) -> TransparencySettings {
    let param = |p: &str| {
        graph
            .param(&format!("::{view}::{p}"))
            .map_err(|e| e.to_string())
    };
    ferromol_render::view_params::transparency_settings(param).unwrap_or_else(|e| {
        tracing::warn!(error = %e, "view transparency parameters");
        TransparencySettings::default()
    })
}

/// The post-processing chain a view's parameters ask for (as `ferromol render` reads them);
/// a bad value logs and falls back to the defaults.
pub fn post_settings(graph: &Graph, view: &str) -> PostSettings {
    let param = |p: &str| {
        graph
            .param(&format!("::{view}::{p}"))
            .map_err(|e| e.to_string())
    };
    let samples = param("quality::samples")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1u32);
    ferromol_render::view_params::post_settings(&param, samples.max(1)).unwrap_or_else(|e| {
        tracing::warn!(error = %e, "view post-processing parameters");
        PostSettings::default()
    })
}

/// How a view's `marking::*` parameters draw hovered and selected groups; a bad value logs
/// and falls back to Mol*'s look.
pub fn marking_settings(graph: &Graph, view: &str) -> ferromol_render::MarkingSettings {
    let param = |p: &str| {
        graph
            .param(&format!("::{view}::{p}"))
            .map_err(|e| e.to_string())
    };
    ferromol_render::view_params::marking_settings(&param).unwrap_or_else(|e| {
        tracing::warn!(error = %e, "view marking parameters");
        Default::default()
    })
}

impl Worker {
    fn edit(&self, f: impl FnOnce(&mut GraphState)) {
        f(&mut self.state.lock().unwrap_or_else(|p| p.into_inner()));
        (self.waker)();
    }

    /// A message for the log panel (which also traces it).
    fn log(&self, error: bool, text: String) {
        self.edit(|s| s.messages.push((error, text)));
    }

    fn run(mut self, rx: mpsc::Receiver<GraphRequest>) {
        loop {
            let mut changed = false;
            match rx.recv_timeout(Duration::from_millis(100)) {
                Ok(GraphRequest::Open(path)) => changed |= self.open(&path),
                Ok(GraphRequest::Apply) => {}
                Ok(GraphRequest::Save { path, extra }) => self.save(&path, &extra),
                Ok(GraphRequest::ProjectText { extra, reply }) => {
                    let text = self.graph.as_ref().map(|g| g.to_lua()).unwrap_or_default();
                    let _ = reply.send(text + &extra);
                }
                Ok(GraphRequest::Lua { code, reply }) => {
                    let _ = reply.send(self.run_lua(&code));
                    changed = true;
                }
                Ok(GraphRequest::GetParam { path, reply }) => {
                    // Commands queued before the question are answered first.
                    if let Some(g) = self.graph.as_mut() {
                        changed |= g.apply_queued(&self.queue) > 0;
                    }
                    let v = match &self.graph {
                        Some(g) => g.param(&path).map_err(|e| e.to_string()),
                        None => Err("no graph".into()),
                    };
                    let _ = reply.send(v);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => return,
            }
            if self.graph.is_none() && !self.queue.is_empty() {
                // Editing before anything was opened builds a graph from scratch.
                self.graph = Some(Graph::new(Arc::new(ferromol_modules::registry())));
                changed = true;
            }
            let Some(graph) = self.graph.as_mut() else {
                continue;
            };
            changed |= graph.apply_queued(&self.queue) > 0;
            let count = graph.notifier().count();
            let notified = count != self.notified;
            self.notified = count;
            if changed || notified {
                self.refresh(changed);
            }
        }
    }

    fn open(&mut self, path: &Path) -> bool {
        let name = path.display().to_string();
        self.edit(|s| s.busy = Some(format!("opening {name}")));
        let made = (self.opener)(path);
        self.edit(|s| s.busy = None);
        match made {
            Ok(g) => {
                self.graph = Some(g);
                self.scene_hash = None;
                self.edit(|s| {
                    s.opened += 1;
                    s.source = Some(path.to_path_buf());
                    s.scene_camera = None;
                });
                self.log(false, format!("opened {name}"));
                true
            }
            Err(e) => {
                self.log(true, format!("cannot open {name}: {e}"));
                false
            }
        }
    }

    /// Runs console code on the graph (one made from scratch when none is open). The host is
    /// kept, so globals a chunk defines stay for the next.
    fn run_lua(&mut self, code: &str) -> Result<String, String> {
        let mut graph = self
            .graph
            .take()
            .unwrap_or_else(|| Graph::new(Arc::new(ferromol_modules::registry())));
        // What the UI queued before the code was sent happens before it.
        graph.apply_queued(&self.queue);
        if self.lua.is_none() {
            let placeholder = Graph::new(Arc::clone(graph.registry()));
            let options = ScriptOptions {
                allow_unsafe: self.allow_unsafe_lua,
            };
            match ScriptHost::new(placeholder, options) {
                Ok(h) => self.lua = Some(h),
                Err(e) => {
                    self.graph = Some(graph);
                    return Err(e.to_string());
                }
            }
        }
        let host = self.lua.as_ref().expect("made above");
        host.with_graph(|g| std::mem::swap(g, &mut graph));
        let result = host.run_code(code, "console").map_err(|e| e.to_string());
        host.with_graph(|g| std::mem::swap(g, &mut graph));
        self.graph = Some(graph);
        let line = code.lines().next().unwrap_or_default();
        match &result {
            Ok(_) => self.log(false, format!("console: {line}")),
            Err(e) => self.log(true, format!("console: {e}")),
        }
        result
    }

    fn save(&self, path: &Path, extra: &str) {
        let Some(g) = &self.graph else {
            self.log(true, "nothing to save: no graph".into());
            return;
        };
        match std::fs::write(path, g.to_lua() + extra) {
            Ok(()) => self.log(false, format!("project saved: {}", path.display())),
            Err(e) => self.log(true, format!("cannot save {}: {e}", path.display())),
        }
    }

    /// Publishes a snapshot (when the graph changed) and pulls the view again.
    fn refresh(&mut self, structure_changed: bool) {
        let Some(graph) = self.graph.as_ref() else {
            return;
        };
        if structure_changed {
            self.generation += 1;
            let snap = Arc::new(GraphSnapshot::of(graph, self.generation));
            self.edit(|s| s.snapshot = snap);
        }
        let view = crate::view_name(graph);
        let Some(view) = view else {
            self.edit(|s| s.problem = Some("the graph has no view: add a View3D".into()));
            return;
        };
        self.edit(|s| s.busy = Some("computing the scene".into()));
        let pulled =
            graph.pull::<GetData<ViewCall>>(&format!("::{view}::view"), FrameRequest::default());
        let frame: u32 = graph
            .param(&format!("::{view}::frame"))
            .ok()
            .and_then(|f| f.parse().ok())
            .unwrap_or(0);
        let frames = graph
            .pull::<GetExtent<ViewCall>>(&format!("::{view}::view"), FrameRequest { frame })
            .map(|e| e.frame_count)
            .unwrap_or(1);
        let pick = pick_source(graph, frame);
        let selection_text = graph
            .param(&format!("::{view}::marking::selection"))
            .unwrap_or_default();
        if let Some((text, atoms, problem)) = evaluate_selection(
            &mut self.selection_source,
            selection_text,
            frame,
            pick.as_ref(),
        ) {
            if let Some(why) = problem {
                self.log(true, why);
            }
            self.edit(|s| {
                s.selection = Some((text, Arc::new(atoms)));
                s.selection_generation += 1;
            });
        }
        let post = post_settings(graph, &view);
        let transparency = transparency_settings(graph, &view);
        if self.transparency != Some(transparency) {
            self.transparency = Some(transparency);
            self.sink.set_transparency(transparency);
        }
        self.sink.set_marking(marking_settings(graph, &view));
        match pulled {
            Ok(v) => {
                let scene = v.data;
                // Post settings are view parameters, not scene data: a change redraws with
                // the GPU objects as they are.
                if self.scene_hash != Some(v.version.hash) {
                    self.scene_hash = Some(v.version.hash);
                    self.post = Some(post.clone());
                    self.sink.set_scene(Arc::clone(&scene), post);
                } else if self.post.as_ref() != Some(&post) {
                    self.post = Some(post.clone());
                    self.sink.set_post(post);
                }
                let bounds = scene.bounds();
                self.edit(|s| {
                    s.problem = None;
                    s.scene_camera = Some(scene.camera.clone());
                    s.scene_bounds = (!bounds.is_empty()).then_some(bounds);
                });
            }
            Err(e) => {
                let msg = e.to_string();
                self.edit(|s| s.problem = Some(msg.clone()));
                self.log(true, msg);
            }
        }
        self.edit(|s| {
            s.busy = None;
            s.frame_count = frames.max(1);
            s.pick_source = pick;
        });
    }
}

/// The structure of the first module offering a `StructureCall` that takes none itself (a
/// loader), at `frame`: what picks and the sequence panel refer to.
/// Evaluates the view's `marking::selection` text on the pick structure when the text, the
/// frame or the structure changed since `seen` (so selections set from Lua, the console or a
/// project show as the user's own clicks do): the atoms, or why the text is not a selection.
fn evaluate_selection(
    seen: &mut Option<(String, u32, usize)>,
    text: String,
    frame: u32,
    pick: Option<&PickSource>,
) -> Option<(String, BTreeSet<u32>, Option<String>)> {
    let p = pick?;
    let key = (text.clone(), frame, Arc::as_ptr(&p.structure) as usize);
    if seen.as_ref() == Some(&key) {
        return None;
    }
    *seen = Some(key);
    Some(
        match ferromol_data::select::indices_of(&p.structure, &text) {
            Ok(atoms) => (text, atoms.into_iter().collect(), None),
            Err(e) => {
                let why = format!("marking::selection `{text}`: {e}");
                (text, BTreeSet::new(), Some(why))
            }
        },
    )
}

fn pick_source(graph: &Graph, frame: u32) -> Option<PickSource> {
    let id = graph.module_ids().find(|&id| {
        let info = graph.info(id);
        info.callees.iter().any(|c| c.call == "StructureCall")
            && !info.callers.iter().any(|c| c.call == "StructureCall")
    })?;
    let info = graph.info(id);
    let slot = info.callees.iter().find(|c| c.call == "StructureCall")?;
    let name = graph.name(id).to_string();
    let v = graph
        .pull::<GetData<StructureCall>>(&format!("::{name}::{}", slot.name), FrameRequest { frame })
        .ok()?;
    Some(PickSource {
        structure: v.data,
        module: name,
    })
}
